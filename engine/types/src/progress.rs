//! How far a running simulation has got.

/// Progress of a running simulation, for progress bars.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    pub time: f64,
    pub end_time: f64,
    pub start_time: f64,
    pub steps: u64,
    pub broken_springs: u32,
    pub wall_seconds: f64,
}
