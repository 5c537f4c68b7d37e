//! From a scene's `[ground_motion]` to the motion the run applies: the records
//! read in their layouts and units, cut to `duration_s`, played as a protocol
//! of levels or scaled once, checked against the plausible-PGA limit, and the
//! summary of what was applied for the run's header and recording. Every error
//! names the scene key at fault as well as the record file and line.

use crate::record::{AppliedComponent, AppliedGroundMotion};
use crate::scene::{GroundMotionSpec, SceneError};

use super::ground_motion::{Axis, GroundMotion, GroundMotionOptions, protocol, reference_peak};
use super::record::{AccelerationRecord, MAX_PLAUSIBLE_PGA_G, STANDARD_GRAVITY};

/// The motion, the scene time at which it starts, and what was applied.
pub struct Built {
    pub motion: GroundMotion,
    pub start: f64,
    pub applied: AppliedGroundMotion,
}

const AXES: [(Axis, &str); 3] = [(Axis::X, "x"), (Axis::Y, "y"), (Axis::Z, "z")];

/// Builds the ground motion of `g`.
pub fn build(g: &GroundMotionSpec) -> Result<Built, SceneError> {
    let input = &g.input;
    let allow = input.allow_implausible_pga;
    let mut records = Vec::new();
    let mut components: [Option<AppliedComponent>; 3] = Default::default();
    for (k, ((axis, key), path)) in AXES.iter().zip(&g.components).enumerate() {
        let Some(path) = path else { continue };
        let r = AccelerationRecord::read(path, &input.record_input(k)).map_err(|e| {
            let at = if e.is_units() && input.has("units") {
                "units"
            } else {
                key
            };
            input.origin(at).record_error(&e)
        })?;
        let peak_g = r.peak() / STANDARD_GRAVITY;
        if peak_g > MAX_PLAUSIBLE_PGA_G && !allow {
            return Err(input.origin(key).error(format!(
                "{} peaks at {peak_g:.3} g read in {}: above the plausible {MAX_PLAUSIBLE_PGA_G} g, \
                 so its values are probably in other units (set `units`); a record this \
                 strong needs `allow_implausible_pga = true`",
                path.display(),
                r.unit.name()
            )));
        }
        components[k] = Some(AppliedComponent {
            file: path.display().to_string(),
            unit: r.unit.name().to_string(),
            format: r.format.name().to_string(),
            dt: r.dt,
            record_pga_g: peak_g,
        });
        let (correction, window_at) = &g.correction;
        let r = if correction.record_from > 0.0 {
            super::correction::window(&r, correction.record_from).ok_or_else(|| {
                window_at.error(format!(
                    "the record {} ends before {} s: fewer than two samples would be played",
                    path.display(),
                    correction.record_from
                ))
            })?
        } else {
            r
        };
        let r = match g.duration {
            Some(d) => {
                let cut = r.truncated(d);
                if cut.values.len() < 2 {
                    return Err(input.origin("duration_s").error(format!(
                        "{d} s keeps fewer than two samples of {} (step {} s)",
                        path.display(),
                        r.dt
                    )));
                }
                cut
            }
            None => r,
        };
        records.push((*axis, r));
    }
    let scales = if g.levels.is_empty() {
        Vec::new()
    } else {
        let reference = reference_peak(&records);
        let scales = g
            .levels
            .iter()
            .map(|l| if reference > 0.0 { l / reference } else { 0.0 })
            .collect();
        // Rest is given in scene time; the record is stretched by `time_scale`.
        records = protocol(&records, &g.levels, g.rest / g.time_scale)
            .map_err(|e| input.origin("rest_s").record_error(&e))?;
        scales
    };
    let options = GroundMotionOptions {
        target_pga_g: g.target_pga.map(|a| a / STANDARD_GRAVITY),
        scale: if g.levels.is_empty() { g.scale } else { 1.0 },
        time_scale: g.time_scale,
        baseline: g.correction.0.baseline,
    };
    let motion = GroundMotion::new(&records, options).map_err(|e| g.origin.record_error(&e))?;
    // The applied motion is kept at the finest step of its records.
    let sample_dt = records
        .iter()
        .map(|(_, r)| r.dt * g.time_scale)
        .fold(f64::INFINITY, f64::min);
    let peak = motion.peak_acceleration() / STANDARD_GRAVITY;
    let strongest = peak.max();
    if strongest > MAX_PLAUSIBLE_PGA_G && !allow {
        let at = ["scale", "target_pga_g", "levels_g"]
            .into_iter()
            .find(|k| input.has(k))
            .unwrap_or("x");
        return Err(input.origin(at).error(format!(
            "the applied motion peaks at {strongest:.3} g, above the plausible \
             {MAX_PLAUSIBLE_PGA_G} g; set `allow_implausible_pga = true` if it is meant"
        )));
    }
    let applied = AppliedGroundMotion {
        components,
        scales: if scales.is_empty() {
            vec![motion.scale]
        } else {
            scales
        },
        pga_g: [peak.x, peak.y, peak.z],
        time_scale: g.time_scale,
        start: g.start,
        baseline: g.correction.0.baseline.name().to_string(),
        record_from: g.correction.0.record_from,
        samples: Some(super::correction::sample(&motion, sample_dt)),
    };
    Ok(Built {
        motion,
        start: g.start,
        applied,
    })
}
