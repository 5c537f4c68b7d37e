//! Plain data a run emits: the model, the frames, the events and the summary.

/// Kind of structural member a block belongs to (docs/ARCHITECTURE.md, "The model").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[repr(u8)]
pub enum MemberKind {
    Column = 0,
    Beam = 1,
    Joint = 2,
    Slab = 3,
    Foundation = 4,
}

impl MemberKind {
    pub const ALL: [MemberKind; 5] = [
        MemberKind::Column,
        MemberKind::Beam,
        MemberKind::Joint,
        MemberKind::Slab,
        MemberKind::Foundation,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MemberKind::Column => "column",
            MemberKind::Beam => "beam",
            MemberKind::Joint => "joint",
            MemberKind::Slab => "slab",
            MemberKind::Foundation => "foundation",
        }
    }

    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(v as usize).copied()
    }
}

/// Kind of a spring: which lattice of the section it represents, or a bar.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[repr(u8)]
pub enum SpringKind {
    ConcreteShell = 0,
    ConcreteCore = 1,
    Steel = 2,
}

impl SpringKind {
    pub const ALL: [SpringKind; 3] = [Self::ConcreteShell, Self::ConcreteCore, Self::Steel];

    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(v as usize).copied()
    }

    pub fn name(self) -> &'static str {
        match self {
            SpringKind::ConcreteShell => "concrete shell",
            SpringKind::ConcreteCore => "concrete core",
            SpringKind::Steel => "steel",
        }
    }
}

/// Damage state of one spring, ordered by severity (docs/spring-laws.md).
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    serde::Serialize,
    serde::Deserialize,
)]
#[repr(u8)]
pub enum SpringState {
    #[default]
    Elastic = 0,
    Cracked = 1,
    Yielded = 2,
    Crushed = 3,
    Fractured = 4,
}

impl SpringState {
    pub const ALL: [SpringState; 5] = [
        Self::Elastic,
        Self::Cracked,
        Self::Yielded,
        Self::Crushed,
        Self::Fractured,
    ];

    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(v as usize).copied()
    }

    /// Crushed and fractured springs are removed from the model for good.
    pub fn is_removed(self) -> bool {
        matches!(self, SpringState::Crushed | SpringState::Fractured)
    }

    pub fn name(self) -> &'static str {
        match self {
            SpringState::Elastic => "elastic",
            SpringState::Cracked => "cracked",
            SpringState::Yielded => "yielded",
            SpringState::Crushed => "crushed",
            SpringState::Fractured => "fractured",
        }
    }
}

/// Damage state of a block for display: the worst state among the springs on its
/// interfaces, or `FreeDebris` once every interface of the block is gone.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum BlockState {
    #[default]
    Intact = 0,
    Cracked = 1,
    Yielded = 2,
    Broken = 3,
    FreeDebris = 4,
    /// Destroyed by a blast (`remove`): no longer part of the model; not drawn.
    Removed = 5,
}

impl BlockState {
    pub const ALL: [BlockState; 6] = [
        Self::Intact,
        Self::Cracked,
        Self::Yielded,
        Self::Broken,
        Self::FreeDebris,
        Self::Removed,
    ];

    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(v as usize).copied()
    }

    pub fn name(self) -> &'static str {
        match self {
            BlockState::Intact => "intact",
            BlockState::Cracked => "cracked",
            BlockState::Yielded => "yielded",
            BlockState::Broken => "crushed/fractured",
            BlockState::FreeDebris => "free debris",
            BlockState::Removed => "removed",
        }
    }
}

/// Static description of one block, written once per recording.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockRecord {
    /// Half-extents along the block's local x, y, z axes \[m\].
    pub half_extents: [f64; 3],
    pub mass: f64,
    pub kind: MemberKind,
    /// Index of the structural member the block was cut from.
    pub member: u32,
    /// Storey: 1 = ground storey; floor blocks of level k carry k; foundations 0.
    pub storey: u32,
    /// Grid position: column line indices (i, j); beams carry the lower end's line.
    pub grid: [u32; 2],
    /// Kinematic blocks (foundations) follow the ground instead of integrating.
    pub kinematic: bool,
}

/// Static description of one interface (a bond between two adjacent blocks).
#[derive(Clone, Debug, PartialEq)]
pub struct InterfaceRecord {
    pub block_a: u32,
    pub block_b: u32,
    /// First spring of this interface in the spring list; springs are contiguous.
    pub spring_start: u32,
    pub spring_count: u32,
}

/// Static description of one spring.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringRecord {
    pub interface: u32,
    pub kind: SpringKind,
    /// Position in the interface plane \[m\], along its two in-plane axes.
    pub local: [f64; 2],
    /// Representative area \[m²\].
    pub area: f64,
}

/// Static description of one structural member.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MemberRecord {
    pub kind: MemberKind,
    /// Human-readable label, e.g. "column C(1,0) storey 2".
    pub label: String,
}

/// Everything about a model that does not change during a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelRecord {
    pub blocks: Vec<BlockRecord>,
    pub interfaces: Vec<InterfaceRecord>,
    pub springs: Vec<SpringRecord>,
    pub members: Vec<MemberRecord>,
    /// Initial block positions \[m\] (before settling), world frame, z up.
    pub initial_positions: Vec<[f64; 3]>,
}

/// Energies at one instant \[J\]. The balance closes when
/// `kinetic + potential + bond_work + damping + impact + friction - input_work`
/// stays at its value at t = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Energies {
    pub kinetic: f64,
    /// Gravitational potential relative to the configuration at t = 0.
    pub potential: f64,
    /// Elastic energy stored in the springs now.
    pub strain: f64,
    /// Cumulative work absorbed by the springs (stored + dissipated by damage).
    pub bond_work: f64,
    /// Cumulative energy dissipated by damping.
    pub damping: f64,
    /// Cumulative energy lost in impacts (normal restitution).
    pub impact: f64,
    /// Cumulative energy lost to contact friction.
    pub friction: f64,
    /// Cumulative work done on the structure by the ground motion and loads.
    pub input_work: f64,
}

impl Energies {
    pub const NAMES: [&'static str; 8] = [
        "kinetic",
        "potential",
        "strain",
        "bond_work",
        "damping",
        "impact",
        "friction",
        "input_work",
    ];

    pub fn to_array(&self) -> [f64; 8] {
        [
            self.kinetic,
            self.potential,
            self.strain,
            self.bond_work,
            self.damping,
            self.impact,
            self.friction,
            self.input_work,
        ]
    }

    pub fn from_array(a: [f64; 8]) -> Self {
        Energies {
            kinetic: a[0],
            potential: a[1],
            strain: a[2],
            bond_work: a[3],
            damping: a[4],
            impact: a[5],
            friction: a[6],
            input_work: a[7],
        }
    }

    /// Energy dissipated by spring damage: absorbed but no longer stored.
    pub fn damage(&self) -> f64 {
        self.bond_work - self.strain
    }

    /// Total that must stay constant; its drift is the balance error.
    pub fn balance(&self) -> f64 {
        self.kinetic + self.potential + self.bond_work + self.damping + self.impact + self.friction
            - self.input_work
    }
}

/// Counts shown by the viewer and the progress bar.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Counters {
    /// Springs removed (crushed or fractured) so far.
    pub broken_springs: u32,
    /// Interfaces deleted because all their springs were gone.
    pub separations: u32,
    /// Active contacts at this instant.
    pub contacts: u32,
}

/// State of the whole model at one output instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Simulation time \[s\]; negative during the gravity settling phase.
    pub time: f64,
    /// Block centre positions \[m\], `[N][3]`.
    pub positions: Vec<[f64; 3]>,
    /// Block orientations as unit quaternions `(x, y, z, w)`, `[N][4]`.
    pub orientations: Vec<[f64; 4]>,
    /// Block linear velocities [m/s], `[N][3]`.
    pub velocities: Vec<[f64; 3]>,
    /// Fraction of the block's original springs that are removed, 0..1.
    pub block_damage: Vec<f32>,
    /// [`BlockState`] as `u8`, per block.
    pub block_state: Vec<u8>,
    /// [`SpringState`] as `u8`, per spring.
    pub spring_states: Vec<u8>,
    pub energies: Energies,
    pub counters: Counters,
    /// Energy balance error at this instant, relative to the largest energy
    /// the run has held (positive: energy appeared); 0 in recordings made
    /// before it was stored.
    pub balance_error: f64,
}

/// What caused an event in the failure sequence.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[repr(u8)]
pub enum EventCause {
    Cracked = 0,
    Yielded = 1,
    Crushed = 2,
    Fractured = 3,
    /// The interface lost its last spring: the two blocks are apart.
    Separated = 4,
    /// A scheduled or interactive `remove`/`cut` acted on it.
    Removed = 5,
}

impl EventCause {
    pub const ALL: [EventCause; 6] = [
        Self::Cracked,
        Self::Yielded,
        Self::Crushed,
        Self::Fractured,
        Self::Separated,
        Self::Removed,
    ];

    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(v as usize).copied()
    }

    pub fn name(self) -> &'static str {
        match self {
            EventCause::Cracked => "cracked",
            EventCause::Yielded => "yielded",
            EventCause::Crushed => "crushed",
            EventCause::Fractured => "fractured",
            EventCause::Separated => "separated",
            EventCause::Removed => "removed",
        }
    }
}

/// One entry of the failure sequence (like YADE's crack recorder).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Event {
    pub time: f64,
    pub cause: EventCause,
    pub interface: u32,
    /// The spring concerned; `u32::MAX` for interface-level events.
    pub spring: u32,
}

/// Wall time spent in one stage of the step.
#[derive(Clone, Debug, PartialEq)]
pub struct StageTiming {
    pub name: String,
    pub seconds: f64,
    pub calls: u64,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunStatus {
    Completed,
    /// Stopped by the user (Ctrl-C) at the given time.
    Interrupted {
        time: f64,
    },
    /// The state went non-finite; the message names block, time and stage.
    NonFinite {
        message: String,
    },
    /// The recording could not be written (disk full, I/O error); the message
    /// names the file and the reason. What was committed before stays readable.
    RecordingFailed {
        message: String,
    },
}

impl RunStatus {
    pub fn label(&self) -> String {
        match self {
            RunStatus::Completed => "completed".into(),
            RunStatus::Interrupted { time } => format!("interrupted at t = {time:.4} s"),
            RunStatus::NonFinite { message } => format!("non-finite: {message}"),
            RunStatus::RecordingFailed { message } => format!("recording failed: {message}"),
        }
    }
}

/// Figures known at the end of a run, stored at the end of the recording.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    pub status: RunStatus,
    pub steps: u64,
    pub wall_seconds: f64,
    /// Time step used in the main phase \[s\] (the smallest one if it changed).
    pub time_step: f64,
    pub end_time: f64,
    pub broken_springs: u32,
    pub separations: u32,
    /// Largest |balance drift| over the run divided by the energy scale.
    pub energy_error: f64,
    pub stages: Vec<StageTiming>,
    /// Named scalar results (collapse duration, debris extents, ...), SI units.
    pub metrics: Vec<(String, f64)>,
    /// The debris field after the run, for scenes with contacts.
    pub debris: Option<DebrisGrid>,
}

/// Pile-height map and mass against distance from the footprint.
#[derive(Clone, Debug, PartialEq)]
pub struct DebrisGrid {
    /// Lower-left corner of the grid \[m\].
    pub origin: [f64; 2],
    /// Cell side \[m\].
    pub cell: f64,
    pub nx: u32,
    pub ny: u32,
    /// Highest debris top per cell, `ny` rows of `nx` from −y to +y \[m\].
    pub heights: Vec<f64>,
    /// Mass \[kg\] per 1 m band of distance from the footprint; band 0 is inside.
    pub mass_by_distance: Vec<f64>,
}

/// Header of a recording: what is known before the first step.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordingHeader {
    pub scene_name: String,
    /// The scene file's text, verbatim.
    pub scene_text: String,
    pub model: ModelRecord,
    /// Nominal output interval \[s\].
    pub output_interval: f64,
    /// The ground motion applied, if any (the `/ground_motion` group).
    pub ground_motion: Option<crate::AppliedGroundMotion>,
}
