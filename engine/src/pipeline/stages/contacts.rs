//! Contacts and impacts between blocks that share no interface, and with the ground
//! (docs/contact-and-ground-motion.md): wraps [`ContactSolver`] as the stage after the second half-kick.
//! Built only when the scene's `[effects] contacts = true`; until the first
//! interface separates, a block is removed, or some block has moved (relative
//! to the ground) by more than its own half thickness, it does no work beyond
//! that last check: a frame swaying over or sinking onto the ground while every
//! interface still holds must meet the ground and itself.

use crate::contact::interval::ContactInterval;
use crate::contact::solver::SolverState;
use crate::contact::{ContactParams, ContactSolver, GroundPlane, PairFilter};
use crate::pipeline::checkpoint::{self, CheckpointError};
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::{StepContext, World};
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
        let mut stage = Contacts::new(s.world, params(&s.scene.contact), 0.0);
        stage.interval = ContactInterval::new(s.scene.contact.max_step);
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
        sleep: spec.sleep,
        sleep_speed: spec.sleep_speed,
        sleep_time: spec.sleep_time,
        ..ContactParams::default()
    }
}

pub struct Contacts {
    solver: ContactSolver,
    filter: PairFilter,
    /// Height of the ground plane at rest [m] (the top of the foundations).
    ground_height: f64,
    /// Which steps solve, over how many steps each (`[contact] max_step_s`).
    pub interval: ContactInterval,
}

impl Contacts {
    /// The stage for `world`, every active interface a bonded pair.
    pub fn new(world: &World, params: ContactParams, ground_height: f64) -> Self {
        let n = world.bodies.blocks.len();
        let mut filter = PairFilter::new(n);
        let f = &world.topology.interfaces;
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
        if (0..n).any(|i| !bonded[i] && !world.bodies.blocks.kinematic[i]) {
            filter.activate();
        }
        Contacts {
            solver: ContactSolver::new(params),
            filter,
            ground_height,
            interval: ContactInterval::new(0.0),
        }
    }
}

/// Whether some dynamic block has moved, relative to the ground, by more than
/// its smallest half-extent since the reference positions were taken.
fn moved_far(w: &StepContext<'_>) -> bool {
    let b = &w.bodies.blocks;
    if w.bodies.reference_position.len() != b.len() {
        return false;
    }
    let ground = w.ground.displacement;
    (0..b.len()).any(|i| {
        !b.kinematic[i] && !w.bodies.removed[i] && {
            let d = b.position[i] - w.bodies.reference_position[i] - ground;
            d.norm() > b.half_extents[i].min()
        }
    })
}

impl Stage for Contacts {
    fn name(&self) -> &'static str {
        "contacts"
    }

    fn phases(&self) -> Vec<(&'static str, f64)> {
        self.solver.times.named()
    }

    /// The solver's state between steps, the pair filter (the topology
    /// changes not yet taken travel with the world) and the countdown to the
    /// next solve.
    fn save(&self) -> Result<Vec<u8>, CheckpointError> {
        checkpoint::encode(&(self.solver.state(), &self.filter, &self.interval))
    }

    fn restore(&mut self, state: &[u8]) -> Result<(), CheckpointError> {
        let (solver, filter, interval): (SolverState, PairFilter, ContactInterval) =
            checkpoint::decode(state)?;
        checkpoint::same_len("contact blocks", filter.len(), self.filter.len())?;
        self.solver.restore(solver);
        self.filter = filter;
        self.interval = interval;
        Ok(())
    }

    fn run(&mut self, w: &mut StepContext<'_>) -> Result<(), StageError> {
        if !self.filter.is_active() && moved_far(w) {
            self.filter.activate();
        }
        for i in w.changes.separated.drain(..) {
            let i = i as usize;
            let f = &w.topology.interfaces;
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
        let Some(dt) = self.interval.due(
            &self.solver,
            &self.filter,
            &w.bodies.blocks,
            &ground.velocity,
            w.params.dt,
        ) else {
            w.contact.step = ContactInterval::between(&w.contact.step);
            return Ok(());
        };
        let stats = self
            .solver
            .step(&mut w.bodies.blocks, &self.filter, &ground, dt);
        // The position correction lifts penetrating blocks out, mostly where an
        // impact was found after it happened; its small potential energy is booked
        // against the impact loss so the balance closes.
        w.ledger.energies.impact += stats.impact_loss - stats.correction_work;
        // What sleeping takes (the last creep of blocks coming to rest) is
        // contact dissipation too.
        w.ledger.energies.friction += stats.friction_loss + stats.sleep_loss;
        w.ledger.energies.input_work += stats.boundary_work;
        w.log.counters.contacts = stats.contacts as u32;
        w.contact.totals.accumulate(&stats);
        w.contact.step = stats;
        Ok(())
    }
}
