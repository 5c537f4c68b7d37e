//! Contacts and impacts between blocks that share no interface, and with the ground
//! (docs/contact-and-ground-motion.md): wraps [`ContactSolver`] as the stage after the second half-kick.
//! Built only when the scene's `[effects] contacts = true`; until the first
//! interface separates, a block is removed, or some block has moved (relative
//! to the ground) by more than its own half thickness, it does no work beyond
//! that last check: a frame swaying over or sinking onto the ground while every
//! interface still holds must meet the ground and itself.

use crate::contact::solver::SolverState;
use crate::contact::{ContactParams, ContactSolver, GroundPlane, PairFilter};
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::checkpoint::{self, CheckpointError};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::World;
use crate::scene::ContactSpec;

/// `[effects] contacts = true`, with the `[contact]` parameters. After the
/// second half kick: impacts on the velocities the next drift will use.
pub const EFFECT: Effect = Effect {
    id: EffectId::Contacts,
    scene_key: "effects.contacts",
    energy: &[EnergyLine::Contacts],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, crate::scene::SceneError> {
    Ok(if s.scene.effects.contacts {
        let stage = Contacts::new(s.world, params(&s.scene.contact), 0.0);
        vec![Placed::new(Slot::Impact, stage)]
    } else {
        Vec::new()
    })
}

/// Contact parameters from the scene's `[contact]` table; the rest keep their
/// defaults ([`ContactParams::default`]).
pub fn params(spec: &ContactSpec) -> ContactParams {
    ContactParams {
        restitution: spec.restitution,
        friction: spec.friction,
        ground_friction: spec.friction,
        max_sweeps: spec.max_iterations,
        max_impact_sweeps: spec
            .max_iterations
            .max(ContactParams::default().max_impact_sweeps),
        ..ContactParams::default()
    }
}

pub struct Contacts {
    solver: ContactSolver,
    filter: PairFilter,
    /// Height of the ground plane at rest [m] (the top of the foundations).
    ground_height: f64,
}

impl Contacts {
    /// The stage for `world`, every active interface a bonded pair.
    pub fn new(world: &World, params: ContactParams, ground_height: f64) -> Self {
        let n = world.blocks.len();
        let mut filter = PairFilter::new(n);
        let f = &world.interfaces;
        let mut bonded = vec![false; n];
        for i in 0..f.len() {
            if f.active[i] {
                let (a, b) = (f.block_a[i] as usize, f.block_b[i] as usize);
                filter.bond(a, b);
                bonded[a] = true;
                bonded[b] = true;
            }
        }
        // A block tied to nothing is loose debris from the start.
        if (0..n).any(|i| !bonded[i] && !world.blocks.kinematic[i]) {
            filter.activate();
        }
        Contacts {
            solver: ContactSolver::new(params),
            filter,
            ground_height,
        }
    }
}

/// Whether some dynamic block has moved, relative to the ground, by more than
/// its smallest half-extent since the reference positions were taken.
fn moved_far(w: &World) -> bool {
    let b = &w.blocks;
    if w.reference_position.len() != b.len() {
        return false;
    }
    let ground = w.ground.displacement;
    (0..b.len()).any(|i| {
        !b.kinematic[i] && !w.removed[i] && {
            let d = b.position[i] - w.reference_position[i] - ground;
            d.norm() > b.half_extents[i].min()
        }
    })
}

impl Stage for Contacts {
    fn name(&self) -> &'static str {
        "contacts"
    }

    /// The solver's state between steps and the pair filter (the topology
    /// changes not yet taken travel with the world).
    fn save(&self) -> Result<Vec<u8>, CheckpointError> {
        checkpoint::encode(&(self.solver.state(), &self.filter))
    }

    fn restore(&mut self, state: &[u8]) -> Result<(), CheckpointError> {
        let (solver, filter): (SolverState, PairFilter) = checkpoint::decode(state)?;
        checkpoint::same_len("contact blocks", filter.len(), self.filter.len())?;
        self.solver.restore(solver);
        self.filter = filter;
        Ok(())
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        if !self.filter.is_active() && moved_far(w) {
            self.filter.activate();
        }
        for i in w.changes.separated.drain(..) {
            let i = i as usize;
            let f = &w.interfaces;
            self.filter
                .separate(f.block_a[i] as usize, f.block_b[i] as usize);
        }
        for b in w.changes.removed.drain(..) {
            self.filter.remove_block(b as usize);
        }
        let ground = GroundPlane {
            height: self.ground_height + w.ground.displacement.z,
            velocity: w.ground.velocity,
        };
        let stats = self.solver.step(&mut w.blocks, &self.filter, &ground, w.dt);
        // The position correction lifts penetrating blocks out, mostly where an
        // impact was found after it happened; its small potential energy is booked
        // against the impact loss so the balance closes.
        w.energies.impact += stats.impact_loss - stats.correction_work;
        w.energies.friction += stats.friction_loss;
        w.energies.input_work += stats.boundary_work;
        w.counters.contacts = stats.contacts as u32;
        w.contact_totals.accumulate(&stats);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;
    use crate::model::{BlockInfo, Model};
    use crate::pipeline::stages::{gravity::Gravity, integrate};
    use crate::record::MemberKind;

    /// Through the pipeline's own integrator: a loose block dropped flat on the ground
    /// bounces to e(v)² of its height, and the energy balance closes.
    #[test]
    fn block_dropped_in_the_pipeline_bounces_to_e_squared() {
        let mut model = Model::default();
        let info = BlockInfo {
            kind: MemberKind::Beam,
            member: 0,
            storey: 0,
            grid: [0, 0],
        };
        let h = 1.0;
        model.blocks.push(
            Vector3::new(0.0, 0.0, 0.25 + h),
            Vector3::new(0.5, 0.5, 0.25),
            1250.0,
            false,
            info,
        );
        let mut w = World::new(model);
        w.gravity = Vector3::new(0.0, 0.0, -crate::scene::G);
        w.dt = 5e-4;
        let params = ContactParams::default();
        let mut stages: Vec<Box<dyn Stage>> = vec![
            Box::new(integrate::Drift),
            Box::new(Gravity),
            Box::new(integrate::Kick),
            Box::new(Contacts::new(&w, params, 0.0)),
        ];
        let e0 = w.kinetic_energy() + w.potential_energy();
        let (mut bounced, mut peak) = (false, f64::NEG_INFINITY);
        for _ in 0..4000 {
            for s in &mut stages {
                s.run(&mut w).unwrap();
            }
            let vz = w.blocks.velocity[0].z;
            bounced |= vz > 0.0;
            if bounced {
                peak = peak.max(w.blocks.position[0].z - 0.25);
                if vz < 0.0 {
                    break;
                }
            }
        }
        let e = params
            .restitution
            .coefficient((2.0 * crate::scene::G * h).sqrt());
        assert!((peak - e * e * h).abs() < 0.02 * e * e * h, "peak {peak}");
        let e1 = w.kinetic_energy() + w.potential_energy();
        let lost = w.energies.impact + w.energies.friction;
        assert!(w.energies.impact > 0.0);
        assert!((e0 - e1 - lost).abs() < 1e-3 * lost, "{e0} {e1} {lost}");
        assert!(w.counters.contacts > 0 || w.contact_totals.contacts > 0);
    }
}
