//! Constant point loads on selected blocks, ramped in while settling or by
//! the load stages (`pipeline::load_stages`); their work is booked as input.

use nalgebra::Vector3;

use crate::pipeline::checkpoint::{self, CheckpointError};
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::StepContext;

/// `[[loads]]`: each load's force shared equally by the blocks it selects.
pub const EFFECT: Effect = Effect {
    id: EffectId::PointLoads,
    scene_key: "loads",
    energy: &[EnergyLine::Input],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, crate::scene::SceneError> {
    let mut loads = Vec::new();
    let mut sources = Vec::new();
    for (k, l) in s.scene.loads.iter().enumerate() {
        let blocks = crate::model::select(&s.world.bodies.blocks, &l.select)?;
        let share = l.force / blocks.len() as f64;
        sources.extend(std::iter::repeat_n(k, blocks.len()));
        loads.extend(blocks.into_iter().map(|b| (b, share)));
    }
    Ok(if loads.is_empty() {
        Vec::new()
    } else {
        let mut stage = PointLoads::new(loads);
        stage.sources = sources;
        vec![Placed::new(Slot::Force, stage)]
    })
}

pub struct PointLoads {
    /// `(block, force per block at full scale)`.
    pub loads: Vec<(usize, Vector3<f64>)>,
    /// The scene load each entry comes from, whose stage factor it takes
    /// (all 0 for loads not from the scene).
    pub sources: Vec<usize>,
    last: Vec<Option<(Vector3<f64>, Vector3<f64>)>>,
}

impl PointLoads {
    pub fn new(loads: Vec<(usize, Vector3<f64>)>) -> Self {
        let n = loads.len();
        PointLoads {
            sources: vec![0; n],
            loads,
            last: vec![None; n],
        }
    }
}

impl Stage for PointLoads {
    fn name(&self) -> &'static str {
        "loads"
    }

    /// Each load's force and point of application at the last step.
    fn save(&self) -> Result<Vec<u8>, CheckpointError> {
        checkpoint::encode(&self.last)
    }

    fn restore(&mut self, state: &[u8]) -> Result<(), CheckpointError> {
        let last: Vec<Option<(Vector3<f64>, Vector3<f64>)>> = checkpoint::decode(state)?;
        checkpoint::same_len("point loads", last.len(), self.loads.len())?;
        self.last = last;
        Ok(())
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        for (k, &(i, f)) in self.loads.iter().enumerate() {
            if ctx.bodies.removed[i] {
                continue;
            }
            let f = f * (ctx.params.load_scale * ctx.staging.load_factor(self.sources[k]));
            let x = ctx.bodies.blocks.position[i];
            if let Some((f_prev, x_prev)) = self.last[k] {
                // Trapezoidal work of the load over the last drift.
                ctx.ledger.energies.input_work += 0.5 * (f + f_prev).dot(&(x - x_prev));
            }
            self.last[k] = Some((f, x));
            ctx.bodies.blocks.force[i] += f;
        }
        Ok(())
    }
}
