//! The step as an ordered list of stages (YADE's engine list): each does one
//! effect, is built only when the scene calls for it, and is timed.

use std::time::{Duration, Instant};

use super::checkpoint::CheckpointError;
use super::world::World;
use crate::record::StageTiming;

/// A stage failed; the simulation stops with this message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct StageError(pub String);

/// One effect of the step.
pub trait Stage: Send {
    fn name(&self) -> &'static str;
    fn run(&mut self, world: &mut World) -> Result<(), StageError>;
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

/// A stage with its accumulated wall time.
pub struct Timed {
    pub stage: Box<dyn Stage>,
    pub elapsed: Duration,
    pub calls: u64,
}

impl Timed {
    pub fn new(stage: Box<dyn Stage>) -> Self {
        Timed {
            stage,
            elapsed: Duration::ZERO,
            calls: 0,
        }
    }

    pub fn run(&mut self, world: &mut World) -> Result<(), StageError> {
        let t0 = Instant::now();
        let r = self.stage.run(world);
        self.elapsed += t0.elapsed();
        self.calls += 1;
        r
    }

    pub fn timing(&self) -> StageTiming {
        StageTiming {
            name: self.stage.name().to_string(),
            seconds: self.elapsed.as_secs_f64(),
            calls: self.calls,
        }
    }
}
