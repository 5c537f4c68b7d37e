//! Resuming a stopped run into its own recording: which checkpoint to take
//! (and which recordings to refuse), and the recording continued from it.
//!
//! The recording is rebuilt rather than edited in place: a fresh file is laid
//! out beside it, the frames, events and response rows up to the checkpoint
//! are copied into it with the checkpoints it holds, and the run goes on
//! writing there; whatever the stopped run wrote after its checkpoint is left
//! behind. The old file is never touched until the copy is complete, so a
//! resume that fails loses nothing, and a file killed in the middle of a
//! write (which HDF5 will not open for writing again) resumes like any other.

use std::path::{Path, PathBuf};

use hdf5::{Dataset, File, H5Type, OpenMode};
use ndarray::IxDyn;

use super::checkpoint::{self, Checkpoint, SavedCheckpoint};
use super::layout as l;
use super::target::{self, Overwrite};
use super::writer::{FileWriter, Recorder, put_rows, sink_error, target_error};
use super::{Recording, RecordingHeader, RunStatus, SinkError};

/// Why a recording cannot be resumed.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    #[error("{0}")]
    Open(#[from] super::RecordingError),
    #[error(
        "{}: the run is complete; there is nothing to resume (run the scene again to \
         make a new recording)",
        path.display()
    )]
    Completed { path: PathBuf },
    #[error(
        "{}: the run ended in a non-finite state ({message}); resuming would meet it \
         again: fix the scene and run it anew",
        path.display()
    )]
    NonFinite { path: PathBuf, message: String },
    #[error(
        "{}: has no checkpoint to resume from (it was recorded without checkpoints, \
         by an older rubble, or stopped before its first one)",
        path.display()
    )]
    NoCheckpoint { path: PathBuf },
    #[error(
        "{}: was recorded from another scene, or with other ground-motion records \
         (scene SHA-256 {recorded}, this scene {now}); resume it with the scene and \
         records it was made from",
        path.display()
    )]
    OtherScene {
        path: PathBuf,
        recorded: String,
        now: String,
    },
    #[error("{}: its checkpoint is corrupt: {why}", path.display())]
    Corrupt { path: PathBuf, why: String },
}

fn hex(bytes: &[u8; 32]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The latest sound checkpoint of the recording at `path`, for a run of the
/// scene with hash `scene` (`Simulation::scene_sha256`), with a note for
/// each newer checkpoint passed over as damaged. Refuses a complete run, a
/// non-finite one, a recording of another scene and one without checkpoints.
pub fn latest_checkpoint(
    path: &Path,
    scene: &[u8; 32],
) -> Result<(SavedCheckpoint, Vec<String>), ResumeError> {
    let rec = Recording::open(path)?;
    let path = path.to_path_buf();
    match rec.summary().map(|s| s.status) {
        Some(RunStatus::Completed) => return Err(ResumeError::Completed { path }),
        Some(RunStatus::NonFinite { message }) => {
            return Err(ResumeError::NonFinite { path, message });
        }
        _ => {}
    }
    let corrupt = |why: String| ResumeError::Corrupt {
        path: path.clone(),
        why,
    };
    let sets = checkpoint::open(rec.file())
        .map_err(|e| corrupt(e.to_string()))?
        .ok_or_else(|| ResumeError::NoCheckpoint { path: path.clone() })?;
    let mut found = Vec::new();
    let mut damaged = Vec::new();
    for k in 0..checkpoint::SLOTS.len() {
        match sets.read(k).map_err(|e| corrupt(e.to_string()))? {
            Ok(Some(c)) => found.push(c),
            Ok(None) => {}
            Err(why) => damaged.push(why),
        }
    }
    let recorded = sets.scene_sha256().map_err(|e| corrupt(e.to_string()))?;
    if (!found.is_empty() || !damaged.is_empty()) && recorded != *scene {
        return Err(ResumeError::OtherScene {
            path,
            recorded: hex(&recorded),
            now: hex(scene),
        });
    }
    let frames = rec.frame_count() as u64;
    found.retain(|c| {
        let fits = c.rows.frames <= frames;
        if !fits {
            damaged.push(format!(
                "slot {} counts {} frames, the recording holds {frames}",
                checkpoint::SLOTS[c.slot],
                c.rows.frames
            ));
        }
        fits
    });
    let Some(best) = found.into_iter().max_by_key(|c| (c.step, c.rows.frames)) else {
        return Err(if damaged.is_empty() {
            ResumeError::NoCheckpoint { path }
        } else {
            corrupt(damaged.join("; "))
        });
    };
    let notes = damaged
        .into_iter()
        .map(|why| format!("passed over a damaged checkpoint: {why}"))
        .collect();
    Ok((best, notes))
}

/// Where a run resumed from `source` writes and where it ends up: the
/// recording's own name (the target), and the temporary name it is written
/// under meanwhile.
pub fn resume_target(source: &Path) -> PathBuf {
    let name = source
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let base = match source.extension() {
        Some(ext) => {
            let ext = ext.to_string_lossy();
            name.strip_suffix(&format!(".partial.{ext}"))
                .map(|s| format!("{s}.{ext}"))
        }
        None => name.strip_suffix(".partial").map(str::to_string),
    };
    if let Some(base) = base {
        let target = source.with_file_name(base);
        if target::partial_path(&target) == source {
            return target;
        }
    }
    source.to_path_buf()
}

/// Copies the first `rows` rows of `name` in `src` to `dst`, a few MiB at a time.
fn copy_rows<T: H5Type + Clone>(
    src: &File,
    name: &str,
    dst: &Dataset,
    rows: usize,
) -> hdf5::Result<()> {
    let ds = src.dataset(name)?;
    let shape = ds.shape();
    if shape.first().copied().unwrap_or(0) < rows {
        return Err(format!("{name} holds {} rows, {rows} needed", shape[0]).into());
    }
    let per_row: usize = shape[1..].iter().product::<usize>().max(1);
    let batch = ((4usize << 20) / (per_row * std::mem::size_of::<T>())).max(1);
    let mut at = 0;
    while at < rows {
        let end = rows.min(at + batch);
        let data = match shape.len() {
            1 => ds.read_slice::<T, _, IxDyn>(at..end)?,
            2 => ds.read_slice::<T, _, IxDyn>((at..end, ..))?,
            _ => ds.read_slice::<T, _, IxDyn>((at..end, .., ..))?,
        };
        let mut rows_shape = shape.clone();
        rows_shape[0] = end - at;
        let flat: Vec<T> = data.iter().cloned().collect();
        put_rows(dst, at, &rows_shape, &flat)?;
        at = end;
    }
    Ok(())
}

/// Copies what the recording `src` held at checkpoint `c` into `w`: frames,
/// events and response rows up to it, and every sound checkpoint not later.
fn copy_into(src: &File, w: &mut FileWriter, c: &SavedCheckpoint) -> hdf5::Result<()> {
    let (f, e, r) = (
        c.rows.frames as usize,
        c.rows.events as usize,
        c.rows.responses as usize,
    );
    let s = &w.sets;
    copy_rows::<f64>(src, l::FRAME_TIME, &s.time, f)?;
    copy_rows::<f64>(src, l::FRAME_POSITIONS, &s.positions, f)?;
    copy_rows::<f64>(src, l::FRAME_ORIENTATIONS, &s.orientations, f)?;
    copy_rows::<f64>(src, l::FRAME_VELOCITIES, &s.velocities, f)?;
    copy_rows::<f32>(src, l::FRAME_BLOCK_DAMAGE, &s.block_damage, f)?;
    copy_rows::<u8>(src, l::FRAME_BLOCK_STATE, &s.block_state, f)?;
    copy_rows::<u8>(src, l::FRAME_SPRING_STATES, &s.spring_states, f)?;
    copy_rows::<f64>(src, l::FRAME_ENERGIES, &s.energies, f)?;
    copy_rows::<u32>(src, l::FRAME_COUNTERS, &s.counters, f)?;
    copy_rows::<f64>(src, l::FRAME_BALANCE_ERROR, &s.balance_error, f)?;
    copy_rows::<f64>(src, l::EVENT_TIME, &s.event_time, e)?;
    copy_rows::<u8>(src, l::EVENT_CAUSE, &s.event_cause, e)?;
    copy_rows::<u32>(src, l::EVENT_INTERFACE, &s.event_interface, e)?;
    copy_rows::<u32>(src, l::EVENT_SPRING, &s.event_spring, e)?;
    for (name, ds) in s.response.named() {
        copy_rows::<f64>(src, name, ds, r)?;
    }
    if let Some(saved) = checkpoint::open(src)? {
        for k in 0..checkpoint::SLOTS.len() {
            let Ok(Some(old)) = saved.read(k)? else {
                continue;
            };
            // The periodic checkpoints up to the one resumed from, and that one.
            if k == c.slot || (k != checkpoint::LAST && old.step <= c.step) {
                let again = Checkpoint {
                    slot: k,
                    time: old.time,
                    step: old.step,
                    state: old.state,
                    wall: old.wall,
                    scene_sha256: old.scene_sha256,
                };
                s.checkpoint.write(&w.file, &again, old.rows)?;
            }
        }
    }
    w.frames = f;
    w.events = e;
    w.responses = r;
    w.file.flush()
}

impl Recorder {
    /// Continues the recording at `source` from its checkpoint `c` (found by
    /// [`latest_checkpoint`]): the recording up to it is copied into a new
    /// file under the temporary name of its target ([`resume_target`]), and
    /// frames go on from there. `finish` moves it onto the target, replacing
    /// the stopped recording when that was the target itself. A temporary file
    /// of another run in the way is refused unless `overwrite` allows it.
    pub fn resume(
        source: &Path,
        header: &RecordingHeader,
        c: &SavedCheckpoint,
        overwrite: Overwrite,
    ) -> Result<Recorder, SinkError> {
        let target = resume_target(source);
        let partial = target::partial_path(&target);
        if partial != source && partial.symlink_metadata().is_ok() {
            if overwrite == Overwrite::Refuse {
                return Err(target_error(
                    &target,
                    target::TargetError::PartialExists {
                        partial,
                        target: target.clone(),
                    },
                ));
            }
            std::fs::remove_file(&partial).map_err(|e| {
                sink_error(&partial, format!("cannot remove the leftover file: {e}"))
            })?;
        }
        let copy = partial.with_file_name(format!(
            "{}.resume",
            partial
                .file_name()
                .map_or_else(|| "recording".into(), |n| n.to_string_lossy().into_owned())
        ));
        if copy.symlink_metadata().is_ok() {
            return Err(sink_error(
                &copy,
                "exists: another resume of this recording is under way, or one was killed \
                 (remove it and try again)"
                    .into(),
            ));
        }
        let mut writer = FileWriter::create(&copy, header)?;
        let copied = File::open_as(source, OpenMode::ReadSWMR)
            .and_then(|src| copy_into(&src, &mut writer, c));
        if let Err(e) = copied {
            drop(writer);
            // This call made the copy: leave nothing half-made behind.
            let _ = std::fs::remove_file(&copy);
            return Err(sink_error(
                source,
                format!(
                    "cannot copy the recording up to its checkpoint: {}",
                    super::write_error::describe(&e)
                ),
            ));
        }
        if let Err(e) = std::fs::rename(&copy, &partial) {
            drop(writer);
            let _ = std::fs::remove_file(&copy);
            return Err(sink_error(
                &partial,
                format!("cannot move the resumed recording into place: {e}"),
            ));
        }
        // The stopped recording at the target is this one's past: replaced.
        let overwrite = if target == source {
            Overwrite::Replace
        } else {
            overwrite
        };
        Recorder::start(&target, partial, overwrite, header, writer)
    }
}
