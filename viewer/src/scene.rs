//! From a [`Snapshot`] to what the renderer draws: per-block instances, the model's
//! bounds for the camera, and the ground square under it.

use std::collections::HashSet;

use glam::Vec3;
use types::ModelRecord;

use crate::camera::Bounds;
use crate::colour::{ColourMode, block_colours};
use crate::filter::{BlockFilter, visible_blocks};
use crate::picking::PickBox;
use crate::render::{BlockInstance, Ground};
use crate::store::Snapshot;

/// One instance per block that `filter` shows, coloured by `mode`; blocks in
/// `selected` are highlighted.
pub fn block_instances(
    model: &ModelRecord,
    snapshot: &Snapshot,
    mode: ColourMode,
    selected: &HashSet<usize>,
    filter: &BlockFilter,
) -> Vec<BlockInstance> {
    let colours = block_colours(mode, model, &snapshot.frame, &snapshot.velocities);
    visible_blocks(model, snapshot, filter)
        .map(|i| {
            let c = colours[i];
            BlockInstance {
                centre: snapshot.positions[i].map(|v| v as f32),
                half_extents: model.blocks[i].half_extents.map(|v| v as f32),
                orientation: snapshot.orientations[i].map(|v| v as f32),
                colour: [
                    c[0],
                    c[1],
                    c[2],
                    if selected.contains(&i) { 1.0 } else { 0.0 },
                ],
            }
        })
        .collect()
}

/// Boxes for picking, each with its block's index: the blocks drawn and no others.
pub fn pick_boxes<'a>(
    model: &'a ModelRecord,
    snapshot: &'a Snapshot,
    filter: &'a BlockFilter,
) -> impl Iterator<Item = (usize, PickBox)> + 'a {
    visible_blocks(model, snapshot, filter).map(|i| {
        let (p, q) = (snapshot.positions[i], snapshot.orientations[i]);
        (
            i,
            PickBox {
                centre: Vec3::from_array(p.map(|v| v as f32)),
                orientation: glam::Quat::from_array(q.map(|v| v as f32)).normalize(),
                half_extents: Vec3::from_array(model.blocks[i].half_extents.map(|v| v as f32)),
            },
        )
    })
}

/// Bounds of blocks at the given positions (each block as its bounding sphere).
pub fn bounds(model: &ModelRecord, positions: &[[f64; 3]]) -> Bounds {
    Bounds::of_spheres(model.blocks.iter().zip(positions).map(|(b, p)| {
        let h = Vec3::from_array(b.half_extents.map(|v| v as f32));
        (Vec3::from_array(p.map(|v| v as f32)), h.length())
    }))
}

/// Merges two bounds.
pub fn union(a: Bounds, b: Bounds) -> Bounds {
    Bounds {
        min: a.min.min(b.min),
        max: a.max.max(b.max),
    }
}

/// The ground square at z = 0 under the model, large enough for its debris field, with
/// a grid of 1 m (or 10 m for large sites).
pub fn ground_for(bounds: &Bounds) -> Ground {
    let c = bounds.centre();
    let half_extent = (bounds.radius() * 2.5).max(5.0);
    let spacing = if half_extent > 150.0 { 10.0 } else { 1.0 };
    Ground {
        centre: [c.x, c.y],
        height: 0.0,
        half_extent,
        spacing,
    }
}
