//! The time settings checked for what they are on their own (finite, positive,
//! in range) and kept with their places in the file, so that the checks made
//! once the step is known (`pipeline::run_limits`: steps and frames of the
//! run, output interval against the step) can name the file, line and field.

use super::file::RawScene;
use super::validate::{Origin, Settling, TimeStep};
use crate::scene::SceneError;

/// Longest main phase accepted \[s\]: a collapse is over in seconds, an
/// earthquake record in minutes; beyond a day of simulated time a value is a
/// unit mistake.
pub const MAX_END_TIME: f64 = 86_400.0;

/// Longest settling phase accepted \[s\]; settling needs a few periods of the
/// frame's slowest mode.
pub const MAX_SETTLING: f64 = 3_600.0;

/// Smallest safety factor accepted: below it the step buys no accuracy and a
/// run takes a thousand times as many steps as at the default.
pub const MIN_SAFETY_FACTOR: f64 = 1e-3;

/// Default limit on the steps of a run (settling and main phase).
pub const DEFAULT_MAX_STEPS: f64 = 1e9;

/// Default limit on the frames of a run.
pub const DEFAULT_MAX_FRAMES: f64 = 1e6;

/// Limits of the run and where each time setting is written.
#[derive(Clone, Debug, PartialEq)]
pub struct RunLimits {
    /// Most steps the run may take (`[time_step] max_steps`).
    pub max_steps: f64,
    /// Most frames the run may record (`[time_step] max_frames`).
    pub max_frames: f64,
    pub end_time: Origin,
    pub output_interval: Origin,
    /// `safety_factor` or `step_s`, whichever sets the step.
    pub step: Origin,
    pub max_steps_at: Origin,
    pub max_frames_at: Origin,
}

/// Checks the time settings of `raw` that need no model; `origin` locates a
/// key path.
pub(super) fn check(
    raw: &RawScene,
    origin: &dyn Fn(&[&str]) -> Origin,
    end_time: f64,
    time_step: &TimeStep,
    settling: Option<Settling>,
) -> Result<RunLimits, SceneError> {
    if end_time > MAX_END_TIME {
        return Err(origin(&["scene", "end_time_s"]).error(format!(
            "end time {end_time:e} s is over the {MAX_END_TIME} s (one day) accepted"
        )));
    }
    if let TimeStep::SafetyFactor(sf) = time_step
        && *sf < MIN_SAFETY_FACTOR
    {
        return Err(origin(&["time_step", "safety_factor"]).error(format!(
            "must be in [{MIN_SAFETY_FACTOR}, 1], got {sf:e}: a smaller factor only multiplies \
             the steps"
        )));
    }
    if let Some(s) = settling
        && s.duration > MAX_SETTLING
    {
        return Err(origin(&["settling", "duration_s"]).error(format!(
            "settling of {:e} s is over the {MAX_SETTLING} s accepted",
            s.duration
        )));
    }
    let limit = |v: Option<f64>, key: &str, default: f64| -> Result<f64, SceneError> {
        match v {
            None => Ok(default),
            Some(n) if n.is_finite() && n >= 1.0 && n.fract() == 0.0 => Ok(n),
            Some(n) => Err(origin(&["time_step", key])
                .error(format!("must be a whole number of at least 1, got {n}"))),
        }
    };
    let ts = &raw.time_step;
    Ok(RunLimits {
        max_steps: limit(ts.max_steps, "max_steps", DEFAULT_MAX_STEPS)?,
        max_frames: limit(ts.max_frames, "max_frames", DEFAULT_MAX_FRAMES)?,
        end_time: origin(&["scene", "end_time_s"]),
        output_interval: origin(&["scene", "output_interval_s"]),
        step: match time_step {
            TimeStep::Fixed { origin, .. } => origin.clone(),
            TimeStep::SafetyFactor(_) => origin(&["time_step", "safety_factor"]),
        },
        max_steps_at: origin(&["time_step", "max_steps"]),
        max_frames_at: origin(&["time_step", "max_frames"]),
    })
}
