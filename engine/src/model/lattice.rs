//! Concrete lattices of a section and where their springs sit (paper Fig. 4,
//! docs/spring-laws.md).
//!
//! Default layout (the paper's figure is not available): the cover ring is cut
//! into 4 corner pieces and 4 side strips (8 shell lattices), the core into a
//! 4 x 2 grid with 4 along the longer side (8 core lattices). Refinement `r`
//! splits each side strip into `r` pieces and the core into `4r x 2r`.
//!
//! The moment-preserving placement keeps the section's area and both second
//! moments with every spring inside the section, because a spring's position
//! is also where its strain — cracking, crushing — is evaluated: shell springs
//! sit on the faces with re-weighted areas, core positions are scaled within
//! the core.

use nalgebra::{Matrix3, Vector3};

use crate::record::SpringKind;
use crate::scene::{Placement, Section};

/// One lattice: its spring position (section coordinates, m), the area its
/// spring stands for (m²; the lattice's own area except for re-weighted shell
/// springs of the moment-preserving placement) and whether it is shell or core.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub y: f64,
    pub z: f64,
    pub area: f64,
    pub kind: SpringKind,
}

/// A rectangle `[y0, y1] x [z0, z1]`.
#[derive(Clone, Copy)]
struct Rect(f64, f64, f64, f64);

impl Rect {
    fn area(&self) -> f64 {
        (self.1 - self.0) * (self.3 - self.2)
    }

    fn centre(&self) -> (f64, f64) {
        (0.5 * (self.0 + self.1), 0.5 * (self.2 + self.3))
    }

    /// Second moments about the section axes: `∫ y² dA`, `∫ z² dA`.
    fn second_moments(&self) -> (f64, f64) {
        let w = self.3 - self.2;
        let h = self.1 - self.0;
        (
            w * (self.1.powi(3) - self.0.powi(3)) / 3.0,
            h * (self.3.powi(3) - self.2.powi(3)) / 3.0,
        )
    }

    /// Splits into `ny x nz` equal pieces.
    fn grid(&self, ny: u32, nz: u32, out: &mut Vec<Rect>) {
        let dy = (self.1 - self.0) / ny as f64;
        let dz = (self.3 - self.2) / nz as f64;
        for i in 0..ny {
            for j in 0..nz {
                let y0 = self.0 + dy * i as f64;
                let z0 = self.2 + dz * j as f64;
                out.push(Rect(y0, y0 + dy, z0, z0 + dz));
            }
        }
    }
}

/// The concrete lattices of `section` at refinement `r` with the given placement.
pub fn cells(section: &Section, refinement: u32, placement: Placement) -> Vec<Cell> {
    let (b, h, c) = (section.b / 2.0, section.h / 2.0, section.cover);
    let (bi, hi) = (b - c, h - c);
    let r = refinement.max(1);
    let mut shell = Vec::new();
    // Corners.
    for (y0, z0) in [(-b, -h), (bi, -h), (-b, hi), (bi, hi)] {
        shell.push(Rect(y0, y0 + c, z0, z0 + c));
    }
    // Side strips along the width (top and bottom) and the depth (left, right).
    Rect(-bi, bi, -h, -hi).grid(r, 1, &mut shell);
    Rect(-bi, bi, hi, h).grid(r, 1, &mut shell);
    Rect(-b, -bi, -hi, hi).grid(1, r, &mut shell);
    Rect(bi, b, -hi, hi).grid(1, r, &mut shell);
    let mut core = Vec::new();
    let (ny, nz) = if bi >= hi {
        (4 * r, 2 * r)
    } else {
        (2 * r, 4 * r)
    };
    Rect(-bi, bi, -hi, hi).grid(ny, nz, &mut core);

    // A section without cover (0 mm) has no shell: its cells would have no area,
    // and a spring of no area has no stiffness and no strength (the Popovics
    // exponent of its law would be 0/0), so none is made.
    shell.retain(|r| r.area() > 0.0);
    let mut out = Vec::with_capacity(shell.len() + core.len());
    match placement {
        Placement::Centroid => {
            push_scaled(&shell, (1.0, 1.0), SpringKind::ConcreteShell, &mut out);
            push_scaled(&core, (1.0, 1.0), SpringKind::ConcreteCore, &mut out);
        }
        Placement::MomentPreserving => {
            // Springs on the faces at their true areas if the moments allow,
            // else re-weighted areas, else moved slightly inward from the faces,
            // and only if none of these exists scaled outward.
            let placed = on_faces_scaled(&shell, b, h, false)
                .or_else(|| on_outline(&shell, b, h))
                .or_else(|| on_faces_scaled(&shell, b, h, true));
            match placed {
                Some(cells) => out.extend(cells),
                None => push_scaled(
                    &shell,
                    moment_scale(&shell),
                    SpringKind::ConcreteShell,
                    &mut out,
                ),
            }
            // Scaled core positions stay inside the core: the outermost of `n`
            // equal cells moves from (1 − 1/n) to at most 0.78 of the half-width.
            push_scaled(
                &core,
                moment_scale(&core),
                SpringKind::ConcreteCore,
                &mut out,
            );
        }
    }
    out
}

/// Springs at the cell centroids scaled by `(sy, sz)` from the section centre.
fn push_scaled(rects: &[Rect], (sy, sz): (f64, f64), kind: SpringKind, out: &mut Vec<Cell>) {
    for rect in rects {
        let (y, z) = rect.centre();
        out.push(Cell {
            y: y * sy,
            z: z * sz,
            area: rect.area(),
            kind,
        });
    }
}

/// Position of a cell's spring with the coordinate across each face the cell
/// touches moved onto that face; also whether it was moved, per axis.
fn snapped(r: &Rect, b: f64, h: f64) -> (f64, f64, bool, bool) {
    let touches = |lo: f64, hi: f64, face: f64| {
        (lo.abs() - face).abs() < 1e-12 * face || (hi.abs() - face).abs() < 1e-12 * face
    };
    let (y, z) = r.centre();
    let (ty, tz) = (touches(r.0, r.1, b), touches(r.2, r.3, h));
    (
        if ty { b.copysign(y) } else { y },
        if tz { h.copysign(z) } else { z },
        ty,
        tz,
    )
}

/// Shell springs on the faces with their true areas, the second moment about
/// each axis restored by scaling coordinates along that axis: those not on a
/// face (while they stay inside), or all of them, inward, when the springs on
/// the faces alone already carry more than the true moment (only with
/// `inward`).
/// `None` when that cannot keep both moments (a cell straddling the axis has
/// no lever arm to scale, e.g. the side strips at refinement 1).
fn on_faces_scaled(rects: &[Rect], b: f64, h: f64, inward: bool) -> Option<Vec<Cell>> {
    let pts: Vec<_> = rects.iter().map(|r| snapped(r, b, h)).collect();
    let mut scale = [(1.0, 1.0); 2];
    for (axis, face) in [(0usize, b), (1, h)] {
        let (mut on, mut off, mut off_max, mut truth) = (0.0, 0.0, 0.0f64, 0.0);
        for (r, p) in rects.iter().zip(&pts) {
            let (c, moved) = if axis == 0 { (p.0, p.2) } else { (p.1, p.3) };
            let a = r.area();
            if moved {
                on += a * c * c;
            } else {
                off += a * c * c;
                off_max = off_max.max(c.abs());
            }
            truth += if axis == 0 {
                r.second_moments().0
            } else {
                r.second_moments().1
            };
        }
        scale[axis] = if on > truth {
            if !inward {
                return None;
            }
            let s = (truth / (on + off)).sqrt();
            (s, s)
        } else if off > 0.0 {
            let s = ((truth - on) / off).sqrt();
            if s * off_max > face {
                return None;
            }
            (1.0, s)
        } else {
            return None;
        };
    }
    Some(
        rects
            .iter()
            .zip(&pts)
            .map(|(r, p)| {
                let sy = if p.2 { scale[0].0 } else { scale[0].1 };
                let sz = if p.3 { scale[1].0 } else { scale[1].1 };
                Cell {
                    y: p.0 * sy,
                    z: p.1 * sz,
                    area: r.area(),
                    kind: SpringKind::ConcreteShell,
                }
            })
            .collect(),
    )
}

/// Shell springs on the section's outline, with areas that keep the shell's
/// area and both second moments. Each cell's spring moves from its centroid to
/// the face the cell lies on (corners to the corner), so the extreme fibres,
/// where a section cracks first and crushes first, carry springs; the areas of
/// the corners, of the cells on the width faces and of those on the depth faces
/// are scaled by one factor each, solved from the three moments (the layout is
/// symmetric, so the centroid stays at the centre). This is the
/// lumping of Gauss–Lobatto fibre integration, which also puts points on the
/// faces. `None` when a weight would not be positive; the caller then scales.
fn on_outline(rects: &[Rect], b: f64, h: f64) -> Option<Vec<Cell>> {
    if rects.is_empty() {
        return Some(Vec::new());
    }
    let on = |lo: f64, hi: f64, face: f64, c: f64| {
        if (lo.abs() - face).abs() < 1e-12 * face || (hi.abs() - face).abs() < 1e-12 * face {
            face.copysign(c)
        } else {
            c
        }
    };
    // Each cell on the faces it touches; its class: 0 corner (both faces),
    // 1 on a width face (z = ±h), 2 on a depth face (y = ±b).
    let points: Vec<(f64, f64, f64, usize)> = rects
        .iter()
        .map(|r| {
            let (y, z) = r.centre();
            let (py, pz) = (on(r.0, r.1, b, y), on(r.2, r.3, h, z));
            let class = match (py != y || py.abs() == b, pz != z || pz.abs() == h) {
                (true, true) => 0,
                (false, true) => 1,
                _ => 2,
            };
            (py, pz, r.area(), class)
        })
        .collect();
    let (mut area, mut iy, mut iz) = (0.0, 0.0, 0.0);
    for r in rects {
        let (sy, sz) = r.second_moments();
        area += r.area();
        iy += sy;
        iz += sz;
    }
    // One area factor per class, from the three moments.
    let mut m = Matrix3::zeros();
    for &(y, z, a, class) in &points {
        m[(0, class)] += a;
        m[(1, class)] += a * y * y;
        m[(2, class)] += a * z * z;
    }
    let factor = m.try_inverse()? * Vector3::new(area, iy, iz);
    let cells: Vec<Cell> = points
        .iter()
        .map(|&(y, z, a, class)| Cell {
            y,
            z,
            area: a * factor[class],
            kind: SpringKind::ConcreteShell,
        })
        .collect();
    cells
        .iter()
        .all(|c| c.area.is_finite() && c.area > 0.0)
        .then_some(cells)
}

/// Scale factors on spring positions that make the point springs of a part keep
/// the part's true second moments about both axes. Centroids miss each cell's
/// own `A w²/12`; scaling outward from the (symmetric) section centre restores
/// it without moving the centroid of the part.
fn moment_scale(rects: &[Rect]) -> (f64, f64) {
    let (mut true_y, mut true_z, mut point_y, mut point_z) = (0.0, 0.0, 0.0, 0.0);
    for r in rects {
        let (iy, iz) = r.second_moments();
        let (y, z) = r.centre();
        true_y += iy;
        true_z += iz;
        point_y += r.area() * y * y;
        point_z += r.area() * z * z;
    }
    let scale = |t: f64, p: f64| if p > 0.0 { (t / p).sqrt() } else { 1.0 };
    (scale(true_y, point_y), scale(true_z, point_z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{ConcreteMaterial, SteelMaterial};

    fn section(b: f64, h: f64, cover: f64) -> Section {
        Section {
            name: "test".into(),
            b,
            h,
            cover,
            concrete: ConcreteMaterial {
                fc: 20e6,
                ft: 2e6,
                ec: 30e9,
                eps_co: 0.002,
                eps_cu: 0.0033,
                density: 2500.0,
            },
            steel: SteelMaterial {
                fy: 335e6,
                es: 200e9,
                hardening: 0.01,
                eps_su: 0.1,
            },
            bars: vec![],
            stirrups: None,
            cohesion: 1e6,
            friction: 0.6,
        }
    }

    /// Σ A y² (about the depth axis, i.e. bending with y lever arms) / true I.
    fn moment_ratio(cells: &[Cell], s: &Section) -> (f64, f64) {
        let iy: f64 = cells.iter().map(|c| c.area * c.y * c.y).sum();
        let iz: f64 = cells.iter().map(|c| c.area * c.z * c.z).sum();
        (
            iy / (s.h * s.b.powi(3) / 12.0),
            iz / (s.b * s.h.powi(3) / 12.0),
        )
    }

    #[test]
    fn default_layout_is_8_plus_8_covering_the_section() {
        let s = section(0.5, 0.5, 0.03);
        let cells = cells(&s, 1, Placement::Centroid);
        let shell = cells
            .iter()
            .filter(|c| c.kind == SpringKind::ConcreteShell)
            .count();
        let core = cells
            .iter()
            .filter(|c| c.kind == SpringKind::ConcreteCore)
            .count();
        assert_eq!((shell, core), (8, 8));
        let area: f64 = cells.iter().map(|c| c.area).sum();
        assert!((area - 0.25).abs() < 1e-12);
        let cy: f64 = cells.iter().map(|c| c.area * c.y).sum();
        assert!(cy.abs() < 1e-12, "centroid stays at the centre");
    }

    #[test]
    fn centroid_placement_loses_second_moment_and_converges_with_refinement() {
        let s = section(0.5, 0.5, 0.03);
        let (r1, _) = moment_ratio(&cells(&s, 1, Placement::Centroid), &s);
        let (r2, _) = moment_ratio(&cells(&s, 2, Placement::Centroid), &s);
        let (r4, _) = moment_ratio(&cells(&s, 4, Placement::Centroid), &s);
        // About 80–90 % at the paper's 8 + 8 count (docs/spring-laws.md).
        assert!(r1 > 0.80 && r1 < 0.92, "8+8 keeps {r1}");
        assert!(r1 < r2 && r2 < r4 && r4 < 1.0);
        assert!(
            1.0 - r4 < (1.0 - r1) / 4.0,
            "error falls at least like 1/r: {r1} {r4}"
        );
    }

    #[test]
    fn moment_preserving_placement_keeps_both_second_moments() {
        for (b, h) in [(0.5, 0.5), (0.25, 0.6), (0.6, 0.3)] {
            let s = section(b, h, 0.03);
            let (ry, rz) = moment_ratio(&cells(&s, 1, Placement::MomentPreserving), &s);
            assert!(
                (ry - 1.0).abs() < 1e-12 && (rz - 1.0).abs() < 1e-12,
                "{b}x{h}: {ry} {rz}"
            );
        }
    }

    /// Every spring of the default placement lies inside the section (shell
    /// springs on the faces), with positive areas that keep the section's area
    /// and both second moments, for slender and stocky sections and covers.
    #[test]
    fn moment_preserving_springs_lie_inside_the_section() {
        for (b, h, c) in [
            (0.4, 0.6, 0.03),
            (0.5, 0.5, 0.03),
            (0.25, 0.6, 0.03),
            (0.6, 0.3, 0.03),
            (0.1, 0.12, 0.01),
            (0.3, 0.3, 0.05),
        ] {
            for r in 1..=4 {
                let s = section(b, h, c);
                let cells = cells(&s, r, Placement::MomentPreserving);
                for cell in &cells {
                    assert!(
                        cell.y.abs() <= b / 2.0 + 1e-12 && cell.z.abs() <= h / 2.0 + 1e-12,
                        "{b}x{h} c {c} r {r}: spring at ({}, {})",
                        cell.y,
                        cell.z
                    );
                    assert!(cell.area > 0.0);
                }
                let area: f64 = cells.iter().map(|c| c.area).sum();
                assert!((area - b * h).abs() < 1e-12, "{area}");
                let (ry, rz) = moment_ratio(&cells, &s);
                assert!(
                    (ry - 1.0).abs() < 1e-9 && (rz - 1.0).abs() < 1e-9,
                    "{ry} {rz}"
                );
                let top = cells.iter().map(|c| c.z).fold(f64::MIN, f64::max);
                // The extreme fibres carry springs, or springs just inside them.
                assert!(
                    top > 0.85 * h / 2.0,
                    "{b}x{h} c {c} r {r}: top spring at {top}"
                );
            }
        }
    }

    #[test]
    fn zero_cover_gives_no_shell() {
        let s = section(0.4, 0.6, 0.0);
        for p in [Placement::Centroid, Placement::MomentPreserving] {
            let cells = cells(&s, 1, p);
            assert!(cells.iter().all(|c| c.kind == SpringKind::ConcreteCore));
            assert_eq!(cells.len(), 8);
            let area: f64 = cells.iter().map(|c| c.area).sum();
            assert!((area - 0.24).abs() < 1e-12);
        }
    }

    #[test]
    fn core_grid_runs_four_along_the_longer_side() {
        let s = section(0.25, 0.6, 0.03);
        let core: Vec<_> = cells(&s, 1, Placement::Centroid)
            .into_iter()
            .filter(|c| c.kind == SpringKind::ConcreteCore)
            .collect();
        let mut zs: Vec<f64> = core.iter().map(|c| (c.z * 1e6).round()).collect();
        zs.dedup();
        zs.sort_by(f64::total_cmp);
        zs.dedup();
        assert_eq!(zs.len(), 4);
    }
}
