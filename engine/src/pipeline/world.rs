//! The state a step works on: the model's sets plus time, loads and energies.

use nalgebra::Vector3;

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

/// Changes to the topology since a stage that keeps its own view of it (the
/// contact pair filter) last took them: filled where they happen (the bonds
/// and events stages), taken with [`std::mem::take`] or drained by the reader.
#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Changes {
    /// Interfaces that separated.
    pub separated: Vec<u32>,
    /// Blocks that were removed (each once).
    pub removed: Vec<u32>,
}

/// Everything the stages read and write.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
pub struct World {
    pub blocks: BlockSet,
    pub interfaces: InterfaceSet,
    pub springs: SpringSet,
    pub adjacency: Adjacency,
    pub members: Vec<MemberRecord>,
    /// Simulation time \[s\], negative while settling.
    pub time: f64,
    pub dt: f64,
    pub step: u64,
    pub phase: Phase,
    /// Gravitational acceleration at full scale [m/s²].
    pub gravity: Vector3<f64>,
    /// Ramp factor (0..1) on gravity and point loads while settling (the
    /// load stages' factors are in `staging`).
    pub load_scale: f64,
    /// Extra mass-proportional damping while settling, or during a load
    /// stage that asks for it [1/s].
    pub settling_damping: f64,
    pub ground: GroundState,
    pub energies: Energies,
    pub counters: Counters,
    /// Events since the last output, in time order.
    pub events: Vec<Event>,
    /// Separations and removals not yet passed on (to the contact pair filter).
    pub changes: Changes,
    /// Springs were removed since the last time-step estimate.
    pub topology_changed: bool,
    /// Blocks destroyed by a blast: not integrated, no interfaces, not drawn.
    pub removed: Vec<bool>,
    /// Contact figures summed over the run (impacts, losses, sweep-cap hits).
    pub contact_totals: crate::contact::ContactStats,
    /// Contact figures of the last step alone (islands, sleepers, cap hits).
    pub contact_step: crate::contact::ContactStats,
    /// Block positions the gravitational potential is measured from (t = 0).
    pub reference_position: Vec<Vector3<f64>>,
    /// Elastic energy the springs held when a `cut` or `remove` took them away
    /// \[J\], cumulative: released from the balance (`pipeline::balance`).
    pub released_strain: f64,
    /// Where the load stages stand (`pipeline::load_stages`).
    #[serde(default)]
    pub staging: super::load_stages::Staging,
}

impl World {
    pub fn new(model: Model) -> Self {
        let n = model.blocks.len();
        World {
            blocks: model.blocks,
            interfaces: model.interfaces,
            springs: model.springs,
            adjacency: model.adjacency,
            members: model.members,
            time: 0.0,
            dt: 0.0,
            step: 0,
            phase: Phase::Main,
            gravity: Vector3::zeros(),
            load_scale: 1.0,
            settling_damping: 0.0,
            ground: GroundState::default(),
            energies: Energies::default(),
            counters: Counters::default(),
            events: Vec::new(),
            changes: Changes::default(),
            topology_changed: false,
            removed: vec![false; n],
            contact_totals: Default::default(),
            contact_step: Default::default(),
            reference_position: Vec::new(),
            released_strain: 0.0,
            staging: Default::default(),
        }
    }

    /// Label of block `i` for messages: index, member and kind.
    pub fn describe_block(&self, i: usize) -> String {
        let info = &self.blocks.info[i];
        let label = self
            .members
            .get(info.member as usize)
            .map_or("?", |m| m.label.as_str());
        format!("block {i} ({label})")
    }

    /// Kinetic energy of the dynamic blocks \[J\].
    pub fn kinetic_energy(&self) -> f64 {
        let b = &self.blocks;
        (0..b.len())
            .filter(|&i| !b.kinematic[i] && !self.removed[i])
            .map(|i| self.block_kinetic(i))
            .sum()
    }

    /// Gravitational potential of block `i` relative to its reference position \[J\].
    pub fn block_potential(&self, i: usize) -> f64 {
        let b = &self.blocks;
        let reference = self.reference_position.get(i).copied().unwrap_or_default();
        -b.mass[i] * self.gravity.dot(&(b.position[i] - reference))
    }

    /// Gravitational potential of the dynamic blocks relative to the reference
    /// positions (set at t = 0) \[J\].
    pub fn potential_energy(&self) -> f64 {
        let b = &self.blocks;
        (0..b.len())
            .filter(|&i| !b.kinematic[i] && !self.removed[i])
            .map(|i| self.block_potential(i))
            .sum()
    }

    /// Kinetic energy of block `i` \[J\].
    pub fn block_kinetic(&self, i: usize) -> f64 {
        let b = &self.blocks;
        0.5 * b.mass[i] * b.velocity[i].norm_squared()
            + 0.5 * b.angular_velocity[i].dot(&b.angular_momentum[i])
    }
}
