//! The HDF5 recorder: a [`FrameSink`] that writes a recording on its own thread,
//! in SWMR mode so that another process can follow the run (docs/recording-format.md).
//!
//! The simulation hands frames to a bounded queue and waits on the disk only when
//! the queue is full. The writer thread appends each frame as it arrives and
//! commits whenever the queue runs dry, or at least every [`COMMIT_INTERVAL`]: it
//! flushes the frame data, then extends `frames/time` (the frame count a reader
//! trusts), then flushes again. A frame committed survives the process being
//! killed.
//!
//! The file is written under its temporary name ([`super::target`]) and moved
//! onto the path asked for when the run's summary is in: a recording at its
//! final name is always complete.

use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, Sender};
use hdf5::file::LibraryVersion;
use hdf5::{Dataset, File, H5Type};
use ndarray::ArrayViewD;

use super::checkpoint::{Checkpoint, Rows};
use super::layout::{self, GrowingDatasets, MessageString, NameString};
use super::response::ResponseSample;
use super::target::{self, Overwrite};
use super::{Event, Frame, FrameSink, RecordingHeader, RunStatus, RunSummary, SinkError};

/// Longest time frames wait in the writer before they are committed while the
/// simulation keeps the queue busy.
pub const COMMIT_INTERVAL: Duration = Duration::from_millis(200);
/// Memory the queue may hold; its capacity in frames follows from the frame size.
const QUEUE_BYTES: usize = 256 << 20;

enum Command {
    Frame(Box<Frame>),
    Events(Vec<Event>),
    Response(Box<ResponseSample>),
    /// Commit, then write the checkpoint.
    Checkpoint(Box<Checkpoint>),
    /// Commit, then answer.
    Sync(Sender<()>),
    LoadStages(Vec<super::LoadStageRecord>),
    Finish(Box<RunSummary>),
}

/// Writes a run to an HDF5 recording. Create it with [`Recorder::create`], feed
/// it through [`FrameSink`]; dropping it without `finish` (a panic, an error
/// path) still commits and closes everything sent so far.
pub struct Recorder {
    path: PathBuf,
    /// Where the file is written until it is complete.
    partial: PathBuf,
    overwrite: Overwrite,
    blocks: usize,
    springs: usize,
    tx: Option<Sender<Command>>,
    thread: Option<JoinHandle<Result<(), SinkError>>>,
    /// Why the writer stopped, repeated to every later call.
    failure: Option<(String, String)>,
    /// The temporary file as created, so that `finish` never moves another
    /// run's file that took its name.
    identity: Option<target::FileIdentity>,
}

impl Recorder {
    /// Starts a recording to `path`, which must not exist yet: see
    /// [`Recorder::create_with`].
    pub fn create(path: &Path, header: &RecordingHeader) -> Result<Recorder, SinkError> {
        Self::create_with(path, header, Overwrite::Refuse)
    }

    /// Creates the recording under its temporary name beside `path`, writes the
    /// header and the static model, lays out every dataset the run will fill,
    /// starts SWMR writing and the writer thread. `finish` moves it onto `path`
    /// (replacing an existing file only under [`Overwrite::Replace`]); a
    /// recorder dropped without `finish` leaves it under the temporary name.
    pub fn create_with(
        path: &Path,
        header: &RecordingHeader,
        overwrite: Overwrite,
    ) -> Result<Recorder, SinkError> {
        let error = |message: String| sink_error(path, message);
        if !hdf5::filters::deflate_available() {
            return Err(error(
                "the HDF5 library has no deflate (zlib) filter; install an HDF5 built with \
                 zlib (Debian: libhdf5-dev)"
                    .into(),
            ));
        }
        let model = &header.model;
        if model.initial_positions.len() != model.blocks.len() {
            return Err(error(format!(
                "the model has {} blocks but {} initial positions",
                model.blocks.len(),
                model.initial_positions.len()
            )));
        }
        target::prepare(path, overwrite).map_err(|e| target_error(path, e))?;
        let partial = target::partial_path(path);
        let writer = FileWriter::create(&partial, header)?;
        Self::start(path, partial, overwrite, header, writer)
    }

    /// Starts the writer thread on `writer`, the file at `partial` that
    /// `finish` moves onto `path`.
    pub(super) fn start(
        path: &Path,
        partial: PathBuf,
        overwrite: Overwrite,
        header: &RecordingHeader,
        writer: FileWriter,
    ) -> Result<Recorder, SinkError> {
        let error = |message: String| sink_error(path, message);
        let model = &header.model;
        let identity = target::identity(&partial);
        let blocks = model.blocks.len();
        let springs = model.springs.len();
        let frame_bytes = blocks * (3 * 8 + 4 * 8 + 3 * 8 + 4 + 1) + springs + 128;
        let capacity = (QUEUE_BYTES / frame_bytes).clamp(8, 4096);
        let (tx, rx) = crossbeam_channel::bounded(capacity);
        let thread = std::thread::Builder::new()
            .name("recorder".into())
            .spawn(move || writer.run(rx))
            .map_err(|e| error(format!("cannot start the writer thread: {e}")))?;
        Ok(Recorder {
            path: path.to_path_buf(),
            partial,
            overwrite,
            blocks,
            springs,
            tx: Some(tx),
            thread: Some(thread),
            failure: None,
            identity,
        })
    }

    /// The path asked for, where the recording is once finished.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Where the recording is while it is written (and stays if unfinished).
    pub fn partial_path(&self) -> &Path {
        &self.partial
    }

    /// Waits until everything sent so far is committed: on disk and visible to
    /// readers, and kept if the process dies now.
    pub fn sync(&mut self) -> Result<(), SinkError> {
        let (tx, rx) = crossbeam_channel::bounded(1);
        self.send(Command::Sync(tx))?;
        if rx.recv().is_ok() {
            return Ok(());
        }
        Err(self
            .join_writer()
            .err()
            .unwrap_or_else(|| sink_error(&self.path, "the writer thread stopped early".into())))
    }

    fn send(&mut self, command: Command) -> Result<(), SinkError> {
        let Some(tx) = &self.tx else {
            return Err(match &self.failure {
                Some((path, message)) => SinkError::Recording {
                    path: path.clone(),
                    message: message.clone(),
                },
                None => sink_error(&self.path, "the recording is closed".into()),
            });
        };
        if tx.send(command).is_ok() {
            return Ok(());
        }
        // The writer hung up: it failed; report why.
        Err(self
            .join_writer()
            .err()
            .unwrap_or_else(|| sink_error(&self.path, "the writer thread stopped early".into())))
    }

    /// Closes the queue and waits until the writer has committed and closed the file.
    fn join_writer(&mut self) -> Result<(), SinkError> {
        self.tx = None;
        let result = match self.thread.take().map(JoinHandle::join) {
            None | Some(Ok(Ok(()))) => Ok(()),
            Some(Ok(Err(e))) => Err(e),
            Some(Err(_)) => Err(sink_error(&self.path, "the writer thread panicked".into())),
        };
        if let Err(SinkError::Recording { path, message }) = &result {
            self.failure
                .get_or_insert_with(|| (path.clone(), message.clone()));
        }
        result
    }

    fn check_frame(&self, frame: &Frame) -> Result<(), SinkError> {
        let per_block = [
            ("positions", frame.positions.len()),
            ("orientations", frame.orientations.len()),
            ("velocities", frame.velocities.len()),
            ("block_damage", frame.block_damage.len()),
            ("block_state", frame.block_state.len()),
        ];
        for (name, len) in per_block {
            if len != self.blocks {
                return Err(sink_error(
                    &self.path,
                    format!(
                        "frame at t = {} s has {len} {name}, the model has {} blocks",
                        frame.time, self.blocks
                    ),
                ));
            }
        }
        if frame.spring_states.len() != self.springs {
            return Err(sink_error(
                &self.path,
                format!(
                    "frame at t = {} s has {} spring states, the model has {} springs",
                    frame.time,
                    frame.spring_states.len(),
                    self.springs
                ),
            ));
        }
        Ok(())
    }
}

impl FrameSink for Recorder {
    fn frame(&mut self, frame: Frame) -> Result<(), SinkError> {
        self.check_frame(&frame)?;
        self.send(Command::Frame(Box::new(frame)))
    }

    fn events(&mut self, events: &[Event]) -> Result<(), SinkError> {
        if events.is_empty() {
            return Ok(());
        }
        self.send(Command::Events(events.to_vec()))
    }

    fn response(&mut self, sample: &ResponseSample) -> Result<(), SinkError> {
        self.send(Command::Response(Box::new(sample.clone())))
    }

    fn checkpoint(&mut self, checkpoint: &Checkpoint) -> Result<(), SinkError> {
        self.send(Command::Checkpoint(Box::new(checkpoint.clone())))
    }

    fn load_stages(&mut self, stages: &[super::LoadStageRecord]) -> Result<(), SinkError> {
        self.send(Command::LoadStages(stages.to_vec()))
    }

    fn finish(mut self: Box<Self>, summary: &RunSummary) -> Result<(), SinkError> {
        self.send(Command::Finish(Box::new(summary.clone())))?;
        self.join_writer()?;
        if target::identity(&self.partial) != self.identity {
            return Err(sink_error(
                &self.path,
                format!(
                    "{} was discarded or replaced by another run writing the same path \
                     (with --force) while this one ran; this run's recording is lost",
                    self.partial.display()
                ),
            ));
        }
        target::commit(&self.partial, &self.path, self.overwrite).map_err(|e| {
            sink_error(
                &self.path,
                format!(
                    "the recording is complete in {} but was not moved into place: {e}",
                    self.partial.display()
                ),
            )
        })
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        // Errors cannot be reported from here; what was sent is committed if it can be.
        let _ = self.join_writer();
    }
}

pub(super) fn target_error(path: &Path, e: target::TargetError) -> SinkError {
    SinkError::Recording {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

pub(super) fn sink_error(path: &Path, message: String) -> SinkError {
    SinkError::Recording {
        path: path.display().to_string(),
        message,
    }
}

/// The open file and where the next rows go; owned by the writer thread.
pub(super) struct FileWriter {
    path: PathBuf,
    pub(super) file: File,
    pub(super) sets: GrowingDatasets,
    /// Rows in the per-frame datasets other than `frames/time`.
    pub(super) frames: usize,
    /// Times of frames written but not yet committed.
    pending_times: Vec<f64>,
    /// Rows in the event datasets other than `events/time`.
    pub(super) events: usize,
    pending_event_times: Vec<f64>,
    /// Rows in the response datasets.
    pub(super) responses: usize,
}

impl FileWriter {
    /// Creates `path`, which must not exist: a file already there is never
    /// touched. Once created, a failure to lay it out removes it again.
    pub(super) fn create(path: &Path, header: &RecordingHeader) -> Result<FileWriter, SinkError> {
        let file = File::with_options()
            .with_fapl(|p| p.libver_bounds(LibraryVersion::V110, LibraryVersion::V110))
            .create_excl(path)
            .map_err(|e| sink_error(path, super::write_error::describe(&e)))?;
        let laid_out = layout::create_layout(&file, header).and_then(|sets| {
            file.flush()?;
            file.start_swmr()?;
            Ok(sets)
        });
        let sets = match laid_out {
            Ok(sets) => sets,
            Err(e) => {
                let message = super::write_error::describe(&e);
                drop(file);
                // This call created the file: leave no half-made one behind.
                let _ = std::fs::remove_file(path);
                return Err(sink_error(path, message));
            }
        };
        Ok(FileWriter {
            path: path.to_path_buf(),
            file,
            sets,
            frames: 0,
            pending_times: Vec::new(),
            events: 0,
            pending_event_times: Vec::new(),
            responses: 0,
        })
    }

    fn run(mut self, rx: Receiver<Command>) -> Result<(), SinkError> {
        let result = self.serve(&rx);
        // Commit and close whatever happened; the first error wins.
        let closed = self.close();
        result.and(closed)
    }

    fn serve(&mut self, rx: &Receiver<Command>) -> Result<(), SinkError> {
        // `recv` fails once the Recorder is dropped: commit and close.
        while let Ok(first) = rx.recv() {
            let batch_start = Instant::now();
            let mut next = Some(first);
            while let Some(command) = next.take() {
                match command {
                    Command::Frame(frame) => self.append_frame(&frame),
                    Command::Events(events) => self.append_events(&events),
                    Command::Response(r) => {
                        self.sets.response.append(self.responses, &r).map(|()| {
                            self.responses += 1;
                        })
                    }
                    Command::Checkpoint(c) => self.commit().and_then(|()| {
                        let rows = Rows {
                            frames: self.frames as u64,
                            events: self.events as u64,
                            responses: self.responses as u64,
                        };
                        self.sets.checkpoint.write(&self.file, &c, rows)
                    }),
                    // On failure `done` drops unanswered and `sync` reports the error.
                    Command::Sync(done) => self.commit().map(|()| {
                        let _ = done.send(());
                    }),
                    Command::LoadStages(stages) => self.sets.load_stages.write(&stages),
                    Command::Finish(summary) => {
                        self.commit().map_err(|e| self.error(e))?;
                        return self.write_summary(&summary);
                    }
                }
                .map_err(|e| self.error(e))?;
                if batch_start.elapsed() < COMMIT_INTERVAL {
                    next = rx.try_recv().ok();
                }
            }
            self.commit().map_err(|e| self.error(e))?;
        }
        Ok(())
    }

    fn error(&self, e: hdf5::Error) -> SinkError {
        sink_error(&self.path, super::write_error::describe(&e))
    }

    fn append_frame(&mut self, f: &Frame) -> hdf5::Result<()> {
        let n = self.frames;
        let s = &self.sets;
        let blocks = f.positions.len();
        let springs = f.spring_states.len();
        put_rows(&s.positions, n, &[1, blocks, 3], f.positions.as_flattened())?;
        put_rows(
            &s.orientations,
            n,
            &[1, blocks, 4],
            f.orientations.as_flattened(),
        )?;
        put_rows(
            &s.velocities,
            n,
            &[1, blocks, 3],
            f.velocities.as_flattened(),
        )?;
        put_rows(&s.block_damage, n, &[1, blocks], &f.block_damage)?;
        put_rows(&s.block_state, n, &[1, blocks], &f.block_state)?;
        put_rows(&s.spring_states, n, &[1, springs], &f.spring_states)?;
        put_rows(&s.energies, n, &[1, 8], &f.energies.to_array())?;
        let c = f.counters;
        let counters = [c.broken_springs, c.separations, c.contacts];
        put_rows(&s.counters, n, &[1, 3], &counters)?;
        put_rows(&s.balance_error, n, &[1], &[f.balance_error])?;
        self.frames += 1;
        self.pending_times.push(f.time);
        Ok(())
    }

    fn append_events(&mut self, events: &[Event]) -> hdf5::Result<()> {
        let n = self.events;
        let k = events.len();
        let s = &self.sets;
        let cause: Vec<u8> = events.iter().map(|e| e.cause as u8).collect();
        put_rows(&s.event_cause, n, &[k], &cause)?;
        let interface: Vec<u32> = events.iter().map(|e| e.interface).collect();
        put_rows(&s.event_interface, n, &[k], &interface)?;
        let spring: Vec<u32> = events.iter().map(|e| e.spring).collect();
        put_rows(&s.event_spring, n, &[k], &spring)?;
        self.events += k;
        self.pending_event_times
            .extend(events.iter().map(|e| e.time));
        Ok(())
    }

    /// Makes the pending frames and events visible: data first, counts second.
    fn commit(&mut self) -> hdf5::Result<()> {
        if self.pending_times.is_empty() && self.pending_event_times.is_empty() {
            return Ok(());
        }
        self.file.flush()?;
        let times = std::mem::take(&mut self.pending_times);
        let at = self.frames - times.len();
        put_rows(&self.sets.time, at, &[times.len()], &times)?;
        let times = std::mem::take(&mut self.pending_event_times);
        let at = self.events - times.len();
        put_rows(&self.sets.event_time, at, &[times.len()], &times)?;
        self.file.flush()
    }

    fn write_summary(&mut self, summary: &RunSummary) -> Result<(), SinkError> {
        self.put_summary(summary).map_err(|e| self.error(e))
    }

    fn put_summary(&mut self, r: &RunSummary) -> hdf5::Result<()> {
        let s = &self.sets.summary;
        let (status, message, interrupted_at) = match &r.status {
            RunStatus::Completed => (layout::STATUS_COMPLETED, "", f64::NAN),
            RunStatus::Interrupted { time } => (layout::STATUS_INTERRUPTED, "", *time),
            RunStatus::NonFinite { message } => {
                (layout::STATUS_NON_FINITE, message.as_str(), f64::NAN)
            }
            RunStatus::RecordingFailed { message } => {
                (layout::STATUS_RECORDING_FAILED, message.as_str(), f64::NAN)
            }
        };
        let message: MessageString = layout::fixed_string(message);
        put_rows(&s.message, 0, &[1], &[message])?;
        put_rows(&s.interrupted_at, 0, &[1], &[interrupted_at])?;
        put_rows(&s.steps, 0, &[1], &[r.steps])?;
        put_rows(&s.wall_seconds, 0, &[1], &[r.wall_seconds])?;
        put_rows(&s.time_step, 0, &[1], &[r.time_step])?;
        put_rows(&s.end_time, 0, &[1], &[r.end_time])?;
        put_rows(&s.broken_springs, 0, &[1], &[r.broken_springs])?;
        put_rows(&s.separations, 0, &[1], &[r.separations])?;
        put_rows(&s.energy_error, 0, &[1], &[r.energy_error])?;
        let k = r.stages.len();
        let names: Vec<NameString> = r
            .stages
            .iter()
            .map(|t| layout::fixed_string(&t.name))
            .collect();
        put_rows(&s.stage_name, 0, &[k], &names)?;
        let seconds: Vec<f64> = r.stages.iter().map(|t| t.seconds).collect();
        put_rows(&s.stage_seconds, 0, &[k], &seconds)?;
        let calls: Vec<u64> = r.stages.iter().map(|t| t.calls).collect();
        put_rows(&s.stage_calls, 0, &[k], &calls)?;
        let k = r.metrics.len();
        let names: Vec<NameString> = r
            .metrics
            .iter()
            .map(|(n, _)| layout::fixed_string(n))
            .collect();
        put_rows(&s.metric_name, 0, &[k], &names)?;
        let values: Vec<f64> = r.metrics.iter().map(|(_, v)| *v).collect();
        put_rows(&s.metric_value, 0, &[k], &values)?;
        if let Some(d) = &r.debris {
            let grid = [d.origin[0], d.origin[1], d.cell, d.nx as f64, d.ny as f64];
            put_rows(&s.debris_grid, 0, &[1, 5], &grid)?;
            put_rows(&s.debris_heights, 0, &[d.heights.len()], &d.heights)?;
            put_rows(
                &s.debris_mass,
                0,
                &[d.mass_by_distance.len()],
                &d.mass_by_distance,
            )?;
        }
        // The status row marks the summary complete, so it goes last.
        self.file.flush()?;
        let status: NameString = layout::fixed_string(status);
        put_rows(&s.status, 0, &[1], &[status])?;
        self.file.flush()
    }

    /// Commits and closes the file; every handle goes with it.
    fn close(mut self) -> Result<(), SinkError> {
        let committed = self.commit().map_err(|e| self.error(e));
        let FileWriter {
            path, file, sets, ..
        } = self;
        drop(sets);
        let closed = file
            .close()
            .map_err(|e| sink_error(&path, super::write_error::describe(&e)));
        committed.and(closed)
    }
}

/// Extends `ds` along its first axis to `at + shape[0]` rows and writes `data`
/// (row-major, of `shape`) there.
pub(super) fn put_rows<T: H5Type>(
    ds: &Dataset,
    at: usize,
    shape: &[usize],
    data: &[T],
) -> hdf5::Result<()> {
    let mut extent = ds.shape();
    extent[0] = at + shape[0];
    extent[1..].copy_from_slice(&shape[1..]);
    ds.resize(extent)?;
    let view = ArrayViewD::from_shape(shape, data).map_err(|e| hdf5::Error::from(e.to_string()))?;
    let rows = at..at + shape[0];
    match shape.len() {
        1 => ds.write_slice(view, rows),
        2 => ds.write_slice(view, (rows, ..)),
        _ => ds.write_slice(view, (rows, .., ..)),
    }
}
