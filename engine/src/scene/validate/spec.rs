//! The validated scene: the SI data every later stage reads, and where each
//! value came from in the file.

use std::path::PathBuf;

use nalgebra::Vector3;

use super::super::error::{Located, SceneError};
use super::super::section::Section;
use crate::record::MemberKind;

/// A validated scene, SI units throughout.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    /// The file it came from, for messages; relative paths resolve against it.
    pub file: String,
    pub text: String,
    pub end_time: f64,
    pub output_interval: f64,
    pub time_step: TimeStep,
    /// Selective mass scaling, off unless asked for (`[time_step] mass_scaling`).
    pub mass_scaling: Option<crate::dynamics::mass_scaling::MassScalingSpec>,
    pub settling: Option<Settling>,
    pub effects: Effects,
    pub frame: FrameSpec,
    pub lattice: LatticeSpec,
    pub sections: Vec<Section>,
    pub loads: Vec<PointLoad>,
    pub events: Vec<EventSpec>,
    pub ground_motion: Option<GroundMotionSpec>,
    pub contact: ContactSpec,
    /// Limits on the run's steps and frames, and where the time keys are.
    /// Loose cuboids of the `[cuboids]` section, in block order after the frame's.
    pub cuboids: Vec<super::super::cuboids::Cuboid>,
    pub limits: super::super::time_checks::RunLimits,
    pub initial_conditions: Vec<super::super::initial::InitialCondition>,
    pub point_masses: Vec<super::super::initial::PointMass>,
    pub pushover: Option<super::super::pushover::PushoverSpec>,
    /// The load stages, in order (`scene::load_stages`); empty: settling
    /// before t = 0, then the analysis.
    pub stages: Vec<super::super::load_stages::LoadStage>,
}

/// Where a value came from in the scene file, so that checks made later (against
/// the model) can still name the file, line and field.
#[derive(Clone, Debug, PartialEq)]
pub struct Origin {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub field: String,
}

impl Origin {
    pub fn error(&self, reason: impl Into<String>) -> SceneError {
        SceneError::Invalid(Box::new(Located {
            file: self.file.clone(),
            line: self.line,
            column: self.column,
            field: self.field.clone(),
            reason: reason.into(),
        }))
    }

    /// The error of a bad ground-motion record named at this place: the
    /// message says it all; the record's file and line are kept apart too.
    pub fn record_error(&self, e: &crate::loads::GroundMotionError) -> SceneError {
        let SceneError::Invalid(at) = self.error(e.to_string()) else {
            unreachable!("`error` makes a located error")
        };
        match e.place() {
            Some(record) => SceneError::GroundMotion { at, record },
            None => SceneError::Invalid(at),
        }
    }
}

/// How the time step is chosen (docs/ARCHITECTURE.md, "The step").
#[derive(Clone, Debug, PartialEq)]
pub enum TimeStep {
    /// A fraction of the estimated critical step.
    SafetyFactor(f64),
    /// A given step \[s\]; refused if above the stability estimate.
    Fixed { step: f64, origin: Origin },
}

/// Gravity settling before t = 0: static loads ramp up under heavy damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settling {
    pub duration: f64,
    pub ramp: f64,
    /// Mass-proportional damping during settling [1/s].
    pub damping: f64,
}

/// The physics a scene calls for; only these stages are built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effects {
    pub gravity: bool,
    /// Nonlinear laws with cracking, yielding and removal; off = linear elastic
    /// springs that never break.
    pub spring_failure: bool,
    pub contacts: bool,
    /// Mass-proportional damping `α` [1/s], on velocity relative to the ground.
    pub mass_damping: f64,
    /// Stiffness-proportional spring dashpots `β` \[s\].
    pub stiffness_damping: f64,
    /// Bars buckle in compression once their cover has crushed
    /// ([`crate::bond::BucklingLaw`]); needs ties in every section with bars.
    pub bar_buckling: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Division {
    BeamColumnJoint,
    SlabColumn,
}

/// Geometry of the frame and which section each member group uses.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSpec {
    pub division: Division,
    pub bays_x: Vec<f64>,
    pub bays_y: Vec<f64>,
    pub storeys: Vec<f64>,
    pub blocks_per_column: u32,
    pub blocks_per_beam: u32,
    /// Section index (into `Scene::sections`) per storey, 1-based storey `s` at `s-1`.
    pub column_section: Vec<usize>,
    pub beam_x_section: Vec<usize>,
    pub beam_y_section: Vec<usize>,
    pub slab_thickness: f64,
    /// Superimposed floor mass [kg/m²].
    pub floor_extra_mass: f64,
    /// Width of floor carried by a planar frame (bays in one direction only) \[m\].
    pub tributary_width: Option<f64>,
    pub foundation_depth: f64,
    /// Where the frame is described, for errors found on the generated model
    /// (the `[cuboids]` section in a scene without a frame, whose `storeys`
    /// are empty).
    pub origin: Origin,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// The paper's: each spring at its lattice centroid.
    Centroid,
    /// Spring positions scaled so the lattice keeps the section's second moments.
    MomentPreserving,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticeSpec {
    /// 1 = the paper's 8 + 8 lattices; `r` gives `4 + 4r` shell and `8r²` core cells.
    pub refinement: u32,
    pub placement: Placement,
    /// Timoshenko shear coefficient κ of the concrete shear springs.
    pub shear_factor: f64,
    pub concrete_poisson: f64,
    pub steel_poisson: f64,
}

/// Which end of each selected member a selection keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemberEnd {
    Bottom,
    Top,
}

/// A set of blocks chosen by member kind, storey, grid lines or ids.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    pub kind: Option<MemberKind>,
    pub storeys: Option<Vec<u32>>,
    pub grid: Option<[u32; 2]>,
    pub line_x: Option<u32>,
    pub line_y: Option<u32>,
    pub blocks: Option<Vec<u32>>,
    /// Keep only the first (`Bottom`) or last (`Top`) block of each member.
    pub end: Option<MemberEnd>,
    pub origin: Origin,
}

/// A constant force shared equally by the selected blocks, ramped in during
/// settling \[N\].
#[derive(Clone, Debug, PartialEq)]
pub struct PointLoad {
    pub select: Selection,
    pub force: Vector3<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum EventAction {
    /// The charge destroys the selected blocks.
    Remove,
    /// Break every spring of the interfaces of the selected blocks.
    Cut,
    /// Add a velocity to the selected blocks [m/s].
    Impulse(Vector3<f64>),
}

/// A scheduled blast or removal (docs/ARCHITECTURE.md, "The step").
#[derive(Clone, Debug, PartialEq)]
pub struct EventSpec {
    /// \[s\], from t = 0, or from the start of `stage` when a stage lists it.
    pub time: f64,
    /// The load stage the event belongs to.
    pub stage: Option<usize>,
    pub select: Selection,
    pub action: EventAction,
}

/// Base excitation from records (docs/contact-and-ground-motion.md).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundMotionSpec {
    /// Record files for x, y, z, resolved against the scene's folder.
    pub components: [Option<PathBuf>; 3],
    pub scale: f64,
    /// Target peak ground acceleration [m/s²] of the strongest component.
    pub target_pga: Option<f64>,
    pub time_scale: f64,
    pub start: f64,
    /// Shaking-table protocol: the record played once per level, each scaled
    /// to this peak [m/s²]; empty for a single play.
    pub levels: Vec<f64>,
    /// Part of the record played [s of the record]; the whole record if `None`.
    pub duration: Option<f64>,
    /// Rest between levels \[s\].
    pub rest: f64,
    pub origin: Origin,
    /// How the record files are read, and where each key sits.
    pub input: super::GroundMotionInput,
    /// Baseline correction and window of the records, and where the window is set.
    pub correction: (crate::loads::correction::Correction, Origin),
}

impl GroundMotionSpec {
    /// Scene-time windows `(peak [m/s²], from, to)` of the levels of a
    /// protocol; empty without one.
    pub fn level_windows(&self) -> Vec<(f64, f64, f64)> {
        let Some(d) = self.duration else {
            return Vec::new();
        };
        let play = d * self.time_scale;
        self.levels
            .iter()
            .enumerate()
            .map(|(k, &a)| {
                let t0 = self.start + k as f64 * (play + self.rest);
                (a, t0, t0 + play + self.rest)
            })
            .collect()
    }
}

pub use crate::contact::RestitutionLaw;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpec {
    pub restitution: RestitutionLaw,
    pub friction: f64,
    pub max_iterations: u32,
    /// Whether debris at rest sleeps, and the speed \[m/s\] and time \[s\] of the
    /// rule ([`crate::contact::ContactParams::sleep_speed`], `sleep_time`).
    pub sleep: bool,
    pub sleep_speed: f64,
    pub sleep_time: f64,
    /// Longest step of the contact solve \[s\], 0 for every step
    /// ([`crate::contact::interval`]).
    pub max_step: f64,
}

/// Standard gravity [m/s²].
pub const G: f64 = 9.80665;
