//! Stability of the explicit integration.

pub mod mass_scaling;
pub mod spectrum;
pub mod step_levels;
pub mod timestep;
