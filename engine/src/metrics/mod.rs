//! Collapse results (DESIGN §3.7): duration, mode and debris distribution,
//! computed at the end of a run from the final state and what was observed at
//! each output instant.

pub mod collapse;
pub mod debris;
pub mod map;

pub use collapse::{CollapseReport, Tracker};
pub use debris::{DebrisReport, Footprint};
