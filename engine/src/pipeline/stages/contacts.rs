//! Contacts and impacts between blocks that share no interface, and with the ground
//! (DESIGN §3.5): wraps [`ContactSolver`] as the stage after the second half-kick.
//! Built only when the scene's `[effects] contacts = true`; until the first
//! interface separates (or a block is removed) it does no work at all.

use crate::contact::{ContactParams, ContactSolver, GroundPlane, PairFilter, RestitutionLaw};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::World;
use crate::scene::{ContactSpec, RestitutionSpec};

/// Contact parameters from the scene's `[contact]` table; the rest keep their
/// defaults ([`ContactParams::default`]).
pub fn params(spec: &ContactSpec) -> ContactParams {
    let restitution = match spec.restitution {
        RestitutionSpec::Constant(e) => RestitutionLaw::Constant(e),
        RestitutionSpec::Concrete {
            e_ref,
            v_ref,
            exponent,
            e_min,
            e_max,
        } => RestitutionLaw::Concrete {
            e_ref,
            v_ref,
            k: exponent,
            e_min,
            e_max,
        },
    };
    ContactParams {
        restitution,
        friction: spec.friction,
        ground_friction: spec.friction,
        max_sweeps: spec.max_iterations,
        ..ContactParams::default()
    }
}

pub struct Contacts {
    solver: ContactSolver,
    filter: PairFilter,
    /// Height of the ground plane at rest [m] (the top of the foundations).
    ground_height: f64,
    /// Removals already passed on to the filter.
    removed_seen: Vec<bool>,
}

impl Contacts {
    /// The stage for `world`, every active interface a bonded pair.
    pub fn new(world: &World, params: ContactParams, ground_height: f64) -> Self {
        let n = world.blocks.len();
        let mut filter = PairFilter::new(n);
        let f = &world.interfaces;
        for i in 0..f.len() {
            if f.active[i] {
                filter.bond(f.block_a[i] as usize, f.block_b[i] as usize);
            }
        }
        Contacts {
            solver: ContactSolver::new(params),
            filter,
            ground_height,
            removed_seen: vec![false; n],
        }
    }
}

impl Stage for Contacts {
    fn name(&self) -> &'static str {
        "contacts"
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        for i in w.separated.drain(..) {
            let i = i as usize;
            let f = &w.interfaces;
            self.filter
                .separate(f.block_a[i] as usize, f.block_b[i] as usize);
        }
        for (i, (&now, seen)) in w.removed.iter().zip(&mut self.removed_seen).enumerate() {
            if now && !*seen {
                *seen = true;
                self.filter.remove_block(i);
            }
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
