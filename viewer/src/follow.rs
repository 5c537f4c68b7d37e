//! "Follow the debris": where the moving part of a collapse is, and a camera
//! target that glides after it.
//!
//! The debris are the blocks that have come free (every interface gone) or move
//! faster than [`MOVING_SPEED`]; kinematic blocks (foundations riding the ground
//! motion) never count. Their mass-weighted centre is the goal: a mass-weighted
//! centre moves little when one light piece flies off, where a bounding box would
//! jump. The camera target approaches the goal exponentially with time constant
//! [`TIME_CONSTANT`] of wall-clock time, so the view neither jitters when blocks
//! join or leave the set nor depends on the frame rate.

use glam::Vec3;
use types::{BlockState, ModelRecord};

use crate::store::Snapshot;

/// Speed above which a block counts as moving debris \[m/s\]: above the sway of
/// settling under gravity, below a falling block's speed after a few centimetres.
pub const MOVING_SPEED: f64 = 0.5;

/// Time constant of the camera target's approach to the debris \[s\] (wall clock).
pub const TIME_CONSTANT: f64 = 0.6;

/// Mass-weighted centre of the debris among the blocks `candidates` (the blocks
/// drawn), `None` while nothing has come free or moves.
pub fn debris_centre(
    model: &ModelRecord,
    snapshot: &Snapshot,
    candidates: impl IntoIterator<Item = usize>,
) -> Option<Vec3> {
    let mut mass = 0.0;
    let mut moment = [0.0f64; 3];
    for i in candidates {
        let Some(b) = model.blocks.get(i) else {
            continue;
        };
        let (Some(p), Some(v)) = (snapshot.positions.get(i), snapshot.velocities.get(i)) else {
            continue;
        };
        let free = snapshot.frame.block_state.get(i) == Some(&(BlockState::FreeDebris as u8));
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if b.kinematic || !(free || speed > MOVING_SPEED) || !p.iter().all(|c| c.is_finite()) {
            continue;
        }
        let m = b.mass.max(1e-9);
        mass += m;
        for k in 0..3 {
            moment[k] += m * p[k];
        }
    }
    (mass > 0.0).then(|| Vec3::from_array(moment.map(|c| (c / mass) as f32)))
}

/// Moves `current` toward `goal` over `wall_dt` seconds of wall clock: the
/// remaining offset shrinks by exp(−dt / τ), whatever the steps dt are cut into.
pub fn approach(current: Vec3, goal: Vec3, wall_dt: f64) -> Vec3 {
    let keep = (-wall_dt.max(0.0) / TIME_CONSTANT).exp() as f32;
    goal + (current - goal) * keep
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::tests::{frame, header};
    use std::sync::Arc;

    fn snapshot(positions: Vec<[f64; 3]>, velocities: Vec<[f64; 3]>, states: Vec<u8>) -> Snapshot {
        let mut f = frame(0.0, positions.clone());
        f.velocities = velocities.clone();
        f.block_state = states;
        Snapshot {
            time: 0.0,
            frame_index: 0,
            orientations: f.orientations.clone(),
            frame: Arc::new(f),
            positions,
            velocities,
        }
    }

    #[test]
    fn the_centre_is_that_of_the_free_and_moving_blocks_by_mass() {
        let mut h = header(4);
        h.model.blocks[1].mass = 3.0;
        h.model.blocks[3].kinematic = true;
        let free = BlockState::FreeDebris as u8;
        let s = snapshot(
            vec![[0.0; 3], [4.0, 0.0, 0.0], [0.0, 8.0, 0.0], [50.0; 3]],
            // Block 0 still, block 1 falling, block 2 free at rest, 3 kinematic.
            vec![[0.0; 3], [0.0, 0.0, -2.0], [0.0; 3], [0.0, 0.0, 9.0]],
            vec![0, 3, free, 0],
        );
        let m1 = h.model.blocks[1].mass as f32;
        let m2 = h.model.blocks[2].mass as f32;
        let want = (Vec3::new(4.0, 0.0, 0.0) * m1 + Vec3::new(0.0, 8.0, 0.0) * m2) / (m1 + m2);
        let got = debris_centre(&h.model, &s, 0..4).unwrap();
        assert!(got.distance(want) < 1e-5, "{got} vs {want}");
        // Hidden blocks are not followed; nothing moving, nothing to follow.
        assert_eq!(
            debris_centre(&h.model, &s, [2]),
            Some(Vec3::new(0.0, 8.0, 0.0))
        );
        assert_eq!(debris_centre(&h.model, &s, [0, 3]), None);
    }

    #[test]
    fn the_target_glides_to_the_goal_whatever_the_frame_rate() {
        let goal = Vec3::new(10.0, 0.0, 0.0);
        let one = approach(Vec3::ZERO, goal, 0.2);
        let mut many = Vec3::ZERO;
        for _ in 0..20 {
            many = approach(many, goal, 0.01);
        }
        assert!(one.distance(many) < 1e-4, "{one} vs {many}");
        // One time constant covers 1 − 1/e of the way, never overshooting.
        let tau = approach(Vec3::ZERO, goal, TIME_CONSTANT);
        assert!((tau.x - 10.0 * (1.0 - (-1.0f32).exp())).abs() < 1e-4);
        let late = approach(Vec3::ZERO, goal, 100.0);
        assert!(late.x <= 10.0 && late.distance(goal) < 1e-4);
        assert_eq!(approach(goal, goal, 0.016), goal);
    }
}
