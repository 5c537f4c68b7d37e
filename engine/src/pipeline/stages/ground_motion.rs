//! Earthquake excitation (DESIGN §3.6): the ground and the kinematic foundation
//! blocks follow the integrated record. `GroundShaking` runs after the drift and
//! before the force stages, so springs see the foundations where they are at the
//! new time; `GroundWork`, after the second half-kick, books the work the moving
//! foundations do on the structure.

use nalgebra::Vector3;

use crate::loads::GroundMotion;
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::{GroundState, Phase, World};

pub struct GroundShaking {
    motion: GroundMotion,
    /// Time of the main phase at which the record starts [s].
    start: f64,
    /// Kinematic blocks and their positions at rest.
    foundations: Vec<(usize, Vector3<f64>)>,
}

impl GroundShaking {
    pub fn new(world: &World, motion: GroundMotion, start: f64) -> Self {
        let b = &world.blocks;
        let foundations = (0..b.len())
            .filter(|&i| b.kinematic[i])
            .map(|i| (i, b.position[i]))
            .collect();
        GroundShaking {
            motion,
            start,
            foundations,
        }
    }
}

impl Stage for GroundShaking {
    fn name(&self) -> &'static str {
        "ground motion"
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        let t = if w.phase == Phase::Settling {
            0.0
        } else {
            w.time - self.start
        };
        w.ground = GroundState {
            displacement: self.motion.displacement(t),
            velocity: self.motion.velocity(t),
            acceleration: self.motion.acceleration(t),
        };
        for &(i, rest) in &self.foundations {
            w.blocks.position[i] = rest + w.ground.displacement;
            w.blocks.velocity[i] = w.ground.velocity;
        }
        Ok(())
    }
}

/// Work of the foundations on the structure: the springs push each foundation
/// with `F` (accumulated on it by the bond stage), so the structure receives `−F`
/// through a foundation displaced by `Δx`; trapezoidal over the step.
#[derive(Default)]
pub struct GroundWork {
    last: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl Stage for GroundWork {
    fn name(&self) -> &'static str {
        "ground motion"
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        let b = &w.blocks;
        let mut k = 0;
        for i in 0..b.len() {
            if !b.kinematic[i] {
                continue;
            }
            let (f, x) = (b.force[i], b.position[i]);
            if let Some((f_prev, x_prev)) = self.last.get(k) {
                w.energies.input_work -= 0.5 * (f + f_prev).dot(&(x - x_prev));
                self.last[k] = (f, x);
            } else {
                self.last.push((f, x));
            }
            k += 1;
        }
        Ok(())
    }
}
