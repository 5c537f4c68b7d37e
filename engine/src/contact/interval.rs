//! The contact solve at its own, longer step (multi-rate stepping).
//!
//! The bonded frame needs the joint blocks' critical step (tens of µs), but
//! contact detection and the impulse solve do not: they are speculative, so
//! what they need is that no block travels far between two solves. With
//! `[contact] max_step_s` set, the solve runs on every k-th step only, over the
//! k steps to come (the solver's step is k·Δt), and k is chosen at each solve
//! from the motion then: no contact-active block may travel more than
//! [`SAFE_FRACTION`] of the Verlet skin, nor of its own smallest half extent,
//! in k·Δt, and k·Δt stays within the maximum contact step.
//!
//! Why k·Δt is the right step for the solver: it works on the drift velocity
//! `v + ½Δt M⁻¹F`. With k·Δt in place of Δt that is the mean drift velocity of
//! the k drifts to come (under the present force), so a resting contact held at
//! zero approach stays put on average, a speculative contact closes at most its
//! gap over the interval, and a sleeper's velocity, reset to `−½kΔt F/m`,
//! sums to no displacement over exactly k steps.

use nalgebra::Vector3;

use super::pair_filter::PairFilter;
use super::solver::{ContactSolver, ContactStats};
use crate::model::BlockSet;

/// Largest fraction of the Verlet skin, and of a block's smallest half
/// extent, that a contact-active block may travel between two solves. A
/// quarter keeps what a speculative contact misses between solves (the change
/// of velocity over the interval) well inside the solver's tolerated depth,
/// which is the same quarter of the thinner block's half extent.
pub const SAFE_FRACTION: f64 = 0.25;

/// When the next contact solve is due, and over how many steps the last ran.
/// Saved with the contact stage, so a resumed run solves on the same steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactInterval {
    /// Longest contact step \[s\]; 0 for a solve on every step (single rate).
    pub max_step: f64,
    /// Steps still to pass before the next solve.
    remaining: u32,
    /// Steps the last solve covered.
    last: u32,
}

impl ContactInterval {
    /// Solves at most `max_step` \[s\] apart (0: every step).
    pub fn new(max_step: f64) -> Self {
        ContactInterval {
            max_step,
            remaining: 0,
            last: 1,
        }
    }

    /// Steps the last solve covered (1 at single rate).
    pub fn last_steps(&self) -> u32 {
        self.last
    }

    /// The solver's step now, `k·dt`, if the solve is due on this step (and
    /// the countdown to the next one set); `None` on the steps in between,
    /// counted down.
    pub fn due(
        &mut self,
        solver: &ContactSolver,
        filter: &PairFilter,
        blocks: &BlockSet,
        ground_velocity: &Vector3<f64>,
        dt: f64,
    ) -> Option<f64> {
        if self.remaining > 0 {
            self.remaining -= 1;
            return None;
        }
        let k = if filter.is_active() {
            let active =
                |i: usize| !blocks.kinematic[i] && !filter.is_removed(i) && !solver.is_asleep(i);
            steps_for(
                blocks,
                active,
                ground_velocity,
                solver.params.skin,
                dt,
                self.max_step,
            )
        } else {
            1
        };
        self.last = k;
        self.remaining = k - 1;
        Some(k as f64 * dt)
    }

    /// What the contact figures of a step without a solve are: none, but the
    /// sleepers of the last solve still sleep.
    pub fn between(last: &ContactStats) -> ContactStats {
        ContactStats {
            asleep: last.asleep,
            ..Default::default()
        }
    }
}

/// Most steps `k ≥ 1` of length `dt` that one contact solve may cover: `k·dt`
/// at most `max_step`, and every block for which `active` holds travels (under
/// its present velocity relative to the ground and its present acceleration)
/// at most [`SAFE_FRACTION`] of `min(skin, its smallest half extent)` in `k·dt`.
pub fn steps_for(
    blocks: &BlockSet,
    active: impl Fn(usize) -> bool,
    ground_velocity: &Vector3<f64>,
    skin: f64,
    dt: f64,
    max_step: f64,
) -> u32 {
    if max_step <= dt {
        return 1;
    }
    let mut step = max_step;
    for i in 0..blocks.len() {
        if !active(i) {
            continue;
        }
        let h = &blocks.half_extents[i];
        let reach = h.norm();
        let speed = (blocks.velocity[i] - ground_velocity).norm()
            + blocks.angular_velocity[i].norm() * reach;
        let inv_inertia = blocks.inv_inertia[i].max();
        let accel = blocks.force[i].norm() * blocks.inv_mass[i]
            + blocks.torque[i].norm() * inv_inertia * reach;
        let room = SAFE_FRACTION * skin.min(h.min());
        // Largest T with speed·T + ½·accel·T² ≤ room (the stable root).
        let t = 2.0 * room / (speed + (speed * speed + 2.0 * accel * room).sqrt());
        step = step.min(t);
    }
    // A hair of slack so that a step of exactly k·dt gives k, not k − 1.
    ((step / dt * (1.0 + 1e-9)).floor() as u32).max(1)
}
