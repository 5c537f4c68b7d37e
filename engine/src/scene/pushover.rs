//! The `[pushover]` table: a displacement-controlled pushover after settling.
//! Gravity and the scene's point loads settle first (the settling phase); the
//! main phase then pushes the control point (the roof's centre of mass or a
//! named block) from its settled place to the target drift at a constant rate,
//! reaching it at `end_time_s`, with a lateral load pattern over the floors.
//! The load's size is whatever holds the control point on its path, so the
//! run follows the softening branch down to collapse.

use serde::Deserialize;

use super::validate::Origin;

/// `[pushover]` as written.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawPushover {
    pub direction: Option<String>,
    pub control: Option<String>,
    pub control_block: Option<u32>,
    pub pattern: Option<String>,
    pub pattern_per_storey: Option<Vec<f64>>,
    pub target_drift: f64,
}

/// How the lateral load is spread over the floors.
#[derive(Clone, Debug, PartialEq)]
pub enum Pattern {
    /// Force on a floor proportional to its mass (uniform acceleration).
    Uniform,
    /// Proportional to mass × height: the first-mode shape of a regular frame
    /// (ASCE 7's vertical distribution with k = 1).
    Triangular,
    /// One weight per storey, bottom first: the force on floor `s` is its
    /// share of the total.
    PerStorey(Vec<f64>),
}

/// The point whose displacement is controlled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// The mass-weighted mean of the top floor's blocks (the top blocks of the
    /// columns where the top storey has no floor).
    Roof,
    /// One block.
    Block(u32),
}

/// A validated `[pushover]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PushoverSpec {
    /// World axis pushed along: 0 for x, 1 for y.
    pub axis: usize,
    pub control: Control,
    pub pattern: Pattern,
    /// Control displacement at the end over the control point's height.
    pub target_drift: f64,
    pub origin: Origin,
}

/// Largest target drift accepted: half the height, well past any collapse.
pub const MAX_TARGET_DRIFT: f64 = 0.5;
