//! What a finished run leaves in its folder: `scene.toml` (the scene it ran),
//! `result.toml` (its metrics) and `histories.csv`. A run counts as done —
//! and a resumed sweep skips it — when its result reads back and its scene
//! is the one the sweep would run now.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::plan::{Level, RunSpec};

pub const SCENE_FILE: &str = "scene.toml";
pub const RESULT_FILE: &str = "result.toml";
pub const HISTORIES_FILE: &str = "histories.csv";
pub const RECORDING_FILE: &str = "recording.h5";

/// The metrics of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub label: String,
    pub record: String,
    /// `pga`, `scale` or `base`, and its value (`pga`: g).
    pub level_kind: String,
    pub level: f64,
    /// Labels of the varied keys' values, in the sweep's order.
    pub values: Vec<String>,
    /// Peak ground acceleration applied (strongest horizontal component) \[g\].
    pub pga_g: f64,
    pub collapsed: bool,
    /// First output instant at which a storey or the roof had come down \[s\].
    pub collapse_time_s: Option<f64>,
    /// Peak interstorey drift ratio of each storey before any collapse \[1\].
    pub peak_drift: Vec<f64>,
    /// Largest distance of a block centre beyond the footprint \[m\].
    pub debris_reach_m: Option<f64>,
    pub roof_drop_m: f64,
    pub broken_springs: u32,
    pub steps: u64,
    pub simulated_s: f64,
    pub wall_s: f64,
}

impl RunResult {
    /// Largest storey drift.
    pub fn max_drift(&self) -> f64 {
        self.peak_drift.iter().copied().fold(0.0, f64::max)
    }

    /// The run's intensity level.
    pub fn level(&self) -> Level {
        match self.level_kind.as_str() {
            "pga" => Level::Pga(self.level),
            "scale" => Level::Scale(self.level),
            _ => Level::Base,
        }
    }
}

/// Kind and value of a level, as stored.
pub fn level_fields(l: Level) -> (String, f64) {
    match l {
        Level::Base => ("base".into(), 0.0),
        Level::Pga(x) => ("pga".into(), x),
        Level::Scale(s) => ("scale".into(), s),
    }
}

fn path(dir: &Path, name: &str) -> PathBuf {
    dir.join(name)
}

/// The finished result of `spec`, if its folder holds one for the same scene.
pub fn done(spec: &RunSpec) -> Option<RunResult> {
    let scene = std::fs::read_to_string(path(&spec.dir, SCENE_FILE)).ok()?;
    if scene != spec.text {
        return None;
    }
    let text = std::fs::read_to_string(path(&spec.dir, RESULT_FILE)).ok()?;
    toml::from_str(&text).ok()
}

/// Writes `name` in `dir` through a temporary file, so that a file of that
/// name is always complete.
pub fn write_atomically(dir: &Path, name: &str, text: &str) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let tmp = path(dir, &format!("{name}.partial"));
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path(dir, name))
}

/// Writes the result last: its presence marks the run finished.
pub fn save(spec: &RunSpec, result: &RunResult) -> std::io::Result<()> {
    let text = toml::to_string(result).map_err(std::io::Error::other)?;
    write_atomically(&spec.dir, RESULT_FILE, &text)
}
