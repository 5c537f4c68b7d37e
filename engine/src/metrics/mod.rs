//! Results of a run: whether and how the frame collapsed, its response
//! relative to the ground (drift, base reactions), damage totals and the
//! debris distribution, computed from what was observed at each output
//! instant and from the final state (docs/results.md).

pub mod collapse;
pub mod damage;
pub mod debris;
pub use types::levels;
pub mod map;
pub mod response;

pub use collapse::{CollapseReport, Tracker};
pub use damage::DamageSummary;
pub use debris::{DebrisReport, Footprint};
pub use levels::Levels;
pub use response::ResponsePeaks;
