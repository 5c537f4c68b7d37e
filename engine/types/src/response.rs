//! Response histories: one row per output frame of the floor displacements and
//! interstorey drifts relative to the ground, the base reactions, the roof
//! acceleration and the applied ground motion (group `response/` of a
//! recording).

/// The response of the frame at one output instant, SI units.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ResponseSample {
    pub time: f64,
    /// Per storey (ground storey first): mean horizontal displacement of the
    /// floor above it relative to the ground, from its position at t = 0 \[m\].
    pub floor_displacement: Vec<[f64; 2]>,
    /// Per storey: interstorey drift ratio in x and y (difference of the floor
    /// displacements above and below over the storey height) \[1\].
    pub drift_ratio: Vec<[f64; 2]>,
    /// Horizontal force the structure exerts on its foundations, from the
    /// springs of the foundation interfaces \[N\]; equals a static lateral load.
    pub base_shear: [f64; 2],
    /// Upward force of the foundations on the structure \[N\]; equals the
    /// weight at rest.
    pub vertical_reaction: f64,
    /// Absolute acceleration of the roof's centre of mass [m/s²].
    pub roof_acceleration: [f64; 3],
    /// The ground motion applied at this instant [m/s², m/s, m].
    pub ground_acceleration: [f64; 3],
    pub ground_velocity: [f64; 3],
    pub ground_displacement: [f64; 3],
}

/// The response histories of a recording.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResponseHistory {
    /// Storey heights at rest \[m\], ground storey first.
    pub storey_height: Vec<f64>,
    /// One sample per frame, in frame order.
    pub samples: Vec<ResponseSample>,
}

impl ResponseHistory {
    /// Largest |value| of `f` over the samples at or after `from` \[s\].
    pub fn peak(&self, from: f64, f: impl Fn(&ResponseSample) -> f64) -> f64 {
        self.samples
            .iter()
            .filter(|s| s.time >= from)
            .map(|s| f(s).abs())
            .fold(0.0, f64::max)
    }
}
