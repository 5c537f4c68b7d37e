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
    /// Counted as a collapse: the frame came down in the simulation, or a
    /// storey's peak drift reached the sweep's collapse drift.
    pub collapsed: bool,
    /// Whether the frame came down in the simulation itself (`None` in
    /// results written before the drift criterion: `collapsed` was that).
    #[serde(default)]
    pub simulated_collapse: Option<bool>,
    /// `"simulation"` or `"drift"`: why the run counts as a collapse.
    #[serde(default)]
    pub collapse_by: Option<String>,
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
    /// Sets `collapsed` and `collapse_by` from the simulated collapse and the
    /// sweep's collapse drift, so that a result read back is classified by
    /// the sweep file as it is now.
    pub fn classify(&mut self, collapse_drift: Option<f64>) {
        let simulated = self.simulated_collapse.unwrap_or(self.collapsed);
        let drift = collapse_drift.is_some_and(|limit| self.max_drift() >= limit);
        self.simulated_collapse = Some(simulated);
        self.collapsed = simulated || drift;
        self.collapse_by = if simulated {
            Some("simulation".into())
        } else if drift {
            Some("drift".into())
        } else {
            None
        };
    }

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
    let mut r: RunResult = toml::from_str(&text).ok()?;
    r.classify(spec.collapse_drift);
    Some(r)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn run(collapsed: bool, drifts: &[f64]) -> RunResult {
        RunResult {
            label: "r".into(),
            record: "acc_1".into(),
            level_kind: "pga".into(),
            level: 1.0,
            values: Vec::new(),
            pga_g: 1.0,
            collapsed,
            simulated_collapse: None,
            collapse_by: None,
            collapse_time_s: None,
            peak_drift: drifts.to_vec(),
            debris_reach_m: None,
            roof_drop_m: 0.0,
            broken_springs: 0,
            steps: 1,
            simulated_s: 1.0,
            wall_s: 1.0,
        }
    }

    #[test]
    fn a_storey_past_the_collapse_drift_is_a_collapse_by_drift() {
        let mut r = run(false, &[0.02, 0.12, 0.05]);
        r.classify(Some(0.10));
        assert!(r.collapsed);
        assert_eq!(r.collapse_by.as_deref(), Some("drift"));
        assert_eq!(r.simulated_collapse, Some(false));
        // The same result under a sweep without the criterion stood.
        r.classify(None);
        assert!(!r.collapsed);
        assert_eq!(r.collapse_by, None);
    }

    #[test]
    fn a_simulated_collapse_stays_one_whatever_the_drift() {
        let mut r = run(true, &[0.01]);
        r.classify(Some(0.10));
        assert!(r.collapsed);
        assert_eq!(r.collapse_by.as_deref(), Some("simulation"));
        r.classify(None);
        assert!(r.collapsed);
    }

    #[test]
    fn a_result_written_before_the_criterion_reads_back_classified() {
        // No `simulated_collapse` or `collapse_by`: `collapsed` was the
        // simulated collapse.
        let mut r = run(false, &[0.15]);
        let text = toml::to_string(&r)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with("simulated_collapse") && !l.starts_with("collapse_by"))
            .collect::<Vec<_>>()
            .join("\n");
        let mut back: RunResult = toml::from_str(&text).unwrap();
        back.classify(Some(0.10));
        r.classify(Some(0.10));
        assert_eq!(back, r);
        assert!(back.collapsed);
    }
}
