//! A ground-motion scene at increasing peak ground accelerations until it
//! collapses, in either of two protocols: the shaking-table one, where the
//! scene's `[ground_motion] levels_g` plays the record once per level on the
//! same, accumulating-damage specimen in a single run; or incremental dynamic
//! analysis, one run per level on the undamaged frame. A sink follows the
//! storey drifts, the roof and the first cracking and yielding as the frames and
//! events stream out of the run, and cuts them into the levels' time windows.

use std::sync::{Arc, Mutex};

use crate::metrics::{CollapseReport, DebrisReport};
use crate::model::Model;
use crate::pipeline::Simulation;
use crate::record::{
    Event, EventCause, Frame, FrameSink, MemberKind, RecordingHeader, RunSummary, SinkError,
};
use crate::scene::{G, Scene, SceneError};

/// Where a spring first yielded: the members of its interface.
#[derive(Clone, Debug, PartialEq)]
pub struct FirstYield {
    pub time: f64,
    /// `column end, storey 1, bottom`, `beam, level 2`, ...
    pub place: String,
    /// A column end (not a beam end or a member's inside).
    pub column_end: bool,
    pub storey: u32,
}

/// What one intensity level did to the frame.
#[derive(Clone, Debug)]
pub struct Level {
    pub pga_g: f64,
    /// Scene-time window of the level.
    pub window: (f64, f64),
    pub first_crack: Option<f64>,
    pub first_yield: Option<FirstYield>,
    /// First yield at a column end.
    pub first_column_yield: Option<FirstYield>,
    /// Peak inter-storey drift ratio of each storey (ground storey first)
    /// before the collapse begins (roof down by a tenth of the lowest storey).
    pub peak_drift: Vec<f64>,
    /// Totals at the end of the level.
    pub broken_springs: u32,
    pub separations: u32,
    /// Fall of the roof at the end of the level \[m\].
    pub roof_drop: f64,
    /// The roof came down by more than half the lowest storey height.
    pub collapsed: bool,
}

/// A study's levels and the run(s) behind them.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub levels: Vec<Level>,
    /// The run of the last level (the whole run for a protocol).
    pub summary: RunSummary,
    pub collapse: CollapseReport,
    pub debris: Option<DebrisReport>,
    /// Cracks that opened under gravity, before any shaking.
    pub cracked_by_gravity: bool,
    /// Wall time of all runs \[s\].
    pub wall_seconds: f64,
}

/// Sinks for a run (e.g. a recorder), made from its header and its label.
pub type MakeSinks<'a> =
    &'a mut dyn FnMut(&RecordingHeader, &str) -> Result<Vec<Box<dyn FrameSink>>, SinkError>;

/// The shaking-table protocol of the scene's `levels_g` (one run), or without
/// it one run per entry of `levels_g` \[g\] on the undamaged frame, stopping at
/// the first level that collapses it.
pub fn run(scene: &Scene, levels_g: &[f64], make_sinks: MakeSinks) -> Result<Outcome, SceneError> {
    let Some(g) = scene.ground_motion.as_ref() else {
        return Err(scene
            .frame
            .origin
            .error("an intensity study needs a [ground_motion] section"));
    };
    let lowest = scene.frame.storeys.iter().copied().fold(f64::MAX, f64::min);
    if !g.levels.is_empty() {
        let mut windows: Vec<(f64, f64, f64)> = g
            .level_windows()
            .into_iter()
            .map(|(a, t0, t1)| (a / G, t0, t1))
            .collect();
        // The last level lasts until the run ends: what it brings down may
        // still be falling when its record is over.
        if let Some(last) = windows.last_mut() {
            last.2 = f64::INFINITY;
        }
        let (watch, summary, collapse, debris) = simulate(scene, "protocol", make_sinks)?;
        let levels = watch.levels(&windows, lowest);
        let keep = levels
            .iter()
            .position(|l| l.collapsed)
            .map_or(levels.len(), |k| k + 1);
        return Ok(Outcome {
            levels: levels[..keep].to_vec(),
            wall_seconds: summary.wall_seconds,
            summary,
            collapse,
            debris,
            cracked_by_gravity: watch.cracked_by_gravity,
        });
    }
    let mut levels = Vec::new();
    let mut wall = 0.0;
    let mut last = None;
    for &pga in levels_g {
        let mut s = scene.clone();
        if let Some(g) = s.ground_motion.as_mut() {
            // The level sets the amplitude in place of the scene's scale.
            g.target_pga = Some(pga * G);
            g.scale = 1.0;
        }
        // Recordings of the levels say which level they hold.
        s.name = format!("{} at PGA {pga:.2} g", s.name);
        s.text = format!(
            "{}\n# intensity study: [ground_motion] target_pga_g = {pga} for this run\n",
            s.text
        );
        let (watch, summary, collapse, debris) = simulate(&s, &format!("{pga:.2}g"), make_sinks)?;
        wall += summary.wall_seconds;
        let level = watch.levels(&[(pga, 0.0, f64::INFINITY)], lowest).remove(0);
        let collapsed = level.collapsed;
        levels.push(level);
        last = Some((watch.cracked_by_gravity, summary, collapse, debris));
        if collapsed {
            break;
        }
    }
    let Some((cracked_by_gravity, summary, collapse, debris)) = last else {
        return Err(scene.frame.origin.error("no intensity levels to run"));
    };
    Ok(Outcome {
        levels,
        summary,
        collapse,
        debris,
        cracked_by_gravity,
        wall_seconds: wall,
    })
}

type Ran = (Watch, RunSummary, CollapseReport, Option<DebrisReport>);

/// One run of `scene` with the watch listening.
fn simulate(scene: &Scene, label: &str, make_sinks: MakeSinks) -> Result<Ran, SceneError> {
    let model = Model::from_scene(scene);
    let mut sim = Simulation::new(scene, model)?;
    let sink_error = |e: SinkError| scene.frame.origin.error(e.to_string());
    let mut sinks = make_sinks(sim.header(), label).map_err(sink_error)?;
    let watch = Arc::new(Mutex::new(Watch::new(sim.header())));
    sinks.push(Box::new(WatchSink(watch.clone())));
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut sinks, &stop, &mut |_| {});
    for s in sinks {
        s.finish(&summary).map_err(sink_error)?;
    }
    let collapse = sim.collapse().cloned().expect("set at the end of a run");
    let watch = Arc::try_unwrap(watch)
        .ok()
        .and_then(|m| m.into_inner().ok())
        .expect("the sink is finished");
    Ok((watch, summary, collapse, sim.debris().cloned()))
}

/// The state of one output frame, reduced to what the study reports.
struct Sample {
    time: f64,
    drift: Vec<f64>,
    roof_drop: f64,
    broken_springs: u32,
    separations: u32,
}

/// Drift and first-damage bookkeeping over the streamed frames and events.
struct Watch {
    header: RecordingHeader,
    /// Blocks of each level: foundations (level 0), then each floor's joints
    /// or slab blocks.
    levels: Vec<Vec<usize>>,
    heights: Vec<f64>,
    samples: Vec<Sample>,
    /// Cracking and yielding events of the main phase.
    damage: Vec<Event>,
    cracked_by_gravity: bool,
}

impl Watch {
    fn new(header: &RecordingHeader) -> Watch {
        let m = &header.model;
        let top = m.blocks.iter().map(|b| b.storey).max().unwrap_or(0);
        let mut levels = vec![Vec::new(); top as usize + 1];
        for (i, b) in m.blocks.iter().enumerate() {
            match b.kind {
                MemberKind::Foundation => levels[0].push(i),
                MemberKind::Joint | MemberKind::Slab => levels[b.storey as usize].push(i),
                _ => {}
            }
        }
        levels.retain(|l| !l.is_empty());
        let heights = levels
            .iter()
            .map(|l| mean(l.iter().map(|&i| m.initial_positions[i][2])))
            .collect();
        Watch {
            header: header.clone(),
            levels,
            heights,
            samples: Vec::new(),
            damage: Vec::new(),
            cracked_by_gravity: false,
        }
    }

    /// The levels of the given windows `(pga [g], from, to)`.
    fn levels(&self, windows: &[(f64, f64, f64)], lowest_storey: f64) -> Vec<Level> {
        let storeys = self.levels.len().saturating_sub(1);
        // Collapse begins when the roof is down by a tenth of the lowest storey.
        let onset = self
            .samples
            .iter()
            .find(|s| s.roof_drop > 0.1 * lowest_storey)
            .map_or(f64::INFINITY, |s| s.time);
        windows
            .iter()
            .map(|&(pga_g, t0, t1)| {
                let inside = |t: f64| t >= t0 && t < t1;
                let mut peak = vec![0.0f64; storeys];
                let mut last: Option<&Sample> = None;
                for s in self.samples.iter().filter(|s| inside(s.time)) {
                    if s.time <= onset {
                        for (p, d) in peak.iter_mut().zip(&s.drift) {
                            *p = p.max(*d);
                        }
                    }
                    last = Some(s);
                }
                let events = || self.damage.iter().filter(|e| inside(e.time));
                let yields = || {
                    events()
                        .filter(|e| e.cause == EventCause::Yielded)
                        .map(|e| self.place(e))
                };
                Level {
                    pga_g,
                    window: (t0, t1),
                    first_crack: events()
                        .find(|e| e.cause == EventCause::Cracked)
                        .map(|e| e.time),
                    first_yield: yields().next(),
                    first_column_yield: yields().find(|y| y.column_end),
                    peak_drift: peak,
                    broken_springs: last.map_or(0, |s| s.broken_springs),
                    separations: last.map_or(0, |s| s.separations),
                    roof_drop: last.map_or(0.0, |s| s.roof_drop),
                    collapsed: last.is_some_and(|s| s.roof_drop > 0.5 * lowest_storey),
                }
            })
            .collect()
    }

    fn frame(&mut self, f: &Frame) {
        if f.time < 0.0 {
            return;
        }
        let init = &self.header.model.initial_positions;
        // Mean displacement of each level.
        let disp: Vec<[f64; 3]> = self
            .levels
            .iter()
            .map(|l| {
                let d = |axis: usize| mean(l.iter().map(|&i| f.positions[i][axis] - init[i][axis]));
                [d(0), d(1), d(2)]
            })
            .collect();
        let drift = (1..disp.len())
            .map(|k| {
                let h = self.heights[k] - self.heights[k - 1];
                let (a, b) = (disp[k], disp[k - 1]);
                (a[0] - b[0]).hypot(a[1] - b[1]) / h
            })
            .collect();
        let roof_drop = match (disp.first(), disp.last()) {
            (Some(ground), Some(roof)) if disp.len() > 1 => ground[2] - roof[2],
            _ => 0.0,
        };
        self.samples.push(Sample {
            time: f.time,
            drift,
            roof_drop,
            broken_springs: f.counters.broken_springs,
            separations: f.counters.separations,
        });
    }

    fn event(&mut self, e: &Event) {
        if !matches!(e.cause, EventCause::Cracked | EventCause::Yielded) {
            return;
        }
        if e.time < 0.0 {
            self.cracked_by_gravity |= e.cause == EventCause::Cracked;
            return;
        }
        self.damage.push(*e);
    }

    fn place(&self, e: &Event) -> FirstYield {
        let m = &self.header.model;
        let iface = &m.interfaces[e.interface as usize];
        let side = |blk: u32| crate::metrics::damage::Side {
            kind: m.blocks[blk as usize].kind,
            storey: m.blocks[blk as usize].storey,
            z: m.initial_positions[blk as usize][2],
        };
        let (column_end, storey, place) =
            crate::metrics::damage::place(side(iface.block_a), side(iface.block_b));
        FirstYield {
            time: e.time,
            place,
            column_end,
            storey,
        }
    }
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { 0.0 } else { sum / n as f64 }
}

struct WatchSink(Arc<Mutex<Watch>>);

impl FrameSink for WatchSink {
    fn frame(&mut self, frame: Frame) -> Result<(), SinkError> {
        self.0.lock().expect("not poisoned").frame(&frame);
        Ok(())
    }

    fn events(&mut self, events: &[Event]) -> Result<(), SinkError> {
        let mut w = self.0.lock().expect("not poisoned");
        for e in events {
            w.event(e);
        }
        Ok(())
    }

    fn finish(self: Box<Self>, _: &RunSummary) -> Result<(), SinkError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one-bay portal frame on shaking ground, through El Centro's first peak.
    fn scene(ground: &str) -> Scene {
        let text = format!(
            "{}\n[ground_motion]\nx = \"../assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2\"\n{ground}\n",
            include_str!("../../../models/portal-frame.toml")
                .replace("end_time_s = 1.0", "end_time_s = 5.0")
                .replace("duration_s = 1.0", "duration_s = 0.3")
                .replace("ramp_s = 0.4", "ramp_s = 0.1")
        );
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/test.toml");
        crate::scene::parse(&text, file).unwrap_or_else(|e| panic!("{e}"))
    }

    fn no_sinks() -> impl FnMut(&RecordingHeader, &str) -> Result<Vec<Box<dyn FrameSink>>, SinkError>
    {
        |_, _| Ok(Vec::new())
    }

    #[test]
    fn drift_grows_with_the_intensity_and_damage_is_seen() {
        let s = scene("time_scale = 0.5");
        let o = run(&s, &[0.05, 1.0], &mut no_sinks()).unwrap();
        let (weak, strong) = (&o.levels[0], &o.levels[1]);
        assert_eq!(weak.peak_drift.len(), 1);
        assert!(weak.peak_drift[0] > 0.0);
        assert!(
            strong.peak_drift[0] > 5.0 * weak.peak_drift[0],
            "{:?} vs {:?}",
            strong.peak_drift,
            weak.peak_drift
        );
        assert!(strong.first_crack.is_some());
        assert!(!strong.collapsed);
    }

    #[test]
    fn a_protocol_plays_the_levels_in_turn_on_one_specimen() {
        // Two plays of the first 2 s of the record (1 s each at time scale 0.5),
        // 1 s of rest after each: windows [0, 2) and [2, end).
        let s = scene("time_scale = 0.5\nlevels_g = [0.05, 1.0]\nduration_s = 2.0\nrest_s = 1.0");
        let o = run(&s, &[], &mut no_sinks()).unwrap();
        assert_eq!(o.levels.len(), 2);
        assert_eq!(o.levels[0].window, (0.0, 2.0));
        assert_eq!(o.levels[1].window, (2.0, f64::INFINITY));
        let (weak, strong) = (&o.levels[0], &o.levels[1]);
        assert!(strong.peak_drift[0] > 5.0 * weak.peak_drift[0]);
        // Damage accumulates: totals never go down from one level to the next.
        assert!(strong.broken_springs >= weak.broken_springs);
        assert!(strong.first_crack.is_some_and(|t| t >= 2.0));
    }

    #[test]
    fn a_scene_without_ground_motion_is_refused() {
        let text = include_str!("../../../models/portal-frame.toml");
        let s = crate::scene::parse(text, "portal.toml").unwrap();
        let e = run(&s, &[0.3], &mut no_sinks()).unwrap_err();
        assert!(e.to_string().contains("[ground_motion]"), "{e}");
    }
}
