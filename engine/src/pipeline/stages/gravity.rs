//! Gravity on every dynamic block, ramped in while settling or by the load
//! stages (`pipeline::load_stages`).

use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::{Phase, StepContext};

/// `[effects] gravity = true`.
pub const EFFECT: Effect = Effect {
    id: EffectId::Gravity,
    scene_key: "effects.gravity",
    energy: &[EnergyLine::Potential, EnergyLine::Input],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, crate::scene::SceneError> {
    Ok(if s.scene.effects.gravity {
        vec![Placed::new(Slot::Force, Gravity)]
    } else {
        Vec::new()
    })
}

/// While settling the load is ramped, so it has no potential: its work over
/// the step is booked as input for the energy balance. At this point of the
/// step the velocities are the mid-step ones the drift used, so the step's
/// displacement is `v Δt` exactly. In the main phase the gravitational
/// potential stands for it; while a load stage holds gravity at a factor
/// other than 1, the potential counts the full weight, so the difference
/// between the load applied and the full weight is booked as input.
pub struct Gravity;

impl Stage for Gravity {
    fn name(&self) -> &'static str {
        "gravity"
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        let factor = ctx.params.load_scale * ctx.staging.gravity_factor();
        let g = ctx.params.gravity * factor;
        // The part of the load whose work the potential does not count.
        let unbooked = if ctx.params.phase == Phase::Settling {
            Some(g)
        } else if factor != 1.0 {
            Some(g - ctx.params.gravity)
        } else {
            None
        };
        let mut work = 0.0;
        let b = &mut ctx.bodies.blocks;
        for i in 0..b.len() {
            if !b.kinematic[i] {
                b.force[i] += g * b.mass[i];
                if let Some(u) = unbooked
                    && !ctx.bodies.removed[i]
                {
                    work += b.mass[i] * u.dot(&b.velocity[i]);
                }
            }
        }
        ctx.ledger.energies.input_work += work * ctx.params.dt;
        Ok(())
    }
}
