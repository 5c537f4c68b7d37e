//! Stability of the explicit integration.

pub mod spectrum;
pub mod timestep;
