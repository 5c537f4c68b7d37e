//! The stages of a step, one effect each.

pub mod bonds;
pub mod damping;
pub mod events;
pub mod gravity;
pub mod integrate;
pub mod loads;
