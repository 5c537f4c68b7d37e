//! The time settings checked against the run they imply, once the step is
//! known: the output interval is never shorter than the step (the step is
//! never shrunk for output, see `clock`), and a run of more steps or frames
//! than the limits (`[time_step] max_steps`, `max_frames`) is refused before it
//! starts rather than filling a disk or never ending.

use crate::scene::{Scene, SceneError};

pub use crate::scene::{DEFAULT_MAX_FRAMES as MAX_FRAMES, DEFAULT_MAX_STEPS as MAX_STEPS};

/// Steps of the run must advance the clock: a step under this fraction of the
/// run's span is lost in the rounding of the time itself.
const MIN_STEP_OF_SPAN: f64 = 1e-12;

/// Checks the run of `scene` at step `dt`, with `settling` seconds of settling
/// before t = 0 (0 when it does not run).
pub fn check(scene: &Scene, dt: f64, settling: f64) -> Result<(), SceneError> {
    let l = &scene.limits;
    let interval = scene.output_interval;
    if interval < dt * (1.0 - 1e-9) {
        return Err(l.output_interval.error(format!(
            "output interval {interval:.3e} s is shorter than the time step {dt:.3e} s: frames \
             come at most once a step and the step is never shrunk for output; use an interval of \
             at least {dt:.3e} s, or a smaller `safety_factor` or `step_s`"
        )));
    }
    let span = scene.end_time + settling;
    if dt < MIN_STEP_OF_SPAN * span {
        return Err(l.step.error(format!(
            "step {dt:.3e} s is too small for a run of {span:.3e} s: the clock would not advance"
        )));
    }
    let steps = (span / dt).ceil();
    if steps > l.max_steps {
        return Err(l.end_time.error(format!(
            "the run would take {steps:.3e} steps of {dt:.3e} s (over {span:.3e} s), more than the \
             limit of {:.3e}; shorten the run, or raise `[time_step] max_steps` if it is meant",
            l.max_steps
        )));
    }
    let frames = (span / interval).floor() + 1.0;
    if frames > l.max_frames {
        return Err(l.output_interval.error(format!(
            "the run would record {frames:.3e} frames (one every {interval:.3e} s over {span:.3e} s), \
             more than the limit of {:.3e}; use a longer interval, or raise `[time_step] max_frames` \
             if it is meant",
            l.max_frames
        )));
    }
    Ok(())
}
