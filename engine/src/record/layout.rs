//! The layout of a recording file: the names, shapes and types the writer and the
//! reader share, and the code that creates them (docs/recording-format.md).
//!
//! HDF5 1.10 lets a SWMR writer only extend and write existing datasets; it may
//! not create groups, datasets or attributes once SWMR writing has started. So
//! everything a run will ever write, the summary included, is created here
//! before SWMR starts: per-frame data, events and summary as empty extendable
//! datasets. Variable-length strings are written only before SWMR starts (the
//! global heap they live in is not SWMR-safe); strings written during the run
//! are fixed-length.

use hdf5::types::{FixedUnicode, VarLenUnicode};
use hdf5::{Dataset, Extent, Extents, File, Group, H5Type, SimpleExtents};
use ndarray::ArrayView2;

use super::SpringState;
use super::{BlockState, Energies, EventCause, MemberKind, RecordingHeader, SpringKind};

/// Value of the root attribute `format`.
pub const FORMAT: &str = "rubble-recording";
/// Value of the root attribute `format_version`; bumped on any incompatible change.
pub const FORMAT_VERSION: u32 = 1;

/// Fixed-length UTF-8 names written under SWMR (stage and metric names, status).
pub type NameString = FixedUnicode<128>;
/// Fixed-length UTF-8 text written under SWMR (the non-finite diagnostic).
pub type MessageString = FixedUnicode<2048>;

/// Root attributes.
pub const ATTR_FORMAT: &str = "format";
pub const ATTR_FORMAT_VERSION: &str = "format_version";
pub const ATTR_SCENE_NAME: &str = "scene_name";
pub const ATTR_CREATED_BY: &str = "created_by";
pub const ATTR_OUTPUT_INTERVAL: &str = "output_interval";
/// Per-dataset attributes.
pub const ATTR_UNITS: &str = "units";
/// Names of the values of an enumeration stored as `u8`, indexed by value.
pub const ATTR_NAMES: &str = "names";
/// Names of the columns of `frames/energies`.
pub const ATTR_COLUMNS: &str = "columns";

pub const SCENE: &str = "scene";

pub const BLOCK_HALF_EXTENTS: &str = "model/blocks/half_extents";
pub const BLOCK_MASS: &str = "model/blocks/mass";
pub const BLOCK_KIND: &str = "model/blocks/kind";
pub const BLOCK_MEMBER: &str = "model/blocks/member";
pub const BLOCK_STOREY: &str = "model/blocks/storey";
pub const BLOCK_GRID: &str = "model/blocks/grid";
pub const BLOCK_KINEMATIC: &str = "model/blocks/kinematic";
pub const BLOCK_INITIAL_POSITIONS: &str = "model/blocks/initial_positions";
pub const INTERFACE_BLOCK_A: &str = "model/interfaces/block_a";
pub const INTERFACE_BLOCK_B: &str = "model/interfaces/block_b";
pub const INTERFACE_SPRING_START: &str = "model/interfaces/spring_start";
pub const INTERFACE_SPRING_COUNT: &str = "model/interfaces/spring_count";
pub const SPRING_INTERFACE: &str = "model/springs/interface";
pub const SPRING_KIND: &str = "model/springs/kind";
pub const SPRING_LOCAL: &str = "model/springs/local";
pub const SPRING_AREA: &str = "model/springs/area";
pub const MEMBER_KIND: &str = "model/members/kind";
pub const MEMBER_LABELS: &str = "model/members/labels";

/// Frame count marker: written last in each commit, so a follower that sees
/// `n` times finds every other frame dataset holding at least `n` rows.
pub const FRAME_TIME: &str = "frames/time";
pub const FRAME_POSITIONS: &str = "frames/positions";
pub const FRAME_ORIENTATIONS: &str = "frames/orientations";
pub const FRAME_VELOCITIES: &str = "frames/velocities";
pub const FRAME_BLOCK_DAMAGE: &str = "frames/block_damage";
pub const FRAME_BLOCK_STATE: &str = "frames/block_state";
pub const FRAME_SPRING_STATES: &str = "frames/spring_states";
pub const FRAME_ENERGIES: &str = "frames/energies";
pub const FRAME_COUNTERS: &str = "frames/counters";
/// Energy balance error per frame (relative); absent in older recordings.
pub const FRAME_BALANCE_ERROR: &str = "frames/balance_error";
/// Columns of `frames/counters`, in order.
pub const COUNTER_NAMES: [&str; 3] = ["broken_springs", "separations", "contacts"];

/// Event count marker, written last like `frames/time`.
pub const EVENT_TIME: &str = "events/time";
pub const EVENT_CAUSE: &str = "events/cause";
pub const EVENT_INTERFACE: &str = "events/interface";
pub const EVENT_SPRING: &str = "events/spring";

/// Summary marker: one row once the run has finished, written last.
pub const SUMMARY_STATUS: &str = "summary/status";
pub const SUMMARY_MESSAGE: &str = "summary/status_message";
pub const SUMMARY_INTERRUPTED_AT: &str = "summary/interrupted_at";
pub const SUMMARY_STEPS: &str = "summary/steps";
pub const SUMMARY_WALL_SECONDS: &str = "summary/wall_seconds";
pub const SUMMARY_TIME_STEP: &str = "summary/time_step";
pub const SUMMARY_END_TIME: &str = "summary/end_time";
pub const SUMMARY_BROKEN_SPRINGS: &str = "summary/broken_springs";
pub const SUMMARY_SEPARATIONS: &str = "summary/separations";
pub const SUMMARY_ENERGY_ERROR: &str = "summary/energy_error";
pub const STAGE_NAME: &str = "summary/stages/name";
pub const STAGE_SECONDS: &str = "summary/stages/seconds";
pub const STAGE_CALLS: &str = "summary/stages/calls";
pub const METRIC_NAME: &str = "summary/metrics/name";
pub const METRIC_VALUE: &str = "summary/metrics/value";
pub const DEBRIS_GRID: &str = "summary/debris/grid";
pub const DEBRIS_HEIGHTS: &str = "summary/debris/heights";
pub const DEBRIS_MASS: &str = "summary/debris/mass_by_distance";

/// Values of `summary/status`.
pub const STATUS_COMPLETED: &str = "completed";
pub const STATUS_INTERRUPTED: &str = "interrupted";
pub const STATUS_NON_FINITE: &str = "non-finite";
/// Written only where the summary still reaches the file after a write error.
pub const STATUS_RECORDING_FAILED: &str = "recording-failed";

/// Deflate level of the frame datasets. On float data after the shuffle filter,
/// level 1 gave files within 1 % of level 4's size and wrote faster
/// (benches/recording.rs); compression is what limits the writer's throughput.
const DEFLATE_LEVEL: u8 = 1;
/// Rows per chunk of the small growing datasets (time, energies, events, ...):
/// they are read whole (plots, event lists), so larger chunks read faster.
const SMALL_ROWS_PER_CHUNK: usize = 256;

/// How a growing dataset is chunked.
#[derive(Clone, Copy)]
enum Chunks {
    /// One row per chunk, shuffled and deflated: the large per-frame arrays, so a
    /// frame is read by decompressing one chunk of each and nothing else.
    Compressed,
    /// `n` rows per chunk, unfiltered: small rows committed a few at a time. An
    /// unfiltered chunk stays where it is while commit after commit fills it; a
    /// compressed one would be rewritten elsewhere each time, its old copy wasted.
    Plain(usize),
}
const SMALL: Chunks = Chunks::Plain(SMALL_ROWS_PER_CHUNK);

/// Handles of the datasets that grow during a run, opened once.
pub struct GrowingDatasets {
    pub time: Dataset,
    pub positions: Dataset,
    pub orientations: Dataset,
    pub velocities: Dataset,
    pub block_damage: Dataset,
    pub block_state: Dataset,
    pub spring_states: Dataset,
    pub energies: Dataset,
    pub counters: Dataset,
    pub event_time: Dataset,
    pub event_cause: Dataset,
    pub event_interface: Dataset,
    pub event_spring: Dataset,
    pub summary: SummaryDatasets,
    pub balance_error: Dataset,
    pub response: super::response::ResponseDatasets,
    pub checkpoint: super::checkpoint::CheckpointDatasets,
    pub load_stages: super::load_stages::LoadStageDatasets,
}

/// Handles of the summary datasets: empty until the run finishes, one row after
/// (`stages` and `metrics` one row per entry).
pub struct SummaryDatasets {
    pub status: Dataset,
    pub message: Dataset,
    pub interrupted_at: Dataset,
    pub steps: Dataset,
    pub wall_seconds: Dataset,
    pub time_step: Dataset,
    pub end_time: Dataset,
    pub broken_springs: Dataset,
    pub separations: Dataset,
    pub energy_error: Dataset,
    pub stage_name: Dataset,
    pub stage_seconds: Dataset,
    pub stage_calls: Dataset,
    pub metric_name: Dataset,
    pub metric_value: Dataset,
    /// `[origin_x, origin_y, cell, nx, ny]`, one row when there is a debris map.
    pub debris_grid: Dataset,
    pub debris_heights: Dataset,
    pub debris_mass: Dataset,
}

/// The text of a string read from a file. libhdf5 hands back the stored
/// bytes unchecked, and the string types' `as_str` assumes they are UTF-8: on
/// a damaged file that would make an invalid `str` (undefined behaviour), so
/// every string read goes through here, invalid bytes shown as U+FFFD.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Truncates `s` to at most `N` bytes at a character boundary.
pub fn fixed_string<const N: usize>(s: &str) -> FixedUnicode<N> {
    let mut end = s.len().min(N);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    // Cannot fail: `end <= N` bytes.
    s[..end].parse().unwrap_or_default()
}

fn varlen(s: &str) -> VarLenUnicode {
    // Only an interior NUL makes this fail; drop NULs rather than the string.
    s.parse()
        .unwrap_or_else(|_| s.replace('\0', "").parse().unwrap_or_default())
}

/// Writes a scalar variable-length UTF-8 string attribute (h5dump 1.10 and h5py
/// read it as text).
pub fn write_string_attr(loc: &hdf5::Location, name: &str, value: &str) -> hdf5::Result<()> {
    loc.new_attr::<VarLenUnicode>()
        .create(name)?
        .write_scalar(&varlen(value))
}

pub(super) fn write_names_attr(ds: &Dataset, name: &str, names: &[&str]) -> hdf5::Result<()> {
    let values: Vec<VarLenUnicode> = names.iter().map(|n| varlen(n)).collect();
    ds.new_attr_builder().with_data(&values[..]).create(name)?;
    Ok(())
}

pub(super) fn write_units(ds: &Dataset, units: &str) -> hdf5::Result<()> {
    write_string_attr(ds, ATTR_UNITS, units)
}

/// Creates the whole file: root attributes, static model, scene text, and every
/// growing dataset, empty. The caller starts SWMR afterwards.
pub fn create_layout(file: &File, header: &RecordingHeader) -> hdf5::Result<GrowingDatasets> {
    write_string_attr(file, ATTR_FORMAT, FORMAT)?;
    file.new_attr::<u32>()
        .create(ATTR_FORMAT_VERSION)?
        .write_scalar(&FORMAT_VERSION)?;
    write_string_attr(file, ATTR_SCENE_NAME, &header.scene_name)?;
    write_string_attr(
        file,
        ATTR_CREATED_BY,
        &format!("rubble {}", env!("CARGO_PKG_VERSION")),
    )?;
    file.new_attr::<f64>()
        .create(ATTR_OUTPUT_INTERVAL)?
        .write_scalar(&header.output_interval)?;

    file.new_dataset::<VarLenUnicode>()
        .create(SCENE)?
        .write_scalar(&varlen(&header.scene_text))?;

    write_model(file, header)?;
    super::ground_motion::write(file, header.ground_motion.as_ref())?;
    let n = header.model.blocks.len();
    let s = header.model.springs.len();
    let frames = file.create_group("frames")?;
    let events = file.create_group("events")?;
    let summary = file.create_group("summary")?;

    let time = growing::<f64>(&frames, "time", &[], SMALL)?;
    write_units(&time, "s")?;
    let positions = growing::<f64>(&frames, "positions", &[n, 3], Chunks::Compressed)?;
    write_units(&positions, "m")?;
    let orientations = growing::<f64>(&frames, "orientations", &[n, 4], Chunks::Compressed)?;
    write_units(&orientations, "1 (unit quaternion x, y, z, w)")?;
    let velocities = growing::<f64>(&frames, "velocities", &[n, 3], Chunks::Compressed)?;
    write_units(&velocities, "m/s")?;
    let block_damage = growing::<f32>(&frames, "block_damage", &[n], Chunks::Compressed)?;
    write_units(&block_damage, "1")?;
    let block_state = growing::<u8>(&frames, "block_state", &[n], Chunks::Compressed)?;
    write_names_attr(
        &block_state,
        ATTR_NAMES,
        &BlockState::ALL.map(BlockState::name),
    )?;
    let spring_states = growing::<u8>(&frames, "spring_states", &[s], Chunks::Compressed)?;
    write_names_attr(
        &spring_states,
        ATTR_NAMES,
        &SpringState::ALL.map(SpringState::name),
    )?;
    let energies = growing::<f64>(&frames, "energies", &[8], SMALL)?;
    write_names_attr(&energies, ATTR_COLUMNS, &Energies::NAMES)?;
    write_units(&energies, "J")?;
    let counters = growing::<u32>(&frames, "counters", &[3], SMALL)?;
    write_names_attr(&counters, ATTR_COLUMNS, &COUNTER_NAMES)?;
    let balance_error = growing::<f64>(&frames, "balance_error", &[], SMALL)?;
    write_units(&balance_error, "1")?;

    let event_time = growing::<f64>(&events, "time", &[], SMALL)?;
    write_units(&event_time, "s")?;
    let event_cause = growing::<u8>(&events, "cause", &[], SMALL)?;
    write_names_attr(
        &event_cause,
        ATTR_NAMES,
        &EventCause::ALL.map(EventCause::name),
    )?;
    let event_interface = growing::<u32>(&events, "interface", &[], SMALL)?;
    let event_spring = growing::<u32>(&events, "spring", &[], SMALL)?;

    let summary = create_summary(&summary)?;
    let storeys = crate::metrics::Levels::of_model(&header.model).storey_heights();
    let response = super::response::create(file, &storeys)?;
    let checkpoint = super::checkpoint::create(file)?;
    let load_stages = super::load_stages::create(file)?;
    Ok(GrowingDatasets {
        time,
        positions,
        orientations,
        velocities,
        block_damage,
        block_state,
        spring_states,
        energies,
        counters,
        event_time,
        event_cause,
        event_interface,
        event_spring,
        summary,
        balance_error,
        response,
        checkpoint,
        load_stages,
    })
}

fn create_summary(summary: &Group) -> hdf5::Result<SummaryDatasets> {
    let stages = summary.create_group("stages")?;
    let metrics = summary.create_group("metrics")?;
    let debris = summary.create_group("debris")?;
    let debris_heights = growing::<f64>(&debris, "heights", &[], Chunks::Plain(4096))?;
    write_units(&debris_heights, "m")?;
    let debris_mass = growing::<f64>(&debris, "mass_by_distance", &[], Chunks::Plain(64))?;
    write_units(&debris_mass, "kg")?;
    let one = |name: &str| growing::<f64>(summary, name, &[], Chunks::Plain(1));
    let wall_seconds = one("wall_seconds")?;
    write_units(&wall_seconds, "s")?;
    let time_step = one("time_step")?;
    write_units(&time_step, "s")?;
    let end_time = one("end_time")?;
    write_units(&end_time, "s")?;
    let interrupted_at = one("interrupted_at")?;
    write_units(&interrupted_at, "s")?;
    let energy_error = one("energy_error")?;
    write_units(&energy_error, "1")?;
    let stage_seconds = growing::<f64>(&stages, "seconds", &[], Chunks::Plain(16))?;
    write_units(&stage_seconds, "s")?;
    Ok(SummaryDatasets {
        status: growing::<NameString>(summary, "status", &[], Chunks::Plain(1))?,
        message: growing::<MessageString>(summary, "status_message", &[], Chunks::Compressed)?,
        interrupted_at,
        steps: growing::<u64>(summary, "steps", &[], Chunks::Plain(1))?,
        wall_seconds,
        time_step,
        end_time,
        broken_springs: growing::<u32>(summary, "broken_springs", &[], Chunks::Plain(1))?,
        separations: growing::<u32>(summary, "separations", &[], Chunks::Plain(1))?,
        energy_error,
        stage_name: growing::<NameString>(&stages, "name", &[], Chunks::Plain(16))?,
        stage_seconds,
        stage_calls: growing::<u64>(&stages, "calls", &[], Chunks::Plain(16))?,
        metric_name: growing::<NameString>(&metrics, "name", &[], Chunks::Plain(16))?,
        metric_value: growing::<f64>(&metrics, "value", &[], Chunks::Plain(16))?,
        debris_grid: growing::<f64>(&debris, "grid", &[5], Chunks::Plain(1))?,
        debris_heights,
        debris_mass,
    })
}

/// A growing dataset of small unfiltered rows (histories read whole).
pub(super) fn growing_plain<T: H5Type>(
    group: &Group,
    name: &str,
    row: &[usize],
) -> hdf5::Result<Dataset> {
    growing::<T>(group, name, row, SMALL)
}

/// An empty dataset extendable along its first axis, rows of shape `row`. A
/// zero-sized row axis is made extendable too, since a chunk cannot exceed a
/// fixed maximum of 0.
fn growing<T: H5Type>(
    group: &Group,
    name: &str,
    row: &[usize],
    chunks: Chunks,
) -> hdf5::Result<Dataset> {
    let mut extents = vec![Extent::resizable(0)];
    extents.extend(row.iter().map(|&d| {
        if d == 0 {
            Extent::resizable(0)
        } else {
            Extent::fixed(d)
        }
    }));
    let rows_per_chunk = match chunks {
        Chunks::Compressed => 1,
        Chunks::Plain(n) => n,
    };
    let mut chunk = vec![rows_per_chunk];
    chunk.extend(row.iter().map(|&d| d.max(1)));
    let builder = group.new_dataset::<T>().chunk(chunk);
    let builder = match chunks {
        Chunks::Compressed => builder.shuffle().deflate(DEFLATE_LEVEL),
        Chunks::Plain(_) => builder,
    };
    builder
        .shape(Extents::Simple(SimpleExtents::from_vec(extents)))
        .create(name)
}

fn write_model(file: &File, header: &RecordingHeader) -> hdf5::Result<()> {
    let model = &header.model;
    let blocks = file.create_group("model/blocks")?;
    let b = &model.blocks;
    let half: Vec<f64> = b.iter().flat_map(|r| r.half_extents).collect();
    write_units(&table(&blocks, "half_extents", &half, 3)?, "m")?;
    let mass: Vec<f64> = b.iter().map(|r| r.mass).collect();
    write_units(&column(&blocks, "mass", &mass)?, "kg")?;
    let kind: Vec<u8> = b.iter().map(|r| r.kind as u8).collect();
    let kind = column(&blocks, "kind", &kind)?;
    write_names_attr(&kind, ATTR_NAMES, &MemberKind::ALL.map(MemberKind::name))?;
    let member: Vec<u32> = b.iter().map(|r| r.member).collect();
    column(&blocks, "member", &member)?;
    let storey: Vec<u32> = b.iter().map(|r| r.storey).collect();
    column(&blocks, "storey", &storey)?;
    let grid: Vec<u32> = b.iter().flat_map(|r| r.grid).collect();
    table(&blocks, "grid", &grid, 2)?;
    let kinematic: Vec<u8> = b.iter().map(|r| u8::from(r.kinematic)).collect();
    column(&blocks, "kinematic", &kinematic)?;
    let initial: Vec<f64> = model.initial_positions.iter().flatten().copied().collect();
    write_units(&table(&blocks, "initial_positions", &initial, 3)?, "m")?;

    let interfaces = file.create_group("model/interfaces")?;
    let i = &model.interfaces;
    column(
        &interfaces,
        "block_a",
        &i.iter().map(|r| r.block_a).collect::<Vec<_>>(),
    )?;
    column(
        &interfaces,
        "block_b",
        &i.iter().map(|r| r.block_b).collect::<Vec<_>>(),
    )?;
    let start: Vec<u32> = i.iter().map(|r| r.spring_start).collect();
    column(&interfaces, "spring_start", &start)?;
    let count: Vec<u32> = i.iter().map(|r| r.spring_count).collect();
    column(&interfaces, "spring_count", &count)?;

    let springs = file.create_group("model/springs")?;
    let s = &model.springs;
    column(
        &springs,
        "interface",
        &s.iter().map(|r| r.interface).collect::<Vec<_>>(),
    )?;
    let kind = column(
        &springs,
        "kind",
        &s.iter().map(|r| r.kind as u8).collect::<Vec<_>>(),
    )?;
    write_names_attr(&kind, ATTR_NAMES, &SpringKind::ALL.map(SpringKind::name))?;
    let local: Vec<f64> = s.iter().flat_map(|r| r.local).collect();
    write_units(&table(&springs, "local", &local, 2)?, "m")?;
    let area: Vec<f64> = s.iter().map(|r| r.area).collect();
    write_units(&column(&springs, "area", &area)?, "m^2")?;

    let members = file.create_group("model/members")?;
    let m = &model.members;
    let kind = column(
        &members,
        "kind",
        &m.iter().map(|r| r.kind as u8).collect::<Vec<_>>(),
    )?;
    write_names_attr(&kind, ATTR_NAMES, &MemberKind::ALL.map(MemberKind::name))?;
    let labels: Vec<VarLenUnicode> = m.iter().map(|r| varlen(&r.label)).collect();
    column(&members, "labels", &labels[..])?;
    Ok(())
}

/// A fixed 1-D dataset.
fn column<T: H5Type>(group: &Group, name: &str, data: &[T]) -> hdf5::Result<Dataset> {
    group.new_dataset_builder().with_data(data).create(name)
}

/// A fixed 2-D dataset of `cols` columns from row-major `data`.
fn table<T: H5Type>(group: &Group, name: &str, data: &[T], cols: usize) -> hdf5::Result<Dataset> {
    let view = ArrayView2::from_shape((data.len() / cols, cols), data)
        .map_err(|e| hdf5::Error::from(e.to_string()))?;
    group.new_dataset_builder().with_data(view).create(name)
}
