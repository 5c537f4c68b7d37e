//! Gravity on every dynamic block, ramped in while settling.

use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::World;

pub struct Gravity;

impl Stage for Gravity {
    fn name(&self) -> &'static str {
        "gravity"
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        let g = w.gravity * w.load_scale;
        let b = &mut w.blocks;
        for i in 0..b.len() {
            if !b.kinematic[i] {
                b.force[i] += g * b.mass[i];
            }
        }
        Ok(())
    }
}
