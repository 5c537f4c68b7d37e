//! Checkpoints inside a recording: the group `/checkpoint`
//! (docs/recording-format.md), from which `rubble run SCENE --resume FILE`
//! continues a stopped run bit for bit.
//!
//! A checkpoint is the whole state of the simulation between two steps,
//! encoded by `pipeline::checkpoint` (CBOR), with the number of frames,
//! events and response rows the recording held when it was taken. It lives in
//! one of three slots: two periodic ones, written in turn every
//! `checkpoint_every` frames (so that a run killed while writing one still has
//! the other), and `last`, written when the run ends, however it ends. Each
//! slot carries a SHA-256 of its contents: a slot half-written when the process
//! died fails the check and is passed over.
//!
//! SWMR writing cannot create datasets, so every dataset of the group is made
//! with the layout. A slot is written crash-safe: its length is set to 0, the
//! state written, the figures and hash written, and the length set last.

use hdf5::{Dataset, Extent, Extents, File, Group, SimpleExtents};
use ndarray::{ArrayView1, ArrayView2};
use sha2::{Digest, Sha256};

/// Group holding the checkpoints.
pub const GROUP: &str = "checkpoint";
/// Names of the slots, in the order of their rows in the slot tables.
pub const SLOTS: [&str; 3] = ["periodic_0", "periodic_1", "last"];
/// Index of the slot written when a run ends.
pub const LAST: usize = 2;
/// Bytes of a chunk of the state datasets.
const STATE_CHUNK: usize = 1 << 16;

/// What a simulation hands its sinks at a checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// Slot to write: 0 or 1 for a periodic checkpoint, [`LAST`] at the end.
    pub slot: usize,
    /// Simulation time \[s\] and step count of the state.
    pub time: f64,
    pub step: u64,
    /// The state, as `pipeline::checkpoint` encodes it.
    pub state: Vec<u8>,
    /// Wall-clock seconds so far: the run, then each stage in order, then
    /// output. Kept apart from the state, which holds only what the run
    /// computes (and so is the same on every machine).
    pub wall: Vec<f64>,
    /// SHA-256 of what the run is made of: the scene text and the ground
    /// motion it applies (`Simulation::scene_sha256`).
    pub scene_sha256: [u8; 32],
}

/// Rows of the recording's growing datasets when a checkpoint was taken.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rows {
    pub frames: u64,
    pub events: u64,
    pub responses: u64,
}

/// A checkpoint read back from a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedCheckpoint {
    pub slot: usize,
    pub rows: Rows,
    pub time: f64,
    pub step: u64,
    pub state: Vec<u8>,
    pub wall: Vec<f64>,
    pub scene_sha256: [u8; 32],
}

/// Handles of the datasets of `/checkpoint`.
pub struct CheckpointDatasets {
    state: [Dataset; 3],
    wall: [Dataset; 3],
    bytes: Dataset,
    frames: Dataset,
    events: Dataset,
    responses: Dataset,
    time: Dataset,
    step: Dataset,
    sha256: Dataset,
    scene_sha256: Dataset,
}

/// An empty 1-D dataset extendable without limit.
fn growing_1d<T: hdf5::H5Type>(g: &Group, name: &str, chunk: usize) -> hdf5::Result<Dataset> {
    g.new_dataset::<T>()
        .chunk(vec![chunk])
        .shape(Extents::Simple(SimpleExtents::from_vec(vec![
            Extent::resizable(0),
        ])))
        .create(name)
}

/// Creates the group, every slot empty. Called before SWMR writing starts.
pub fn create(file: &File) -> hdf5::Result<CheckpointDatasets> {
    use super::layout::write_units;
    let g = file.create_group(GROUP)?;
    let mut state = Vec::new();
    let mut wall = Vec::new();
    for slot in SLOTS {
        state.push(growing_1d::<u8>(&g, &format!("state_{slot}"), STATE_CHUNK)?);
        let w = growing_1d::<f64>(&g, &format!("wall_seconds_{slot}"), 64)?;
        write_units(&w, "s")?;
        wall.push(w);
    }
    let zeros = [0u64; 3];
    let column = |name: &str| g.new_dataset_builder().with_data(&zeros[..]).create(name);
    let time = g
        .new_dataset_builder()
        .with_data(&[f64::NAN; 3][..])
        .create("time")?;
    write_units(&time, "s")?;
    let sha = [0u8; 3 * 32];
    let sha256 = g
        .new_dataset_builder()
        .with_data(ArrayView2::from_shape((3, 32), &sha[..]).map_err(|e| e.to_string())?)
        .create("sha256")?;
    let scene_sha256 = g
        .new_dataset_builder()
        .with_data(&[0u8; 32][..])
        .create("scene_sha256")?;
    let bytes = column("bytes")?;
    super::layout::write_names_attr(&bytes, super::layout::ATTR_NAMES, &SLOTS)?;
    Ok(CheckpointDatasets {
        state: state.try_into().map_err(|_| "three slots")?,
        wall: wall.try_into().map_err(|_| "three slots")?,
        bytes,
        frames: column("frames")?,
        events: column("events")?,
        responses: column("responses")?,
        time,
        step: column("step")?,
        sha256,
        scene_sha256,
    })
}

/// Opens the group of an existing recording; `None` for a recording made
/// before checkpoints existed.
pub fn open(file: &File) -> hdf5::Result<Option<CheckpointDatasets>> {
    if !file.link_exists(GROUP) {
        return Ok(None);
    }
    let g = file.group(GROUP)?;
    let slot_sets = |prefix: &str| -> hdf5::Result<[Dataset; 3]> {
        let sets = SLOTS
            .iter()
            .map(|s| g.dataset(&format!("{prefix}_{s}")))
            .collect::<hdf5::Result<Vec<_>>>()?;
        Ok(sets.try_into().map_err(|_| "three slots")?)
    };
    Ok(Some(CheckpointDatasets {
        state: slot_sets("state")?,
        wall: slot_sets("wall_seconds")?,
        bytes: g.dataset("bytes")?,
        frames: g.dataset("frames")?,
        events: g.dataset("events")?,
        responses: g.dataset("responses")?,
        time: g.dataset("time")?,
        step: g.dataset("step")?,
        sha256: g.dataset("sha256")?,
        scene_sha256: g.dataset("scene_sha256")?,
    }))
}

/// The hash a slot carries: of its state, rows, time, step and scene hash.
fn digest(state: &[u8], rows: Rows, time: f64, step: u64, scene: &[u8; 32]) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update(state);
    for v in [
        rows.frames,
        rows.events,
        rows.responses,
        time.to_bits(),
        step,
    ] {
        h.update(v.to_le_bytes());
    }
    h.update(scene);
    h.finalize().into()
}

/// Writes element `slot` of a fixed 1-D table.
fn put<T: hdf5::H5Type>(ds: &Dataset, slot: usize, value: T) -> hdf5::Result<()> {
    ds.write_slice(ArrayView1::from(&[value][..]), slot..slot + 1)
}

/// Sets `ds` to exactly `data`.
fn put_all<T: hdf5::H5Type>(ds: &Dataset, data: &[T]) -> hdf5::Result<()> {
    ds.resize([data.len()])?;
    if data.is_empty() {
        return Ok(());
    }
    ds.write_slice(ArrayView1::from(data), 0..data.len())
}

impl CheckpointDatasets {
    /// Writes `c` into its slot, taken when the recording held `rows`.
    pub fn write(&self, file: &File, c: &Checkpoint, rows: Rows) -> hdf5::Result<()> {
        let k = c.slot;
        // Invalid while it is rewritten: a death halfway leaves an empty slot.
        put(&self.bytes, k, 0u64)?;
        file.flush()?;
        put_all(&self.state[k], &c.state)?;
        put_all(&self.wall[k], &c.wall)?;
        put(&self.frames, k, rows.frames)?;
        put(&self.events, k, rows.events)?;
        put(&self.responses, k, rows.responses)?;
        put(&self.time, k, c.time)?;
        put(&self.step, k, c.step)?;
        let hash = digest(&c.state, rows, c.time, c.step, &c.scene_sha256);
        self.sha256.write_slice(
            ArrayView2::from_shape((1, 32), &hash[..]).map_err(|e| e.to_string())?,
            (k..k + 1, ..),
        )?;
        self.scene_sha256
            .write_slice(ArrayView1::from(&c.scene_sha256[..]), 0..32)?;
        file.flush()?;
        put(&self.bytes, k, c.state.len() as u64)?;
        file.flush()
    }

    /// The scene hash the recording's checkpoints were taken for (zeros
    /// before the first).
    pub fn scene_sha256(&self) -> hdf5::Result<[u8; 32]> {
        let v = self.scene_sha256.read_raw::<u8>()?;
        v.try_into()
            .map_err(|_| hdf5::Error::from("checkpoint/scene_sha256 is not 32 bytes"))
    }

    /// Slot `k` as written, `None` when empty; `Err` with the reason when its
    /// contents do not match its hash.
    pub fn read(&self, k: usize) -> hdf5::Result<Result<Option<SavedCheckpoint>, String>> {
        let n = self.bytes.read_raw::<u64>()?;
        let len = n.get(k).copied().unwrap_or(0) as usize;
        if len == 0 {
            return Ok(Ok(None));
        }
        let state = self.state[k].read_raw::<u8>()?;
        if state.len() != len {
            return Ok(Err(format!(
                "slot {} holds {} bytes, its length says {len}",
                SLOTS[k],
                state.len()
            )));
        }
        let at = |ds: &Dataset| -> hdf5::Result<u64> {
            Ok(ds.read_raw::<u64>()?.get(k).copied().unwrap_or(0))
        };
        let rows = Rows {
            frames: at(&self.frames)?,
            events: at(&self.events)?,
            responses: at(&self.responses)?,
        };
        let time = self
            .time
            .read_raw::<f64>()?
            .get(k)
            .copied()
            .unwrap_or(f64::NAN);
        let step = at(&self.step)?;
        let sha = self.sha256.read_raw::<u8>()?;
        let scene_sha256 = self.scene_sha256()?;
        let stored = sha.get(32 * k..32 * k + 32).unwrap_or(&[]);
        if stored != digest(&state, rows, time, step, &scene_sha256) {
            return Ok(Err(format!(
                "slot {} does not match its SHA-256 (written when the run died?)",
                SLOTS[k]
            )));
        }
        Ok(Ok(Some(SavedCheckpoint {
            slot: k,
            rows,
            time,
            step,
            state,
            wall: self.wall[k].read_raw::<f64>()?,
            scene_sha256,
        })))
    }
}
