//! Scheduled blasts and removals (docs/ARCHITECTURE.md, "The step"), and removals asked for live.
//! Each event fires once, at the first step at or after its time.

use nalgebra::Vector3;

use super::bonds::cut;
use crate::pipeline::checkpoint::{self, CheckpointError};
use crate::pipeline::registry::{Effect, EffectId, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::{Phase, StepContext};
use crate::scene::EventAction;

/// `[[events]]`: removals, cuts and impulses at given times.
pub const EFFECT: Effect = Effect {
    id: EffectId::Events,
    scene_key: "events",
    energy: &[],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, crate::scene::SceneError> {
    let mut scheduled = Vec::new();
    let mut held = Vec::new();
    for e in &s.scene.events {
        let event = Scheduled {
            time: e.time,
            blocks: crate::model::select(&s.world.bodies.blocks, &e.select)?,
            action: match &e.action {
                EventAction::Remove => Action::Remove,
                EventAction::Cut => Action::Cut,
                EventAction::Impulse(v) => Action::Impulse(*v),
            },
        };
        match e.stage {
            Some(k) => held.push((k, event)),
            None => scheduled.push(event),
        }
    }
    Ok(if scheduled.is_empty() && held.is_empty() {
        Vec::new()
    } else {
        let mut events = Events::new(scheduled);
        events.held = held;
        vec![Placed::new(Slot::Impose, events)]
    })
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Action {
    Remove,
    Cut,
    Impulse(Vector3<f64>),
}

/// An event with its selection already resolved to blocks.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scheduled {
    pub time: f64,
    pub blocks: Vec<usize>,
    pub action: Action,
}

pub struct Events {
    /// Pending events, sorted by time.
    pending: Vec<Scheduled>,
    /// Events of a load stage not yet begun, with the stage; their times
    /// count from its start.
    held: Vec<(usize, Scheduled)>,
}

/// What the events stage carries between steps.
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    pending: Vec<Scheduled>,
    held: Vec<(usize, Scheduled)>,
}

impl Events {
    pub fn new(mut pending: Vec<Scheduled>) -> Self {
        pending.sort_by(|a, b| a.time.total_cmp(&b.time));
        Events {
            pending,
            held: Vec::new(),
        }
    }

    /// Adds an event (e.g. from the live viewer); it fires at the next step if
    /// its time has passed.
    pub fn push(&mut self, event: Scheduled) {
        let at = self.pending.partition_point(|e| e.time <= event.time);
        self.pending.insert(at, event);
    }
}

impl Stage for Events {
    fn name(&self) -> &'static str {
        "events"
    }

    /// The events still to fire, and those of stages not yet begun.
    fn save(&self) -> Result<Vec<u8>, CheckpointError> {
        checkpoint::encode(&Saved {
            pending: self.pending.clone(),
            held: self.held.clone(),
        })
    }

    fn restore(&mut self, state: &[u8]) -> Result<(), CheckpointError> {
        let saved: Saved = checkpoint::decode(state)?;
        self.pending = saved.pending;
        self.held = saved.held;
        Ok(())
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        if ctx.params.phase == Phase::Settling {
            return Ok(());
        }
        // Events of a stage that began are timed from its start.
        let mut k = 0;
        while k < self.held.len() {
            match ctx.staging.stage_start(self.held[k].0) {
                Some(start) => {
                    let (_, mut e) = self.held.remove(k);
                    e.time += start;
                    self.push(e);
                }
                None => k += 1,
            }
        }
        while self
            .pending
            .first()
            .is_some_and(|e| e.time <= ctx.clock.time + 1e-12)
        {
            let e = self.pending.remove(0);
            apply(ctx, &e);
        }
        Ok(())
    }
}

/// Carries out one event on the world.
pub fn apply(ctx: &mut StepContext<'_>, e: &Scheduled) {
    match &e.action {
        Action::Remove => {
            for &blk in &e.blocks {
                for k in 0..ctx.topology.adjacency.of(blk).len() {
                    let (i, _) = ctx.topology.adjacency.of(blk)[k];
                    cut(ctx, i as usize);
                }
                // The charge takes the block's energy out of the system.
                if !ctx.bodies.blocks.kinematic[blk] && !ctx.bodies.removed[blk] {
                    ctx.ledger.energies.input_work -= ctx.bodies.block_kinetic(blk)
                        + ctx.bodies.block_potential(blk, &ctx.params.gravity);
                }
                if !ctx.bodies.removed[blk] {
                    ctx.changes.removed.push(blk as u32);
                }
                ctx.bodies.removed[blk] = true;
                ctx.bodies.blocks.velocity[blk].fill(0.0);
                ctx.bodies.blocks.angular_momentum[blk].fill(0.0);
                ctx.bodies.blocks.angular_velocity[blk].fill(0.0);
            }
        }
        Action::Cut => {
            for &blk in &e.blocks {
                for k in 0..ctx.topology.adjacency.of(blk).len() {
                    let (i, _) = ctx.topology.adjacency.of(blk)[k];
                    cut(ctx, i as usize);
                }
            }
        }
        Action::Impulse(v) => {
            for &blk in &e.blocks {
                if !ctx.bodies.blocks.kinematic[blk] && !ctx.bodies.removed[blk] {
                    // The kick's kinetic energy is work put in, for the balance.
                    let (m, before) =
                        (ctx.bodies.blocks.mass[blk], ctx.bodies.blocks.velocity[blk]);
                    ctx.bodies.blocks.velocity[blk] += v;
                    let after = ctx.bodies.blocks.velocity[blk];
                    ctx.ledger.energies.input_work +=
                        0.5 * m * (after.norm_squared() - before.norm_squared());
                }
            }
        }
    }
}
