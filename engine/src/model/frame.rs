//! Generates the blocks of an RC frame in either division system (paper §2.1,
//! docs/ARCHITECTURE.md, "The model"): beam-column-joint, or slab-column.

use nalgebra::Vector3;

use super::build::{Axis, Builder};
use super::{BlockInfo, Model};
use crate::record::MemberKind;
use crate::scene::{Division, FrameSpec, Scene, Section};

/// Builds the model of the scene's frame: the foundations, then storey by
/// storey its columns, its floor blocks (joints or slab regions) and its beams
/// (or floor-to-floor bonds). Blocks are numbered in that order.
pub fn generate(scene: &Scene) -> Model {
    let builder =
        Builder::new(&scene.sections, scene.lattice).with_bar_buckling(scene.effects.bar_buckling);
    let mut g = FrameGen::new(scene, builder);
    g.foundations();
    for k in 1..=scene.frame.storeys.len() {
        g.columns(k);
        if g.floor_depth[k - 1] == 0.0 {
            // No beams and no slab: the column runs on into the next storey.
            continue;
        }
        g.floor_blocks(k);
        g.beams(k);
    }
    g.b.finish()
}

/// The frame being generated: grid lines, levels, and the blocks each grid
/// point ends in so far.
struct FrameGen<'a> {
    scene: &'a Scene,
    f: &'a FrameSpec,
    b: Builder<'a>,
    /// Grid lines along x and y and levels \[m\], from 0.
    xs: Vec<f64>,
    ys: Vec<f64>,
    zs: Vec<f64>,
    has_x: bool,
    has_y: bool,
    floor_depth: Vec<f64>,
    /// Plan of the frame along x and y \[m\] (the tributary width without bays).
    plan_x: f64,
    plan_y: f64,
    /// The topmost block at each grid point so far.
    top_of: Vec<Vec<u32>>,
    /// The floor block of each level and grid point.
    floor: Vec<Vec<Vec<u32>>>,
}

/// Cumulative sums from 0: grid lines from bay widths.
fn cumulative(v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0];
    for x in v {
        out.push(out.last().unwrap() + x);
    }
    out
}

impl<'a> FrameGen<'a> {
    fn new(scene: &'a Scene, b: Builder<'a>) -> Self {
        let f = &scene.frame;
        let xs = cumulative(&f.bays_x);
        let ys = cumulative(&f.bays_y);
        let zs = cumulative(&f.storeys);
        let has_x = !f.bays_x.is_empty();
        let has_y = !f.bays_y.is_empty();
        let ground_col = &scene.sections[f.column_section[0]];
        let plan_x = if has_x {
            xs[xs.len() - 1]
        } else {
            f.tributary_width.unwrap_or(ground_col.b)
        };
        let plan_y = if has_y {
            ys[ys.len() - 1]
        } else {
            f.tributary_width.unwrap_or(ground_col.h)
        };
        let top_of = vec![vec![0; ys.len()]; xs.len()];
        let floor = vec![vec![vec![0; ys.len()]; xs.len()]; f.storeys.len() + 1];
        FrameGen {
            scene,
            f,
            b,
            floor_depth: floor_depths(f, &scene.sections),
            xs,
            ys,
            zs,
            has_x,
            has_y,
            plan_x,
            plan_y,
            top_of,
            floor,
        }
    }

    fn sec(&self, i: usize) -> &'a Section {
        &self.scene.sections[i]
    }

    fn density(&self, s: usize) -> f64 {
        self.sec(s).concrete.density
    }

    /// Width and depth of the columns of storey `k` (1-based) \[m\].
    fn col_plan(&self, k: usize) -> (f64, f64) {
        let s = self.sec(self.f.column_section[k - 1]);
        (s.b, s.h)
    }

    /// The grid points `(i, j)`, x line by x line (the order blocks are
    /// numbered in).
    fn grid(&self) -> impl Iterator<Item = (usize, usize)> + use<> {
        let ny = self.ys.len();
        (0..self.xs.len()).flat_map(move |i| (0..ny).map(move |j| (i, j)))
    }

    /// A new member of `kind` called `label`, and the info of its blocks at
    /// storey (or level) `storey` and grid point `(i, j)`.
    fn member_info(
        &mut self,
        kind: MemberKind,
        label: String,
        storey: usize,
        (i, j): (usize, usize),
    ) -> BlockInfo {
        BlockInfo {
            kind,
            member: self.b.member(kind, label),
            storey: storey as u32,
            grid: [i as u32, j as u32],
        }
    }

    /// A kinematic foundation block under every grid point.
    fn foundations(&mut self) {
        let f = self.f;
        let (cb, ch) = self.col_plan(1);
        let s = f.column_section[0];
        for (i, j) in self.grid() {
            let (x, y) = (self.xs[i], self.ys[j]);
            let label = format!("foundation F({i},{j})");
            let info = self.member_info(MemberKind::Foundation, label, 0, (i, j));
            let half = Vector3::new(cb / 2.0, ch / 2.0, f.foundation_depth / 2.0);
            let mass = solid(half, self.density(s));
            self.top_of[i][j] = self.b.block(
                Vector3::new(x, y, -f.foundation_depth / 2.0),
                half,
                mass,
                true,
                info,
            );
        }
    }

    /// The columns of storey `k`, from the floor below up to the underside of
    /// floor `k`, each tied to what is below it.
    fn columns(&mut self, k: usize) {
        let f = self.f;
        let z_top = self.zs[k];
        let z_bot = self.zs[k - 1];
        let z_under = z_top - self.floor_depth[k - 1];
        let s_col = f.column_section[k - 1];
        let (cb, ch) = self.col_plan(k);
        let n = f.blocks_per_column;
        let l = (z_under - z_bot) / n as f64;
        for (i, j) in self.grid() {
            let (x, y) = (self.xs[i], self.ys[j]);
            let label = format!("column C({i},{j}) storey {k}");
            let info = self.member_info(MemberKind::Column, label, k, (i, j));
            let half = Vector3::new(cb / 2.0, ch / 2.0, l / 2.0);
            let mass = solid(half, self.density(s_col));
            let mut below = self.top_of[i][j];
            for s in 0..n {
                let zc = z_bot + l * (s as f64 + 0.5);
                let blk = self
                    .b
                    .block(Vector3::new(x, y, zc), half, mass, false, info);
                self.b
                    .interface(below, blk, Vector3::new(x, y, zc - l / 2.0), Axis::Z, s_col);
                below = blk;
            }
            self.top_of[i][j] = below;
        }
    }

    /// The floor blocks of level `k` (joints, or slab-column regions), each
    /// tied to the column below.
    fn floor_blocks(&mut self, k: usize) {
        let f = self.f;
        let z_top = self.zs[k];
        let depth = self.floor_depth[k - 1];
        let z_under = z_top - depth;
        let s_col = f.column_section[k - 1];
        for (i, j) in self.grid() {
            let (x, y) = (self.xs[i], self.ys[j]);
            let zc = z_top - depth / 2.0;
            let blk = match f.division {
                Division::BeamColumnJoint => self.joint(k, (i, j), zc),
                Division::SlabColumn => self.slab_region(k, (i, j), zc),
            };
            self.b.interface(
                self.top_of[i][j],
                blk,
                Vector3::new(x, y, z_under),
                Axis::Z,
                s_col,
            );
            self.floor[k][i][j] = blk;
            self.top_of[i][j] = blk;
        }
    }

    /// The joint block of level `k` at grid point `(i, j)`, centred at `zc`.
    fn joint(&mut self, k: usize, (i, j): (usize, usize), zc: f64) -> u32 {
        let depth = self.floor_depth[k - 1];
        let (cb, ch) = self.col_plan(k);
        let s_col = self.f.column_section[k - 1];
        let label = format!("joint J({i},{j}) level {k}");
        let info = self.member_info(MemberKind::Joint, label, k, (i, j));
        let half = Vector3::new(cb / 2.0, ch / 2.0, depth / 2.0);
        let mass = solid(half, self.density(s_col));
        self.b.block(
            Vector3::new(self.xs[i], self.ys[j], zc),
            half,
            mass,
            false,
            info,
        )
    }

    /// The slab-column floor block of level `k` at grid point `(i, j)`: its
    /// tributary region, half a bay each way and the column face at the edges.
    fn slab_region(&mut self, k: usize, (i, j): (usize, usize), zc: f64) -> u32 {
        let (f, scene) = (self.f, self.scene);
        let (has_x, has_y) = (self.has_x, self.has_y);
        let depth = self.floor_depth[k - 1];
        let (cb, ch) = self.col_plan(k);
        let s_col = f.column_section[k - 1];
        let span = |v: &[f64], idx: usize, face: f64| {
            let lo = if idx == 0 {
                v[0] - face / 2.0
            } else {
                0.5 * (v[idx - 1] + v[idx])
            };
            let hi = if idx + 1 == v.len() {
                v[idx] + face / 2.0
            } else {
                0.5 * (v[idx] + v[idx + 1])
            };
            (lo, hi)
        };
        let (x0, x1) = span(&self.xs, i, cb);
        let (y0, y1) = span(&self.ys, j, ch);
        let half = Vector3::new((x1 - x0) / 2.0, (y1 - y0) / 2.0, depth / 2.0);
        let centre = Vector3::new(0.5 * (x0 + x1), 0.5 * (y0 + y1), zc);
        let label = format!("slab S({i},{j}) level {k}");
        let info = self.member_info(MemberKind::Slab, label, k, (i, j));
        // Lumped mass: the beams, joint and slab of the region, the slab less
        // the plan the full-depth beams and joint already fill.
        let (ax, ay) = (x1 - x0, y1 - y0);
        let [bx, by] = beam_widths(scene, k);
        let full_depth = cb * ch
            + if has_x { (ax - cb).max(0.0) * bx } else { 0.0 }
            + if has_y { (ay - ch).max(0.0) * by } else { 0.0 };
        let mass = slab_column_mass(scene, k, (ax, ay), (cb, ch), has_x, has_y)
            + (ax * ay - full_depth).max(0.0) * f.slab_thickness * self.density(s_col)
            + ax * ay * f.floor_extra_mass;
        self.b.block(centre, half, mass, false, info)
    }

    /// Mass of the slab of level `k` that the beams carry \[kg\]: the slab over
    /// the gross plan, to the columns' outer faces where there are bays, less
    /// the plan of the full-depth beams and joints that already carry its depth
    /// (docs/scene-format.md, floor mass), plus the extra floor mass.
    fn slab_mass(&self, k: usize) -> f64 {
        let f = self.f;
        let (has_x, has_y) = (self.has_x, self.has_y);
        let (cb, ch) = self.col_plan(k);
        let s_col = f.column_section[k - 1];
        let gross = |has: bool, plan: f64, face: f64| if has { plan + face } else { plan };
        let gross_area = gross(has_x, self.plan_x, cb) * gross(has_y, self.plan_y, ch);
        let full_depth_area = (self.xs.len() * self.ys.len()) as f64 * cb * ch
            + beam_plan_area(
                &self.xs,
                &self.ys,
                (cb, ch),
                beam_widths(self.scene, k),
                (has_x, has_y),
            );
        (gross_area - full_depth_area).max(0.0) * f.slab_thickness * self.density(s_col)
            + gross_area * f.floor_extra_mass
    }

    /// The beams of level `k` (beam-column-joint), carrying the slab's mass
    /// by length, or the floor-to-floor bonds (slab-column).
    fn beams(&mut self, k: usize) {
        let f = self.f;
        let (cb, ch) = self.col_plan(k);
        let total_beam_len = beam_length_sum(&self.xs, &self.ys, cb, ch, self.has_x, self.has_y);
        let slab_mass = self.slab_mass(k);
        let (xs, ys) = (self.xs.clone(), self.ys.clone());
        for (axis, along, n_lines, s_beam) in [
            (Axis::X, &xs, ys.len(), f.beam_x_section[k - 1]),
            (Axis::Y, &ys, xs.len(), f.beam_y_section[k - 1]),
        ] {
            if along.len() < 2 {
                continue;
            }
            let sb = self.sec(s_beam);
            let zc = self.zs[k] - sb.h / 2.0;
            for line in 0..n_lines {
                for bay in 0..along.len() - 1 {
                    let (ia, ja, ib, jb) = match axis {
                        Axis::X => (bay, line, bay + 1, line),
                        _ => (line, bay, line, bay + 1),
                    };
                    let (pa, pb) = (self.floor[k][ia][ja], self.floor[k][ib][jb]);
                    let face = if axis == Axis::X { cb } else { ch };
                    let other = |v: f64| match axis {
                        Axis::X => Vector3::new(v, ys[line], zc),
                        _ => Vector3::new(xs[line], v, zc),
                    };
                    match f.division {
                        Division::SlabColumn => {
                            let mid = 0.5 * (along[bay] + along[bay + 1]);
                            self.b.interface(pa, pb, other(mid), axis, s_beam);
                        }
                        Division::BeamColumnJoint => {
                            let start = along[bay] + face / 2.0;
                            let end = along[bay + 1] - face / 2.0;
                            let nb = f.blocks_per_beam;
                            let l = (end - start) / nb as f64;
                            let label = match axis {
                                Axis::X => format!("beam BX({ia}-{ib},{line}) level {k}"),
                                _ => format!("beam BY({line},{ja}-{jb}) level {k}"),
                            };
                            let info = self.member_info(MemberKind::Beam, label, k, (ia, ja));
                            let half = match axis {
                                Axis::X => Vector3::new(l / 2.0, sb.b / 2.0, sb.h / 2.0),
                                _ => Vector3::new(sb.b / 2.0, l / 2.0, sb.h / 2.0),
                            };
                            let extra = if total_beam_len > 0.0 {
                                slab_mass * l / total_beam_len
                            } else {
                                0.0
                            };
                            let mut prev = pa;
                            for s in 0..nb {
                                let c = start + l * (s as f64 + 0.5);
                                let blk = self.b.block(
                                    other(c),
                                    half,
                                    solid(half, sb.concrete.density) + extra,
                                    false,
                                    info,
                                );
                                self.b
                                    .interface(prev, blk, other(c - l / 2.0), axis, s_beam);
                                prev = blk;
                            }
                            self.b.interface(prev, pb, other(end), axis, s_beam);
                        }
                    }
                }
            }
        }
    }
}

/// Depth of the floor at each level (level `k`, 1-based, at `k - 1`): the
/// deepest beam framing in, or the slab in a slab-column frame without beams;
/// zero where nothing spans (the columns run on). Shared with the scene checks
/// so they test the very dimensions the blocks are built from.
pub fn floor_depths(f: &FrameSpec, sections: &[Section]) -> Vec<f64> {
    let (has_x, has_y) = (!f.bays_x.is_empty(), !f.bays_y.is_empty());
    (0..f.storeys.len())
        .map(|k| {
            let mut d: f64 = 0.0;
            if has_x {
                d = d.max(sections[f.beam_x_section[k]].h);
            }
            if has_y {
                d = d.max(sections[f.beam_y_section[k]].h);
            }
            if f.division == Division::SlabColumn && d == 0.0 {
                d = f.slab_thickness;
            }
            d
        })
        .collect()
}

/// Mass of a solid cuboid of half-extents `half`.
fn solid(half: Vector3<f64>, density: f64) -> f64 {
    8.0 * half.x * half.y * half.z * density
}

/// Clear length of the x beams and of the y beams of one level [m] (zero
/// along an axis without bays).
fn beam_lengths(
    xs: &[f64],
    ys: &[f64],
    (cb, ch): (f64, f64),
    (has_x, has_y): (bool, bool),
) -> [f64; 2] {
    let clear = |has: bool, along: &[f64], face: f64, lines: usize| {
        if has {
            ((along[along.len() - 1] - along[0]) - (along.len() - 1) as f64 * face) * lines as f64
        } else {
            0.0
        }
    };
    [
        clear(has_x, xs, cb, ys.len()),
        clear(has_y, ys, ch, xs.len()),
    ]
}

/// Total clear length of the beams of one level [m].
fn beam_length_sum(xs: &[f64], ys: &[f64], cb: f64, ch: f64, has_x: bool, has_y: bool) -> f64 {
    let [lx, ly] = beam_lengths(xs, ys, (cb, ch), (has_x, has_y));
    let mut sum = 0.0;
    if has_x {
        sum += lx;
    }
    if has_y {
        sum += ly;
    }
    sum
}

/// Widths of the x and y beams of level `k` [m].
fn beam_widths(scene: &Scene, k: usize) -> [f64; 2] {
    let f = &scene.frame;
    [
        scene.sections[f.beam_x_section[k - 1]].b,
        scene.sections[f.beam_y_section[k - 1]].b,
    ]
}

/// Plan area of the beams of one level between the column faces [m²].
fn beam_plan_area(
    xs: &[f64],
    ys: &[f64],
    (cb, ch): (f64, f64),
    [bx, by]: [f64; 2],
    (has_x, has_y): (bool, bool),
) -> f64 {
    let [lx, ly] = beam_lengths(xs, ys, (cb, ch), (has_x, has_y));
    let mut a = 0.0;
    if has_x {
        a += lx * bx;
    }
    if has_y {
        a += ly * by;
    }
    a
}

/// Mass of the beams, joint and slab in a slab-column floor block's tributary
/// region of size `(ax, ay)` at level `k` (slab and extra floor mass excluded).
fn slab_column_mass(
    scene: &Scene,
    k: usize,
    (ax, ay): (f64, f64),
    (cb, ch): (f64, f64),
    has_x: bool,
    has_y: bool,
) -> f64 {
    let f = &scene.frame;
    let mut m = 0.0;
    let depth_x = scene.sections[f.beam_x_section[k - 1]].h;
    let depth_y = scene.sections[f.beam_y_section[k - 1]].h;
    let joint_depth = if has_x || has_y {
        depth_x.max(depth_y)
    } else {
        f.slab_thickness
    };
    let col = &scene.sections[f.column_section[k - 1]];
    m += cb * ch * joint_depth * col.concrete.density;
    if has_x {
        let s = &scene.sections[f.beam_x_section[k - 1]];
        m += (ax - cb).max(0.0) * s.b * s.h * s.concrete.density;
    }
    if has_y {
        let s = &scene.sections[f.beam_y_section[k - 1]];
        m += (ay - ch).max(0.0) * s.b * s.h * s.concrete.density;
    }
    m
}
