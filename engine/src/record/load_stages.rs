//! The load stages a run went through (group `load_stages/` of a recording,
//! docs/recording-format.md): each stage's name, start and end time and why
//! it ended. Written once, with the summary, for every stage the run reached
//! (the last one ends where the run did); a scene without stages leaves the
//! group empty.

use hdf5::{Dataset, File, Group};

use super::layout::{NameString, fixed_string, growing_plain, text, write_units};

/// Why a load stage ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EndReason {
    /// Its `duration_s` was over.
    Duration,
    /// The kinetic energy fell below the stage's threshold (or fraction of
    /// its peak): static equilibrium.
    Kinetic,
    /// The roof drift reached the stage's `drift`.
    Drift,
    /// A storey or the roof came down.
    Collapse,
    /// The run reached its end time during the stage.
    EndTime,
    /// The run stopped during the stage (interrupted, or a failure).
    Stopped,
}

impl EndReason {
    pub const ALL: [EndReason; 6] = [
        EndReason::Duration,
        EndReason::Kinetic,
        EndReason::Drift,
        EndReason::Collapse,
        EndReason::EndTime,
        EndReason::Stopped,
    ];

    /// The name written in the recording and printed in summaries.
    pub fn name(self) -> &'static str {
        match self {
            EndReason::Duration => "duration",
            EndReason::Kinetic => "kinetic energy",
            EndReason::Drift => "drift",
            EndReason::Collapse => "collapse",
            EndReason::EndTime => "end time",
            EndReason::Stopped => "stopped",
        }
    }

    /// Why the stage ended, in words.
    pub fn describe(self) -> &'static str {
        match self {
            EndReason::Duration => "its duration was over",
            EndReason::Kinetic => "the kinetic energy fell below its limit (at rest)",
            EndReason::Drift => "the roof drift was reached",
            EndReason::Collapse => "the frame collapsed",
            EndReason::EndTime => "the run reached its end time",
            EndReason::Stopped => "the run stopped",
        }
    }

    pub fn from_name(name: &str) -> Option<EndReason> {
        EndReason::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// One load stage as the run went through it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadStageRecord {
    pub name: String,
    /// \[s\]
    pub start: f64,
    /// \[s\]
    pub end: f64,
    pub reason: EndReason,
}

/// One line for summaries: name, start and end, how long, why it ended.
impl std::fmt::Display for LoadStageRecord {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: t = {:.4} .. {:.4} s ({:.4} s), ended: {}",
            self.name,
            self.start,
            self.end,
            self.end - self.start,
            self.reason.describe()
        )
    }
}

pub const GROUP: &str = "load_stages";
pub const NAME: &str = "load_stages/name";
pub const START: &str = "load_stages/start";
pub const END: &str = "load_stages/end";
pub const REASON: &str = "load_stages/end_reason";

/// Handles of the (empty until the run ends) load-stage datasets.
pub struct LoadStageDatasets {
    name: Dataset,
    start: Dataset,
    end: Dataset,
    reason: Dataset,
}

/// Creates the group and its empty datasets.
pub fn create(file: &File) -> hdf5::Result<LoadStageDatasets> {
    let g: Group = file.create_group(GROUP)?;
    let start = growing_plain::<f64>(&g, "start", &[])?;
    write_units(&start, "s")?;
    let end = growing_plain::<f64>(&g, "end", &[])?;
    write_units(&end, "s")?;
    Ok(LoadStageDatasets {
        name: growing_plain::<NameString>(&g, "name", &[])?,
        start,
        end,
        reason: growing_plain::<NameString>(&g, "end_reason", &[])?,
    })
}

impl LoadStageDatasets {
    /// Writes `stages` as the whole list.
    pub fn write(&self, stages: &[LoadStageRecord]) -> hdf5::Result<()> {
        use super::writer::put_rows;
        let k = stages.len();
        let names: Vec<NameString> = stages.iter().map(|s| fixed_string(&s.name)).collect();
        put_rows(&self.name, 0, &[k], &names)?;
        let start: Vec<f64> = stages.iter().map(|s| s.start).collect();
        put_rows(&self.start, 0, &[k], &start)?;
        let end: Vec<f64> = stages.iter().map(|s| s.end).collect();
        put_rows(&self.end, 0, &[k], &end)?;
        let reason: Vec<NameString> = stages
            .iter()
            .map(|s| fixed_string(s.reason.name()))
            .collect();
        put_rows(&self.reason, 0, &[k], &reason)
    }
}

/// The load stages of a recording; none in one without the group (a scene
/// without stages, or a recording from before them).
pub fn read(file: &File) -> Result<Vec<LoadStageRecord>, String> {
    if file.group(GROUP).is_err() {
        return Ok(Vec::new());
    }
    let all = |name: &str| -> Result<Dataset, String> {
        let ds = file
            .dataset(name)
            .map_err(|e| format!("dataset `{name}`: {e}"))?;
        let _ = ds.refresh();
        Ok(ds)
    };
    let floats = |name: &str| -> Result<Vec<f64>, String> {
        all(name)?
            .read_raw()
            .map_err(|e| format!("dataset `{name}`: {e}"))
    };
    let strings = |name: &str| -> Result<Vec<NameString>, String> {
        all(name)?
            .read_raw()
            .map_err(|e| format!("dataset `{name}`: {e}"))
    };
    let (names, start, end, reasons) = (
        strings(NAME)?,
        floats(START)?,
        floats(END)?,
        strings(REASON)?,
    );
    if [start.len(), end.len(), reasons.len()]
        .iter()
        .any(|&n| n != names.len())
    {
        return Err(format!(
            "the load_stages datasets differ in length ({}, {}, {}, {})",
            names.len(),
            start.len(),
            end.len(),
            reasons.len()
        ));
    }
    names
        .iter()
        .zip(start)
        .zip(end)
        .zip(reasons)
        .map(|(((name, start), end), reason)| {
            let reason = text(reason.as_bytes());
            let reason = EndReason::from_name(&reason)
                .ok_or_else(|| format!("unknown end reason \"{reason}\""))?;
            Ok(LoadStageRecord {
                name: text(name.as_bytes()),
                start,
                end,
                reason,
            })
        })
        .collect()
}
