//! The state a step works on, in named parts, and the step context that lends
//! them to the stages.
//!
//! [`World`] owns everything (a checkpoint serializes it whole); a stage sees
//! it only through a [`StepContext`]: the step's parameters read-only, and a
//! separate `&mut` to each part, so a stage names the parts it touches and the
//! borrow checker lets it hold one part while it writes another (the bonds
//! stage reads the bodies' poses while it writes their forces, the springs
//! and the ledger). Changes a stage makes for another one to take up later
//! travel in [`Changes`], not in copies of the state.

use nalgebra::Vector3;

use super::load_stages::Staging;
use crate::contact::ContactStats;
use crate::model::{Adjacency, BlockSet, InterfaceSet, Model, SpringSet};
use crate::record::{Counters, Energies, Event, MemberRecord};

/// Before t = 0 the static loads ramp in under heavy damping (docs/ARCHITECTURE.md, "The step").
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Phase {
    Settling,
    Main,
}

/// Motion of the ground (and the foundations that follow it) at this instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GroundState {
    pub displacement: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
}

/// The parameters of the step under way: set by the time loop (`Simulation`)
/// and the load stages between steps, read by the stages during one.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepParams {
    /// Step length \[s\], constant between re-estimates (`pipeline::clock`).
    pub dt: f64,
    pub phase: Phase,
    /// Gravitational acceleration at full scale [m/s²].
    pub gravity: Vector3<f64>,
    /// Ramp factor (0..1) on gravity and point loads while settling (the
    /// load stages' factors are in [`Staging`]).
    pub load_scale: f64,
    /// Extra mass-proportional damping while settling, or during a load
    /// stage that asks for it [1/s].
    pub settling_damping: f64,
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            dt: 0.0,
            phase: Phase::Main,
            gravity: Vector3::zeros(),
            load_scale: 1.0,
            settling_damping: 0.0,
        }
    }
}

/// Where the run is: time and step count.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Clock {
    /// Simulation time \[s\], negative while settling.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
}

/// The rigid blocks and what says which of them still take part.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
pub struct Bodies {
    pub blocks: BlockSet,
    /// Blocks destroyed by a blast: not integrated, no interfaces, not drawn.
    pub removed: Vec<bool>,
    /// Block positions the gravitational potential is measured from (t = 0).
    pub reference_position: Vec<Vector3<f64>>,
}

impl Bodies {
    /// Whether block `i` moves under the forces (not kinematic, not removed).
    pub fn is_dynamic(&self, i: usize) -> bool {
        !self.blocks.kinematic[i] && !self.removed[i]
    }

    /// Kinetic energy of block `i` \[J\].
    pub fn block_kinetic(&self, i: usize) -> f64 {
        let b = &self.blocks;
        0.5 * b.mass[i] * b.velocity[i].norm_squared()
            + 0.5 * b.angular_velocity[i].dot(&b.angular_momentum[i])
    }

    /// Gravitational potential of block `i` under `gravity` relative to its
    /// reference position \[J\].
    pub fn block_potential(&self, i: usize, gravity: &Vector3<f64>) -> f64 {
        let b = &self.blocks;
        let reference = self.reference_position.get(i).copied().unwrap_or_default();
        -b.mass[i] * gravity.dot(&(b.position[i] - reference))
    }

    /// Kinetic energy of the dynamic blocks \[J\].
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.blocks.len())
            .filter(|&i| self.is_dynamic(i))
            .map(|i| self.block_kinetic(i))
            .sum()
    }

    /// Gravitational potential of the dynamic blocks relative to the
    /// reference positions (set at t = 0) \[J\].
    pub fn potential_energy(&self, gravity: &Vector3<f64>) -> f64 {
        (0..self.blocks.len())
            .filter(|&i| self.is_dynamic(i))
            .map(|i| self.block_potential(i, gravity))
            .sum()
    }
}

/// What ties the blocks together: interfaces, their springs, which
/// interfaces each block has, and the members the blocks belong to.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
pub struct Topology {
    pub interfaces: InterfaceSet,
    pub springs: SpringSet,
    pub adjacency: Adjacency,
    pub members: Vec<MemberRecord>,
}

/// The energy books the balance (`pipeline::balance`) closes.
#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Ledger {
    pub energies: Energies,
    /// Elastic energy the springs held when a `cut` or `remove` took them away
    /// \[J\], cumulative: released from the balance.
    pub released_strain: f64,
}

/// What happened: the events not yet recorded and the running counts.
#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Log {
    /// Events since the last output, in time order.
    pub events: Vec<Event>,
    pub counters: Counters,
}

/// Changes to the topology since the stage or loop that keeps its own view of
/// it last took them: filled where they happen (the bonds and events stages),
/// taken with [`std::mem::take`] or drained by the reader.
#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Changes {
    /// Interfaces that separated (for the contact pair filter).
    pub separated: Vec<u32>,
    /// Blocks that were removed, each once (for the contact pair filter).
    pub removed: Vec<u32>,
    /// Springs were removed since the last time-step estimate (for the loop).
    pub topology_changed: bool,
}

/// Contact figures of the run and of the last step.
#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactFigures {
    /// Summed over the run (impacts, losses, sweep-cap hits).
    pub totals: ContactStats,
    /// The last step alone (islands, sleepers, cap hits).
    pub step: ContactStats,
}

/// Everything the stages read and write, by part.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
pub struct World {
    pub params: StepParams,
    pub clock: Clock,
    pub bodies: Bodies,
    pub topology: Topology,
    pub ground: GroundState,
    pub ledger: Ledger,
    pub log: Log,
    pub changes: Changes,
    pub contact: ContactFigures,
    /// Where the load stages stand (`pipeline::load_stages`).
    pub staging: Staging,
}

/// What a stage works on during a step: the step's parameters and the load
/// stages' factors read-only, every part of the world mutably and apart from
/// the others (docs/ARCHITECTURE.md, "The step context").
pub struct StepContext<'a> {
    pub params: &'a StepParams,
    pub staging: &'a Staging,
    pub clock: &'a mut Clock,
    pub bodies: &'a mut Bodies,
    pub topology: &'a mut Topology,
    pub ground: &'a mut GroundState,
    pub ledger: &'a mut Ledger,
    pub log: &'a mut Log,
    pub changes: &'a mut Changes,
    pub contact: &'a mut ContactFigures,
}

impl StepContext<'_> {
    /// Kinetic energy of the dynamic blocks \[J\].
    pub fn kinetic_energy(&self) -> f64 {
        self.bodies.kinetic_energy()
    }

    /// Gravitational potential of the dynamic blocks \[J\].
    pub fn potential_energy(&self) -> f64 {
        self.bodies.potential_energy(&self.params.gravity)
    }
}

impl World {
    pub fn new(model: Model) -> Self {
        let n = model.blocks.len();
        World {
            params: StepParams::default(),
            clock: Clock::default(),
            bodies: Bodies {
                blocks: model.blocks,
                removed: vec![false; n],
                reference_position: Vec::new(),
            },
            topology: Topology {
                interfaces: model.interfaces,
                springs: model.springs,
                adjacency: model.adjacency,
                members: model.members,
            },
            ground: GroundState::default(),
            ledger: Ledger::default(),
            log: Log::default(),
            changes: Changes::default(),
            contact: ContactFigures::default(),
            staging: Staging::default(),
        }
    }

    /// The parts lent to the stages for one of them to run.
    pub fn context(&mut self) -> StepContext<'_> {
        StepContext {
            params: &self.params,
            staging: &self.staging,
            clock: &mut self.clock,
            bodies: &mut self.bodies,
            topology: &mut self.topology,
            ground: &mut self.ground,
            ledger: &mut self.ledger,
            log: &mut self.log,
            changes: &mut self.changes,
            contact: &mut self.contact,
        }
    }

    /// Label of block `i` for messages: index, member and kind.
    pub fn describe_block(&self, i: usize) -> String {
        let info = &self.bodies.blocks.info[i];
        let label = self
            .topology
            .members
            .get(info.member as usize)
            .map_or("?", |m| m.label.as_str());
        format!("block {i} ({label})")
    }

    /// Kinetic energy of the dynamic blocks \[J\].
    pub fn kinetic_energy(&self) -> f64 {
        self.bodies.kinetic_energy()
    }

    /// Gravitational potential of the dynamic blocks relative to the reference
    /// positions (set at t = 0) \[J\].
    pub fn potential_energy(&self) -> f64 {
        self.bodies.potential_energy(&self.params.gravity)
    }
}
