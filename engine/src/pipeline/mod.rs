//! The simulation: the world, the ordered stages the scene calls for, the time
//! loop with settling, output, energy bookkeeping and non-finite checks.

pub mod checkpoint;
pub mod load_stages;
pub mod registry;
pub mod stage;
pub mod stages;
pub mod world;

mod balance;
mod clock;
mod output;
mod run_limits;

pub use balance::BALANCE_LIMIT;
pub use run_limits::{MAX_FRAMES, MAX_STEPS};

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use nalgebra::Vector3;

pub use registry::{EffectId, Slot};
pub use stage::{Stage, StageError, Timed};
pub use world::{
    Bodies, Changes, Clock, ContactFigures, GroundState, Ledger, Log, Phase, StepContext,
    StepParams, Topology, World,
};

use crate::dynamics::timestep::{self, StepEstimate};
use crate::model::Model;
use crate::record::{
    FrameSink, LiveCommand, RecordingHeader, RunStatus, RunSummary, SinkError, StageTiming,
};
use crate::scene::{Scene, SceneError, Settling, TimeStep};
use stages::events::{Action, Scheduled};

/// Shortest critical step accepted \[s\]: below it a run would take millions of
/// steps per second of simulated time; the model is refused instead.
pub const MIN_CRITICAL_STEP: f64 = 1e-7;

/// Upper bound on the step once springs are gone and nothing limits it \[s\]:
/// free debris and impacts are resolved at this rate at most.
pub const MAX_STEP: f64 = 1e-3;

pub use types::Progress;

/// A simulation built from a scene: state plus the stages it calls for.
pub struct Simulation {
    pub world: World,
    stages: Vec<Timed>,
    header: RecordingHeader,
    time_step: TimeStep,
    beta: f64,
    end_time: f64,
    output_interval: f64,
    settling: Option<Settling>,
    estimate: StepEstimate,
    steps_since_estimate: u64,
    /// Step chosen from the estimate; constant between re-estimates (output
    /// never changes it, see `clock`).
    nominal_dt: f64,
    /// Whether springs can fail (and so dissipate by damage), for the balance.
    spring_failure: bool,
    output: output::Output,
    tracker: crate::metrics::Tracker,
    footprint: crate::metrics::Footprint,
    collapse: Option<crate::metrics::CollapseReport>,
    debris: Option<crate::metrics::DebrisReport>,
    /// Commands of a live viewer, polled between steps.
    commands: Option<crossbeam_channel::Receiver<LiveCommand>>,
    /// The capacity curve a pushover fills.
    capacity: Option<crate::pushover::SharedCurve>,
    /// Checkpoints for the sinks: `None` for none, else every that many
    /// frames (0: only when the run ends) and when the run ends.
    checkpoints: Option<u64>,
    /// Time at which the run stops as if interrupted (`--stop-at`).
    stop_at: Option<f64>,
    /// What the run is made of (`checkpoint::scene_sha256`).
    scene_sha256: [u8; 32],
    /// Where a restored checkpoint left the loop, for the next `run`.
    resume: Option<checkpoint::RunState>,
    /// Wall seconds of the run before the checkpoint it was resumed from.
    wall_before: f64,
    /// The scene's load stages, moved on after every step.
    sequence: Option<load_stages::Sequence>,
    /// The load stages the last run went through.
    stage_records: Vec<crate::record::LoadStageRecord>,
    /// What selective mass scaling added, when the scene asks for it.
    mass_scaling: Option<crate::dynamics::mass_scaling::MassScalingReport>,
}

/// What the loop does after reading the live commands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Flow {
    Continue,
    Stop,
}

impl Simulation {
    /// Builds the simulation of `scene` on its generated `model`: the world,
    /// the stages the registry builds for the scene, the step and its checks.
    pub fn new(scene: &Scene, mut model: Model) -> Result<Simulation, SceneError> {
        stages::initial::add_point_masses(&mut model, &scene.point_masses)?;
        let mut header = RecordingHeader {
            scene_name: scene.name.clone(),
            scene_text: scene.text.clone(),
            model: model.record(),
            output_interval: scene.output_interval,
            ground_motion: None,
        };
        let mut world = World::new(model);
        world.params.gravity = scene.gravity();
        // Before the stages are built and the step estimated: both see the
        // scaled masses.
        let mass_scaling = scene.mass_scaling.map(|spec| {
            let safety = match scene.time_step {
                TimeStep::SafetyFactor(sf) => sf,
                TimeStep::Fixed { .. } => 1.0,
            };
            let beta = scene.effects.stiffness_damping;
            crate::dynamics::mass_scaling::apply(&mut world, &spec, beta, safety)
        });
        let mut setup = registry::Setup {
            scene,
            world: &world,
            header: &mut header,
            capacity: None,
            motion_sha256: None,
        };
        let stages = registry::build(&mut setup)?;
        let sequence = load_stages::Sequence::new(scene, &world)?;
        let capacity = setup.capacity.take();
        let scene_sha256 = checkpoint::scene_sha256(&scene.text, setup.motion_sha256.as_ref());
        let fx = &scene.effects;
        let estimate = stable_estimate(scene, &world)?;
        let footprint = crate::metrics::Footprint::of(&world);
        let mut sim = Simulation {
            world,
            stages: stages
                .into_iter()
                .map(|b| Timed::new(b.effect, b.slot, b.stage))
                .collect(),
            header,
            time_step: scene.time_step.clone(),
            beta: fx.stiffness_damping,
            end_time: scene.end_time,
            output_interval: scene.output_interval,
            settling: scene.settling_phase(),
            estimate,
            steps_since_estimate: 0,
            nominal_dt: 0.0,
            spring_failure: fx.spring_failure,
            output: output::Output::default(),
            tracker: crate::metrics::Tracker::default(),
            footprint,
            collapse: None,
            debris: None,
            commands: None,
            capacity,
            checkpoints: None,
            stop_at: None,
            scene_sha256,
            resume: None,
            wall_before: 0.0,
            sequence,
            stage_records: Vec::new(),
            mass_scaling,
        };
        sim.nominal_dt = sim.choose_step()?;
        sim.world.params.dt = sim.nominal_dt;
        let settling = sim.settling.map_or(0.0, |s| s.duration);
        run_limits::check(scene, sim.nominal_dt, settling)?;
        Ok(sim)
    }

    /// Takes commands from a live viewer: pause, resume, removal of blocks (an
    /// event like a scheduled `remove`, recorded as such) and stop.
    pub fn listen(&mut self, commands: crossbeam_channel::Receiver<LiveCommand>) {
        self.commands = Some(commands);
    }

    /// Carries out the pending live commands; blocks while paused. A viewer
    /// that went away counts as a stop.
    fn poll_commands(&mut self) -> Flow {
        // Taken out for the call (no clone on every step), put back after.
        let Some(rx) = self.commands.take() else {
            return Flow::Continue;
        };
        let flow = self.drain_commands(&rx);
        self.commands = Some(rx);
        flow
    }

    fn drain_commands(&mut self, rx: &crossbeam_channel::Receiver<LiveCommand>) -> Flow {
        let mut paused = false;
        loop {
            let command = if paused {
                rx.recv().ok()
            } else {
                match rx.try_recv() {
                    Ok(c) => Some(c),
                    Err(crossbeam_channel::TryRecvError::Empty) => return Flow::Continue,
                    Err(crossbeam_channel::TryRecvError::Disconnected) => None,
                }
            };
            match command {
                None | Some(LiveCommand::Stop) => return Flow::Stop,
                Some(LiveCommand::Pause) => paused = true,
                Some(LiveCommand::Resume) => paused = false,
                Some(LiveCommand::RemoveBlocks(blocks)) => self.remove_now(&blocks),
            }
        }
    }

    /// Removes blocks at the current time, as a scheduled `remove` event does.
    fn remove_now(&mut self, blocks: &[u32]) {
        let n = self.world.bodies.blocks.len();
        let blocks: Vec<usize> = blocks
            .iter()
            .map(|&b| b as usize)
            .filter(|&b| b < n)
            .collect();
        let event = Scheduled {
            time: self.world.clock.time,
            blocks,
            action: Action::Remove,
        };
        stages::events::apply(&mut self.world.context(), &event);
    }

    /// Hands the sinks a checkpoint every `every_frames` frames (none
    /// periodic for 0) and one when the run ends, unless it ends in a
    /// non-finite state or a failed write (see `checkpoint`).
    pub fn enable_checkpoints(&mut self, every_frames: u64) {
        self.checkpoints = Some(every_frames);
    }

    /// Stops the run at the step nearest `time` as an interrupt would: the
    /// status is interrupted, and with checkpoints on the run can be resumed.
    pub fn stop_at(&mut self, time: f64) {
        self.stop_at = Some(time);
    }

    /// SHA-256 of the scene text and the ground motion the run applies.
    pub fn scene_sha256(&self) -> [u8; 32] {
        self.scene_sha256
    }

    /// Sends the checkpoint of the state now to the sinks.
    fn send_checkpoint(
        &self,
        sinks: &mut [Box<dyn FrameSink>],
        run: &checkpoint::RunState,
        wall: Instant,
        slot: usize,
    ) -> Result<(), String> {
        let c = self
            .checkpoint(run, wall.elapsed().as_secs_f64(), slot)
            .map_err(|e| e.to_string())?;
        for s in sinks.iter_mut() {
            s.checkpoint(&c).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// The periodic slot due after the `frames`-th frame, if one is.
    fn periodic_slot(&self, frames: u64) -> Option<usize> {
        match self.checkpoints {
            Some(every) if every > 0 && frames.is_multiple_of(every) => {
                Some(((frames / every) % 2) as usize)
            }
            _ => None,
        }
    }

    /// The loop's state at the start of a fresh run: the clock at the start
    /// of settling (a whole number of steps ending on t = 0, see `clock`).
    fn begin_run(&mut self) -> checkpoint::RunState {
        let start_time = self.settling.map_or(0.0, |s| {
            -(clock::settling_steps(s.duration, self.nominal_dt) as f64) * self.nominal_dt
        });
        self.world.clock.time = start_time;
        self.world.params.dt = self.nominal_dt;
        if let Some(s) = self.settling {
            self.world.params.phase = Phase::Settling;
            self.world.params.settling_damping = s.damping;
        }
        self.output.begin(&mut self.world, self.spring_failure);
        if let Some(s) = &self.sequence {
            s.begin(&mut self.world);
        }
        checkpoint::RunState {
            start_time,
            min_dt: self.nominal_dt,
            schedule: clock::Schedule::new(start_time, self.output_interval),
            main_started: self.settling.is_none(),
            frames: 0,
        }
    }

    /// The recording header (static model, scene text).
    pub fn header(&self) -> &RecordingHeader {
        &self.header
    }

    /// The phases of each stage that times them ([`Stage::phases`]), by the
    /// stage's timing name: where inside a stage its time went.
    pub fn stage_phases(&self) -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
        self.stages
            .iter()
            .map(|t| (t.stage.timing_name(), t.stage.phases()))
            .filter(|(_, p)| !p.is_empty())
            .collect()
    }

    /// Names of the stages in the order they run.
    pub fn stage_names(&self) -> Vec<&'static str> {
        self.stages.iter().map(|t| t.stage.name()).collect()
    }

    /// Adds a stage among the forces, before the second half kick, or after
    /// the whole step as an observer.
    pub fn insert_stage(&mut self, stage: Box<dyn Stage>, after_kick: bool) {
        let slot = if after_kick {
            registry::Slot::Observe
        } else {
            registry::Slot::Dissipate
        };
        let at = self.stages.partition_point(|t| t.slot <= slot);
        self.stages
            .insert(at, Timed::new(registry::EffectId::Added, slot, stage));
    }

    /// Whether the step holds a stage of `effect`.
    pub fn has_effect(&self, effect: registry::EffectId) -> bool {
        self.stages.iter().any(|t| t.effect == effect)
    }

    /// The load stages the last run went through, with their start and end
    /// times and why each ended; none for a scene without stages.
    pub fn load_stages(&self) -> &[crate::record::LoadStageRecord] {
        &self.stage_records
    }

    /// Names of the scene's load stages, in order.
    pub fn load_stage_names(&self) -> Vec<String> {
        self.sequence
            .as_ref()
            .map(|s| s.names().map(str::to_owned).collect())
            .unwrap_or_default()
    }

    /// The capacity curve of a pushover so far.
    pub fn capacity(&self) -> Option<crate::pushover::CapacityCurve> {
        let c = self.capacity.as_ref()?;
        Some(
            c.lock()
                .map_or_else(|e| e.into_inner().clone(), |c| c.clone()),
        )
    }

    /// The mass selective mass scaling added, per member kind (`None` with
    /// the scaling off).
    pub fn mass_scaling(&self) -> Option<&crate::dynamics::mass_scaling::MassScalingReport> {
        self.mass_scaling.as_ref()
    }

    /// Collapse duration and mode, once a run has ended.
    pub fn collapse(&self) -> Option<&crate::metrics::CollapseReport> {
        self.collapse.as_ref()
    }

    /// Debris distribution, once a run has ended in a collapse.
    pub fn debris(&self) -> Option<&crate::metrics::DebrisReport> {
        self.debris.as_ref()
    }

    /// Whether the scene simulates contacts (and so leaves a debris field).
    pub fn has_contacts(&self) -> bool {
        self.has_effect(registry::EffectId::Contacts)
    }

    /// Height of the building at rest: the highest block top \[m\].
    pub fn building_height(&self) -> f64 {
        let m = &self.header.model;
        m.blocks
            .iter()
            .zip(&m.initial_positions)
            .map(|(b, p)| p[2] + b.half_extents[2])
            .fold(0.0, f64::max)
    }

    /// The step in use \[s\].
    pub fn time_step(&self) -> f64 {
        self.nominal_dt
    }

    /// Estimated critical step (safety factor 1) at the current state.
    pub fn estimate(&self) -> StepEstimate {
        self.estimate
    }

    /// The blocks' own critical steps in octaves of the model's, at the
    /// current state (what a multi-rate step could save).
    pub fn step_levels(&self) -> crate::dynamics::step_levels::StepLevels {
        crate::dynamics::step_levels::of(&self.world, self.beta)
    }

    fn choose_step(&self) -> Result<f64, SceneError> {
        let crit = self.estimate.critical;
        match &self.time_step {
            TimeStep::SafetyFactor(sf) => Ok((crit * sf).min(MAX_STEP)),
            TimeStep::Fixed { step, origin } => {
                if *step > crit * (1.0 + 1e-12) {
                    let who = self
                        .estimate
                        .limiting_block
                        .map(|b| self.world.describe_block(b))
                        .unwrap_or_default();
                    Err(origin.error(format!(
                        "step {step:.3e} s is above the stability limit {crit:.3e} s (set by {who}); \
                         use at most {crit:.3e} s or a `safety_factor`"
                    )))
                } else {
                    Ok(*step)
                }
            }
        }
    }

    /// Re-estimates the step after springs broke (the larger step of a softer
    /// model is always safe to keep, so this runs at most every 100 steps).
    /// The change falls between two whole steps, where positions and velocities
    /// are in step: the next step's two half kicks both use the new length, so
    /// the scheme stays velocity Verlet. Growth is capped at the output interval
    /// so that every output instant still has its own step.
    fn refresh_step(&mut self) {
        self.steps_since_estimate += 1;
        if !self.world.changes.topology_changed || self.steps_since_estimate < 100 {
            return;
        }
        self.world.changes.topology_changed = false;
        self.steps_since_estimate = 0;
        self.estimate = timestep::estimate(&self.world, self.beta);
        if let TimeStep::SafetyFactor(sf) = self.time_step {
            self.nominal_dt = (self.estimate.critical * sf)
                .min(MAX_STEP)
                .min(self.output_interval);
            self.world.params.dt = self.nominal_dt;
        }
    }

    /// One step through every stage; checks the state stays finite.
    pub fn step(&mut self) -> Result<(), StageError> {
        for t in &mut self.stages {
            t.run(&mut self.world.context())?;
            if let Some((block, quantity, value)) = non_finite(&self.world) {
                return Err(StageError::NonFinite {
                    time: self.world.clock.time,
                    stage: t.stage.name(),
                    block,
                    label: self.world.describe_block(block),
                    quantity,
                    value,
                });
            }
        }
        if let Some(block) = diverged(&self.world) {
            let velocity = self.world.bodies.blocks.velocity[block];
            return Err(StageError::Diverged {
                time: self.world.clock.time,
                block,
                label: self.world.describe_block(block),
                speed: velocity.norm(),
                velocity,
            });
        }
        self.refresh_step();
        if let Some(s) = &self.sequence {
            s.advance(&mut self.world, self.tracker.collapsed());
        }
        Ok(())
    }

    /// Runs settling (if any) and the main phase to the end time, sending frames
    /// to `sinks`. Stops early, with a readable record, on `stop` or a
    /// non-finite state. Returns the summary (also sent to the sinks).
    pub fn run(
        &mut self,
        sinks: &mut Vec<Box<dyn FrameSink>>,
        stop: &AtomicBool,
        progress: &mut dyn FnMut(&Progress),
    ) -> RunSummary {
        let wall = Instant::now();
        // A restored checkpoint goes on where it was taken, between two steps.
        let mut run = match self.resume.take() {
            Some(run) => run,
            None => self.begin_run(),
        };
        let start_time = run.start_time;
        // Whether the loop stopped between two steps, where a checkpoint can
        // be taken (not in the middle of an output instant).
        let mut resumable = false;
        let mut last_progress = Instant::now();
        // Time of the last frame, so that a run the load stages end has a
        // frame at its end.
        let mut framed = f64::NAN;
        let mut status = loop {
            if !run.main_started && self.settle(start_time) {
                run.main_started = true;
                run.schedule = clock::Schedule::new(0.0, self.output_interval);
            }
            let staged_end = self.world.staging.finished && framed != self.world.clock.time;
            if run
                .schedule
                .due(self.world.clock.time, self.world.params.dt)
                || staged_end
            {
                if let Err(e) = self.output_instant(sinks) {
                    break self.status_after_output(&e);
                }
                framed = self.world.clock.time;
                run.schedule
                    .advance(self.world.clock.time, self.world.params.dt);
                run.frames += 1;
                if let Some(message) = self.output.balance_failure(self.world.clock.time) {
                    break RunStatus::NonFinite { message };
                }
                if let Some(slot) = self.periodic_slot(run.frames)
                    && let Err(message) = self.send_checkpoint(sinks, &run, wall, slot)
                {
                    break RunStatus::RecordingFailed { message };
                }
            }
            if run.main_started
                && (clock::reached(self.world.clock.time, self.end_time, self.world.params.dt)
                    || self.world.staging.finished)
            {
                resumable = true;
                break RunStatus::Completed;
            }
            let stop_now = self
                .stop_at
                .is_some_and(|t| clock::reached(self.world.clock.time, t, self.world.params.dt));
            if stop_now || stop.load(Ordering::Relaxed) || self.poll_commands() == Flow::Stop {
                resumable = true;
                break RunStatus::Interrupted {
                    time: self.world.clock.time,
                };
            }
            run.min_dt = run.min_dt.min(self.nominal_dt);
            if let Err(e) = self.step() {
                break self.last_frame_after(&e, sinks);
            }
            if last_progress.elapsed().as_secs_f64() > 0.1 {
                last_progress = Instant::now();
                progress(&self.progress(start_time, wall));
            }
        };
        // The state the run ended in, before the books below are closed on it.
        if resumable
            && self.checkpoints.is_some()
            && let Err(message) =
                self.send_checkpoint(sinks, &run, wall, crate::record::checkpoint::LAST)
        {
            status = RunStatus::RecordingFailed { message };
        }
        progress(&self.progress(start_time, wall));
        let metrics = self.finish_reports();
        let mut summary = RunSummary {
            status,
            steps: self.world.clock.step,
            wall_seconds: self.wall_before + wall.elapsed().as_secs_f64(),
            time_step: run.min_dt,
            end_time: self.world.clock.time,
            broken_springs: self.world.log.counters.broken_springs,
            separations: self.world.log.counters.separations,
            energy_error: self.output.energy_error(),
            stages: self.timings(),
            metrics,
            debris: self
                .debris
                .as_ref()
                .filter(|_| self.has_contacts())
                .map(|d| d.grid()),
        };
        if let Err(e) = self.send_load_stages(&summary.status, sinks)
            && !matches!(e, SinkError::Disconnected)
            && summary.status == RunStatus::Completed
        {
            summary.status = recording_failed(&e);
        }
        // Events of the last steps; a run that ended well but could not write
        // them failed to record (a live window closed at the end is no failure).
        if let Err(e) = self.output.flush_events(&mut self.world, sinks)
            && !matches!(e, SinkError::Disconnected)
            && summary.status == RunStatus::Completed
        {
            summary.status = recording_failed(&e);
        }
        summary
    }

    /// Hands the sinks the load stages the run went through (the one on
    /// when the run stopped ends for that reason).
    fn send_load_stages(
        &mut self,
        status: &RunStatus,
        sinks: &mut [Box<dyn FrameSink>],
    ) -> Result<(), SinkError> {
        let Some(seq) = &self.sequence else {
            return Ok(());
        };
        let reason = match status {
            RunStatus::Completed => crate::record::EndReason::EndTime,
            _ => crate::record::EndReason::Stopped,
        };
        self.stage_records = seq.records(&self.world, reason);
        for s in sinks.iter_mut() {
            s.load_stages(&self.stage_records)?;
        }
        Ok(())
    }

    /// Settling: ramps the static loads in; at the step nearest t = 0 (the last
    /// of settling's whole steps or, had a re-estimate changed the step, within
    /// half a step) hands over to the main phase and returns `true`.
    fn settle(&mut self, start_time: f64) -> bool {
        let Some(s) = self.settling else {
            return true;
        };
        let since = self.world.clock.time - start_time;
        self.world.params.load_scale = if s.ramp > 0.0 {
            (since / s.ramp).min(1.0)
        } else {
            1.0
        };
        if !clock::reached(self.world.clock.time, 0.0, self.world.params.dt) {
            return false;
        }
        self.world.params.phase = Phase::Main;
        self.world.params.settling_damping = 0.0;
        self.world.params.load_scale = 1.0;
        self.world.clock.time = 0.0;
        self.output.start_main(&mut self.world);
        true
    }

    /// An output instant: the response tracker and a frame to every sink.
    fn output_instant(&mut self, sinks: &mut [Box<dyn FrameSink>]) -> Result<(), StageError> {
        self.tracker.observe(&self.world);
        self.tracker.send(sinks)?;
        self.output.emit(&mut self.world, sinks)?;
        Ok(())
    }

    /// The status a failed output instant ends the run with.
    fn status_after_output(&self, e: &StageError) -> RunStatus {
        match e {
            // The live window was closed: the user ended the run.
            StageError::Sink(SinkError::Disconnected) => RunStatus::Interrupted {
                time: self.world.clock.time,
            },
            StageError::Sink(e) => recording_failed(e),
            other => RunStatus::NonFinite {
                message: other.to_string(),
            },
        }
    }

    /// After a failed step: keeps what happened up to the failure in one last
    /// frame; the status names the failure (and a failure to write that frame).
    fn last_frame_after(&mut self, e: &StageError, sinks: &mut [Box<dyn FrameSink>]) -> RunStatus {
        self.tracker.observe(&self.world);
        let written = self
            .tracker
            .send(sinks)
            .and_then(|()| self.output.emit(&mut self.world, sinks));
        let message = match written {
            Ok(()) | Err(SinkError::Disconnected) => e.to_string(),
            Err(w) => format!("{e}; the last frame was not written: {w}"),
        };
        RunStatus::NonFinite { message }
    }

    /// The balance, collapse and debris at the state the run stopped in,
    /// whatever the stop; returns the named figures for the summary.
    fn finish_reports(&mut self) -> Vec<(String, f64)> {
        self.output.check_balance(&mut self.world);
        self.tracker.observe(&self.world);
        let collapse = crate::metrics::CollapseReport::compute(&self.world, &self.tracker);
        let mut metrics = collapse.metrics();
        // Debris only for a collapse: a standing frame leaves none.
        self.debris = collapse
            .collapsed
            .then(|| crate::metrics::DebrisReport::compute(&self.world, self.footprint));
        if let Some(d) = &self.debris {
            metrics.extend(d.metrics(self.building_height()));
        }
        self.collapse = Some(collapse);
        metrics.extend(self.capacity().map(|c| c.metrics()).unwrap_or_default());
        if let Some(m) = &self.mass_scaling {
            metrics.extend(m.metrics());
        }
        if self.has_contacts() {
            let asleep = self.world.contact.step.asleep as f64;
            metrics.push(("contact_blocks_asleep".into(), asleep));
        }
        metrics
    }

    fn progress(&self, start_time: f64, wall: Instant) -> Progress {
        Progress {
            time: self.world.clock.time,
            end_time: self.end_time,
            start_time,
            steps: self.world.clock.step,
            broken_springs: self.world.log.counters.broken_springs,
            wall_seconds: wall.elapsed().as_secs_f64(),
        }
    }

    /// Wall time per stage (stages sharing a timing name, such as several
    /// probes, are merged), plus output.
    pub fn timings(&self) -> Vec<StageTiming> {
        let mut out: Vec<StageTiming> = Vec::new();
        for t in &self.stages {
            let s = t.timing();
            match out.iter_mut().find(|o| o.name == s.name) {
                Some(o) => {
                    o.seconds += s.seconds;
                    o.calls = o.calls.max(s.calls);
                }
                None => out.push(s),
            }
        }
        out.push(self.output.timing());
        out
    }
}

/// The critical-step estimate of `world`, refused when it is below
/// [`MIN_CRITICAL_STEP`] (a model no run could finish).
fn stable_estimate(scene: &Scene, world: &World) -> Result<StepEstimate, SceneError> {
    let estimate = timestep::estimate(world, scene.effects.stiffness_damping);
    if estimate.critical < MIN_CRITICAL_STEP {
        let blk = estimate.limiting_block.unwrap_or(0);
        return Err(scene.frame.origin.error(format!(
            "{} is so small or thin next to its springs that the stable step would be {:.2e} s \
             (under {MIN_CRITICAL_STEP:.0e} s); use fewer blocks per member or larger sections",
            world.describe_block(blk),
            estimate.critical
        )));
    }
    Ok(estimate)
}

/// Speed [m/s] above which a block has diverged: nothing in a collapse moves at
/// a hundredth of it, and a run blowing up passes it long before it overflows.
pub const DIVERGED_SPEED: f64 = 1e4;

/// The first block faster than [`DIVERGED_SPEED`]; checked once a step (a run
/// blowing up takes many steps to get there, not one stage).
fn diverged(w: &World) -> Option<usize> {
    w.bodies
        .blocks
        .velocity
        .iter()
        .position(|v| v.norm_squared() > DIVERGED_SPEED * DIVERGED_SPEED)
}

/// The first non-finite block quantity: block, what, value; `None` when all
/// is finite.
fn non_finite(w: &World) -> Option<(usize, &'static str, Vector3<f64>)> {
    let b = &w.bodies.blocks;
    if [
        &b.position,
        &b.velocity,
        &b.force,
        &b.angular_momentum,
        &b.torque,
    ]
    .into_iter()
    .all(|v| all_finite(v))
    {
        return None;
    }
    for i in 0..b.len() {
        for (what, v) in [
            ("position", b.position[i]),
            ("velocity", b.velocity[i]),
            ("force", b.force[i]),
            ("angular momentum", b.angular_momentum[i]),
            ("torque", b.torque[i]),
        ] {
            if !v.iter().all(|x| x.is_finite()) {
                return Some((i, what, v));
            }
        }
    }
    None
}

/// The status of a run whose recording failed.
fn recording_failed(e: &SinkError) -> RunStatus {
    RunStatus::RecordingFailed {
        message: e.to_string(),
    }
}

/// Whether every component is finite: `x·0` is 0 for a finite `x` and NaN
/// otherwise. Summed in four independent lanes, so it takes a few microseconds
/// for thousands of blocks (one serial sum after every stage cost more than the
/// integrator).
fn all_finite(v: &[Vector3<f64>]) -> bool {
    let mut lanes = [Vector3::zeros(); 4];
    let chunks = v.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for (lane, x) in lanes.iter_mut().zip(c) {
            *lane += x * 0.0;
        }
    }
    for x in rest {
        lanes[0] += x * 0.0;
    }
    lanes.iter().all(|l| l.iter().all(|x| *x == 0.0))
}
