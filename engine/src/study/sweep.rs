//! The runs of a study: each swept choice varied one at a time around the
//! engine's defaults, on the problems it affects.

use super::{ImpactLaw, Problem, Settings};

/// How much of the study to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// Every setting (a few minutes on 2 cores, release build).
    Full,
    /// Two values of each choice (about a minute in release).
    Quick,
}

/// One run to make: which choice it varies, the problem and the settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    /// The choice this run varies (`"safety factor"`, `"blocks per member"`,
    /// `"lattice"`, `"impact law"`, `"contact step"`, `"mass scaling"`), for
    /// grouping in the report.
    pub varies: &'static str,
    pub problem: Problem,
    pub settings: Settings,
}

impl Case {
    /// Whether `other` is the same run (problem and settings), as the base
    /// settings are in every group of a sweep.
    pub fn same_run(&self, other: &Case) -> bool {
        self.problem == other.problem && self.settings == other.settings
    }
}

/// The cases of a sweep, in report order (the defaults' run appears once per group).
pub fn cases(sweep: Sweep) -> Vec<Case> {
    let d = Settings::DEFAULT;
    let quick = sweep == Sweep::Quick;
    let mut out = Vec::new();
    let mut add = |varies, problem, settings| {
        out.push(Case {
            varies,
            problem,
            settings,
        })
    };

    let factors: &[f64] = if quick {
        &[0.5, 1.0]
    } else {
        &[0.1, 0.25, 0.5, 0.75, 1.0]
    };
    for p in [Problem::CantileverPeriod, Problem::FreeFall] {
        for &sf in factors {
            add(
                "safety factor",
                p,
                Settings {
                    safety_factor: sf,
                    ..d
                },
            );
        }
    }

    let blocks: &[u32] = if quick { &[2, 4] } else { &[2, 4, 8, 16] };
    for p in [
        Problem::CantileverDeflection,
        Problem::CantileverPeriod,
        Problem::FreeFall,
    ] {
        for &n in blocks {
            add(
                "blocks per member",
                p,
                Settings {
                    blocks_per_member: n,
                    ..d
                },
            );
        }
    }

    let lattices: &[(bool, u32)] = if quick {
        &[(false, 1), (true, 1)]
    } else {
        &[(false, 1), (false, 2), (false, 4), (true, 1), (true, 2)]
    };
    for p in [Problem::CantileverDeflection, Problem::CantileverPeriod] {
        for &(mp, r) in lattices {
            add(
                "lattice",
                p,
                Settings {
                    moment_preserving: mp,
                    refinement: r,
                    ..d
                },
            );
        }
    }

    let laws: &[ImpactLaw] = &[ImpactLaw::Concrete, ImpactLaw::Constant(0.5)];
    let rebound_factors: &[f64] = if quick { &[0.5] } else { &[0.5, 1.0] };
    for &law in laws {
        for &sf in rebound_factors {
            add(
                "impact law",
                Problem::Rebound,
                Settings {
                    impact_law: law,
                    safety_factor: sf,
                    ..d
                },
            );
        }
    }

    // The contact solve at its own step: single rate against the longest
    // contact step, on the problems with impacts.
    for p in [Problem::FreeFall, Problem::Rebound] {
        for step in [0.0, crate::pipeline::MAX_STEP] {
            add(
                "contact step",
                p,
                Settings {
                    contact_max_step: step,
                    ..d
                },
            );
        }
    }

    // Selective mass scaling: none against the step that a share of added
    // mass allows, on the problem whose answer depends on the mass (the
    // period; a static deflection and a free block's fall do not).
    let shares: &[f64] = if quick {
        &[0.0, 0.05]
    } else {
        &[0.0, 0.05, 0.2]
    };
    for &share in shares {
        add(
            "mass scaling",
            Problem::CantileverPeriod,
            Settings {
                mass_scaling_share: share,
                ..d
            },
        );
    }
    out
}
