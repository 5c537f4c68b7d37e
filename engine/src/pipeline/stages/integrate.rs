//! Velocity Verlet for rigid blocks (DESIGN §3.4): a half kick with the forces of
//! the last step and a drift (`Drift`), the force stages, then the second half
//! kick (`Kick`). Rotation integrates the world angular momentum, so free spin
//! conserves it exactly and the gyroscopic term needs no explicit treatment. The
//! orientation advances by the symmetric splitting of the free rigid body into
//! rotations about its principal axes (Dullweber, Leimkuhler & McLachlan 1997,
//! J. Chem. Phys. 107, 5840): each sub-rotation is exact and leaves the world
//! angular momentum unchanged, and the composition is symplectic and
//! time-reversible, so the rotational energy of a tumbling block stays bounded.
//! (Advancing by `exp(ω Δt)` with `ω` from the start of the step lets a block
//! spinning near its intermediate axis at `ω Δt = 0.1` gain 60 % energy.)

use nalgebra::{UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::model::BlockSet;
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::World;

/// Blocks per rayon task: below this the pose update is not worth splitting.
const CHUNK: usize = 256;

/// `v += F/m Δt/2`, `L += τ Δt/2`, for dynamic blocks.
#[allow(clippy::needless_range_loop)] // structure-of-arrays: one index, several arrays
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

/// Orientation after a free rotation of `dt` with world angular momentum `l`
/// and principal inertia `inertia`: the splitting 1(½) 2(½) 3(1) 2(½) 1(½) of the
/// body-frame flow into exact rotations about the principal axes.
fn free_rotation(
    q: UnitQuaternion<f64>,
    l: &Vector3<f64>,
    inertia: &Vector3<f64>,
    dt: f64,
) -> UnitQuaternion<f64> {
    let mut q = q;
    let mut body = q.inverse_transform_vector(l);
    for (axis, share) in [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)] {
        let angle = share * dt * body[axis] / inertia[axis];
        if angle == 0.0 {
            continue;
        }
        let turn = UnitQuaternion::from_axis_angle(&Vector3::ith_axis(axis), angle);
        q *= turn;
        body = turn.inverse_transform_vector(&body);
    }
    q.renormalize_fast();
    q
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
            .zip(b.angular_momentum.par_iter())
            .zip(b.inertia.par_iter())
            .zip(b.kinematic.par_iter())
            .zip(removed.par_iter())
            .with_min_len(CHUNK)
            .for_each(|(((((((x, q), r), v), l), inertia), &kin), &gone)| {
                if kin || gone {
                    return;
                }
                *x += v * dt;
                *q = free_rotation(*q, l, inertia, dt);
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
