//! Stability of the explicit integration.

pub mod timestep;
