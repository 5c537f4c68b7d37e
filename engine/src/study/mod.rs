//! "What accuracy costs in time" (docs/validation.md): reference problems with known
//! answers, run through the whole pipeline (scene text -> model -> simulation)
//! under chosen modelling settings, each giving its error against the answer and
//! its wall time. One file per reference problem; `sweep` lists the runs of a
//! study and `report` writes its tables.

pub mod cantilever;
pub mod examples;
pub mod free_fall;
pub mod intensity;
pub mod rebound;
pub mod report;
pub mod sweep;

use std::sync::{Arc, Mutex};
use std::time::Instant;

use crate::model::BlockSet;
use crate::model::Model;
use crate::pipeline::{Simulation, Stage, StageError, StepContext};
use crate::record::RunStatus;
use crate::scene::{self, SceneError};

pub use examples::ExampleSource;
pub use sweep::{Case, Sweep, cases};

/// The modelling and numerical choices a study varies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Step = factor × estimated critical step (`[time_step] safety_factor`).
    pub safety_factor: f64,
    /// Blocks per column per storey, and per beam span (`[frame]`).
    pub blocks_per_member: u32,
    /// `[model] lattice_refinement`.
    pub refinement: u32,
    /// `[model] spring_placement`: moment-preserving (true) or centroid.
    pub moment_preserving: bool,
    /// `[contact] restitution`.
    pub impact_law: ImpactLaw,
    /// `[contact] max_step_s`: the contact solve's longest step \[s\]; 0 for
    /// a solve on every step (single rate).
    pub contact_max_step: f64,
    /// `[time_step] mass_scaling`: the most mass that may be added to a
    /// member kind, as a share of its own mass, with the step raised as far
    /// as that share allows (target: the 1 ms cap on any step); 0 for no
    /// mass scaling.
    pub mass_scaling_share: f64,
}

/// Restitution law of the impacts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImpactLaw {
    /// The velocity-dependent concrete law with its default parameters.
    Concrete,
    /// A constant coefficient.
    Constant(f64),
}

impl Settings {
    /// The engine's defaults (docs/scene-format.md): safety factor 0.5, 8 blocks
    /// per member, the paper's 8 + 8 lattices, moment-preserving placement, the
    /// concrete impact law.
    pub const DEFAULT: Settings = Settings {
        safety_factor: 0.5,
        blocks_per_member: crate::scene::DEFAULT_BLOCKS_PER_MEMBER,
        refinement: 1,
        moment_preserving: true,
        impact_law: ImpactLaw::Concrete,
        contact_max_step: 0.0,
        mass_scaling_share: 0.0,
    };

    /// The `[time_step]`, `[model]` and `[contact]` tables of these settings.
    pub fn tables(&self) -> String {
        let placement = if self.moment_preserving {
            "moment-preserving"
        } else {
            "centroid"
        };
        let contact = match self.impact_law {
            ImpactLaw::Concrete => "restitution = \"concrete\"".to_string(),
            ImpactLaw::Constant(e) => format!("restitution = \"constant\"\ne = {e}"),
        };
        let mass_scaling = if self.mass_scaling_share > 0.0 {
            format!(
                "mass_scaling = {{ target_step_s = {:e}, max_added_share = {} }}\n",
                crate::pipeline::MAX_STEP,
                self.mass_scaling_share
            )
        } else {
            String::new()
        };
        format!(
            "[time_step]\nsafety_factor = {}\n{mass_scaling}\n[model]\nlattice_refinement = {}\nspring_placement = \"{placement}\"\n\n[contact]\n{contact}\nmax_step_s = {:e}\n",
            self.safety_factor, self.refinement, self.contact_max_step
        )
    }

    /// Short label of the settings, e.g. `sf 0.5, 4 blk, r1, mp, concrete e(v)`
    /// (and the contact step where it is not every step, the mass scaling
    /// where there is some).
    pub fn label(&self) -> String {
        let mut extra = if self.contact_max_step > 0.0 {
            format!(", contact step ≤ {} ms", self.contact_max_step * 1e3)
        } else {
            String::new()
        };
        if self.mass_scaling_share > 0.0 {
            extra.push_str(&format!(
                ", mass scaling ≤ {} %",
                self.mass_scaling_share * 100.0
            ));
        }
        format!(
            "sf {}, {} blk, r{}, {}, {}{extra}",
            self.safety_factor,
            self.blocks_per_member,
            self.refinement,
            if self.moment_preserving {
                "mp"
            } else {
                "centroid"
            },
            self.impact_law.label()
        )
    }
}

impl ImpactLaw {
    pub fn label(&self) -> String {
        match self {
            ImpactLaw::Concrete => "concrete e(v)".into(),
            ImpactLaw::Constant(e) => format!("constant e={e}"),
        }
    }
}

/// A reference problem with a known answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Problem {
    /// Static tip deflection of an elastic cantilever column under a tip load.
    CantileverDeflection,
    /// First free-vibration period of the same cantilever.
    CantileverPeriod,
    /// Fall of a frame whose ground-storey columns are all removed.
    FreeFall,
    /// A block dropped flat on the ground rebounds to e(v)² of its drop height.
    Rebound,
    /// The demolition example's debris reach (no known answer: the finest run).
    Demolition,
    /// The shaking-table example's peak storey drift at one level (likewise).
    ShakingTable,
}

impl Problem {
    pub const ALL: [Problem; 4] = [
        Problem::CantileverDeflection,
        Problem::CantileverPeriod,
        Problem::FreeFall,
        Problem::Rebound,
    ];

    pub fn title(&self) -> &'static str {
        match self {
            Problem::CantileverDeflection => "cantilever tip deflection",
            Problem::CantileverPeriod => "cantilever first period",
            Problem::FreeFall => "free fall of a storey-removed frame",
            Problem::Rebound => "drop-test rebound",
            Problem::Demolition => "demolition debris reach",
            Problem::ShakingTable => "shaking-table peak drift",
        }
    }

    /// What is compared, and its unit.
    pub fn quantity(&self) -> (&'static str, &'static str) {
        match self {
            Problem::CantileverDeflection => ("tip deflection", "mm"),
            Problem::CantileverPeriod => ("period", "ms"),
            Problem::FreeFall => ("time to the ground", "ms"),
            Problem::Rebound => ("rebound height", "mm"),
            Problem::Demolition => ("debris beyond the front face", "m"),
            Problem::ShakingTable => ("peak storey drift", "%"),
        }
    }

    /// One of the paper's examples, compared with its finest run.
    pub fn is_example(&self) -> bool {
        matches!(self, Problem::Demolition | Problem::ShakingTable)
    }

    /// Runs the problem under `settings` (an example from `examples`). An
    /// example's expected value and error are those of its own run until
    /// [`examples::against_finest`] sets them.
    pub fn run(
        &self,
        settings: &Settings,
        examples: &ExampleSource,
    ) -> Result<Outcome, StudyError> {
        let t0 = Instant::now();
        let (expected, measured, steps) = match self {
            Problem::CantileverDeflection => cantilever::deflection(settings)?,
            Problem::CantileverPeriod => cantilever::period(settings)?,
            Problem::FreeFall => free_fall::run(settings)?,
            Problem::Rebound => rebound::run(settings)?,
            Problem::Demolition | Problem::ShakingTable => {
                let (measured, steps) = examples::run(*self, settings, examples)?;
                (measured, measured, steps)
            }
        };
        Ok(Outcome {
            problem: *self,
            settings: *settings,
            expected,
            measured,
            error: measured / expected - 1.0,
            wall_seconds: t0.elapsed().as_secs_f64(),
            steps,
        })
    }
}

/// One run of a study: the known answer, the measured value (in the problem's
/// unit), the signed relative error and the cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    pub problem: Problem,
    pub settings: Settings,
    pub expected: f64,
    pub measured: f64,
    /// `measured / expected − 1`.
    pub error: f64,
    /// Wall time of model generation and simulation \[s\].
    pub wall_seconds: f64,
    pub steps: u64,
}

impl Outcome {
    /// The outcome of a run that stopped before its answer (it diverged): no
    /// value and no error, so the report and the plot show it as stopped.
    pub fn stopped(case: &Case) -> Outcome {
        Outcome {
            problem: case.problem,
            settings: case.settings,
            expected: f64::NAN,
            measured: f64::NAN,
            error: f64::NAN,
            wall_seconds: f64::NAN,
            steps: 0,
        }
    }
}

/// Why a study run could not give a figure.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("{problem}: {source}")]
    Scene {
        problem: &'static str,
        #[source]
        source: SceneError,
    },
    #[error("{problem}: the run stopped: {message}")]
    Run {
        problem: &'static str,
        message: String,
    },
    #[error("{problem}: {message}")]
    NoAnswer {
        problem: &'static str,
        message: String,
    },
}

/// The reference problems' C30 concrete table (a macro, so that the scene
/// texts below can be assembled from it at compile time).
macro_rules! c30 {
    () => {
        r#"
[materials.concrete.C30]
fc_mpa = 20.1
ft_mpa = 2.01
ec_mpa = 30000
eps_co = 0.002
eps_cu = 0.0033
density_kg_m3 = 2500
"#
    };
}

/// C30 concrete and HRB335 bars, as `c30!`.
macro_rules! c30_hrb335 {
    () => {
        concat!(
            c30!(),
            r#"
[materials.steel.HRB335]
fy_mpa = 335
es_mpa = 200000
"#
        )
    };
}

/// C30 concrete and HRB335 bars, the materials of the reference problems.
pub const C30_HRB335: &str = c30_hrb335!();

/// The C30 concrete table alone, for tests with a steel of their own.
pub const C30: &str = c30!();

/// Materials and sections of the reference problems: C30 concrete, HRB335 bars,
/// a 500 × 500 mm column with 8 bars of 22 mm and a 250 × 600 mm beam (docs/ARCHITECTURE.md, "The reference problems").
pub const MATERIALS: &str = concat!(
    c30_hrb335!(),
    r#"
[sections.column]
b_mm = 500
h_mm = 500
cover_mm = 30
concrete = "C30"
steel = "HRB335"
bars = { layout = "perimeter", count = 8, diameter_mm = 22 }
stirrups = { diameter_mm = 8, legs = 2, spacing_mm = 100 }

[sections.beam]
b_mm = 250
h_mm = 600
cover_mm = 30
concrete = "C30"
steel = "HRB335"
bars = { layout = "top-bottom", top = 3, bottom = 3, diameter_mm = 20 }
stirrups = { diameter_mm = 8, legs = 2, spacing_mm = 150 }
"#
);

/// Builds the simulation of scene `text`.
fn build(problem: &'static str, text: &str) -> Result<Simulation, StudyError> {
    let scene =
        scene::parse(text, problem).map_err(|source| StudyError::Scene { problem, source })?;
    let model = Model::from_scene(&scene);
    Simulation::new(&scene, model).map_err(|source| StudyError::Scene { problem, source })
}

/// Runs `sim` to its end time with no output; an early stop is an error.
fn run_to_end(problem: &'static str, sim: &mut Simulation) -> Result<u64, StudyError> {
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    match summary.status {
        RunStatus::Completed => Ok(summary.steps),
        other => Err(StudyError::Run {
            problem,
            message: format!("{other:?}"),
        }),
    }
}

/// A stage that hands the step context to a closure after every step (inserted after
/// the contacts), so a problem can watch its answer form without output frames.
struct Probe<F: FnMut(&StepContext<'_>) + Send> {
    watch: F,
}

impl<F: FnMut(&StepContext<'_>) + Send> Stage for Probe<F> {
    fn name(&self) -> &'static str {
        "probe"
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        (self.watch)(ctx);
        Ok(())
    }
}

/// Adds a probe calling `watch` after every step; its state lives in `shared`.
fn probe<T: Send + 'static>(
    sim: &mut Simulation,
    shared: &Arc<Mutex<T>>,
    mut watch: impl FnMut(&StepContext<'_>, &mut T) + Send + 'static,
) {
    let s = shared.clone();
    sim.insert_stage(
        Box::new(Probe {
            watch: move |w: &StepContext<'_>| watch(w, &mut s.lock().unwrap()),
        }),
        true,
    );
}

/// Lowest point of block `i` [m] (its lowest corner).
fn lowest_point(b: &BlockSet, i: usize) -> f64 {
    let r = &b.rotation[i];
    let h = b.half_extents[i];
    let reach: f64 = (0..3).map(|j| (r[(2, j)] * h[j]).abs()).sum();
    b.position[i].z - reach
}
