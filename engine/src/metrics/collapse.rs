//! Collapse duration and mode from the kinetic-energy history and the failure
//! sequence.

use nalgebra::Vector3;

use crate::pipeline::world::{Phase, World};
use crate::record::{EventCause, MemberKind};

/// The collapse is over once kinetic energy stays below this fraction of its peak.
pub const REST_FRACTION: f64 = 0.01;

/// A storey has failed once this fraction of its columns has a separated interface.
pub const STOREY_FAILURE_FRACTION: f64 = 0.5;

/// What the run looked like at each output instant of the main phase.
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    kinetic: Vec<(f64, f64)>,
    /// First time of a trigger: a blast/removal, or the first broken spring.
    trigger: Option<f64>,
    /// Per column member: time its first interface separated.
    column_failed: Vec<Option<f64>>,
}

impl Tracker {
    /// Records the instant and the events since the last one (call before the
    /// events are handed to the sinks).
    pub fn observe(&mut self, w: &World) {
        if w.phase != Phase::Main {
            return;
        }
        if self.column_failed.is_empty() {
            self.column_failed = vec![None; w.members.len()];
        }
        self.kinetic.push((w.time, w.kinetic_energy()));
        for e in &w.events {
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
            if matches!(e.cause, EventCause::Separated | EventCause::Removed) {
                let i = e.interface as usize;
                for blk in [w.interfaces.block_a[i], w.interfaces.block_b[i]] {
                    let info = &w.blocks.info[blk as usize];
                    if info.kind == MemberKind::Column {
                        let slot = &mut self.column_failed[info.member as usize];
                        slot.get_or_insert(e.time);
                    }
                }
            }
        }
    }
}

/// Duration and mode of a collapse.
#[derive(Clone, Debug, PartialEq)]
pub struct CollapseReport {
    /// Time of the trigger [s] (first blast or first broken spring).
    pub trigger: Option<f64>,
    /// From the trigger until kinetic energy stays below 1 % of its peak [s].
    pub duration: Option<f64>,
    /// Kinetic energy was still above 1 % of its peak at the end of the run.
    pub still_moving: bool,
    pub peak_kinetic: f64,
    /// Storeys that failed, in order, with the time.
    pub storey_failures: Vec<(u32, f64)>,
    /// Mean tilt of the column blocks from vertical at the end [deg].
    pub overturning_angle_deg: f64,
    /// Direction of the roof's horizontal displacement, from +x towards +y [deg].
    pub overturning_direction_deg: f64,
    /// Horizontal displacement of the roof's centre of mass [m].
    pub roof_drift: f64,
    /// Fall of the roof's centre of mass [m].
    pub roof_drop: f64,
}

impl CollapseReport {
    #[allow(clippy::needless_range_loop)] // structure-of-arrays: one index, several arrays
    pub fn compute(w: &World, t: &Tracker, initial: &[[f64; 3]]) -> CollapseReport {
        let peak = t.kinetic.iter().map(|&(_, k)| k).fold(0.0, f64::max);
        let trigger = t.trigger;
        let (mut duration, mut still_moving) = (None, false);
        if let Some(t0) = trigger
            && peak > 0.0
        {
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
        // Storey failures: a storey fails when half of its columns broke apart.
        let b = &w.blocks;
        let mut storeys: Vec<(u32, Vec<Option<f64>>)> = Vec::new();
        let mut seen = vec![false; w.members.len()];
        for i in 0..b.len() {
            let info = b.info[i];
            if info.kind != MemberKind::Column || seen[info.member as usize] {
                continue;
            }
            seen[info.member as usize] = true;
            let time = t.column_failed.get(info.member as usize).copied().flatten();
            match storeys.iter_mut().find(|(s, _)| *s == info.storey) {
                Some((_, v)) => v.push(time),
                None => storeys.push((info.storey, vec![time])),
            }
        }
        let mut storey_failures: Vec<(u32, f64)> = storeys
            .into_iter()
            .filter_map(|(s, mut times)| {
                let need = ((times.len() as f64) * STOREY_FAILURE_FRACTION).ceil() as usize;
                let mut failed: Vec<f64> = times.drain(..).flatten().collect();
                failed.sort_by(f64::total_cmp);
                (failed.len() >= need.max(1)).then(|| (s, failed[need.max(1) - 1]))
            })
            .collect();
        storey_failures.sort_by(|a, c| a.1.total_cmp(&c.1));

        // Tilt of the columns, mass-weighted.
        let (mut tilt, mut mass) = (0.0, 0.0);
        for i in 0..b.len() {
            if b.info[i].kind == MemberKind::Column && !w.removed[i] {
                let axis = b.rotation[i].column(2);
                tilt += b.mass[i] * axis.z.clamp(-1.0, 1.0).acos();
                mass += b.mass[i];
            }
        }
        // The roof: the blocks of the top level that are not columns.
        let top = b
            .info
            .iter()
            .filter(|i| i.kind != MemberKind::Column)
            .map(|i| i.storey)
            .max()
            .unwrap_or(0);
        let (mut now, mut then, mut m) = (Vector3::zeros(), Vector3::zeros(), 0.0);
        for i in 0..b.len() {
            let info = b.info[i];
            if info.storey == top
                && matches!(
                    info.kind,
                    MemberKind::Beam | MemberKind::Joint | MemberKind::Slab
                )
                && !w.removed[i]
            {
                now += b.position[i] * b.mass[i];
                then += Vector3::from(initial[i]) * b.mass[i];
                m += b.mass[i];
            }
        }
        let (drift, drop, direction) = if m > 0.0 {
            let d = (now - then) / m;
            (d.xy().norm(), -d.z, d.y.atan2(d.x).to_degrees())
        } else {
            (0.0, 0.0, 0.0)
        };
        CollapseReport {
            trigger,
            duration,
            still_moving,
            peak_kinetic: peak,
            storey_failures,
            overturning_angle_deg: if mass > 0.0 {
                (tilt / mass).to_degrees()
            } else {
                0.0
            },
            overturning_direction_deg: direction,
            roof_drift: drift,
            roof_drop: drop,
        }
    }

    /// Named scalars for summaries and recordings.
    pub fn metrics(&self) -> Vec<(String, f64)> {
        let mut out = vec![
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
            ("roof_drop_m".to_string(), self.roof_drop),
        ];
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
