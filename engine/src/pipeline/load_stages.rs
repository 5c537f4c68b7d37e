//! The load stages of a scene (`scene::load_stages`) as the run goes through
//! them: which stage is on, since when, and what each load's factor is now.
//!
//! The state ([`Staging`]) lives in the world, so that a checkpoint holds it
//! and every effect reads its own factor there — gravity
//! ([`Staging::gravity_factor`]), each point load ([`Staging::load_factor`]),
//! the push's time window ([`Staging::push_window`]), the time the ground
//! motion's record has been playing ([`Staging::ground_time`]) and the start
//! of the stage a scheduled event counts from ([`Staging::stage_start`]).
//! Without stages every factor is 1 and the windows are the main phase's, so
//! a scene without stages runs exactly as it did before stages existed.
//!
//! [`Sequence`] moves the state on after every step: it checks the current
//! stage's end (its duration, or its end condition once `min_s` is over, and
//! for the kinetic energy once the ramp is over too), starts the next stage where one ended, and sets the factors
//! for the next step: each load goes linearly from its factor at the start of
//! the stage to the stage's over the stage's ramp and stays there (a load
//! applied in a stage stays applied, as OpenSees' `loadConst`).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::clock;
use super::world::{Phase, World};
use crate::record::{EndReason, LoadStageRecord};
use crate::scene::load_stages::LoadStage;
use crate::scene::{Scene, SceneError};

/// Where the load stages stand.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Staging {
    /// Whether the scene has load stages.
    pub staged: bool,
    /// The stage on now.
    pub current: usize,
    /// Start of each stage reached so far \[s\].
    pub starts: Vec<f64>,
    /// Factors at the start of the current stage, which its ramp starts from.
    from_gravity: f64,
    from_loads: Vec<f64>,
    /// Factors for the step under way.
    gravity: f64,
    loads: Vec<f64>,
    /// Start and duration of the push \[s\], once its stage began.
    push: Option<(f64, f64)>,
    /// Time the ground-motion record started \[s\], once its stage began.
    ground_from: Option<f64>,
    /// Largest kinetic energy in the current stage \[J\].
    peak_kinetic: f64,
    /// The stages that ended.
    pub ended: Vec<LoadStageRecord>,
    /// The last stage ended: the run is over.
    pub finished: bool,
}

impl Staging {
    /// Factor on gravity.
    pub fn gravity_factor(&self) -> f64 {
        if self.staged { self.gravity } else { 1.0 }
    }

    /// Factor on the scene's `k`-th point load.
    pub fn load_factor(&self, k: usize) -> f64 {
        if self.staged {
            self.loads.get(k).copied().unwrap_or(0.0)
        } else {
            1.0
        }
    }

    /// Start and duration of the push \[s\]: its stage's, or without stages
    /// the main phase from 0 to `end_time`; none before.
    pub fn push_window(&self, phase: Phase, end_time: f64) -> Option<(f64, f64)> {
        if self.staged {
            self.push
        } else if phase == Phase::Main {
            Some((0.0, end_time))
        } else {
            None
        }
    }

    /// Time into the ground motion at `time` (before its offset `start_s`):
    /// from its stage's start, or without stages from t = 0; 0 before (the
    /// ground at rest, as while settling).
    pub fn ground_time(&self, time: f64, phase: Phase) -> Option<f64> {
        if self.staged {
            self.ground_from.map(|t0| time - t0)
        } else if phase == Phase::Main {
            Some(time)
        } else {
            None
        }
    }

    /// Start of stage `k` \[s\], once it began.
    pub fn stage_start(&self, k: usize) -> Option<f64> {
        self.starts.get(k).copied()
    }
}

/// The stages of a scene, and what their end conditions watch.
pub struct Sequence {
    stages: Vec<LoadStage>,
    /// Roof blocks and their mass weights, for a drift condition.
    roof: Vec<(usize, f64)>,
    /// Height of the roof's centre of mass \[m\].
    height: f64,
}

impl Sequence {
    /// The sequence of `scene` on `world`; none for a scene without stages.
    pub fn new(scene: &Scene, world: &World) -> Result<Option<Sequence>, SceneError> {
        if scene.stages.is_empty() {
            return Ok(None);
        }
        let b = &world.bodies.blocks;
        let roof = super::stages::pushover::roof(b, scene.frame.storeys.len());
        let mass: f64 = roof.iter().map(|&i| b.mass[i]).sum();
        let roof: Vec<(usize, f64)> = roof.iter().map(|&i| (i, b.mass[i] / mass)).collect();
        let height: f64 = roof.iter().map(|&(i, s)| s * b.position[i].z).sum();
        if let Some(s) = scene.stages.iter().find(|s| s.end.drift.is_some())
            && !(height.is_finite() && height > 0.0)
        {
            return Err(s.origin.error(format!(
                "stage `{}` ends on a drift, but the model has no roof above the foundations \
                 to measure it on",
                s.name
            )));
        }
        Ok(Some(Sequence {
            stages: scene.stages.clone(),
            roof,
            height,
        }))
    }

    /// Starts the first stage at the world's time.
    pub fn begin(&self, w: &mut World) {
        w.staging = Staging {
            staged: true,
            loads: vec![0.0; self.stages[0].loads.len()],
            ..Staging::default()
        };
        self.start(w, 0, w.clock.time);
        self.set_factors(w, w.clock.time + w.params.dt);
    }

    /// After a step: ends the current stage if it is over, starts the next,
    /// and sets the factors for the next step.
    pub fn advance(&self, w: &mut World, collapsed: bool) {
        if !w.staging.staged || w.staging.finished {
            return;
        }
        if let Some(reason) = self.ended(w, collapsed) {
            let k = w.staging.current;
            let record = self.record(w, reason);
            w.staging.ended.push(record);
            if k + 1 < self.stages.len() {
                self.start(w, k + 1, w.clock.time);
            } else {
                w.staging.finished = true;
                return;
            }
        }
        self.set_factors(w, w.clock.time + w.params.dt);
    }

    /// Every stage the run went through; the current one, unless the last
    /// ended, ends now for `reason`.
    pub fn records(&self, w: &World, reason: EndReason) -> Vec<LoadStageRecord> {
        let mut out = w.staging.ended.clone();
        if !w.staging.finished && w.staging.staged {
            out.push(self.record(w, reason));
        }
        out
    }

    /// Names of the stages, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.stages.iter().map(|s| s.name.as_str())
    }

    fn record(&self, w: &World, reason: EndReason) -> LoadStageRecord {
        let k = w.staging.current;
        LoadStageRecord {
            name: self.stages[k].name.clone(),
            start: w.staging.starts[k],
            end: w.clock.time,
            reason,
        }
    }

    fn start(&self, w: &mut World, k: usize, time: f64) {
        let s = &self.stages[k];
        let st = &mut w.staging;
        st.current = k;
        st.starts.push(time);
        st.from_gravity = st.gravity;
        st.from_loads = st.loads.clone();
        st.peak_kinetic = 0.0;
        if s.pushover {
            st.push = Some((time, s.duration.unwrap_or(f64::INFINITY)));
        }
        if s.ground_motion {
            st.ground_from = Some(time);
        }
        w.params.settling_damping = s.damping;
    }

    fn set_factors(&self, w: &mut World, time: f64) {
        let st = &mut w.staging;
        let s = &self.stages[st.current];
        let since = time - st.starts[st.current];
        let r = if s.ramp > 0.0 {
            (since / s.ramp).clamp(0.0, 1.0)
        } else {
            1.0
        };
        st.gravity = st.from_gravity + (s.gravity - st.from_gravity) * r;
        for (k, f) in st.loads.iter_mut().enumerate() {
            let from = st.from_loads[k];
            *f = from + (s.loads[k] - from) * r;
        }
    }

    /// Why the current stage ends at the world's time, if it does.
    fn ended(&self, w: &mut World, collapsed: bool) -> Option<EndReason> {
        let k = w.staging.current;
        let s = &self.stages[k];
        let start = w.staging.starts[k];
        let (t, dt) = (w.clock.time, w.params.dt);
        let e = &s.end;
        if e.kinetic_below.is_some() || e.kinetic_fraction.is_some() {
            let kinetic = w.kinetic_energy();
            let st = &mut w.staging;
            st.peak_kinetic = st.peak_kinetic.max(kinetic);
            let judged = clock::reached(t, start + s.ramp.max(e.min), dt);
            let below = e.kinetic_below.is_some_and(|j| kinetic < j)
                || e.kinetic_fraction
                    .is_some_and(|f| kinetic < f * st.peak_kinetic);
            if judged && below {
                return Some(EndReason::Kinetic);
            }
        }
        // A drift or a collapse may come while the loads still rise (a load
        // ramped until a drift is reached).
        let judged = clock::reached(t, start + e.min, dt);
        if judged && e.drift.is_some_and(|d| self.drift(w) >= d) {
            return Some(EndReason::Drift);
        }
        if judged && e.collapse && collapsed {
            return Some(EndReason::Collapse);
        }
        if s.duration.is_some_and(|d| clock::reached(t, start + d, dt)) {
            return Some(EndReason::Duration);
        }
        None
    }

    /// Horizontal displacement of the roof's centre of mass from t = 0 over
    /// its height.
    fn drift(&self, w: &World) -> f64 {
        let b = &w.bodies.blocks;
        let u: Vector2<f64> = self
            .roof
            .iter()
            .map(|&(i, s)| {
                let d = b.position[i] - w.bodies.reference_position[i];
                Vector2::new(d.x, d.y) * s
            })
            .sum();
        u.norm() / self.height
    }
}
