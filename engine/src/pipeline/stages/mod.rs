//! The stages of a step, one effect each.

pub mod bonds;
pub mod contacts;
pub mod damping;
pub mod events;
pub mod gravity;
pub mod ground_motion;
pub mod initial;
pub mod integrate;
pub mod loads;
pub mod pushover;
