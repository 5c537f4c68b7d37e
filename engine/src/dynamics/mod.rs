//! Stability of the explicit integration.

pub mod spectrum;
pub mod mass_scaling;
pub mod timestep;
