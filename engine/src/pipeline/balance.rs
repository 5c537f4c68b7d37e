//! The energy balance, checked at every output instant from the state itself:
//! the mechanical energy (kinetic + strain + gravitational potential) against
//! the energy at the start of the run plus the work put in (ground motion,
//! point loads, impulses, removals) minus what was dissipated (damping,
//! impacts, friction, spring damage).
//!
//! The kinetic and potential energies are computed from the blocks' velocities
//! and positions and the strain energy from the springs' deformations, so an
//! integration that goes unstable shows here even though every stage's books
//! close step by step. In a run with `spring_failure = false` the springs
//! cannot dissipate, so nothing of the bonds' own bookkeeping enters; with
//! failing springs the energy lost to damage is the bonds' absorbed work minus
//! what they still store.
//!
//! The error is relative to the largest energy the run has held so far: the
//! initial energy, the work put in, or the mechanical energy (with |potential|)
//! at any instant. Everything the balance compares is bounded by these in a
//! sound run, the scale never shrinks, and for a run that blows up the error
//! tends to its whole energy, so the ratio tends to 1. Below the energy of the
//! whole model moving at 1 mm/s the error is not judged: a model nearly at
//! rest has nothing to compare with.

use super::world::{Phase, World};
use crate::record::Energies;

/// Balance error (relative) at which a run is stopped as diverged.
pub const BALANCE_LIMIT: f64 = 0.05;

/// Speed [m/s] of the whole model whose kinetic energy is the smallest scale
/// the balance is judged against.
const QUIET_SPEED: f64 = 1e-3;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Balance {
    /// Mechanical energy at the reference instant [J] (the start of the run,
    /// then t = 0 where the settling's books are closed).
    reference: Option<f64>,
    /// Absolute error [J] carried over the hand-over at t = 0.
    carried: f64,
    /// Largest energy held so far [J].
    scale: f64,
    /// Energy of the model moving at [`QUIET_SPEED`] [J].
    floor: f64,
    /// Whether springs can dissipate by damage.
    damage: bool,
    /// Latest and largest relative errors.
    last: f64,
    worst: f64,
    /// Whether the latest check found the error over [`BALANCE_LIMIT`].
    exceeded: bool,
    /// Latest absolute error and energy figures, for the message.
    last_abs: f64,
    last_energy: f64,
}

/// Mechanical energy of the world now: kinetic, strain and potential [J],
/// the kinetic part as velocity Verlet keeps it (`verlet_offset`). While
/// settling, gravity ramps in and its work is booked as input instead (the
/// gravity stage), so the potential is left out.
fn mechanical(w: &World, e: &Energies, settling: bool) -> f64 {
    let potential = if settling { 0.0 } else { e.potential };
    e.kinetic - verlet_offset(w) + e.strain + potential
}

/// `Σ h²/8 (|F|²/m + Σ τ_k²/I_k)` over the dynamic blocks [J], with the forces
/// of the current state. At a constant step `h`, velocity Verlet conserves
/// `kinetic − this + potential` exactly for linear springs (its kinetic energy
/// changes by the trapezoidal work plus `h²/8m Δ|F|²`); the plain sum
/// oscillates about it by this much, which near the stability limit is a large
/// share of the energy of the highest modes without being an error. A changing
/// step breaks the invariant, which is what the balance is there to see.
fn verlet_offset(w: &World) -> f64 {
    let b = &w.bodies.blocks;
    let h2 = w.params.dt * w.params.dt / 8.0;
    (0..b.len())
        .filter(|&i| !b.kinematic[i] && !w.bodies.removed[i])
        .map(|i| {
            let tau = b.rotation[i].transpose() * b.torque[i];
            let rot: f64 = (0..3).map(|k| tau[k] * tau[k] * b.inv_inertia[i][k]).sum();
            h2 * (b.force[i].norm_squared() * b.inv_mass[i] + rot)
        })
        .sum()
}

/// What left the mechanical energy for good: damping, impacts, friction and
/// damage [J]. Linear springs lose energy only when a `cut` or `remove` takes
/// them away with what they held; failing springs by their laws, taken as the
/// bonds' absorbed work minus what they still store (which covers cuts too).
fn dissipated(w: &World, damage: bool) -> f64 {
    let e = &w.ledger.energies;
    let lost = e.damping + e.impact + e.friction;
    if damage {
        lost + e.damage()
    } else {
        lost + w.ledger.released_strain
    }
}

impl Balance {
    /// Starts the balance at the state of `w` (the start of the run).
    pub fn begin(w: &World, spring_failure: bool) -> Self {
        let mass: f64 = (0..w.bodies.blocks.len())
            .filter(|&i| !w.bodies.blocks.kinematic[i])
            .map(|i| w.bodies.blocks.mass[i])
            .sum();
        Balance {
            floor: 0.5 * mass * QUIET_SPEED * QUIET_SPEED,
            damage: spring_failure,
            ..Default::default()
        }
    }

    /// Closes the books of settling just before they are cleared at t = 0: the
    /// error so far is carried, and the settled state becomes the reference.
    pub fn hand_over(&mut self, w: &World) {
        self.carried = self.absolute(w, true);
        self.reference = None;
    }

    /// Absolute error [J] of the balance at the state of `w` (0 at the reference).
    fn absolute(&mut self, w: &World, settling: bool) -> f64 {
        let e = &w.ledger.energies;
        let now = mechanical(w, e, settling);
        let reference = *self
            .reference
            .get_or_insert(now - e.input_work + dissipated(w, self.damage));
        self.carried + now - (reference + e.input_work - dissipated(w, self.damage))
    }

    /// Checks the balance at an output instant; returns the relative error
    /// (signed: positive when energy appeared from nowhere).
    pub fn check(&mut self, w: &World) -> f64 {
        let settling = w.params.phase == Phase::Settling;
        let abs = self.absolute(w, settling);
        let e = &w.ledger.energies;
        let potential = if settling { 0.0 } else { e.potential.abs() };
        let held = e.kinetic + e.strain + potential;
        let reference = self.reference.unwrap_or(0.0).abs();
        self.scale = self.scale.max(held).max(e.input_work.abs()).max(reference);
        let rel = if !abs.is_finite() || !held.is_finite() {
            f64::INFINITY
        } else if self.scale.max(abs.abs()) <= self.floor {
            0.0
        } else {
            abs / self.scale.max(self.floor)
        };
        self.last = rel;
        self.last_abs = abs;
        self.last_energy = mechanical(w, e, settling);
        if rel.abs() > self.worst || rel.is_nan() {
            self.worst = rel.abs();
        }
        self.exceeded = rel.is_nan() || rel.abs() > BALANCE_LIMIT;
        rel
    }

    /// Largest relative error found so far (infinite once the state was not finite).
    pub fn worst(&self) -> f64 {
        self.worst
    }

    /// The message of a run stopped by the balance, when the last check failed.
    pub fn failure(&self, time: f64) -> Option<String> {
        self.exceeded.then(|| {
            format!(
                "energy balance error {:.1} % exceeds {:.0} % at t = {time:.6} s: the mechanical \
                 energy is {:.4e} J, {:+.4e} J away from the initial energy plus the work put in \
                 minus what was dissipated (the integration has diverged; use a smaller \
                 `safety_factor` or `step_s`)",
                100.0 * self.last.abs(),
                100.0 * BALANCE_LIMIT,
                self.last_energy,
                self.last_abs,
            )
        })
    }
}
