//! Selective mass scaling: mass, and rotational inertia in the
//! same proportion, added only to the blocks whose own critical step is below
//! a target, so that the global step, set by the stiffest-for-their-mass
//! blocks (the joints of a frame), grows to the target. Off unless the scene
//! asks for it (`[time_step] mass_scaling`); the mass added to each class of
//! block (member kind) is capped at a share of that class's own mass, and
//! reported, because it adds inertia and weight that the real structure does
//! not have.
//!
//! Per block the critical step is `(2/ω)(√(1+ξ²) − ξ)`, `ξ = βω/2`, with
//! `ω² = 2λ` from its mass-normalised spring stiffness
//! ([`super::timestep`]). Scaling the block's mass and inertia by `s` divides
//! `λ` by `s` and leaves every other block's `λ` alone (their estimates hold
//! their neighbours fixed), so the step `T` is reached with the `ω` that solves
//! the formula for `T`: `ω_T = 2/√(T² + 2βT)`, i.e. `s = (ω/ω_T)²`.

use crate::pipeline::world::World;
use crate::record::MemberKind;

use super::timestep;

/// What the scene asks for (`[time_step] mass_scaling`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassScalingSpec {
    /// Step to reach \[s\] (the step of the run: the critical step times the
    /// safety factor).
    pub target_step: f64,
    /// Most mass that may be added to a class of blocks, as a share of the
    /// class's own mass.
    pub max_added_share: f64,
}

/// Mass added to one class of blocks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassMass {
    pub kind: MemberKind,
    /// The class's dynamic mass before scaling \[kg\].
    pub mass: f64,
    /// Mass added \[kg\].
    pub added: f64,
    /// Blocks that received mass.
    pub blocks: usize,
}

impl ClassMass {
    /// Added mass as a share of the class's own.
    pub fn share(&self) -> f64 {
        if self.mass > 0.0 {
            self.added / self.mass
        } else {
            0.0
        }
    }
}

/// What the scaling did.
#[derive(Clone, Debug, PartialEq)]
pub struct MassScalingReport {
    /// The step asked for \[s\].
    pub target_step: f64,
    /// The step reached \[s\]: the target, or less where a class's share
    /// capped it.
    pub reached_step: f64,
    /// Per class, in [`MemberKind::ALL`] order; classes without blocks left out.
    pub classes: Vec<ClassMass>,
}

impl MassScalingReport {
    /// Total mass added \[kg\].
    pub fn added(&self) -> f64 {
        self.classes.iter().map(|c| c.added).sum()
    }

    /// Named figures for the run summary (and the recording's metrics):
    /// the step reached and the mass added per class.
    pub fn metrics(&self) -> Vec<(String, f64)> {
        let mut out = vec![
            ("mass_scaling_target_step_s".to_string(), self.target_step),
            ("mass_scaling_reached_step_s".to_string(), self.reached_step),
        ];
        for c in &self.classes {
            let name = c.kind.name();
            out.push((format!("added_mass_{name}_kg"), c.added));
            out.push((format!("added_mass_{name}_share"), c.share()));
        }
        out
    }
}

/// Largest `ω` at which a block's step is `t` with dashpot coefficient `beta`.
fn omega_for(t: f64, beta: f64) -> f64 {
    2.0 / (t * t + 2.0 * beta * t).sqrt()
}

/// Mass factor of each dynamic block for a critical step of `critical`:
/// `(ω_b/ω_T)²` where above 1, else 1.
fn factors(omegas: &[f64], critical: f64, beta: f64) -> Vec<f64> {
    let target = omega_for(critical, beta);
    omegas
        .iter()
        .map(|&w| {
            if w > target {
                (w / target).powi(2)
            } else {
                1.0
            }
        })
        .collect()
}

/// Added mass per class for the given factors.
fn classes(w: &World, factors: &[f64]) -> Vec<ClassMass> {
    let b = &w.bodies.blocks;
    let mut out: Vec<ClassMass> = MemberKind::ALL
        .iter()
        .map(|&kind| ClassMass {
            kind,
            mass: 0.0,
            added: 0.0,
            blocks: 0,
        })
        .collect();
    for (i, &s) in factors.iter().enumerate() {
        if b.kinematic[i] || w.bodies.removed[i] {
            continue;
        }
        let c = &mut out[b.info[i].kind as usize];
        c.mass += b.mass[i];
        if s > 1.0 {
            c.added += (s - 1.0) * b.mass[i];
            c.blocks += 1;
        }
    }
    out.retain(|c| c.mass > 0.0);
    out
}

/// Scales the masses of `w` so that the critical step reaches
/// `spec.target_step / safety` (the step of a run at that safety factor), or
/// the largest step short of it at which no class receives more than
/// `spec.max_added_share` of its own mass. `beta` is the stiffness-damping
/// coefficient \[s\].
pub fn apply(w: &mut World, spec: &MassScalingSpec, beta: f64, safety: f64) -> MassScalingReport {
    let n = w.bodies.blocks.len();
    let omegas: Vec<f64> = (0..n)
        .map(|i| {
            if w.bodies.blocks.kinematic[i] || w.bodies.removed[i] {
                0.0
            } else {
                timestep::block_omega(w, i)
            }
        })
        .collect();
    let within = |critical: f64| {
        classes(w, &factors(&omegas, critical, beta))
            .iter()
            .all(|c| c.share() <= spec.max_added_share * (1.0 + 1e-12))
    };
    let wanted = spec.target_step / safety;
    let start = timestep::estimate(w, beta).critical;
    let critical = if wanted <= start || !start.is_finite() {
        // Nothing to do: the model's own step is already at or above it.
        start.min(wanted)
    } else if within(wanted) {
        wanted
    } else {
        // The added mass grows with the step: bisect for the largest step
        // the shares allow (60 halvings: to the last bit).
        let (mut lo, mut hi) = (start, wanted);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if within(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    let f = if critical > start {
        factors(&omegas, critical, beta)
    } else {
        vec![1.0; n]
    };
    let report = MassScalingReport {
        target_step: spec.target_step,
        reached_step: (critical * safety).min(spec.target_step),
        classes: classes(w, &f),
    };
    let b = &mut w.bodies.blocks;
    for (i, &s) in f.iter().enumerate() {
        if s > 1.0 {
            b.mass[i] *= s;
            b.inv_mass[i] = 1.0 / b.mass[i];
            b.inertia[i] *= s;
            b.inv_inertia[i] = b.inertia[i].map(|x| 1.0 / x);
            // The same velocities: momenta grow with the mass.
            b.angular_momentum[i] *= s;
        }
    }
    report
}
