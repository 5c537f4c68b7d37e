//! Earthquake excitation (docs/contact-and-ground-motion.md): the ground and the kinematic foundation
//! blocks follow the integrated record. `GroundShaking` runs after the drift and
//! before the force stages, so springs see the foundations where they are at the
//! new time. The work the moving foundations do on the structure is booked by
//! the bond stage, from the spring forces on them.

use nalgebra::Vector3;

use crate::loads::GroundMotion;
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::{GroundState, StepContext, World};

/// `[ground_motion]`: the record (or protocol) the foundations follow.
pub const EFFECT: Effect = Effect {
    id: EffectId::GroundMotion,
    scene_key: "ground_motion",
    energy: &[EnergyLine::Input],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, crate::scene::SceneError> {
    let Some(g) = &s.scene.ground_motion else {
        return Ok(Vec::new());
    };
    let built = crate::loads::applied::build(g)?;
    s.header.ground_motion = Some(built.applied);
    s.motion_sha256 = Some(crate::pipeline::checkpoint::motion_sha256(&built.motion));
    Ok(vec![Placed::new(
        Slot::Impose,
        GroundShaking::new(s.world, built.motion, built.start),
    )])
}

pub struct GroundShaking {
    motion: GroundMotion,
    /// Time of the main phase at which the record starts [s].
    start: f64,
    /// Kinematic blocks and their positions at rest.
    foundations: Vec<(usize, Vector3<f64>)>,
}

impl GroundShaking {
    pub fn new(world: &World, motion: GroundMotion, start: f64) -> Self {
        let b = &world.bodies.blocks;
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

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        // At rest while settling, and before the load stage that plays it.
        let t = ctx
            .staging
            .ground_time(ctx.clock.time, ctx.params.phase)
            .map_or(0.0, |t| t - self.start);
        *ctx.ground = GroundState {
            displacement: self.motion.displacement(t),
            velocity: self.motion.velocity(t),
            acceleration: self.motion.acceleration(t),
        };
        for &(i, rest) in &self.foundations {
            ctx.bodies.blocks.position[i] = rest + ctx.ground.displacement;
            ctx.bodies.blocks.velocity[i] = ctx.ground.velocity;
        }
        Ok(())
    }
}
