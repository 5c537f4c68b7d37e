//! The ground motion a run applied, as the recording keeps it (group
//! `/ground_motion`): which record files on which axis, in what units and
//! layout they were read, the scale applied and the motion as applied.

/// One component: a record file on an axis.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AppliedComponent {
    /// The record file, as resolved from the scene.
    pub file: String,
    /// Unit its values were read in: "g", "m/s2" or "cm/s2".
    pub unit: String,
    /// Layout it was read in, e.g. "PEER AT2 (NGA-West2 header)".
    pub format: String,
    /// Time step of the record \[s\], before any time scale.
    pub dt: f64,
    /// Peak absolute acceleration of the record as read, before scaling \[g\].
    pub record_pga_g: f64,
}

/// The applied ground motion of a run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AppliedGroundMotion {
    /// Components on x, y, z.
    pub components: [Option<AppliedComponent>; 3],
    /// Factor applied to the records: one value for a single play, one per level
    /// for a shaking-table protocol.
    pub scales: Vec<f64>,
    /// Peak absolute ground acceleration applied per axis \[g\] (0 without a
    /// component); for a protocol, that of its strongest level.
    pub pga_g: [f64; 3],
    /// Factor on the record's time axis.
    pub time_scale: f64,
    /// Scene time at which the record starts \[s\].
    pub start: f64,
    /// Baseline correction applied: "end-at-rest" or "none".
    pub baseline: String,
    /// Start of the part of the record played \[s of the record\].
    pub record_from: f64,
    /// The motion as applied (scaled, windowed, corrected), sampled.
    pub samples: Option<AppliedSamples>,
}

/// The ground's motion as applied, sampled at a constant step from the start
/// of the record (scene time `start + k dt`); datasets of `/ground_motion`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AppliedSamples {
    /// Step between samples \[s\].
    pub dt: f64,
    /// Acceleration per sample, x y z [m/s²].
    pub acceleration: Vec<[f64; 3]>,
    /// Velocity per sample \[m/s\].
    pub velocity: Vec<[f64; 3]>,
    /// Displacement per sample \[m\].
    pub displacement: Vec<[f64; 3]>,
}
