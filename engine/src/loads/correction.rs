//! The corrections a record goes through before it shakes the model, under the
//! scene's control: the time window of the record that is played and the
//! baseline correction of its integrated motion (on by default; off applies a
//! pulse exactly as given, even one that leaves the ground moving). No filter
//! is applied: the record's accelerations are integrated as they are, linear
//! between samples. The motion as applied (scaled, windowed, corrected) is
//! sampled for the recording, so that a recording says what shook it.

use super::ground_motion::{Baseline, GroundMotion};
use super::record::AccelerationRecord;
use crate::record::AppliedSamples;

/// What the scene asks done to the records besides scaling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Correction {
    pub baseline: Baseline,
    /// Start of the part of the record played [s of the record]; 0 plays it
    /// from its first sample.
    pub record_from: f64,
}

impl Default for Correction {
    fn default() -> Self {
        Correction {
            baseline: Baseline::EndAtRest,
            record_from: 0.0,
        }
    }
}

impl Baseline {
    /// The scene's name of the correction.
    pub fn name(self) -> &'static str {
        match self {
            Baseline::None => "none",
            Baseline::EndAtRest => "end-at-rest",
        }
    }

    /// The correction a scene names; `None` for an unknown name.
    pub fn from_name(name: &str) -> Option<Baseline> {
        [Baseline::None, Baseline::EndAtRest]
            .into_iter()
            .find(|b| b.name() == name)
    }
}

/// The record from the sample nearest `from` [s of the record] on, its time
/// starting again at 0 there; `None` when fewer than two samples would be left.
pub fn window(r: &AccelerationRecord, from: f64) -> Option<AccelerationRecord> {
    let skip = (from / r.dt).round();
    if !(skip.is_finite() && skip >= 0.0) || skip + 2.0 > r.values.len() as f64 {
        return None;
    }
    Some(AccelerationRecord {
        values: r.values[skip as usize..].to_vec(),
        ..r.clone()
    })
}

/// Most samples of the applied motion kept in a recording: at the record's
/// own step a 10 000 s protocol at 0.005 s fits; a longer one is sampled more
/// coarsely (the recording says at what step).
pub const MAX_RECORDED_SAMPLES: usize = 2_000_000;

/// The motion as applied, sampled every `dt` \[s\] (coarser if needed to stay
/// within [`MAX_RECORDED_SAMPLES`]) from 0 to its end.
pub fn sample(motion: &GroundMotion, dt: f64) -> AppliedSamples {
    let duration = motion.duration();
    let steps = (duration / dt).ceil().max(1.0);
    let steps = steps.min((MAX_RECORDED_SAMPLES - 1) as f64) as usize;
    let dt = duration / steps as f64;
    let mut out = AppliedSamples {
        dt,
        ..Default::default()
    };
    for k in 0..=steps {
        let t = k as f64 * dt;
        out.acceleration.push(motion.acceleration(t).into());
        out.velocity.push(motion.velocity(t).into());
        out.displacement.push(motion.displacement(t).into());
    }
    out
}
