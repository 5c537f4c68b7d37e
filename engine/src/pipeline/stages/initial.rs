//! Initial conditions and point masses (`scene::initial`). Point masses are
//! added to the model's blocks before the world is built, so the step
//! estimate, gravity and the recording's masses all see them. Initial
//! conditions fire once, at the first step of the main phase (t = 0, after
//! settling has brought the frame to rest under its loads), and are added to
//! the settled state. What they put in is booked as input work for the
//! energy balance: the kinetic and gravitational energy at once, the strain
//! energy of a displacement at the next step, once the bonds have evaluated
//! the displaced springs.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::model::{BlockSet, Model};
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::{Phase, StepContext};
use crate::scene::SceneError;
use crate::scene::initial::{DisplacementShape, InitialCondition, PointMass};

/// `[[initial_conditions]]`: velocities, spins, displacements and rotations
/// given once at t = 0, booked as input work.
pub const EFFECT: Effect = Effect {
    id: EffectId::InitialConditions,
    scene_key: "initial_conditions",
    energy: &[EnergyLine::Input],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, SceneError> {
    if s.scene.initial_conditions.is_empty() {
        return Ok(Vec::new());
    }
    let stage = InitialConditions::new(&s.world.bodies.blocks, &s.scene.initial_conditions)?;
    Ok(vec![Placed::new(Slot::Start, stage)])
}

/// Adds each point mass to its selection's dynamic blocks, shared equally.
pub fn add_point_masses(model: &mut Model, masses: &[PointMass]) -> Result<(), SceneError> {
    for pm in masses {
        let blocks: Vec<usize> = model
            .select(&pm.select)?
            .into_iter()
            .filter(|&i| !model.blocks.kinematic[i])
            .collect();
        if blocks.is_empty() {
            return Err(pm
                .select
                .origin
                .error("the selection holds only foundations, which do not move: a point mass needs a block that does"));
        }
        let share = pm.mass / blocks.len() as f64;
        let b = &mut model.blocks;
        for i in blocks {
            b.mass[i] += share;
            b.inv_mass[i] = 1.0 / b.mass[i];
        }
    }
    Ok(())
}

/// The initial conditions of a scene with their selections resolved.
pub struct InitialConditions {
    pending: Vec<(Vec<usize>, InitialCondition)>,
    /// Strain energy before the conditions were applied, until it is booked.
    strain_before: Option<f64>,
}

impl InitialConditions {
    /// Resolves the selections on the blocks; only moving blocks are kept.
    pub fn new(b: &BlockSet, conditions: &[InitialCondition]) -> Result<Self, SceneError> {
        let mut pending = Vec::new();
        for c in conditions {
            let blocks: Vec<usize> = crate::model::select(b, &c.select)?
                .into_iter()
                .filter(|&i| !b.kinematic[i])
                .collect();
            if blocks.is_empty() {
                return Err(c.select.origin.error(
                    "the selection holds only foundations, which follow the ground: \
                     initial conditions need blocks that move",
                ));
            }
            pending.push((blocks, c.clone()));
        }
        Ok(InitialConditions {
            pending,
            strain_before: None,
        })
    }
}

impl Stage for InitialConditions {
    fn name(&self) -> &'static str {
        "initial_conditions"
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        if ctx.params.phase == Phase::Settling {
            return Ok(());
        }
        if let Some(before) = self.strain_before.take() {
            ctx.ledger.energies.input_work += ctx.ledger.energies.strain - before;
            return Ok(());
        }
        if self.pending.is_empty() {
            return Ok(());
        }
        let before = ctx.kinetic_energy() + ctx.potential_energy();
        self.strain_before = Some(ctx.ledger.energies.strain);
        for (blocks, c) in std::mem::take(&mut self.pending) {
            apply(&mut ctx.bodies.blocks, &blocks, &c);
        }
        ctx.ledger.energies.input_work += ctx.kinetic_energy() + ctx.potential_energy() - before;
        Ok(())
    }
}

/// Centre of mass of `blocks`.
fn centre_of_mass(b: &BlockSet, blocks: &[usize]) -> Vector3<f64> {
    let m: f64 = blocks.iter().map(|&i| b.mass[i]).sum();
    blocks
        .iter()
        .map(|&i| b.position[i] * b.mass[i])
        .sum::<Vector3<f64>>()
        / m
}

/// Turns block `i` about its centre by `turn` (its angular momentum turns with it).
fn turn_block(b: &mut BlockSet, i: usize, turn: &UnitQuaternion<f64>) {
    b.orientation[i] = turn * b.orientation[i];
    b.rotation[i] = b.orientation[i].to_rotation_matrix().into_inner();
    b.angular_momentum[i] = turn * b.angular_momentum[i];
    b.refresh_angular_velocity(i);
}

/// Applies one condition to its blocks: rotation, displacement, then motion.
fn apply(b: &mut BlockSet, blocks: &[usize], c: &InitialCondition) {
    if c.rotation != Vector3::zeros() {
        let pivot = c.pivot.unwrap_or_else(|| centre_of_mass(b, blocks));
        let turn = UnitQuaternion::from_scaled_axis(c.rotation);
        for &i in blocks {
            b.position[i] = pivot + turn * (b.position[i] - pivot);
            turn_block(b, i, &turn);
        }
    }
    if c.displacement != Vector3::zeros() {
        let d = c.displacement;
        match c.shape {
            DisplacementShape::Uniform => {
                for &i in blocks {
                    b.position[i] += d;
                }
            }
            DisplacementShape::Cantilever => {
                let top = blocks
                    .iter()
                    .map(|&i| b.position[i].z)
                    .fold(f64::MIN, f64::max);
                let top = top.max(f64::MIN_POSITIVE);
                for &i in blocks {
                    let xi = (b.position[i].z / top).max(0.0);
                    b.position[i] += d * (xi * xi * (3.0 - xi) / 2.0);
                    // The block takes the slope of the shape: its vertical axis
                    // turns towards `du/dz`.
                    let slope = d * (3.0 * xi * (2.0 - xi) / (2.0 * top));
                    let turn = UnitQuaternion::from_scaled_axis(Vector3::z().cross(&slope));
                    turn_block(b, i, &turn);
                }
            }
        }
    }
    if c.velocity != Vector3::zeros() || c.angular_velocity != Vector3::zeros() {
        let centre = centre_of_mass(b, blocks);
        let omega = c.angular_velocity;
        for &i in blocks {
            b.velocity[i] += c.velocity + omega.cross(&(b.position[i] - centre));
            let r = &b.rotation[i];
            let inertia: Matrix3<f64> = r * Matrix3::from_diagonal(&b.inertia[i]) * r.transpose();
            b.angular_momentum[i] += inertia * omega;
            b.refresh_angular_velocity(i);
        }
    }
}
