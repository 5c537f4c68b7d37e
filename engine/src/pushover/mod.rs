//! Displacement-controlled pushover: the capacity curve a run records (base
//! shear against roof drift), the points engineers read off it (first yield
//! of the idealised curve, peak, ultimate), its table, CSV and PNG. The stage
//! that pushes the frame is `pipeline::stages::pushover`.

pub mod capacity;
mod plot;

pub use capacity::{CapacityCurve, CapacityPoint, KeyPoints};
pub use plot::{PlotError, draw};

/// The curve the pushover stage fills and the simulation reads.
pub type SharedCurve = std::sync::Arc<std::sync::Mutex<CapacityCurve>>;
