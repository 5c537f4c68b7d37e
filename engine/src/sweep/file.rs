//! The raw structures of a sweep file, as serde reads them.

use serde::Deserialize;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawSweep {
    pub sweep: RawMeta,
    /// Scene keys set in every run, by dotted path (nested tables are
    /// flattened to their leaves).
    #[serde(default)]
    pub set: toml::Table,
    pub records: Option<RawRecords>,
    pub intensity: Option<RawIntensity>,
    #[serde(default)]
    pub vary: Vec<RawVary>,
    #[serde(default)]
    pub slurm: RawSlurm,
    #[serde(default)]
    pub cost: RawCost,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawMeta {
    pub name: String,
    /// The base scene, relative to the sweep file.
    pub scene: String,
    /// Folder of the results, relative to the sweep file.
    pub output: String,
    /// `"summary"` (metrics and histories) or `"recording"` (an HDF5 recording per run).
    #[serde(default)]
    pub keep: Option<String>,
    /// Peak storey drift ratio at which a run counts as a collapse although
    /// the frame had not come down by its end; 0 turns the criterion off.
    #[serde(default)]
    pub collapse_drift: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawRecords {
    pub files: Option<Vec<String>>,
    pub folder: Option<String>,
    /// File names in `folder` that are records, one `*` (default `*.AT2`).
    pub pattern: Option<String>,
    /// The time file of each record: the `*` of `pattern` put in this one.
    pub time_pattern: Option<String>,
    pub units: Option<String>,
    pub dt_s: Option<f64>,
    /// The axis the records drive: `"x"` (default), `"y"` or `"z"`.
    pub axis: Option<String>,
    /// Play only this many seconds of each record, from where its Arias
    /// intensity reaches 5 %.
    pub window_s: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawIntensity {
    pub pga_g: Option<Vec<f64>>,
    pub scale: Option<Vec<f64>>,
    pub ida: Option<RawIda>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawIda {
    pub start_g: f64,
    pub step_g: f64,
    /// Factor on the step after each hunting run (1 = constant steps).
    #[serde(default = "one")]
    pub step_growth: f64,
    pub max_g: f64,
    pub tolerance_g: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawVary {
    pub key: String,
    pub values: Vec<toml::Value>,
    pub name: Option<String>,
    pub labels: Option<Vec<String>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, default)]
pub struct RawSlurm {
    pub partition: Option<String>,
    pub time: String,
    pub cpus_per_task: u32,
    pub mem: Option<String>,
    pub runs_per_task: u32,
    /// Further `#SBATCH` options, e.g. `"--account=abc"`.
    pub extra: Vec<String>,
}

impl Default for RawSlurm {
    fn default() -> Self {
        RawSlurm {
            partition: None,
            time: "01:00:00".into(),
            cpus_per_task: 1,
            mem: None,
            runs_per_task: 1,
            extra: Vec::new(),
        }
    }
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, default)]
pub struct RawCost {
    pub spring_updates_per_s: f64,
}

impl Default for RawCost {
    fn default() -> Self {
        RawCost {
            spring_updates_per_s: super::spec::DEFAULT_RATE,
        }
    }
}
