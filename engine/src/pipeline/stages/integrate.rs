//! Velocity Verlet for rigid blocks (DESIGN §3.4): a half kick with the forces of
//! the last step and a drift (`Drift`), the force stages, then the second half
//! kick (`Kick`). Rotation integrates the world angular momentum, so free spin
//! conserves it exactly and the gyroscopic term needs no explicit treatment; the
//! orientation advances by the exact exponential of `ω Δt`.

use nalgebra::UnitQuaternion;
use rayon::prelude::*;

use crate::model::BlockSet;
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::World;

/// Blocks per rayon task: below this the pose update is not worth splitting.
const CHUNK: usize = 256;

/// `v += F/m Δt/2`, `L += τ Δt/2`, for dynamic blocks.
fn half_kick(b: &mut BlockSet, removed: &[bool], dt: f64) {
    let h = 0.5 * dt;
    for i in 0..b.len() {
        if b.kinematic[i] || removed[i] {
            continue;
        }
        b.velocity[i] += b.force[i] * (b.inv_mass[i] * h);
        b.angular_momentum[i] += b.torque[i] * h;
        b.refresh_angular_velocity(i);
    }
}

/// First half kick, then drift of positions and orientations; clears forces for
/// the force stages.
pub struct Drift;

impl Stage for Drift {
    fn name(&self) -> &'static str {
        "integrate"
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        let dt = w.dt;
        half_kick(&mut w.blocks, &w.removed, dt);
        let b = &mut w.blocks;
        let removed = &w.removed;
        b.position
            .par_iter_mut()
            .zip(b.orientation.par_iter_mut())
            .zip(b.rotation.par_iter_mut())
            .zip(b.velocity.par_iter())
            .zip(b.angular_velocity.par_iter())
            .zip(b.kinematic.par_iter())
            .zip(removed.par_iter())
            .with_min_len(CHUNK)
            .for_each(|((((((x, q), r), v), om), &kin), &gone)| {
                if kin || gone {
                    return;
                }
                *x += v * dt;
                *q = UnitQuaternion::from_scaled_axis(om * dt) * *q;
                *r = q.to_rotation_matrix().into_inner();
            });
        for i in 0..b.len() {
            if !b.kinematic[i] && !w.removed[i] {
                b.refresh_angular_velocity(i);
            }
        }
        b.force.iter_mut().for_each(|f| f.fill(0.0));
        b.torque.iter_mut().for_each(|t| t.fill(0.0));
        w.time += dt;
        w.step += 1;
        Ok(())
    }
}

/// Second half kick with the forces of this step.
pub struct Kick;

impl Stage for Kick {
    fn name(&self) -> &'static str {
        "integrate"
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        half_kick(&mut w.blocks, &w.removed, w.dt);
        Ok(())
    }
}
