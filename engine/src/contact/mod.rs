//! Contact and impact between blocks that share no interface, and with the ground
//! (docs/contact-and-ground-motion.md): a hashed-grid broad phase, parry's cuboid manifolds, and an impulse
//! solve with the successive impact hypothesis, velocity-dependent restitution and
//! Coulomb friction, plus a position correction that adds no energy.

pub mod broad_phase;
pub mod ground;
mod impulse;
pub mod interval;
pub mod narrow_phase;
pub mod pair_filter;
pub mod params;
pub mod solver;
pub mod verlet_list;

#[cfg(test)]
mod validation;

pub use ground::GroundPlane;
pub use pair_filter::PairFilter;
pub use params::{ContactParams, RestitutionLaw};
pub use solver::{ContactSolver, ContactStats};
