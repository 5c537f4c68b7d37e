//! A minimal velocity-Verlet loop of gravity and contacts, the same scheme as the
//! simulation pipeline (half-kick, drift, forces, half-kick, contacts), for the
//! known-answer tests of the contact stage and the debris benchmark.

use nalgebra::{UnitQuaternion, Vector3};

use crate::model::BlockSet;

/// Sets the force on every dynamic block to its weight and the torque to zero.
pub fn apply_gravity(blocks: &mut BlockSet, gravity: &Vector3<f64>) {
    for i in 0..blocks.len() {
        blocks.force[i] = if blocks.kinematic[i] {
            Vector3::zeros()
        } else {
            gravity * blocks.mass[i]
        };
        blocks.torque[i] = Vector3::zeros();
    }
}

fn half_kick(blocks: &mut BlockSet, dt: f64) {
    for i in 0..blocks.len() {
        if blocks.kinematic[i] {
            continue;
        }
        let f = blocks.force[i] * (0.5 * dt * blocks.inv_mass[i]);
        blocks.velocity[i] += f;
        let t = blocks.torque[i] * (0.5 * dt);
        blocks.angular_momentum[i] += t;
        blocks.refresh_angular_velocity(i);
    }
}

fn drift(blocks: &mut BlockSet, dt: f64) {
    for i in 0..blocks.len() {
        if blocks.kinematic[i] {
            continue;
        }
        blocks.position[i] += blocks.velocity[i] * dt;
        let w = blocks.angular_velocity[i];
        if w != Vector3::zeros() {
            let q = UnitQuaternion::from_scaled_axis(w * dt) * blocks.orientation[i];
            blocks.orientation[i] = q;
            blocks.rotation[i] = q.to_rotation_matrix().into_inner();
            blocks.refresh_angular_velocity(i);
        }
    }
}

/// One step of length `dt`: half-kick, drift, gravity, half-kick, then `contacts`
/// acting on the new velocities while the forces are still in place.
pub fn step(
    blocks: &mut BlockSet,
    gravity: &Vector3<f64>,
    dt: f64,
    mut contacts: impl FnMut(&mut BlockSet),
) {
    apply_gravity(blocks, gravity);
    half_kick(blocks, dt);
    drift(blocks, dt);
    apply_gravity(blocks, gravity);
    half_kick(blocks, dt);
    contacts(blocks);
}

/// Kinetic energy, translational and rotational \[J\].
pub fn kinetic_energy(blocks: &BlockSet) -> f64 {
    (0..blocks.len())
        .filter(|&i| !blocks.kinematic[i])
        .map(|i| {
            0.5 * blocks.mass[i] * blocks.velocity[i].norm_squared()
                + 0.5 * blocks.angular_velocity[i].dot(&blocks.angular_momentum[i])
        })
        .sum()
}

/// Gravitational potential energy relative to z = 0 \[J\].
pub fn potential_energy(blocks: &BlockSet, gravity: &Vector3<f64>) -> f64 {
    (0..blocks.len())
        .filter(|&i| !blocks.kinematic[i])
        .map(|i| -blocks.mass[i] * gravity.dot(&blocks.position[i]))
        .sum()
}
