//! Contact and impact parameters (docs/contact-and-ground-motion.md): one `Copy` struct with documented defaults.

/// Coefficient of restitution as a function of the pre-impact approach speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RestitutionLaw {
    /// The same coefficient at every speed.
    Constant(f64),
    /// Concrete on concrete: `e(v) = clamp(e_ref (v / v_ref)^(−k), e_min, e_max)`;
    /// e falls with impact speed, as concrete drop tests show (docs/contact-and-ground-motion.md).
    Concrete {
        e_ref: f64,
        v_ref: f64,
        k: f64,
        e_min: f64,
        e_max: f64,
    },
}

impl RestitutionLaw {
    /// The default concrete law: e_ref 0.5 at v_ref 1 m/s, k 0.4, clamped to [0.1, 0.6].
    pub const CONCRETE: RestitutionLaw = RestitutionLaw::Concrete {
        e_ref: 0.5,
        v_ref: 1.0,
        k: 0.4,
        e_min: 0.1,
        e_max: 0.6,
    };

    /// Coefficient for an impact at approach speed `v` [m/s] (v > 0).
    pub fn coefficient(&self, v: f64) -> f64 {
        match *self {
            RestitutionLaw::Constant(e) => e,
            RestitutionLaw::Concrete {
                e_ref,
                v_ref,
                k,
                e_min,
                e_max,
            } => {
                let v = v.max(1e-12);
                (e_ref * (v / v_ref).powf(-k)).clamp(e_min, e_max)
            }
        }
    }
}

impl Default for RestitutionLaw {
    fn default() -> Self {
        RestitutionLaw::CONCRETE
    }
}

/// Parameters of contact detection and the impulse solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParams {
    /// Restitution law of block–block and block–ground impacts.
    pub restitution: RestitutionLaw,
    /// Coulomb friction coefficient between blocks (default 0.6).
    pub friction: f64,
    /// Coulomb friction coefficient between a block and the ground (default 0.6).
    pub ground_friction: f64,
    /// Approach speed [m/s] below which a contact is resting, not an impact: its
    /// restitution is 0, so blocks at rest do not bounce and debris piles settle
    /// (default 0.25 m/s: bounces lower than about 1 mm are not followed).
    pub resting_speed: f64,
    /// Contacts are kept while the gap is below this distance \[m\] plus the distance
    /// the pair can close in one step (speculative contacts; default 2 mm).
    pub margin: f64,
    /// Candidate pairs are found with boxes grown by this much \[m\] and reused until
    /// some block has moved (or can move in a step) farther (Verlet list; default
    /// 20 mm: an intact frame never rebuilds it, falling debris every few dozen steps).
    pub skin: f64,
    /// Penetration \[m\] left uncorrected, so resting contacts persist (default 0.1 mm).
    pub slop: f64,
    /// Fraction of the remaining penetration removed per step by the position
    /// correction of resting contacts (split impulse; default 0.8).
    pub correction: f64,
    /// Largest penetration per step, as a fraction of the thinner body's smallest
    /// half-extent, that a fast approach may reach before it is stopped in advance
    /// (tunnelling guard; default 0.25).
    pub max_penetration_fraction: f64,
    /// Velocity residual [m/s] at which the sweeps over a resting island stop
    /// (default 1e-4).
    pub tolerance: f64,
    /// Most sweeps over the contacts of a resting island per step; reaching it is
    /// counted as a cap hit (default 32).
    pub max_sweeps: u32,
    /// The same two for an island with an impact in it, resolved more tightly so
    /// that simultaneous impacts stay symmetric (defaults 1e-5 m/s, 64).
    pub impact_tolerance: f64,
    pub max_impact_sweeps: u32,
    /// Sweeps of the position correction per step (default 8).
    pub correction_sweeps: u32,
    /// Fraction of last step's impulses applied first to persisting contacts
    /// (warm start; default 1.0: resting stacks converge in one sweep).
    pub warm_start: f64,
    /// Debris at rest sleeps: skipped by the narrow phase and the solve, held in
    /// place, until something hits it or a force moves it (default true).
    pub sleep: bool,
    /// Speed [m/s] (of the centre, and of the corners through the spin) below which
    /// a block counts as still (default 0.01 m/s); five times it wakes a sleeper.
    pub sleep_speed: f64,
    /// Time \[s\] all blocks of an island must stay still before it sleeps (default 0.3 s).
    pub sleep_time: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            restitution: RestitutionLaw::CONCRETE,
            friction: 0.6,
            ground_friction: 0.6,
            resting_speed: 0.25,
            margin: 2e-3,
            skin: 0.02,
            slop: 1e-4,
            correction: 0.8,
            max_penetration_fraction: 0.25,
            tolerance: 1e-4,
            max_sweeps: 32,
            impact_tolerance: 1e-5,
            max_impact_sweeps: 64,
            correction_sweeps: 8,
            warm_start: 1.0,
            sleep: true,
            sleep_speed: 0.01,
            sleep_time: 0.3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concrete_law_matches_its_formula_and_clamps() {
        let law = RestitutionLaw::CONCRETE;
        assert!((law.coefficient(1.0) - 0.5).abs() < 1e-12);
        let v: f64 = 4.0;
        assert!((law.coefficient(v) - 0.5 * v.powf(-0.4)).abs() < 1e-12);
        assert_eq!(law.coefficient(0.01), 0.6);
        assert_eq!(law.coefficient(1e4), 0.1);
        assert_eq!(RestitutionLaw::Constant(0.3).coefficient(7.0), 0.3);
    }
}
