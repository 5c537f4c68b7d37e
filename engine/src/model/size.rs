//! How big a scene's model will be, counted from the scene before any of it is
//! generated, so that a model too large for memory is refused with its figures
//! instead of aborting the process half-way through allocating it.
//!
//! The counts follow the generator (`frame::generate`) exactly; the memory is
//! the model's arrays (blocks, interfaces, spring slots at the padded stride),
//! the recorded copy of the model and one frame, times a margin for vectors
//! growing by doubling and the stages' own arrays.

use crate::bond::{ConcreteHistory, ShearHistory, SpringLaw, SteelHistory};
use crate::record::{SpringRecord, SpringState};
use crate::scene::{Division, Scene, SceneError};

/// Largest estimated memory of a model accepted by default \[bytes\]: 8 GiB
/// (`rubble run --max-memory-gb` sets another).
pub const MAX_MODEL_BYTES: u64 = 8 << 30;

/// Counts and memory of the model a scene generates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelSize {
    pub blocks: u64,
    pub interfaces: u64,
    /// Springs in use.
    pub springs: u64,
    /// Spring slots allocated: interfaces x the largest section's springs.
    pub slots: u64,
    /// Estimated memory \[bytes\].
    pub bytes: u64,
}

/// Bytes per block: the block arrays, the recorded block and its frame rows.
const BLOCK_BYTES: u64 = 420 + 64 + 90;
/// Bytes per interface: anchors, axes, lengths, counts, the record.
const INTERFACE_BYTES: u64 = 260 + 16;
/// Growth of vectors built by pushing, and the stages' per-slot scratch.
const MARGIN: f64 = 1.6;

fn slot_bytes() -> u64 {
    let per_slot = std::mem::size_of::<[f64; 2]>()
        + 1
        + std::mem::size_of::<f64>()
        + std::mem::size_of::<SpringLaw>()
        + 2 * std::mem::size_of::<SpringState>()
        + std::mem::size_of::<[f64; 3]>();
    per_slot as u64
}

/// Bytes per spring in use beyond its slot: its law's history (the larger of
/// the two laws') and its slip.
fn history_bytes() -> u64 {
    let law = std::mem::size_of::<ConcreteHistory>().max(std::mem::size_of::<SteelHistory>());
    (law + std::mem::size_of::<ShearHistory>()) as u64
}

/// The sizes of the model `scene` generates, in saturating arithmetic (a
/// scene asking for absurd counts gets absurd figures, never an overflow).
pub fn estimate(scene: &Scene) -> ModelSize {
    let f = &scene.frame;
    let per_section: Vec<u64> = scene
        .sections
        .iter()
        .map(|s| {
            let cells = super::lattice::cells(s, scene.lattice.refinement, scene.lattice.placement);
            (cells.len() + s.bars.len()) as u64
        })
        .collect();
    let springs_of = |section: usize| per_section.get(section).copied().unwrap_or(0);
    let stride = per_section.iter().copied().max().unwrap_or(0);
    let (nx, ny) = (f.bays_x.len() as u64 + 1, f.bays_y.len() as u64 + 1);
    let points = nx * ny;
    let (bpc, bpb) = (u64::from(f.blocks_per_column), u64::from(f.blocks_per_beam));
    let h = |s: usize| scene.sections.get(s).map_or(0.0, |s| s.h);
    // The frame's foundations (none without a frame), and the loose cuboids.
    let mut blocks = if f.storeys.is_empty() { 0 } else { points };
    blocks = blocks.saturating_add(scene.cuboids.len() as u64);
    let mut interfaces = 0u64;
    let mut springs = 0u64;
    let mut add = |b: u64, i: u64, section: usize| {
        blocks = blocks.saturating_add(b);
        interfaces = interfaces.saturating_add(i);
        springs = springs.saturating_add(i.saturating_mul(springs_of(section)));
    };
    for k in 0..f.storeys.len() {
        let col = f.column_section.get(k).copied().unwrap_or(0);
        add(points * bpc, points * bpc, col);
        let bx = f.beam_x_section.get(k).copied().unwrap_or(0);
        let by = f.beam_y_section.get(k).copied().unwrap_or(0);
        let mut depth: f64 = 0.0;
        if nx > 1 {
            depth = depth.max(h(bx));
        }
        if ny > 1 {
            depth = depth.max(h(by));
        }
        if f.division == Division::SlabColumn && depth == 0.0 {
            depth = f.slab_thickness;
        }
        if depth == 0.0 {
            continue;
        }
        add(points, points, col);
        for (along, lines, section) in [(nx, ny, bx), (ny, nx, by)] {
            if along < 2 {
                continue;
            }
            let beams = lines * (along - 1);
            match f.division {
                Division::SlabColumn => add(0, beams, section),
                Division::BeamColumnJoint => add(beams * bpb, beams * (bpb + 1), section),
            }
        }
    }
    let slots = interfaces.saturating_mul(stride);
    let raw = blocks as f64 * BLOCK_BYTES as f64
        + interfaces as f64 * INTERFACE_BYTES as f64
        + slots as f64 * slot_bytes() as f64
        + springs as f64
            * (std::mem::size_of::<SpringRecord>() as u64 + 1 + history_bytes()) as f64;
    ModelSize {
        blocks,
        interfaces,
        springs,
        slots,
        bytes: (raw * MARGIN).min(u64::MAX as f64) as u64,
    }
}

/// Refuses a scene whose model would need more than `max_bytes`, naming its
/// counts and the estimated memory; returns the estimate otherwise.
pub fn check(scene: &Scene, max_bytes: u64) -> Result<ModelSize, SceneError> {
    let size = estimate(scene);
    // Indices of blocks, interfaces and springs are stored as 32-bit numbers.
    let indexable = size.blocks < u64::from(u32::MAX) && size.slots < u64::from(u32::MAX);
    if size.bytes <= max_bytes && indexable {
        return Ok(size);
    }
    Err(scene.frame.origin.error(format!(
        "the model would have {} blocks, {} interfaces and {} springs and need about {} of \
         memory, over the maximum of {}{}: use fewer storeys or bays, fewer blocks per member \
         (blocks_per_column, blocks_per_beam), fewer bars or a coarser lattice (or raise the \
         maximum: rubble run --max-memory-gb)",
        size.blocks,
        size.interfaces,
        size.springs,
        gigabytes(size.bytes),
        gigabytes(max_bytes),
        if indexable {
            ""
        } else {
            " (and more than 4294967295 blocks or spring slots)"
        }
    )))
}

/// `8.0 GB`-style figure of a byte count (GiB, as memory is sold and shown).
pub fn gigabytes(bytes: u64) -> String {
    let gb = bytes as f64 / (1u64 << 30) as f64;
    if gb >= 100.0 {
        format!("{gb:.0} GB")
    } else if gb >= 0.1 {
        format!("{gb:.1} GB")
    } else {
        format!("{:.0} MB", bytes as f64 / (1u64 << 20) as f64)
    }
}
