//! Generates the blocks of an RC frame in either division system (paper §2.1,
//! DESIGN §3.2): beam-column-joint, or slab-column.

use nalgebra::Vector3;

use super::build::{Axis, Builder};
use super::{BlockInfo, Model};
use crate::record::MemberKind;
use crate::scene::{Division, FrameSpec, Scene, Section};

/// Builds the model of the scene's frame.
pub fn generate(scene: &Scene) -> Model {
    let f = &scene.frame;
    let mut b = Builder::new(&scene.sections, scene.lattice);
    let cum = |v: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0];
        for x in v {
            out.push(out.last().unwrap() + x);
        }
        out
    };
    let xs = cum(&f.bays_x);
    let ys = cum(&f.bays_y);
    let zs = cum(&f.storeys);
    let ns = f.storeys.len();
    let sec = |i: usize| &scene.sections[i];
    let has_x = !f.bays_x.is_empty();
    let has_y = !f.bays_y.is_empty();
    let floor_depth = floor_depths(f, &scene.sections);
    let density = |s: usize| sec(s).concrete.density;
    let col_plan = |k: usize| {
        let s = sec(f.column_section[k - 1]);
        (s.b, s.h)
    };

    // Foundations.
    let mut top_of: Vec<Vec<u32>> = vec![vec![0; ys.len()]; xs.len()];
    for (i, &x) in xs.iter().enumerate() {
        for (j, &y) in ys.iter().enumerate() {
            let (cb, ch) = col_plan(1);
            let m = b.member(MemberKind::Foundation, format!("foundation F({i},{j})"));
            let info = BlockInfo {
                kind: MemberKind::Foundation,
                member: m,
                storey: 0,
                grid: [i as u32, j as u32],
            };
            let half = Vector3::new(cb / 2.0, ch / 2.0, f.foundation_depth / 2.0);
            let s = f.column_section[0];
            top_of[i][j] = b.block(
                Vector3::new(x, y, -f.foundation_depth / 2.0),
                half,
                solid(half, density(s)),
                true,
                info,
            );
        }
    }

    // Floor blocks (joints, or slab-column floor blocks) per level and grid point.
    let mut floor: Vec<Vec<Vec<u32>>> = vec![vec![vec![0; ys.len()]; xs.len()]; ns + 1];
    let plan_x = if has_x {
        xs[xs.len() - 1]
    } else {
        f.tributary_width.unwrap_or(col_plan(1).0)
    };
    let plan_y = if has_y {
        ys[ys.len() - 1]
    } else {
        f.tributary_width.unwrap_or(col_plan(1).1)
    };
    for k in 1..=ns {
        let z_top = zs[k];
        let depth = floor_depth[k - 1];
        // Columns of storey k, from the floor below up to the underside of floor k.
        let z_bot = zs[k - 1];
        let z_under = z_top - depth;
        let s_col = f.column_section[k - 1];
        let (cb, ch) = col_plan(k);
        let n = f.blocks_per_column;
        let l = (z_under - z_bot) / n as f64;
        for (i, &x) in xs.iter().enumerate() {
            for (j, &y) in ys.iter().enumerate() {
                let m = b.member(MemberKind::Column, format!("column C({i},{j}) storey {k}"));
                let info = BlockInfo {
                    kind: MemberKind::Column,
                    member: m,
                    storey: k as u32,
                    grid: [i as u32, j as u32],
                };
                let half = Vector3::new(cb / 2.0, ch / 2.0, l / 2.0);
                let mut below = top_of[i][j];
                for s in 0..n {
                    let zc = z_bot + l * (s as f64 + 0.5);
                    let blk = b.block(
                        Vector3::new(x, y, zc),
                        half,
                        solid(half, density(s_col)),
                        false,
                        info,
                    );
                    b.interface(below, blk, Vector3::new(x, y, zc - l / 2.0), Axis::Z, s_col);
                    below = blk;
                }
                top_of[i][j] = below;
            }
        }
        if depth == 0.0 {
            // No beams and no slab: the column runs on into the next storey.
            continue;
        }
        // Floor blocks at level k.
        for (i, &x) in xs.iter().enumerate() {
            for (j, &y) in ys.iter().enumerate() {
                let zc = z_top - depth / 2.0;
                let blk = match f.division {
                    Division::BeamColumnJoint => {
                        let m = b.member(MemberKind::Joint, format!("joint J({i},{j}) level {k}"));
                        let info = BlockInfo {
                            kind: MemberKind::Joint,
                            member: m,
                            storey: k as u32,
                            grid: [i as u32, j as u32],
                        };
                        let half = Vector3::new(cb / 2.0, ch / 2.0, depth / 2.0);
                        b.block(
                            Vector3::new(x, y, zc),
                            half,
                            solid(half, density(s_col)),
                            false,
                            info,
                        )
                    }
                    Division::SlabColumn => {
                        // Tributary region of the grid point: half a bay each way,
                        // the column face at the edges.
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
                        let (x0, x1) = span(&xs, i, cb);
                        let (y0, y1) = span(&ys, j, ch);
                        let half = Vector3::new((x1 - x0) / 2.0, (y1 - y0) / 2.0, depth / 2.0);
                        let centre = Vector3::new(0.5 * (x0 + x1), 0.5 * (y0 + y1), zc);
                        let m = b.member(MemberKind::Slab, format!("slab S({i},{j}) level {k}"));
                        let info = BlockInfo {
                            kind: MemberKind::Slab,
                            member: m,
                            storey: k as u32,
                            grid: [i as u32, j as u32],
                        };
                        // Lumped mass: the beams, joint and slab of the region,
                        // the slab less the plan the full-depth beams and
                        // joint already fill.
                        let (ax, ay) = (x1 - x0, y1 - y0);
                        let [bx, by] = beam_widths(scene, k);
                        let full_depth = cb * ch
                            + if has_x { (ax - cb).max(0.0) * bx } else { 0.0 }
                            + if has_y { (ay - ch).max(0.0) * by } else { 0.0 };
                        let mass = slab_column_mass(scene, k, (ax, ay), (cb, ch), has_x, has_y)
                            + (ax * ay - full_depth).max(0.0) * f.slab_thickness * density(s_col)
                            + ax * ay * f.floor_extra_mass;
                        b.block(centre, half, mass, false, info)
                    }
                };
                b.interface(
                    top_of[i][j],
                    blk,
                    Vector3::new(x, y, z_under),
                    Axis::Z,
                    s_col,
                );
                floor[k][i][j] = blk;
                top_of[i][j] = blk;
            }
        }
        // Beams (beam-column-joint) or floor-to-floor bonds (slab-column).
        let total_beam_len = beam_length_sum(&xs, &ys, cb, ch, has_x, has_y);
        // The slab over the gross plan, to the columns' outer faces where there
        // are bays, less the plan of the full-depth beams and joints that
        // already carry its depth (docs/scene-format.md, floor mass).
        let gross = |has: bool, plan: f64, face: f64| if has { plan + face } else { plan };
        let gross_area = gross(has_x, plan_x, cb) * gross(has_y, plan_y, ch);
        let full_depth_area = (xs.len() * ys.len()) as f64 * cb * ch
            + beam_plan_area(&xs, &ys, (cb, ch), beam_widths(scene, k), (has_x, has_y));
        let slab_mass = (gross_area - full_depth_area).max(0.0) * f.slab_thickness * density(s_col)
            + gross_area * f.floor_extra_mass;
        for (axis, along, n_lines, s_beam) in [
            (Axis::X, &xs, ys.len(), f.beam_x_section[k - 1]),
            (Axis::Y, &ys, xs.len(), f.beam_y_section[k - 1]),
        ] {
            if along.len() < 2 {
                continue;
            }
            let sb = sec(s_beam);
            let zc = z_top - sb.h / 2.0;
            for line in 0..n_lines {
                for bay in 0..along.len() - 1 {
                    let (ia, ja, ib, jb) = match axis {
                        Axis::X => (bay, line, bay + 1, line),
                        _ => (line, bay, line, bay + 1),
                    };
                    let (pa, pb) = (floor[k][ia][ja], floor[k][ib][jb]);
                    let face = if axis == Axis::X { cb } else { ch };
                    let other = |v: f64| match axis {
                        Axis::X => Vector3::new(v, ys[line], zc),
                        _ => Vector3::new(xs[line], v, zc),
                    };
                    match f.division {
                        Division::SlabColumn => {
                            let mid = 0.5 * (along[bay] + along[bay + 1]);
                            b.interface(pa, pb, other(mid), axis, s_beam);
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
                            let m = b.member(MemberKind::Beam, label);
                            let info = BlockInfo {
                                kind: MemberKind::Beam,
                                member: m,
                                storey: k as u32,
                                grid: [ia as u32, ja as u32],
                            };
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
                                let blk = b.block(
                                    other(c),
                                    half,
                                    solid(half, sb.concrete.density) + extra,
                                    false,
                                    info,
                                );
                                b.interface(prev, blk, other(c - l / 2.0), axis, s_beam);
                                prev = blk;
                            }
                            b.interface(prev, pb, other(end), axis, s_beam);
                        }
                    }
                }
            }
        }
    }
    b.finish()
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

/// Total clear length of the beams of one level [m].
fn beam_length_sum(xs: &[f64], ys: &[f64], cb: f64, ch: f64, has_x: bool, has_y: bool) -> f64 {
    let mut sum = 0.0;
    if has_x {
        sum += ((xs[xs.len() - 1] - xs[0]) - (xs.len() - 1) as f64 * cb) * ys.len() as f64;
    }
    if has_y {
        sum += ((ys[ys.len() - 1] - ys[0]) - (ys.len() - 1) as f64 * ch) * xs.len() as f64;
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
    let mut a = 0.0;
    if has_x {
        a += ((xs[xs.len() - 1] - xs[0]) - (xs.len() - 1) as f64 * cb) * ys.len() as f64 * bx;
    }
    if has_y {
        a += ((ys[ys.len() - 1] - ys[0]) - (ys.len() - 1) as f64 * ch) * xs.len() as f64 * by;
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
