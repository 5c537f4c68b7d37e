//! The step as an ordered list of stages (YADE's engine list): each does one
//! effect, is built only when the scene calls for it (`registry`), and is timed.

use std::time::{Duration, Instant};

use super::checkpoint::CheckpointError;
use nalgebra::Vector3;

use super::registry::{EffectId, Slot};
use super::world::StepContext;
use crate::record::{SinkError, StageTiming};

/// Why a step failed; the simulation stops with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StageError {
    /// A block quantity became NaN or infinite during a stage.
    #[error(
        "non-finite state at t = {time:.6} s after stage `{stage}`: {label} has {quantity} {value:?}"
    )]
    NonFinite {
        time: f64,
        stage: &'static str,
        block: usize,
        /// The block described for people: index and member.
        label: String,
        quantity: &'static str,
        value: Vector3<f64>,
    },
    /// A block moves faster than [`super::DIVERGED_SPEED`]: the step is unstable.
    #[error(
        "non-finite state at t = {time:.6} s, end of the step: {label} has diverged: \
         it moves at {speed:.3e} m/s (velocity {velocity:?})"
    )]
    Diverged {
        time: f64,
        block: usize,
        label: String,
        speed: f64,
        velocity: Vector3<f64>,
    },
    /// A frame or the events could not be written.
    #[error(transparent)]
    Sink(#[from] SinkError),
    /// A stage's own failure, in words.
    #[error("{0}")]
    Failed(String),
}

/// One effect of the step.
pub trait Stage: Send {
    /// The name the stage list prints (the effect's).
    fn name(&self) -> &'static str;
    /// The row of the timing table; stages of one effect that run at two
    /// places of the step (drift and kick) give each its own.
    fn timing_name(&self) -> &'static str {
        self.name()
    }
    /// Wall time of the stage's own phases so far \[s\], named, for the
    /// timing table (`rubble run` prints them under the stage's row); empty
    /// for a stage that is one piece.
    fn phases(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }
    /// One step of the effect, on the parts of the world `ctx` lends (see
    /// [`StepContext`]: the step parameters read-only, each part apart).
    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError>;
    /// What the stage carries from one step to the next, encoded for a
    /// checkpoint (`pipeline::checkpoint::encode`). A stage that keeps only
    /// its configuration and scratch memory rebuilt every step keeps the
    /// default: nothing.
    fn save(&self) -> Result<Vec<u8>, CheckpointError> {
        Ok(Vec::new())
    }
    /// Takes back what [`Stage::save`] wrote; the default accepts only nothing.
    fn restore(&mut self, state: &[u8]) -> Result<(), CheckpointError> {
        if state.is_empty() {
            Ok(())
        } else {
            Err(CheckpointError::Mismatch(format!(
                "stage `{}` keeps no state, the checkpoint holds {} bytes for it",
                self.name(),
                state.len()
            )))
        }
    }
}

/// A stage with its effect, its slot and its accumulated wall time.
pub struct Timed {
    pub stage: Box<dyn Stage>,
    pub effect: EffectId,
    pub slot: Slot,
    pub elapsed: Duration,
    pub calls: u64,
}

impl Timed {
    pub fn new(effect: EffectId, slot: Slot, stage: Box<dyn Stage>) -> Self {
        Timed {
            stage,
            effect,
            slot,
            elapsed: Duration::ZERO,
            calls: 0,
        }
    }

    pub fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        let t0 = Instant::now();
        let r = self.stage.run(ctx);
        self.elapsed += t0.elapsed();
        self.calls += 1;
        r
    }

    pub fn timing(&self) -> StageTiming {
        StageTiming {
            name: self.stage.timing_name().to_string(),
            seconds: self.elapsed.as_secs_f64(),
            calls: self.calls,
        }
    }
}
