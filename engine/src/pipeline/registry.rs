//! The effects a step can hold, in one list ([`EFFECTS`]), and the step built
//! from it (docs/ARCHITECTURE.md, "The effect registry").
//!
//! Each effect lives in its own module under `stages/` and declares there, as
//! one [`Effect`] value, the scene key that asks for it, the energy lines it
//! books, and a factory that builds its stages — each placed in a [`Slot`] of
//! the velocity-Verlet step — or none when the scene does not call for it. The
//! simulation runs the stages sorted by slot (stably: within a slot, in the
//! order of this list), so adding an effect is one module, one line in
//! [`EFFECTS`] and one section in docs/scene-format.md.

use super::stage::Stage;
use super::stages;
use super::world::World;
use crate::record::RecordingHeader;
use crate::scene::{Scene, SceneError};

/// Where a stage runs in the velocity-Verlet step. Stages run in this order;
/// the scheme needs the forces of the new positions between the drift and the
/// second half kick, and impacts on the velocities the next drift uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Slot {
    /// Before the step's first half kick: conditions given once at t = 0.
    Start,
    /// First half kick with the last step's forces, then the drift of
    /// positions and orientations to the new time.
    Drift,
    /// What is imposed at the new time before forces are summed: the ground
    /// and foundations where the record puts them, scheduled removals.
    Impose,
    /// Forces at the new positions: gravity, point loads, springs.
    Force,
    /// Dissipative forces on the mid-step velocities: damping.
    Dissipate,
    /// Second half kick with this step's forces.
    Kick,
    /// Velocity changes after the kick: impacts and friction.
    Impact,
    /// Observers of the finished step (probes of the studies); they change nothing.
    Observe,
}

/// Which effect a stage belongs to, so that the simulation asks for an effect
/// by its identity rather than by the name its stage prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EffectId {
    Integrate,
    GroundMotion,
    Events,
    Gravity,
    PointLoads,
    Bonds,
    Damping,
    Contacts,
    InitialConditions,
    Pushover,
    /// A stage added from outside the registry ([`super::Simulation::insert_stage`]).
    Added,
}

/// A line of the energy ledger ([`crate::record::Energies`]) an effect books.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EnergyLine {
    /// `kinetic`: the integrator's.
    Kinetic,
    /// `potential`: gravity's, relative to the state at t = 0.
    Potential,
    /// `strain` and `bond_work`: the springs'.
    Springs,
    /// `damping`: dissipated by dashpots and mass damping.
    Damping,
    /// `impact` and `friction`: lost in contacts.
    Contacts,
    /// `input_work`: done by the ground motion, loads and ramped gravity.
    Input,
}

/// A stage with the slot it runs in.
pub struct Placed {
    pub slot: Slot,
    pub stage: Box<dyn Stage>,
}

impl Placed {
    pub fn new(slot: Slot, stage: impl Stage + 'static) -> Self {
        Placed {
            slot,
            stage: Box::new(stage),
        }
    }
}

/// What a factory builds from: the scene, the world made from its model, and
/// the recording header (an effect may describe itself there, as the ground
/// motion does).
pub struct Setup<'a> {
    pub scene: &'a Scene,
    pub world: &'a World,
    pub header: &'a mut RecordingHeader,
    /// The capacity curve a pushover fills, shared with the simulation.
    pub capacity: Option<crate::pushover::SharedCurve>,
    /// SHA-256 of the ground motion as applied, part of the run's identity
    /// that a checkpoint is taken back into (`checkpoint::scene_sha256`).
    pub motion_sha256: Option<[u8; 32]>,
}

/// Builds an effect's stages for a scene; none when the scene does not call
/// for the effect.
pub type Factory = fn(&mut Setup<'_>) -> Result<Vec<Placed>, SceneError>;

/// One effect of the step.
pub struct Effect {
    pub id: EffectId,
    /// The scene key that asks for it (docs/scene-format.md).
    pub scene_key: &'static str,
    /// The ledger lines it books; the balance sums them all.
    pub energy: &'static [EnergyLine],
    pub build: Factory,
}

/// Every effect, in the order stages of the same slot run.
pub const EFFECTS: &[&Effect] = &[
    &stages::initial::EFFECT,
    &stages::integrate::EFFECT,
    &stages::ground_motion::EFFECT,
    &stages::events::EFFECT,
    &stages::gravity::EFFECT,
    &stages::loads::EFFECT,
    &stages::bonds::EFFECT,
    &stages::damping::EFFECT,
    &stages::pushover::EFFECT,
    &stages::contacts::EFFECT,
];

/// A built stage: its effect and slot, for the ordering and for lookups.
pub struct Built {
    pub effect: EffectId,
    pub slot: Slot,
    pub stage: Box<dyn Stage>,
}

/// The stages `scene` calls for, in step order.
pub fn build(setup: &mut Setup<'_>) -> Result<Vec<Built>, SceneError> {
    let mut out = Vec::new();
    for effect in EFFECTS {
        for p in (effect.build)(setup)? {
            out.push(Built {
                effect: effect.id,
                slot: p.slot,
                stage: p.stage,
            });
        }
    }
    // Stable: within a slot, registry order.
    out.sort_by_key(|b| b.slot);
    Ok(out)
}

/// The effect registered under `id`.
pub fn effect(id: EffectId) -> Option<&'static Effect> {
    EFFECTS.iter().copied().find(|e| e.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_effect_is_registered_once_with_a_scene_key() {
        for (i, a) in EFFECTS.iter().enumerate() {
            assert!(!a.scene_key.is_empty(), "{:?}", a.id);
            assert!(
                EFFECTS[i + 1..].iter().all(|b| b.id != a.id),
                "{:?} twice",
                a.id
            );
            assert_eq!(effect(a.id).map(|e| e.id), Some(a.id));
        }
        assert!(effect(EffectId::Added).is_none());
    }
}
