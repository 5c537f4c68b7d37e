//! Reads a recording (docs/recording-format.md): the header at open, any frame on
//! demand by a hyperslab of that frame alone, and the events and summary.
//! [`Recording::open_follow`] reads a file while its run is still writing it
//! (HDF5 SWMR); [`Recording::refresh`] picks up what was committed since.

use std::path::{Path, PathBuf};

use hdf5::file::OpenMode;
use hdf5::types::VarLenUnicode;
use hdf5::{Dataset, File, H5Type};
use ndarray::IxDyn;

use super::layout::{self as l, MessageString, NameString};
use super::{
    BlockRecord, Counters, DebrisGrid, Energies, Event, EventCause, Frame, InterfaceRecord,
};
use super::{MemberKind, MemberRecord, ModelRecord, RecordingHeader, RunStatus, RunSummary};
use super::{SpringKind, SpringRecord, StageTiming};

/// Why a recording cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    #[error("{}: no such file", path.display())]
    NotFound { path: PathBuf },
    #[error(
        "{}: no such file yet: a run writing it keeps it as {} until it ends \
         (open that to see what it holds so far)",
        path.display(),
        partial.display()
    )]
    Unfinished { path: PathBuf, partial: PathBuf },
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not an HDF5 file", path.display())]
    NotHdf5 { path: PathBuf },
    #[error("{}: an HDF5 file but not a rubble recording ({found})", path.display())]
    NotRubble { path: PathBuf, found: String },
    #[error(
        "{}: recording format version {found}; this build of rubble reads version {supported}",
        path.display()
    )]
    Version {
        path: PathBuf,
        found: i64,
        supported: u32,
    },
    #[error("{}: malformed recording: {what}", path.display())]
    Malformed { path: PathBuf, what: String },
    #[error("{}: frame {index} does not exist (the recording holds {count})", path.display())]
    FrameOutOfRange {
        path: PathBuf,
        index: usize,
        count: usize,
    },
    #[error("{}: {source}", path.display())]
    Hdf5 { path: PathBuf, source: hdf5::Error },
}

type Result<T> = std::result::Result<T, RecordingError>;

// The viewer reads recordings on a loader thread.
const _: fn() = || {
    fn assert_send<T: Send>() {}
    assert_send::<Recording>();
};

/// Handles of the growing datasets, opened once.
struct Growing {
    time: Dataset,
    positions: Dataset,
    orientations: Dataset,
    velocities: Dataset,
    block_damage: Dataset,
    block_state: Dataset,
    spring_states: Dataset,
    energies: Dataset,
    counters: Dataset,
    event_time: Dataset,
    event_cause: Dataset,
    event_interface: Dataset,
    event_spring: Dataset,
    /// `frames/balance_error`, absent in recordings made before it existed.
    balance_error: Option<Dataset>,
}

impl Growing {
    /// The frame datasets other than the `time` marker.
    fn frame_data(&self) -> [&Dataset; 8] {
        [
            &self.positions,
            &self.orientations,
            &self.velocities,
            &self.block_damage,
            &self.block_state,
            &self.spring_states,
            &self.energies,
            &self.counters,
        ]
    }

    fn event_data(&self) -> [&Dataset; 3] {
        [&self.event_cause, &self.event_interface, &self.event_spring]
    }
}

/// An open recording.
pub struct Recording {
    path: PathBuf,
    file: File,
    swmr: bool,
    format_version: u32,
    created_by: String,
    header: RecordingHeader,
    sets: Growing,
    /// Times of the committed frames; their count is the frame count.
    times: Vec<f64>,
    summary: Option<RunSummary>,
}

/// Read attempts of a SWMR reader on a metadata checksum mismatch. HDF5
/// retries a torn read (the writer flushing at that instant) with sleeps that
/// double from 1 µs; its default of 100 attempts spends minutes on a file that
/// is simply corrupt. 16 attempts wait about 65 ms in all: plenty for a writer
/// to finish a flush, and a damaged file fails at once.
const SWMR_READ_ATTEMPTS: u32 = 16;

/// Opens `path` as a SWMR reader with bounded read attempts.
fn open_swmr(path: &Path) -> hdf5::Result<File> {
    File::with_options()
        .with_fapl(|p| p.metadata_read_attempts(SWMR_READ_ATTEMPTS))
        .open_as(path, OpenMode::ReadSWMR)
}

impl Recording {
    /// Opens a recording to read. A file whose writer is still running, or was
    /// killed, is opened as a SWMR reader and shows what was committed.
    pub fn open(path: &Path) -> Result<Recording> {
        Self::open_mode(path, false)
    }

    /// Opens a recording that a run may still be writing, to follow it with
    /// [`Recording::refresh`]. Works on finished recordings too.
    pub fn open_follow(path: &Path) -> Result<Recording> {
        Self::open_mode(path, true)
    }

    fn open_mode(path: &Path, follow: bool) -> Result<Recording> {
        // A run writes under the temporary name until it ends: follow that.
        let partial = super::target::partial_path(path);
        let path = if follow && !path.exists() && partial.exists() {
            partial.as_path()
        } else {
            path
        };
        let path_buf = path.to_path_buf();
        std::fs::metadata(path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound if partial.exists() => RecordingError::Unfinished {
                path: path_buf.clone(),
                partial: partial.clone(),
            },
            std::io::ErrorKind::NotFound => RecordingError::NotFound {
                path: path_buf.clone(),
            },
            _ => RecordingError::Io {
                path: path_buf.clone(),
                source: e,
            },
        })?;
        // A plain read-only open fails on a file still flagged as being written;
        // a SWMR reader is allowed there.
        let opened = if follow {
            open_swmr(path).map(|f| (f, true))
        } else {
            File::open(path)
                .map(|f| (f, false))
                .or_else(|first| open_swmr(path).map(|f| (f, true)).map_err(|_| first))
        };
        let (file, swmr) = opened.map_err(|source| {
            if has_hdf5_signature(path) {
                RecordingError::Hdf5 {
                    path: path_buf.clone(),
                    source,
                }
            } else {
                RecordingError::NotHdf5 {
                    path: path_buf.clone(),
                }
            }
        })?;
        let r = Reader { path, file: &file };
        let format_version = r.check_format()?;
        let created_by = r.string_attr(l::ATTR_CREATED_BY)?;
        let header = r.header()?;
        super::checks::model(&header.model).map_err(|what| r.malformed(what))?;
        let sets = r.growing(&header.model)?;
        let mut recording = Recording {
            path: path_buf,
            file,
            swmr,
            format_version,
            created_by,
            header,
            sets,
            times: Vec::new(),
            summary: None,
        };
        recording.load_times()?;
        recording.load_summary()?;
        Ok(recording)
    }

    /// The open HDF5 file, for what has no reader of its own here.
    pub(crate) fn file(&self) -> &File {
        &self.file
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn format_version(&self) -> u32 {
        self.format_version
    }

    /// The `created_by` attribute, e.g. "rubble 0.1.0".
    pub fn created_by(&self) -> &str {
        &self.created_by
    }

    pub fn header(&self) -> &RecordingHeader {
        &self.header
    }

    /// Frames committed (as of open or the last [`Recording::refresh`]).
    pub fn frame_count(&self) -> usize {
        self.times.len()
    }

    /// Times of all frames \[s\], cached.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The run's summary; `None` if the run has not finished (still running,
    /// crashed or killed).
    pub fn summary(&self) -> Option<RunSummary> {
        self.summary.clone()
    }

    /// Picks up frames, events and the summary committed by the writer since the
    /// last look; returns how many frames are new. Meaningful for a file opened
    /// as a SWMR reader ([`Recording::open_follow`]).
    pub fn refresh(&mut self) -> Result<usize> {
        if !self.swmr {
            return Ok(0);
        }
        let before = self.times.len();
        // The count markers first: the datasets refreshed after them hold at
        // least as many rows.
        let s = &self.sets;
        let marked = [&s.time, &s.event_time];
        for ds in marked
            .into_iter()
            .chain(s.frame_data())
            .chain(s.event_data())
            .chain(s.balance_error.as_ref())
        {
            ds.refresh().map_err(|e| self.hdf5(e))?;
        }
        self.load_times()?;
        if self.summary.is_none() {
            self.load_summary()?;
        }
        Ok(self.times.len() - before)
    }

    /// Frame `index`, read alone (one chunk per dataset).
    pub fn frame(&self, index: usize) -> Result<Frame> {
        let count = self.frame_count();
        if index >= count {
            return Err(RecordingError::FrameOutOfRange {
                path: self.path.clone(),
                index,
                count,
            });
        }
        let s = &self.sets;
        let energies: Vec<f64> = self.row(&s.energies, index)?;
        let counters: Vec<u32> = self.row(&s.counters, index)?;
        let malformed = |what: &str| self.malformed(format!("frame {index}: {what}"));
        let energies: [f64; 8] = energies.try_into().map_err(|_| malformed("energies"))?;
        let [broken_springs, separations, contacts]: [u32; 3] =
            counters.try_into().map_err(|_| malformed("counters"))?;
        let frame = Frame {
            time: self.times[index],
            positions: triples(self.row(&s.positions, index)?),
            orientations: quads(self.row(&s.orientations, index)?),
            velocities: triples(self.row(&s.velocities, index)?),
            block_damage: self.row(&s.block_damage, index)?,
            block_state: self.row(&s.block_state, index)?,
            spring_states: self.row(&s.spring_states, index)?,
            energies: Energies::from_array(energies),
            counters: Counters {
                broken_springs,
                separations,
                contacts,
            },
            balance_error: match &s.balance_error {
                Some(ds) => self.row::<f64>(ds, index)?.first().copied().unwrap_or(0.0),
                None => 0.0,
            },
        };
        super::checks::frame(&frame, index).map_err(|what| self.malformed(what))?;
        Ok(frame)
    }

    /// Response histories of every frame (drift, base reactions, ground
    /// motion); `None` for a recording made before they were recorded.
    pub fn response(&self) -> Result<Option<super::ResponseHistory>> {
        super::response::read(&self.file, &self.times).map_err(|e| self.hdf5(e))
    }

    /// The load stages the run went through (`record::load_stages`); none
    /// for a scene without stages or a run that has not ended.
    pub fn load_stages(&self) -> Result<Vec<super::LoadStageRecord>> {
        super::load_stages::read(&self.file).map_err(|what| self.malformed(what))
    }

    /// Energies of every frame, in frame order (for plots).
    pub fn energies_all(&self) -> Result<Vec<Energies>> {
        let count = self.frame_count();
        let flat: Vec<f64> = self.rows(&self.sets.energies, count)?;
        Ok(flat
            .chunks_exact(8)
            .map(|c| Energies::from_array(c.try_into().unwrap_or_default()))
            .collect())
    }

    /// Energy balance error of every frame (relative), in frame order; zeros
    /// for a recording made before `frames/balance_error` existed.
    pub fn balance_errors_all(&self) -> Result<Vec<f64>> {
        let count = self.frame_count();
        match &self.sets.balance_error {
            Some(ds) => self.rows(ds, count),
            None => Ok(vec![0.0; count]),
        }
    }

    /// Counters of every frame, in frame order.
    pub fn counters_all(&self) -> Result<Vec<Counters>> {
        let count = self.frame_count();
        let flat: Vec<u32> = self.rows(&self.sets.counters, count)?;
        Ok(flat
            .chunks_exact(3)
            .map(|c| Counters {
                broken_springs: c[0],
                separations: c[1],
                contacts: c[2],
            })
            .collect())
    }

    /// The failure sequence committed so far, in order.
    pub fn events(&self) -> Result<Vec<Event>> {
        let s = &self.sets;
        let count = s.event_time.shape()[0];
        let count = s
            .event_data()
            .iter()
            .fold(count, |n, d| n.min(d.shape()[0]));
        let time: Vec<f64> = self.rows(&s.event_time, count)?;
        let cause: Vec<u8> = self.rows(&s.event_cause, count)?;
        let interface: Vec<u32> = self.rows(&s.event_interface, count)?;
        let spring: Vec<u32> = self.rows(&s.event_spring, count)?;
        (0..count)
            .map(|i| {
                let cause = EventCause::from_u8(cause[i])
                    .ok_or_else(|| self.malformed(format!("event {i}: cause {}", cause[i])))?;
                Ok(Event {
                    time: time[i],
                    cause,
                    interface: interface[i],
                    spring: spring[i],
                })
            })
            .collect()
    }

    fn load_times(&mut self) -> Result<()> {
        let s = &self.sets;
        let count = s.time.shape()[0];
        let count = s
            .frame_data()
            .into_iter()
            .chain(s.balance_error.as_ref())
            .fold(count, |n, d| n.min(d.shape()[0]));
        let have = self.times.len();
        if count > have {
            let ds = &self.sets.time;
            let new = ds
                .read_slice_1d::<f64, _>(have..count)
                .map_err(|e| self.hdf5(e))?;
            self.times.extend(new.iter());
        }
        Ok(())
    }

    fn load_summary(&mut self) -> Result<()> {
        let r = Reader {
            path: &self.path,
            file: &self.file,
        };
        self.summary = r.summary()?;
        Ok(())
    }

    /// Row `index` of a dataset growing along its first axis, flattened.
    fn row<T: H5Type>(&self, ds: &Dataset, index: usize) -> Result<Vec<T>> {
        let read = match ds.ndim() {
            1 => ds.read_slice::<T, _, IxDyn>(index),
            2 => ds.read_slice::<T, _, IxDyn>((index, ..)),
            _ => ds.read_slice::<T, _, IxDyn>((index, .., ..)),
        };
        Ok(read.map_err(|e| self.hdf5(e))?.into_raw_vec_and_offset().0)
    }

    /// The first `count` rows, flattened.
    fn rows<T: H5Type>(&self, ds: &Dataset, count: usize) -> Result<Vec<T>> {
        let read = match ds.ndim() {
            1 => ds.read_slice::<T, _, IxDyn>(0..count),
            _ => ds.read_slice::<T, _, IxDyn>((0..count, ..)),
        };
        Ok(read.map_err(|e| self.hdf5(e))?.into_raw_vec_and_offset().0)
    }

    fn hdf5(&self, source: hdf5::Error) -> RecordingError {
        RecordingError::Hdf5 {
            path: self.path.clone(),
            source,
        }
    }

    fn malformed(&self, what: String) -> RecordingError {
        RecordingError::Malformed {
            path: self.path.clone(),
            what,
        }
    }
}

fn triples(flat: Vec<f64>) -> Vec<[f64; 3]> {
    flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn quads(flat: Vec<f64>) -> Vec<[f64; 4]> {
    flat.chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}

/// The HDF5 signature at offset 0 or at a user-block boundary (512, 1024, ...).
fn has_hdf5_signature(path: &Path) -> bool {
    use std::io::{Read, Seek, SeekFrom};
    const SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";
    let Ok(mut file) = std::fs::File::open(path) else {
        return false;
    };
    let len = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut offset = 0u64;
    while offset + 8 <= len {
        let mut buf = [0u8; 8];
        if file.seek(SeekFrom::Start(offset)).is_err() || file.read_exact(&mut buf).is_err() {
            return false;
        }
        if &buf == SIGNATURE {
            return true;
        }
        offset = if offset == 0 { 512 } else { offset * 2 };
    }
    false
}

/// Reads the parts of a file that are read once.
struct Reader<'a> {
    path: &'a Path,
    file: &'a File,
}

impl Reader<'_> {
    fn malformed(&self, what: impl Into<String>) -> RecordingError {
        RecordingError::Malformed {
            path: self.path.to_path_buf(),
            what: what.into(),
        }
    }

    fn hdf5(&self, what: &str, e: hdf5::Error) -> RecordingError {
        self.malformed(format!("{what}: {e}"))
    }

    /// Checks `format` and `format_version`; returns the version.
    fn check_format(&self) -> Result<u32> {
        let not_rubble = |found: String| RecordingError::NotRubble {
            path: self.path.to_path_buf(),
            found,
        };
        let attr = self
            .file
            .attr(l::ATTR_FORMAT)
            .map_err(|_| not_rubble("it has no `format` attribute".into()))?;
        let format = attr
            .read_scalar::<VarLenUnicode>()
            .map_err(|_| not_rubble("its `format` attribute is not a string".into()))?;
        let format = l::text(format.as_bytes());
        if format != l::FORMAT {
            return Err(not_rubble(format!("its format is \"{format}\"")));
        }
        let version = self
            .file
            .attr(l::ATTR_FORMAT_VERSION)
            .and_then(|a| a.read_scalar::<i64>())
            .map_err(|e| self.hdf5("attribute `format_version`", e))?;
        if version != i64::from(l::FORMAT_VERSION) {
            return Err(RecordingError::Version {
                path: self.path.to_path_buf(),
                found: version,
                supported: l::FORMAT_VERSION,
            });
        }
        Ok(l::FORMAT_VERSION)
    }

    fn string_attr(&self, name: &str) -> Result<String> {
        self.file
            .attr(name)
            .and_then(|a| a.read_scalar::<VarLenUnicode>())
            .map(|s| l::text(s.as_bytes()))
            .map_err(|e| self.hdf5(&format!("attribute `{name}`"), e))
    }

    fn dataset(&self, name: &str) -> Result<Dataset> {
        self.file
            .dataset(name)
            .map_err(|e| self.hdf5(&format!("dataset `{name}`"), e))
    }

    /// All of a fixed dataset, flattened, checked to hold `rows` rows of `cols`.
    fn read<T: H5Type>(&self, name: &str, rows: usize, cols: usize) -> Result<Vec<T>> {
        let data: Vec<T> = self
            .dataset(name)?
            .read_raw()
            .map_err(|e| self.hdf5(&format!("dataset `{name}`"), e))?;
        if data.len() != rows * cols {
            return Err(self.malformed(format!(
                "dataset `{name}` holds {} values, expected {rows} x {cols}",
                data.len()
            )));
        }
        Ok(data)
    }

    fn header(&self) -> Result<RecordingHeader> {
        let scene_name = self.string_attr(l::ATTR_SCENE_NAME)?;
        let output_interval = self
            .file
            .attr(l::ATTR_OUTPUT_INTERVAL)
            .and_then(|a| a.read_scalar::<f64>())
            .map_err(|e| self.hdf5("attribute `output_interval`", e))?;
        let scene_text = l::text(
            self.dataset(l::SCENE)?
                .read_scalar::<VarLenUnicode>()
                .map_err(|e| self.hdf5("dataset `scene`", e))?
                .as_bytes(),
        );
        Ok(RecordingHeader {
            scene_name,
            scene_text,
            model: self.model()?,
            output_interval,
            ground_motion: super::ground_motion::read(self.file),
        })
    }

    fn model(&self) -> Result<ModelRecord> {
        let n = self
            .dataset(l::BLOCK_MASS)?
            .shape()
            .first()
            .copied()
            .unwrap_or(0);
        let half = self.read::<f64>(l::BLOCK_HALF_EXTENTS, n, 3)?;
        let mass = self.read::<f64>(l::BLOCK_MASS, n, 1)?;
        let kind = self.read::<u8>(l::BLOCK_KIND, n, 1)?;
        let member = self.read::<u32>(l::BLOCK_MEMBER, n, 1)?;
        let storey = self.read::<u32>(l::BLOCK_STOREY, n, 1)?;
        let grid = self.read::<u32>(l::BLOCK_GRID, n, 2)?;
        let kinematic = self.read::<u8>(l::BLOCK_KINEMATIC, n, 1)?;
        let initial = self.read::<f64>(l::BLOCK_INITIAL_POSITIONS, n, 3)?;
        let member_kind = |v: u8, what: &str| {
            MemberKind::from_u8(v).ok_or_else(|| self.malformed(format!("{what}: kind {v}")))
        };
        let blocks = (0..n)
            .map(|i| {
                Ok(BlockRecord {
                    half_extents: [half[3 * i], half[3 * i + 1], half[3 * i + 2]],
                    mass: mass[i],
                    kind: member_kind(kind[i], &format!("block {i}"))?,
                    member: member[i],
                    storey: storey[i],
                    grid: [grid[2 * i], grid[2 * i + 1]],
                    kinematic: kinematic[i] != 0,
                })
            })
            .collect::<Result<Vec<_>>>()?;

        let k = self
            .dataset(l::INTERFACE_BLOCK_A)?
            .shape()
            .first()
            .copied()
            .unwrap_or(0);
        let a = self.read::<u32>(l::INTERFACE_BLOCK_A, k, 1)?;
        let b = self.read::<u32>(l::INTERFACE_BLOCK_B, k, 1)?;
        let start = self.read::<u32>(l::INTERFACE_SPRING_START, k, 1)?;
        let count = self.read::<u32>(l::INTERFACE_SPRING_COUNT, k, 1)?;
        let interfaces = (0..k)
            .map(|i| InterfaceRecord {
                block_a: a[i],
                block_b: b[i],
                spring_start: start[i],
                spring_count: count[i],
            })
            .collect();

        let s = self
            .dataset(l::SPRING_AREA)?
            .shape()
            .first()
            .copied()
            .unwrap_or(0);
        let interface = self.read::<u32>(l::SPRING_INTERFACE, s, 1)?;
        let kind = self.read::<u8>(l::SPRING_KIND, s, 1)?;
        let local = self.read::<f64>(l::SPRING_LOCAL, s, 2)?;
        let area = self.read::<f64>(l::SPRING_AREA, s, 1)?;
        let springs = (0..s)
            .map(|i| {
                Ok(SpringRecord {
                    interface: interface[i],
                    kind: SpringKind::from_u8(kind[i])
                        .ok_or_else(|| self.malformed(format!("spring {i}: kind {}", kind[i])))?,
                    local: [local[2 * i], local[2 * i + 1]],
                    area: area[i],
                })
            })
            .collect::<Result<Vec<_>>>()?;

        let m = self
            .dataset(l::MEMBER_KIND)?
            .shape()
            .first()
            .copied()
            .unwrap_or(0);
        let kind = self.read::<u8>(l::MEMBER_KIND, m, 1)?;
        let labels = self.read::<VarLenUnicode>(l::MEMBER_LABELS, m, 1)?;
        let members = (0..m)
            .map(|i| {
                Ok(MemberRecord {
                    kind: member_kind(kind[i], &format!("member {i}"))?,
                    label: l::text(labels[i].as_bytes()),
                })
            })
            .collect::<Result<Vec<_>>>()?;

        Ok(ModelRecord {
            blocks,
            interfaces,
            springs,
            members,
            initial_positions: triples(initial),
        })
    }

    /// Opens the growing datasets and checks their row shapes against the model.
    fn growing(&self, model: &ModelRecord) -> Result<Growing> {
        let n = model.blocks.len();
        let s = model.springs.len();
        let open = |name: &str, row: &[usize]| -> Result<Dataset> {
            let ds = self.dataset(name)?;
            let shape = ds.shape();
            if shape.len() != row.len() + 1 || shape[1..] != *row {
                return Err(self.malformed(format!(
                    "dataset `{name}` has shape {shape:?}, expected [F, {row:?}]"
                )));
            }
            Ok(ds)
        };
        Ok(Growing {
            time: open(l::FRAME_TIME, &[])?,
            positions: open(l::FRAME_POSITIONS, &[n, 3])?,
            orientations: open(l::FRAME_ORIENTATIONS, &[n, 4])?,
            velocities: open(l::FRAME_VELOCITIES, &[n, 3])?,
            block_damage: open(l::FRAME_BLOCK_DAMAGE, &[n])?,
            block_state: open(l::FRAME_BLOCK_STATE, &[n])?,
            spring_states: open(l::FRAME_SPRING_STATES, &[s])?,
            energies: open(l::FRAME_ENERGIES, &[8])?,
            counters: open(l::FRAME_COUNTERS, &[3])?,
            event_time: open(l::EVENT_TIME, &[])?,
            event_cause: open(l::EVENT_CAUSE, &[])?,
            event_interface: open(l::EVENT_INTERFACE, &[])?,
            event_spring: open(l::EVENT_SPRING, &[])?,
            balance_error: match self.file.dataset(l::FRAME_BALANCE_ERROR) {
                Ok(_) => Some(open(l::FRAME_BALANCE_ERROR, &[])?),
                Err(_) => None,
            },
        })
    }

    /// The summary, if the run finished (its `status` row is written last).
    fn summary(&self) -> Result<Option<RunSummary>> {
        let Ok(status) = self.file.dataset(l::SUMMARY_STATUS) else {
            return Ok(None);
        };
        // A follower sees the summary datasets as they were at open; refresh them.
        let _ = status.refresh();
        let status: Vec<NameString> = status
            .read_raw()
            .map_err(|e| self.hdf5("dataset `summary/status`", e))?;
        let Some(status) = status.first() else {
            return Ok(None);
        };
        let all = |name: &str| -> Result<Dataset> {
            let ds = self.dataset(name)?;
            let _ = ds.refresh();
            Ok(ds)
        };
        let first = |name: &str| -> Result<f64> { self.first::<f64>(&all(name)?, name) };
        let message: MessageString = self.first(&all(l::SUMMARY_MESSAGE)?, l::SUMMARY_MESSAGE)?;
        let message = l::text(message.as_bytes());
        let status = match l::text(status.as_bytes()).as_str() {
            l::STATUS_COMPLETED => RunStatus::Completed,
            l::STATUS_INTERRUPTED => RunStatus::Interrupted {
                time: first(l::SUMMARY_INTERRUPTED_AT)?,
            },
            l::STATUS_NON_FINITE => RunStatus::NonFinite { message },
            l::STATUS_RECORDING_FAILED => RunStatus::RecordingFailed { message },
            other => return Err(self.malformed(format!("summary status \"{other}\""))),
        };
        let names: Vec<NameString> = self.all(&all(l::STAGE_NAME)?, l::STAGE_NAME)?;
        let seconds: Vec<f64> = self.all(&all(l::STAGE_SECONDS)?, l::STAGE_SECONDS)?;
        let calls: Vec<u64> = self.all(&all(l::STAGE_CALLS)?, l::STAGE_CALLS)?;
        let stages = names
            .iter()
            .zip(seconds)
            .zip(calls)
            .map(|((name, seconds), calls)| StageTiming {
                name: l::text(name.as_bytes()),
                seconds,
                calls,
            })
            .collect();
        let names: Vec<NameString> = self.all(&all(l::METRIC_NAME)?, l::METRIC_NAME)?;
        let values: Vec<f64> = self.all(&all(l::METRIC_VALUE)?, l::METRIC_VALUE)?;
        let metrics = names
            .iter()
            .zip(values)
            .map(|(name, value)| (l::text(name.as_bytes()), value))
            .collect();
        // Recordings from before the debris map have no such group.
        let debris = match self.file.dataset(l::DEBRIS_GRID) {
            Ok(grid) => {
                let g: Vec<f64> = self.all(&grid, l::DEBRIS_GRID)?;
                if g.len() == 5 {
                    Some(DebrisGrid {
                        origin: [g[0], g[1]],
                        cell: g[2],
                        nx: g[3] as u32,
                        ny: g[4] as u32,
                        heights: self.all(&all(l::DEBRIS_HEIGHTS)?, l::DEBRIS_HEIGHTS)?,
                        mass_by_distance: self.all(&all(l::DEBRIS_MASS)?, l::DEBRIS_MASS)?,
                    })
                } else {
                    None
                }
            }
            Err(_) => None,
        };
        Ok(Some(RunSummary {
            status,
            steps: self.first(&all(l::SUMMARY_STEPS)?, l::SUMMARY_STEPS)?,
            wall_seconds: first(l::SUMMARY_WALL_SECONDS)?,
            time_step: first(l::SUMMARY_TIME_STEP)?,
            end_time: first(l::SUMMARY_END_TIME)?,
            broken_springs: self
                .first(&all(l::SUMMARY_BROKEN_SPRINGS)?, l::SUMMARY_BROKEN_SPRINGS)?,
            separations: self.first(&all(l::SUMMARY_SEPARATIONS)?, l::SUMMARY_SEPARATIONS)?,
            energy_error: first(l::SUMMARY_ENERGY_ERROR)?,
            stages,
            metrics,
            debris,
        }))
    }

    fn all<T: H5Type>(&self, ds: &Dataset, name: &str) -> Result<Vec<T>> {
        ds.read_raw()
            .map_err(|e| self.hdf5(&format!("dataset `{name}`"), e))
    }

    fn first<T: H5Type + Clone>(&self, ds: &Dataset, name: &str) -> Result<T> {
        self.all::<T>(ds, name)?
            .first()
            .cloned()
            .ok_or_else(|| self.malformed(format!("dataset `{name}` is empty")))
    }
}
