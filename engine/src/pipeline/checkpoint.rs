//! The whole state of a running simulation, saved between two steps and taken
//! back so that the run goes on exactly as if it had never stopped.
//!
//! "Exactly" is meant bit for bit: a resumed run writes the same recording as
//! the uninterrupted one. So the state is everything a step or an output
//! instant reads and an earlier one wrote: the world (poses, velocities,
//! angular momenta, forces of the last step, every spring's law state and
//! history, broken and separated flags, removed blocks, energies and counters,
//! the events not yet recorded), each stage's own memory (the bonds' previous
//! loads and poses, the events still to fire, the point loads' last
//! positions, the contact solver's Verlet list, warm-start cache and sleep
//! state, the pair filter), the energy balance, the collapse tracker and
//! response peaks, the step estimate and the loop's output schedule. Scratch
//! memory that every step rebuilds is left out; wall-clock times are kept
//! apart ([`crate::record::Checkpoint::wall`]). Nothing in the engine draws
//! random numbers, so there is no generator to save.
//!
//! The encoding is CBOR (RFC 8949) through serde: self-describing, exact for
//! every `f64` (NaN and infinities included), and readable by any CBOR
//! library. [`STATE_VERSION`] changes whenever the layout does.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::Simulation;
use super::clock::Schedule;
use super::output::Output;
use super::world::World;
use crate::dynamics::timestep::StepEstimate;
use crate::metrics::{Footprint, Tracker};
use crate::record::Checkpoint;

/// Version of the state layout; a checkpoint of another version is refused.
pub const STATE_VERSION: u32 = 3;

/// Why a checkpoint cannot be made or taken back.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckpointError {
    #[error("cannot encode the checkpoint: {0}")]
    Encode(String),
    #[error(
        "the checkpoint cannot be read (damaged, or written by another version of rubble): {0}"
    )]
    Decode(String),
    #[error("the checkpoint does not fit this scene: {0}")]
    Mismatch(String),
}

/// Encodes `value` as CBOR.
pub fn encode<T: Serialize + ?Sized>(value: &T) -> Result<Vec<u8>, CheckpointError> {
    let mut out = Vec::new();
    ciborium::into_writer(value, &mut out).map_err(|e| CheckpointError::Encode(e.to_string()))?;
    Ok(out)
}

/// Decodes what [`encode`] wrote.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, CheckpointError> {
    ciborium::from_reader(bytes).map_err(|e| CheckpointError::Decode(e.to_string()))
}

/// Refuses a saved array whose length is not that of the model now.
pub fn same_len(what: &str, saved: usize, now: usize) -> Result<(), CheckpointError> {
    if saved == now {
        Ok(())
    } else {
        Err(CheckpointError::Mismatch(format!(
            "{what}: {saved} in the checkpoint, {now} in this model"
        )))
    }
}

/// Where [`Simulation::run`] stands between two steps.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub(super) struct RunState {
    /// Start of the run: the beginning of settling, or 0 \[s\].
    pub start_time: f64,
    /// Shortest step so far \[s\] (the summary's `time_step`).
    pub min_dt: f64,
    pub schedule: Schedule,
    pub main_started: bool,
    /// Frames recorded so far.
    pub frames: u64,
}

/// One stage's saved state, with its call count (its wall time is kept apart).
#[derive(Serialize, Deserialize)]
struct SavedStage {
    name: String,
    calls: u64,
    #[serde(with = "serde_bytes")]
    state: Vec<u8>,
}

/// The state as written (borrowing the simulation).
#[derive(Serialize)]
struct StateRef<'a> {
    version: u32,
    engine: &'a str,
    world: &'a World,
    run: &'a RunState,
    estimate: &'a StepEstimate,
    steps_since_estimate: u64,
    nominal_dt: f64,
    output: &'a Output,
    tracker: &'a Tracker,
    footprint: &'a Footprint,
    stages: Vec<SavedStage>,
}

/// The state as read back.
#[derive(Deserialize)]
struct State {
    version: u32,
    engine: String,
    world: World,
    run: RunState,
    estimate: StepEstimate,
    steps_since_estimate: u64,
    nominal_dt: f64,
    output: Output,
    tracker: Tracker,
    footprint: Footprint,
    stages: Vec<SavedStage>,
}

/// SHA-256 of what a run is made of: the scene text, then the ground motion
/// as applied ([`motion_sha256`]). A checkpoint is taken back only into a run
/// of the same.
pub fn scene_sha256(scene_text: &str, motion_sha256: Option<&[u8; 32]>) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update((scene_text.len() as u64).to_le_bytes());
    h.update(scene_text.as_bytes());
    if let Some(m) = motion_sha256 {
        h.update(m);
    }
    h.finalize().into()
}

/// SHA-256 of a ground motion as applied (`loads::GroundMotion::hash_into`).
pub fn motion_sha256(motion: &crate::loads::GroundMotion) -> [u8; 32] {
    let mut h = Sha256::new();
    motion.hash_into(&mut |bytes| h.update(bytes));
    h.finalize().into()
}

impl Simulation {
    /// The state now, for slot `slot` of the recording (see
    /// [`crate::record::checkpoint`]).
    pub(super) fn checkpoint(
        &self,
        run: &RunState,
        wall_seconds: f64,
        slot: usize,
    ) -> Result<Checkpoint, CheckpointError> {
        let mut stages = Vec::with_capacity(self.stages.len());
        let mut wall = vec![self.wall_before + wall_seconds];
        for t in &self.stages {
            stages.push(SavedStage {
                name: t.stage.name().to_string(),
                calls: t.calls,
                state: t.stage.save()?,
            });
            wall.push(t.elapsed.as_secs_f64());
        }
        wall.push(self.output.timing().seconds);
        let state = encode(&StateRef {
            version: STATE_VERSION,
            engine: env!("CARGO_PKG_VERSION"),
            world: &self.world,
            run,
            estimate: &self.estimate,
            steps_since_estimate: self.steps_since_estimate,
            nominal_dt: self.nominal_dt,
            output: &self.output,
            tracker: &self.tracker,
            footprint: &self.footprint,
            stages,
        })?;
        Ok(Checkpoint {
            slot,
            time: self.world.clock.time,
            step: self.world.clock.step,
            state,
            wall,
            scene_sha256: self.scene_sha256,
        })
    }

    /// Takes back the state of a checkpoint (`state` and `wall` as
    /// `Simulation::checkpoint` made them): the next [`Simulation::run`]
    /// continues from it. The simulation must be built from the same scene;
    /// a checkpoint of another model or stage list is refused, and nothing is
    /// changed then.
    pub fn restore(&mut self, state: &[u8], wall: &[f64]) -> Result<(), CheckpointError> {
        let s: State = decode(state)?;
        if s.version != STATE_VERSION {
            return Err(CheckpointError::Decode(format!(
                "state layout {} (written by rubble {}), this rubble reads layout {STATE_VERSION}",
                s.version, s.engine
            )));
        }
        let (w, now) = (&s.world, &self.world);
        same_len("blocks", w.bodies.blocks.len(), now.bodies.blocks.len())?;
        same_len(
            "interfaces",
            w.topology.interfaces.len(),
            now.topology.interfaces.len(),
        )?;
        same_len(
            "spring slots",
            w.topology.springs.law.len(),
            now.topology.springs.law.len(),
        )?;
        let saved: Vec<&str> = s.stages.iter().map(|t| t.name.as_str()).collect();
        if saved != self.stage_names() {
            return Err(CheckpointError::Mismatch(format!(
                "its stages are {}, this scene runs {}",
                saved.join(" -> "),
                self.stage_names().join(" -> ")
            )));
        }
        // Every stage first (they may refuse), then the rest, so that a refusal
        // leaves the simulation as it was built.
        let before: Vec<Vec<u8>> = self
            .stages
            .iter()
            .map(|t| t.stage.save())
            .collect::<Result<_, _>>()?;
        for (k, (t, saved)) in self.stages.iter_mut().zip(&s.stages).enumerate() {
            if let Err(e) = t.stage.restore(&saved.state) {
                for (t, b) in self.stages.iter_mut().zip(&before).take(k) {
                    t.stage.restore(b).map_err(|undo| {
                        CheckpointError::Mismatch(format!(
                            "{e}; and undoing the stages restored before it failed: {undo}"
                        ))
                    })?;
                }
                return Err(e);
            }
        }
        let seconds = |k: usize| {
            let s = wall.get(k).copied().unwrap_or(0.0);
            std::time::Duration::try_from_secs_f64(s).unwrap_or_default()
        };
        for (k, (t, saved)) in self.stages.iter_mut().zip(&s.stages).enumerate() {
            t.calls = saved.calls;
            t.elapsed = seconds(k + 1);
        }
        self.world = s.world;
        self.estimate = s.estimate;
        self.steps_since_estimate = s.steps_since_estimate;
        self.nominal_dt = s.nominal_dt;
        self.output = s.output;
        self.output.restore_elapsed(seconds(self.stages.len() + 1));
        self.tracker = s.tracker;
        self.footprint = s.footprint;
        self.wall_before = wall.first().copied().unwrap_or(0.0).max(0.0);
        self.resume = Some(s.run);
        Ok(())
    }
}
