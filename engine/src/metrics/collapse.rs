//! Whether the frame collapsed, and if so when, how and how long it took; the
//! response peaks and the damage whether it did or not (docs/results.md).
//!
//! A collapse is a loss of vertical support, measured relative to the ground:
//! a storey loses more than [`STOREY_HEIGHT_LOSS`] of its height at a column
//! line, or the roof comes down by more than [`ROOF_DROP_FRACTION`] of the
//! lowest storey's height. Broken springs alone are damage, not collapse.

use nalgebra::Vector3;

use super::damage::{DamageSummary, place_in};
use super::levels::Levels;
use super::response::{ResponsePeaks, levels_of, mean_displacement, relative_displacement, sample};
use crate::pipeline::world::{Phase, World};
use crate::record::{EventCause, FrameSink, MemberKind, ResponseSample, SinkError};

/// The collapse is over once kinetic energy stays below this fraction of its peak.
pub const REST_FRACTION: f64 = 0.01;

/// A storey has failed once, at some column line, the floor above has come
/// down on the floor below by this fraction of the storey's height.
pub const STOREY_HEIGHT_LOSS: f64 = 0.2;

/// The roof has fallen once its mean level is down, relative to the ground,
/// by this fraction of the lowest storey's height.
pub const ROOF_DROP_FRACTION: f64 = 0.2;

/// Mean column tilt \[deg\] above which a collapse is called an overturning.
pub const OVERTURNING_TILT_DEG: f64 = 30.0;

/// What the run looked like at each output instant.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Tracker {
    levels: Option<Levels>,
    /// The response at the last instant observed.
    last: ResponseSample,
    kinetic: Vec<(f64, f64)>,
    /// First time of a trigger: a blast/removal, or the first broken spring.
    trigger: Option<f64>,
    /// Per storey: first time it lost its height at a column line.
    storey_failed: Vec<Option<f64>>,
    /// First time the roof was down by the limit.
    roof_fell: Option<f64>,
    peaks: ResponsePeaks,
    /// Time and interface of the first yielded spring of the main phase.
    first_yield: Option<(f64, u32)>,
}

impl Tracker {
    /// Records the instant and the events since the last one (call before the
    /// events are handed to the sinks).
    pub fn observe(&mut self, w: &World) {
        let collapsed_before = self.collapse_time().is_some();
        let levels = self.levels.get_or_insert_with(|| levels_of(w));
        self.last = sample(w, levels);
        if w.params.phase != Phase::Main {
            return;
        }
        if self.storey_failed.len() != levels.lines.len() {
            self.storey_failed = vec![None; levels.lines.len()];
        }
        self.kinetic.push((w.clock.time, w.kinetic_energy()));
        for e in &w.log.events {
            let broke = matches!(
                e.cause,
                EventCause::Removed
                    | EventCause::Crushed
                    | EventCause::Fractured
                    | EventCause::Separated
            );
            if broke && self.trigger.is_none() {
                self.trigger = Some(e.time);
            }
            if e.cause == EventCause::Yielded && self.first_yield.is_none() {
                self.first_yield = Some((e.time, e.interface));
            }
        }
        let fall = |i: usize| -relative_displacement(w, i).z;
        for (k, lines) in levels.lines.iter().enumerate() {
            let lost = lines.iter().any(|&(up, down, h)| {
                !w.bodies.removed[up]
                    && !w.bodies.removed[down]
                    && fall(up) - fall(down) > STOREY_HEIGHT_LOSS * h
            });
            if lost {
                self.storey_failed[k].get_or_insert(w.clock.time);
            }
        }
        let lowest = levels
            .storey_heights()
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        if lowest.is_finite() && -mean_displacement(w, &levels.roof).z > ROOF_DROP_FRACTION * lowest
        {
            self.roof_fell.get_or_insert(w.clock.time);
        }
        // Peaks of the standing frame: what happens once it comes down is debris.
        if !collapsed_before {
            self.peaks.update(&self.last);
        }
    }

    /// Sends the response of the last instant observed to the sinks (with the
    /// frame of that instant).
    pub fn send(&self, sinks: &mut [Box<dyn FrameSink>]) -> Result<(), SinkError> {
        for s in sinks.iter_mut() {
            s.response(&self.last)?;
        }
        Ok(())
    }

    /// Whether a storey or the roof came down at an instant observed so far.
    pub fn collapsed(&self) -> bool {
        self.collapse_time().is_some()
    }

    /// First instant a storey or the roof came down.
    fn collapse_time(&self) -> Option<f64> {
        self.storey_failed
            .iter()
            .flatten()
            .chain(&self.roof_fell)
            .copied()
            .reduce(f64::min)
    }
}

/// The outcome of a run: response peaks and damage always; the collapse's
/// time, duration and mode when there was one.
#[derive(Clone, Debug, PartialEq)]
pub struct CollapseReport {
    /// The frame lost vertical support (see the module documentation).
    pub collapsed: bool,
    /// First output instant at which a storey or the roof had come down \[s\].
    pub collapse_time: Option<f64>,
    /// Time of the trigger \[s\] (first blast or first broken spring).
    pub trigger: Option<f64>,
    /// From the trigger until kinetic energy stays below 1 % of its peak \[s\];
    /// only for a collapse.
    pub duration: Option<f64>,
    /// Kinetic energy was still above 1 % of its peak at the end of the run.
    pub still_moving: bool,
    pub peak_kinetic: f64,
    /// Storeys that failed, in order, with the time.
    pub storey_failures: Vec<(u32, f64)>,
    /// "vertical" or "overturning", and how many column lines came down.
    pub mode: Option<String>,
    /// Mean tilt of the column blocks from vertical at the end \[deg\].
    pub overturning_angle_deg: f64,
    /// Direction of the roof's horizontal displacement, from +x towards +y \[deg\].
    pub overturning_direction_deg: f64,
    /// Horizontal displacement of the roof relative to the ground at the end \[m\].
    pub roof_drift: f64,
    /// Fall of the roof relative to the ground at the end \[m\].
    pub roof_drop: f64,
    pub peaks: ResponsePeaks,
    pub damage: DamageSummary,
    /// Time and place of the first yielded spring of the main phase.
    pub first_yield: Option<(f64, u32, String)>,
}

impl CollapseReport {
    #[allow(clippy::needless_range_loop)] // structure-of-arrays: one index, several arrays
    pub fn compute(w: &World, t: &Tracker) -> CollapseReport {
        let collapse_time = t.collapse_time();
        let collapsed = collapse_time.is_some();
        let peak = t.kinetic.iter().map(|&(_, k)| k).fold(0.0, f64::max);
        let trigger = t.trigger.or(collapse_time);
        let (mut duration, mut still_moving) = (None, false);
        if let Some(t0) = trigger.filter(|_| collapsed && peak > 0.0) {
            let last_moving = t
                .kinetic
                .iter()
                .rev()
                .find(|&&(_, k)| k > REST_FRACTION * peak)
                .map(|&(time, _)| time);
            still_moving = t
                .kinetic
                .last()
                .is_some_and(|&(_, k)| k > REST_FRACTION * peak);
            duration = last_moving.map(|end| (end - t0).max(0.0));
        }
        let mut storey_failures: Vec<(u32, f64)> = t
            .storey_failed
            .iter()
            .enumerate()
            .filter_map(|(k, f)| f.map(|time| (k as u32 + 1, time)))
            .collect();
        storey_failures.sort_by(|a, c| a.1.total_cmp(&c.1));

        // Tilt of the columns, mass-weighted.
        let b = &w.bodies.blocks;
        let (mut tilt, mut mass) = (0.0, 0.0);
        for i in 0..b.len() {
            if b.info[i].kind == MemberKind::Column && !w.bodies.removed[i] {
                let axis = b.rotation[i].column(2);
                tilt += b.mass[i] * axis.z.clamp(-1.0, 1.0).acos();
                mass += b.mass[i];
            }
        }
        let tilt = if mass > 0.0 {
            (tilt / mass).to_degrees()
        } else {
            0.0
        };
        let levels = t.levels.clone().unwrap_or_else(|| levels_of(w));
        let d = if levels.roof.is_empty() {
            Vector3::zeros()
        } else {
            mean_displacement(w, &levels.roof)
        };
        let (drift, drop) = (d.xy().norm(), -d.z);
        let mode = collapsed.then(|| {
            let fall = |i: usize| -relative_displacement(w, i).z;
            let line_down = |grid: [u32; 2]| {
                levels.lines.iter().flatten().any(|&(up, dn, h)| {
                    b.info[up].grid == grid
                        && !w.bodies.removed[up]
                        && !w.bodies.removed[dn]
                        && fall(up) - fall(dn) > STOREY_HEIGHT_LOSS * h
                })
            };
            let grids: Vec<[u32; 2]> = levels
                .blocks
                .first()
                .map(|l| l.iter().map(|&i| b.info[i].grid).collect())
                .unwrap_or_default();
            let down = grids.iter().filter(|&&g| line_down(g)).count();
            let kind = if tilt > OVERTURNING_TILT_DEG {
                "overturning"
            } else {
                "vertical"
            };
            format!(
                "{kind}, {down} of {} column lines down at the end",
                grids.len()
            )
        });
        let mut peaks = t.peaks.clone();
        peaks.finish(&t.last);
        CollapseReport {
            collapsed,
            collapse_time,
            trigger,
            duration,
            still_moving,
            peak_kinetic: peak,
            storey_failures,
            mode,
            overturning_angle_deg: tilt,
            overturning_direction_deg: d.y.atan2(d.x).to_degrees(),
            roof_drift: drift,
            roof_drop: drop,
            peaks,
            damage: DamageSummary::of(w),
            first_yield: t.first_yield.map(|(time, i)| {
                let (_, storey, place) = place_in(w, i as usize);
                (time, storey, place)
            }),
        }
    }

    /// Named scalars for summaries and recordings: the response and damage
    /// always, the collapse figures only for a collapse.
    pub fn metrics(&self) -> Vec<(String, f64)> {
        let mut out = vec![("collapse".to_string(), f64::from(u8::from(self.collapsed)))];
        out.extend(self.peaks.metrics());
        let d = &self.damage;
        out.extend([
            ("springs_cracked".to_string(), f64::from(d.cracked)),
            ("springs_yielded".to_string(), f64::from(d.yielded)),
            ("springs_crushed".to_string(), f64::from(d.crushed)),
            ("springs_fractured".to_string(), f64::from(d.fractured)),
            ("interfaces_separated".to_string(), f64::from(d.separated)),
            ("roof_drop_m".to_string(), self.roof_drop),
        ]);
        if let Some((time, storey, _)) = &self.first_yield {
            out.push(("first_yield_s".into(), *time));
            out.push(("first_yield_storey".into(), f64::from(*storey)));
        }
        if !self.collapsed {
            return out;
        }
        out.extend([
            ("collapse_peak_kinetic_j".to_string(), self.peak_kinetic),
            (
                "collapse_still_moving".to_string(),
                f64::from(u8::from(self.still_moving)),
            ),
            (
                "overturning_angle_deg".to_string(),
                self.overturning_angle_deg,
            ),
            (
                "overturning_direction_deg".to_string(),
                self.overturning_direction_deg,
            ),
            ("roof_drift_m".to_string(), self.roof_drift),
        ]);
        if let Some(t) = self.collapse_time {
            out.push(("collapse_time_s".into(), t));
        }
        if let Some(t) = self.trigger {
            out.push(("collapse_trigger_s".into(), t));
        }
        if let Some(d) = self.duration {
            out.push(("collapse_duration_s".into(), d));
        }
        for (k, (s, t)) in self.storey_failures.iter().enumerate() {
            out.push((format!("storey_failure_{}_storey", k + 1), *s as f64));
            out.push((format!("storey_failure_{}_time_s", k + 1), *t));
        }
        out
    }
}
