//! Debris distribution after a collapse: extents beyond the footprint, throw,
//! pile-height map and mass against distance. Only blocks that have fallen
//! count (see [`is_debris`]), placed relative to the ground at the same
//! instant and measured from the footprint at rest (docs/results.md).

use nalgebra::Vector3;

use crate::pipeline::world::World;
use crate::record::MemberKind;

/// Plan rectangle of the building at rest \[m\].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Footprint {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

impl Footprint {
    /// The plan outline of the foundations (the columns' outer faces).
    pub fn of(w: &World) -> Footprint {
        let b = &w.bodies.blocks;
        let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for i in 0..b.len() {
            if b.info[i].kind == MemberKind::Foundation {
                for k in 0..2 {
                    min[k] = min[k].min(b.position[i][k] - b.half_extents[i][k]);
                    max[k] = max[k].max(b.position[i][k] + b.half_extents[i][k]);
                }
            }
        }
        Footprint { min, max }
    }

    /// Horizontal distance of a point from the rectangle (0 inside).
    pub fn distance(&self, x: f64, y: f64) -> f64 {
        let dx = (self.min[0] - x).max(x - self.max[0]).max(0.0);
        let dy = (self.min[1] - y).max(y - self.max[1]).max(0.0);
        dx.hypot(dy)
    }
}

/// A block is debris once it is this far below its level at t = 0, relative
/// to the ground \[m\].
pub const DEBRIS_DROP: f64 = 0.5;

/// Whether block `i` has fallen: down by more than [`DEBRIS_DROP`] relative to
/// the ground, or separated from every block it was bonded to. Foundations
/// and blocks removed by a blast are never debris.
pub fn is_debris(w: &World, i: usize) -> bool {
    if w.bodies.blocks.kinematic[i] || w.bodies.removed[i] {
        return false;
    }
    let adj = w.topology.adjacency.of(i);
    let separated = !adj.is_empty()
        && adj
            .iter()
            .all(|&(f, _)| !w.topology.interfaces.active[f as usize]);
    separated || -super::response::relative_displacement(w, i).z > DEBRIS_DROP
}

/// Side of a pile-height cell \[m\].
pub const CELL: f64 = 1.0;

#[derive(Clone, Debug, PartialEq)]
pub struct DebrisReport {
    pub footprint: Footprint,
    /// How far debris reaches beyond the footprint in +x, −x, +y, −y \[m\].
    pub extent: [f64; 4],
    /// Largest distance of a block centre from the footprint \[m\].
    pub max_throw: f64,
    /// Highest debris top \[m\] anywhere.
    pub max_height: f64,
    /// Pile-height grid: origin (lower-left corner), cell size, `nx` x `ny`
    /// heights row by row from −y to +y \[m\].
    pub origin: [f64; 2],
    pub cell: f64,
    pub nx: usize,
    pub ny: usize,
    pub heights: Vec<f64>,
    /// Mass \[kg\] whose centres lie within each 1 m band of distance from the
    /// footprint; band 0 is inside it.
    pub mass_by_distance: Vec<f64>,
}

impl DebrisReport {
    pub fn compute(w: &World, footprint: Footprint) -> DebrisReport {
        let b = &w.bodies.blocks;
        let live: Vec<usize> = (0..b.len()).filter(|&i| is_debris(w, i)).collect();
        // Where each block is relative to the ground, which carries the
        // footprint with it.
        let at = |i: usize| b.position[i] - w.ground.displacement;
        // AABB of each block from its rotated half-extents.
        let aabb = |i: usize| {
            let r = b.rotation[i].abs();
            let h = r * b.half_extents[i];
            (at(i) - h, at(i) + h)
        };
        let mut extent = [0.0f64; 4];
        let mut max_throw = 0.0f64;
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for &i in &live {
            let (a, c) = aabb(i);
            extent[0] = extent[0].max(c.x - footprint.max[0]);
            extent[1] = extent[1].max(footprint.min[0] - a.x);
            extent[2] = extent[2].max(c.y - footprint.max[1]);
            extent[3] = extent[3].max(footprint.min[1] - a.y);
            max_throw = max_throw.max(footprint.distance(at(i).x, at(i).y));
            lo = lo.inf(&a);
            hi = hi.sup(&c);
        }
        if live.is_empty() {
            lo = Vector3::new(footprint.min[0], footprint.min[1], 0.0);
            hi = Vector3::new(footprint.max[0], footprint.max[1], 0.0);
        }
        let origin = [
            lo.x.min(footprint.min[0]).floor() - CELL,
            lo.y.min(footprint.min[1]).floor() - CELL,
        ];
        // At most 4096 cells a side, whatever the spread (a thrown block far away
        // is cut to the edge, not an overflow).
        let cells = |span: f64| ((span / CELL).ceil().clamp(0.0, 4095.0)) as usize + 1;
        let nx = cells(hi.x.max(footprint.max[0]) - origin[0]);
        let ny = cells(hi.y.max(footprint.max[1]) - origin[1]);
        let mut heights = vec![0.0f64; nx * ny];
        let mut max_height = 0.0f64;
        for &i in &live {
            let (a, c) = aabb(i);
            let top = c.z.max(0.0);
            max_height = max_height.max(top);
            // Every cell the block's plan box overlaps gets its top.
            let cx0 = (((a.x - origin[0]) / CELL).floor().max(0.0) as usize).min(nx - 1);
            let cx1 = (((c.x - origin[0]) / CELL).floor().max(0.0) as usize).min(nx - 1);
            let cy0 = (((a.y - origin[1]) / CELL).floor().max(0.0) as usize).min(ny - 1);
            let cy1 = (((c.y - origin[1]) / CELL).floor().max(0.0) as usize).min(ny - 1);
            for cy in cy0..=cy1 {
                for cx in cx0..=cx1 {
                    let h = &mut heights[cy * nx + cx];
                    *h = h.max(top);
                }
            }
        }
        let mut mass_by_distance = Vec::new();
        for &i in &live {
            let d = footprint.distance(at(i).x, at(i).y);
            let band = if d <= 0.0 {
                0
            } else {
                1 + (d / CELL).floor().min(4096.0) as usize
            };
            if mass_by_distance.len() <= band {
                mass_by_distance.resize(band + 1, 0.0);
            }
            mass_by_distance[band] += b.mass[i];
        }
        DebrisReport {
            footprint,
            extent: extent.map(|e| e.max(0.0)),
            max_throw,
            max_height,
            origin,
            cell: CELL,
            nx,
            ny,
            heights,
            mass_by_distance,
        }
    }

    /// The map and histogram as stored in recordings.
    pub fn grid(&self) -> crate::record::DebrisGrid {
        crate::record::DebrisGrid {
            origin: self.origin,
            cell: self.cell,
            nx: self.nx as u32,
            ny: self.ny as u32,
            heights: self.heights.clone(),
            mass_by_distance: self.mass_by_distance.clone(),
        }
    }

    pub fn metrics(&self, building_height: f64) -> Vec<(String, f64)> {
        let mut out = vec![
            ("debris_extent_plus_x_m".to_string(), self.extent[0]),
            ("debris_extent_minus_x_m".to_string(), self.extent[1]),
            ("debris_extent_plus_y_m".to_string(), self.extent[2]),
            ("debris_extent_minus_y_m".to_string(), self.extent[3]),
            ("debris_max_throw_m".to_string(), self.max_throw),
            ("debris_pile_height_m".to_string(), self.max_height),
        ];
        if building_height > 0.0 {
            let reach = self.extent.iter().copied().fold(0.0, f64::max);
            out.push((
                "debris_extent_over_height".to_string(),
                reach / building_height,
            ));
        }
        out
    }
}
