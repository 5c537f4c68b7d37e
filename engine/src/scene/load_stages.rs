//! The `[[stages]]` list: load stages run one after the other from t = 0, as
//! an engineer stages an analysis (gravity first and held, then a lateral
//! load or a pushover, then a ground motion or a blast). Each stage names the
//! loads it applies or takes off, ramps them over its `ramp_s`, may add heavy
//! damping to reach static equilibrium, and ends after its duration or when
//! its end condition is met (the kinetic energy has died away, a drift is
//! reached, the frame collapsed). A load applied in a stage stays applied in
//! the later ones unless a stage removes it (OpenSees' `loadConst`). A scene
//! without stages settles before t = 0 as `[settling]` says.

use serde::Deserialize;

use super::validate::Origin;

/// A `[[stages]]` entry as written.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawLoadStage {
    pub name: String,
    pub duration_s: Option<f64>,
    #[serde(default)]
    pub ramp_s: f64,
    /// Gravity factor at the end of the ramp; as before when absent.
    pub gravity: Option<f64>,
    #[serde(default)]
    pub loads: Vec<String>,
    #[serde(default)]
    pub remove_loads: Vec<String>,
    #[serde(default)]
    pub pushover: bool,
    #[serde(default)]
    pub ground_motion: bool,
    #[serde(default)]
    pub events: Vec<String>,
    #[serde(default)]
    pub damping_per_s: f64,
    pub end: Option<RawStageEnd>,
}

/// `[stages.end]` as written: any of the conditions ends the stage.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct RawStageEnd {
    pub kinetic_below_j: Option<f64>,
    pub kinetic_fraction: Option<f64>,
    pub drift: Option<f64>,
    #[serde(default)]
    pub collapse: bool,
    pub min_s: Option<f64>,
}

/// When a stage ends before its duration; checked once `min_s` has passed,
/// and the kinetic energy once the stage's ramp is over too (it is small
/// while the loads rise slowly).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StageEnd {
    /// Kinetic energy below this \[J\].
    pub kinetic_below: Option<f64>,
    /// Kinetic energy below this fraction of its peak in the stage.
    pub kinetic_fraction: Option<f64>,
    /// Roof drift (horizontal roof displacement over the roof's height) at or
    /// above this.
    pub drift: Option<f64>,
    /// A storey or the roof came down (`metrics::collapse`).
    pub collapse: bool,
    /// Shortest time the stage lasts before a condition may end it \[s\].
    pub min: f64,
}

impl StageEnd {
    /// Whether any condition is given.
    pub fn any(&self) -> bool {
        self.kinetic_below.is_some()
            || self.kinetic_fraction.is_some()
            || self.drift.is_some()
            || self.collapse
    }
}

/// A validated load stage. The factors are those reached at the end of the
/// stage's ramp, for every load of the scene (those the stage does not name
/// keep the previous stage's).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadStage {
    pub name: String,
    /// Longest the stage lasts \[s\]; none: until its end condition (or the
    /// run's end time).
    pub duration: Option<f64>,
    /// Time over which the loads go from the previous stage's factors to
    /// this one's \[s\].
    pub ramp: f64,
    /// Factor on gravity.
    pub gravity: f64,
    /// Factor on each `[[loads]]` entry, in scene order.
    pub loads: Vec<f64>,
    /// The `[pushover]` runs over this stage's duration.
    pub pushover: bool,
    /// The `[ground_motion]` record starts with this stage.
    pub ground_motion: bool,
    /// Mass-proportional damping during the stage \[1/s\] (as `[settling]`'s).
    pub damping: f64,
    pub end: StageEnd,
    pub origin: Origin,
}

/// Largest drift an end condition may wait for (as a pushover's target).
pub const MAX_END_DRIFT: f64 = 0.5;
