//! The paper's two examples in the accuracy study. They have no known answer, so
//! each run is compared with the finest run of its sweep: the most blocks per
//! member, the smallest step, the finest moment-preserving lattice; the impact
//! laws against the concrete e(v). The scenes are the bundled ones
//! (`models/demolition-6storey.toml`, `models/shaking-table-3storey.toml`), with
//! the swept settings written over theirs; the shaking table plays one level of
//! its protocol on the undamaged frame.

use std::path::{Path, PathBuf};

use super::{Case, ImpactLaw, Outcome, Problem, Settings, StudyError, intensity};
use crate::dynamics::mass_scaling::MassScalingSpec;
use crate::model::Model;
use crate::pipeline::Simulation;
use crate::record::RunStatus;
use crate::scene::{self, Placement, RestitutionLaw, Scene, TimeStep};

/// Where the example scenes are, and how much of them to run.
#[derive(Clone, Debug)]
pub struct ExampleSource {
    /// The folder of the bundled scenes (`models/`).
    pub models: PathBuf,
    /// Short runs of coarse models, to check the study end to end.
    pub quick: bool,
}

impl Default for ExampleSource {
    fn default() -> Self {
        ExampleSource {
            models: PathBuf::from("models"),
            quick: false,
        }
    }
}

/// PGA of the shaking-table level the study plays \[g\].
pub const SHAKING_LEVEL_G: f64 = 1.0;

/// How long each example runs \[s\]: the demolition (`None`: to the scene's own
/// end) and the shaking-table level. The quick check runs their first moments.
pub fn durations(quick: bool) -> (Option<f64>, f64) {
    if quick { (Some(1.0), 0.5) } else { (None, 5.0) }
}

/// The examples' own settings, around which the sweep varies one choice at a
/// time: both scenes use 4 blocks per member (their collapse kinematics do not
/// need the 8 of the engine default; this sweep is what shows it).
pub const BASE: Settings = Settings {
    blocks_per_member: 4,
    ..Settings::DEFAULT
};

/// The runs of the examples' sweep, in report order.
pub fn cases(quick: bool) -> Vec<Case> {
    let base = if quick {
        Settings {
            blocks_per_member: 1,
            ..BASE
        }
    } else {
        BASE
    };
    let mut out = Vec::new();
    for problem in [Problem::Demolition, Problem::ShakingTable] {
        let mut add = |varies, settings| {
            out.push(Case {
                varies,
                problem,
                settings,
            })
        };
        let blocks: &[u32] = if quick { &[1, 2] } else { &[2, 4, 8] };
        for &n in blocks {
            add(
                "blocks per member",
                Settings {
                    blocks_per_member: n,
                    ..base
                },
            );
        }
        let factors: &[f64] = if quick {
            &[0.5, 1.0]
        } else {
            &[0.25, 0.5, 1.0]
        };
        for &sf in factors {
            add(
                "safety factor",
                Settings {
                    safety_factor: sf,
                    ..base
                },
            );
        }
        if !quick {
            for (mp, r) in [(false, 1), (true, 1), (true, 2)] {
                add(
                    "lattice",
                    Settings {
                        moment_preserving: mp,
                        refinement: r,
                        ..base
                    },
                );
            }
        }
        for share in [0.0, 0.05] {
            add(
                "mass scaling",
                Settings {
                    mass_scaling_share: share,
                    ..base
                },
            );
        }
        // The shaking table's frame stays up at this level: nothing to impact.
        if problem == Problem::Demolition {
            for step in [0.0, crate::pipeline::MAX_STEP] {
                add(
                    "contact step",
                    Settings {
                        contact_max_step: step,
                        ..base
                    },
                );
            }
            for law in [ImpactLaw::Concrete, ImpactLaw::Constant(0.5)] {
                add(
                    "impact law",
                    Settings {
                        impact_law: law,
                        ..base
                    },
                );
            }
        }
    }
    out
}

/// Whether `a` is the finer of two runs that vary `varies` (the reference of
/// its group); the impact laws are compared with the concrete e(v).
fn finer(varies: &str, a: &Settings, b: &Settings) -> bool {
    match varies {
        "blocks per member" => a.blocks_per_member > b.blocks_per_member,
        "safety factor" => a.safety_factor < b.safety_factor,
        "lattice" => (a.moment_preserving, a.refinement) > (b.moment_preserving, b.refinement),
        // Single rate is the reference of the multi-rate contact solve.
        "contact step" => a.contact_max_step < b.contact_max_step,
        // The run without added mass is the reference of the scaled one.
        "mass scaling" => a.mass_scaling_share < b.mass_scaling_share,
        _ => a.impact_law == ImpactLaw::Concrete && b.impact_law != ImpactLaw::Concrete,
    }
}

/// Sets each example run's expected value to the measured value of the finest
/// run of its group (same problem, same varied choice), and its error against it.
pub fn against_finest(runs: &mut [(Case, Outcome)]) {
    let references: Vec<f64> = runs
        .iter()
        .map(|(case, _)| {
            let group = runs
                .iter()
                .filter(|(c, _)| c.problem == case.problem && c.varies == case.varies);
            let finest = group
                .reduce(|best, r| {
                    if finer(case.varies, &r.0.settings, &best.0.settings) {
                        r
                    } else {
                        best
                    }
                })
                .expect("the run itself is in its group");
            finest.1.measured
        })
        .collect();
    for ((case, o), reference) in runs.iter_mut().zip(references) {
        if case.problem.is_example() {
            o.expected = reference;
            o.error = o.measured / reference - 1.0;
        }
    }
}

/// Runs example `problem` under `settings`: (measured value in the problem's
/// unit, steps). The expected value comes later, from the finest run.
pub fn run(
    problem: Problem,
    settings: &Settings,
    source: &ExampleSource,
) -> Result<(f64, u64), StudyError> {
    let name = problem.title();
    let file = match problem {
        Problem::Demolition => "demolition-6storey.toml",
        Problem::ShakingTable => "shaking-table-3storey.toml",
        _ => {
            return Err(StudyError::NoAnswer {
                problem: name,
                message: "not an example".into(),
            });
        }
    };
    let path = source.models.join(file);
    let mut scene = scene::load(&path).map_err(|source| StudyError::Scene {
        problem: name,
        source,
    })?;
    let (demolition_end, shaking_end) = durations(source.quick);
    if problem == Problem::Demolition {
        scene.end_time = demolition_end.unwrap_or(scene.end_time);
        apply(&mut scene, settings);
        demolition(&scene)
    } else {
        scene.end_time = shaking_end;
        apply(&mut scene, settings);
        shaking_table(&scene, &path)
    }
}

/// Writes the swept settings over the scene's own.
fn apply(scene: &mut Scene, s: &Settings) {
    scene.time_step = TimeStep::SafetyFactor(s.safety_factor);
    scene.frame.blocks_per_column = s.blocks_per_member;
    scene.frame.blocks_per_beam = s.blocks_per_member;
    scene.lattice.refinement = s.refinement;
    scene.lattice.placement = if s.moment_preserving {
        Placement::MomentPreserving
    } else {
        Placement::Centroid
    };
    if let ImpactLaw::Constant(e) = s.impact_law {
        scene.contact.restitution = RestitutionLaw::Constant(e);
    }
    scene.contact.max_step = s.contact_max_step;
    scene.mass_scaling = (s.mass_scaling_share > 0.0).then_some(MassScalingSpec {
        target_step: crate::pipeline::MAX_STEP,
        max_added_share: s.mass_scaling_share,
    });
    scene.text = format!(
        "{}\n# accuracy study: {}, end at {} s\n",
        scene.text,
        s.label(),
        scene.end_time
    );
}

/// Debris reach beyond the front face (the toppling side, −y) [m].
fn demolition(scene: &Scene) -> Result<(f64, u64), StudyError> {
    let name = Problem::Demolition.title();
    let mut sim =
        Simulation::new(scene, Model::from_scene(scene)).map_err(|source| StudyError::Scene {
            problem: name,
            source,
        })?;
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    if summary.status != RunStatus::Completed {
        return Err(StudyError::Run {
            problem: name,
            message: format!("{:?}", summary.status),
        });
    }
    // The typed report, not its summary line: extents are +x, −x, +y, −y.
    let reach = sim
        .debris()
        .map(|d| d.extent[3])
        .ok_or(StudyError::NoAnswer {
            problem: name,
            message: "the run left no debris field".into(),
        })?;
    Ok((reach, summary.steps))
}

/// Peak inter-storey drift ratio of any storey at one level of the protocol on
/// the undamaged frame [%].
fn shaking_table(scene: &Scene, path: &Path) -> Result<(f64, u64), StudyError> {
    let name = Problem::ShakingTable.title();
    let mut scene = scene.clone();
    if let Some(g) = scene.ground_motion.as_mut() {
        g.levels.clear();
        g.duration = None;
    }
    let outcome = intensity::run(&scene, &[SHAKING_LEVEL_G], &mut |_, _| Ok(Vec::new())).map_err(
        |source| StudyError::Scene {
            problem: name,
            source,
        },
    )?;
    let level = outcome.levels.first().ok_or(StudyError::NoAnswer {
        problem: name,
        message: format!("{} gave no level", path.display()),
    })?;
    let peak = level.peak_drift.iter().copied().fold(0.0, f64::max);
    Ok((peak * 100.0, outcome.summary.steps))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_group_is_compared_with_its_finest_run() {
        let cases = cases(false);
        let mut runs: Vec<(Case, Outcome)> = cases
            .iter()
            .map(|c| {
                let measured = f64::from(c.settings.blocks_per_member) + c.settings.safety_factor;
                (
                    *c,
                    Outcome {
                        problem: c.problem,
                        settings: c.settings,
                        expected: f64::NAN,
                        measured,
                        error: f64::NAN,
                        wall_seconds: 1.0,
                        steps: 1,
                    },
                )
            })
            .collect();
        against_finest(&mut runs);
        for (c, o) in &runs {
            let expected = match c.varies {
                "blocks per member" => 8.5,
                "safety factor" => 4.25,
                _ => 4.5,
            };
            assert_eq!(o.expected, expected, "{} {}", c.varies, c.settings.label());
            assert!(o.error.is_finite());
        }
        // The finest run of each group has no error.
        assert!(
            runs.iter()
                .any(|(c, o)| c.settings.blocks_per_member == 8 && o.error == 0.0)
        );
    }
}
