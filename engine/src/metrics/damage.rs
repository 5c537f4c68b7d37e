//! Damage totals at the end of a run and where a spring first yielded.

use crate::pipeline::world::World;
use crate::record::{MemberKind, SpringState};

/// Springs by the state they reached, and interfaces separated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DamageSummary {
    pub cracked: u32,
    pub yielded: u32,
    pub crushed: u32,
    pub fractured: u32,
    pub separated: u32,
}

impl DamageSummary {
    /// Counts the springs in use by their state now (a state is the worst one
    /// a spring has reached).
    pub fn of(w: &World) -> DamageSummary {
        let (ifs, sp) = (&w.topology.interfaces, &w.topology.springs);
        let mut d = DamageSummary {
            separated: w.log.counters.separations,
            ..Default::default()
        };
        for i in 0..ifs.len() {
            for k in 0..ifs.spring_count[i] as usize {
                match sp.state[i * sp.stride + k] {
                    SpringState::Elastic => {}
                    SpringState::Cracked => d.cracked += 1,
                    SpringState::Yielded => d.yielded += 1,
                    SpringState::Crushed => d.crushed += 1,
                    SpringState::Fractured => d.fractured += 1,
                }
            }
        }
        d
    }
}

/// One side of an interface, as [`place`] needs it.
#[derive(Clone, Copy, Debug)]
pub struct Side {
    pub kind: MemberKind,
    pub storey: u32,
    /// Height of the block's centre at rest \[m\].
    pub z: f64,
}

/// Where an interface sits in the frame: whether it is a column end, its
/// storey, and words for it (`column end, storey 1, bottom`, `beam, level 2`).
pub fn place(a: Side, b: Side) -> (bool, u32, String) {
    let is_column = |k| k == MemberKind::Column;
    if is_column(a.kind) != is_column(b.kind) {
        let (col, other) = if is_column(a.kind) { (a, b) } else { (b, a) };
        let end = if other.z < col.z { "bottom" } else { "top" };
        let s = col.storey;
        (true, s, format!("column end, storey {s}, {end}"))
    } else if a.kind == MemberKind::Beam || b.kind == MemberKind::Beam {
        (false, a.storey, format!("beam, level {}", a.storey))
    } else {
        let s = a.storey;
        (false, s, format!("{} inside, storey {s}", a.kind.name()))
    }
}

/// Where interface `i` of the world sits (see [`place`]).
pub fn place_in(w: &World, i: usize) -> (bool, u32, String) {
    let side = |blk: u32| {
        let blk = blk as usize;
        let rest = w
            .bodies
            .reference_position
            .get(blk)
            .copied()
            .unwrap_or(w.bodies.blocks.position[blk]);
        Side {
            kind: w.bodies.blocks.info[blk].kind,
            storey: w.bodies.blocks.info[blk].storey,
            z: rest.z,
        }
    };
    place(
        side(w.topology.interfaces.block_a[i]),
        side(w.topology.interfaces.block_b[i]),
    )
}
