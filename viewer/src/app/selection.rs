//! What the user can select in live mode and what a picked block shows: pure
//! functions over the static model, tested without a window.

use std::collections::BTreeSet;

use types::{BlockState, Frame, MemberKind, ModelRecord, SpringState};

/// Blocks of the column on grid line `grid`, in every storey or in one.
pub fn column_blocks(model: &ModelRecord, grid: [u32; 2], storey: Option<u32>) -> BTreeSet<usize> {
    model
        .blocks
        .iter()
        .enumerate()
        .filter(|(_, b)| {
            b.kind == MemberKind::Column && b.grid == grid && storey.is_none_or(|s| b.storey == s)
        })
        .map(|(i, _)| i)
        .collect()
}

/// Blocks of every column of one storey.
pub fn storey_columns(model: &ModelRecord, storey: u32) -> BTreeSet<usize> {
    model
        .blocks
        .iter()
        .enumerate()
        .filter(|(_, b)| b.kind == MemberKind::Column && b.storey == storey)
        .map(|(i, _)| i)
        .collect()
}

/// Blocks of the same member as `block`.
pub fn member_blocks(model: &ModelRecord, block: usize) -> BTreeSet<usize> {
    let Some(member) = model.blocks.get(block).map(|b| b.member) else {
        return BTreeSet::new();
    };
    model
        .blocks
        .iter()
        .enumerate()
        .filter(|(_, b)| b.member == member)
        .map(|(i, _)| i)
        .collect()
}

/// What the side panel shows about a picked block.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockInfo {
    pub block: usize,
    pub member: String,
    pub kind: MemberKind,
    pub storey: u32,
    pub grid: [u32; 2],
    /// Worst spring state of its interfaces (or free debris).
    pub state: BlockState,
    /// Damage index, 0..1 ([`crate::damage`]).
    pub index: f32,
    /// Share of its springs removed, by count (the recording's `block_damage`).
    pub damage: f32,
    pub speed: f64,
    /// Interfaces of the block: neighbour and the count of springs per state.
    pub interfaces: Vec<InterfaceInfo>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct InterfaceInfo {
    pub interface: usize,
    pub neighbour: usize,
    /// Springs per [`SpringState`], index = state.
    pub springs: [u32; 5],
}

pub fn block_info(
    model: &ModelRecord,
    frame: &Frame,
    velocities: &[[f64; 3]],
    block: usize,
) -> Option<BlockInfo> {
    let b = model.blocks.get(block)?;
    let member = model
        .members
        .get(b.member as usize)
        .map(|m| m.label.clone())
        .unwrap_or_else(|| format!("{} #{}", b.kind.name(), b.member));
    let interfaces = model
        .interfaces
        .iter()
        .enumerate()
        .filter(|(_, f)| f.block_a as usize == block || f.block_b as usize == block)
        .map(|(k, f)| {
            let mut springs = [0u32; 5];
            let start = f.spring_start as usize;
            for s in start..start + f.spring_count as usize {
                let state = frame
                    .spring_states
                    .get(s)
                    .and_then(|&v| SpringState::from_u8(v))
                    .unwrap_or_default();
                springs[state as usize] += 1;
            }
            InterfaceInfo {
                interface: k,
                neighbour: if f.block_a as usize == block {
                    f.block_b
                } else {
                    f.block_a
                } as usize,
                springs,
            }
        })
        .collect();
    let v = velocities.get(block).copied().unwrap_or_default();
    Some(BlockInfo {
        block,
        member,
        kind: b.kind,
        storey: b.storey,
        grid: b.grid,
        state: frame
            .block_state
            .get(block)
            .and_then(|&s| BlockState::from_u8(s))
            .unwrap_or_default(),
        index: crate::damage::block_index(model, frame)
            .get(block)
            .copied()
            .unwrap_or(0.0),
        damage: frame.block_damage.get(block).copied().unwrap_or(0.0),
        speed: (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(),
        interfaces,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use types::{BlockRecord, InterfaceRecord, MemberRecord, SpringKind, SpringRecord};

    /// Two column lines, two storeys, one block per column per storey, and a beam.
    fn model() -> ModelRecord {
        let col = |grid, storey, member| BlockRecord {
            half_extents: [0.2, 0.2, 1.5],
            mass: 1.0,
            kind: MemberKind::Column,
            member,
            storey,
            grid,
            kinematic: false,
        };
        let mut blocks = vec![
            col([0, 0], 1, 0),
            col([1, 0], 1, 1),
            col([0, 0], 2, 2),
            col([1, 0], 2, 3),
        ];
        blocks.push(BlockRecord {
            kind: MemberKind::Beam,
            member: 4,
            ..col([0, 0], 1, 4)
        });
        ModelRecord {
            blocks,
            interfaces: vec![InterfaceRecord {
                block_a: 0,
                block_b: 2,
                spring_start: 0,
                spring_count: 3,
            }],
            springs: (0..3)
                .map(|_| SpringRecord {
                    interface: 0,
                    kind: SpringKind::ConcreteCore,
                    local: [0.0, 0.0],
                    area: 0.01,
                })
                .collect(),
            members: (0..5)
                .map(|i| MemberRecord {
                    kind: MemberKind::Column,
                    label: format!("member {i}"),
                })
                .collect(),
            ..ModelRecord::default()
        }
    }

    #[test]
    fn a_column_line_spans_storeys_and_excludes_beams() {
        let m = model();
        assert_eq!(column_blocks(&m, [0, 0], None), BTreeSet::from([0, 2]));
        assert_eq!(column_blocks(&m, [0, 0], Some(2)), BTreeSet::from([2]));
        assert_eq!(storey_columns(&m, 1), BTreeSet::from([0, 1]));
        assert_eq!(member_blocks(&m, 3), BTreeSet::from([3]));
        assert!(member_blocks(&m, 99).is_empty());
    }

    #[test]
    fn picked_block_lists_its_springs_by_state() {
        let m = model();
        let frame = Frame {
            spring_states: vec![0, 1, 4],
            block_state: vec![1, 0, 0, 0, 0],
            ..Frame::default()
        };
        let info = block_info(&m, &frame, &[[3.0, 4.0, 0.0]], 2).unwrap();
        assert_eq!(info.member, "member 2");
        assert_eq!(info.storey, 2);
        assert_eq!(info.interfaces.len(), 1);
        assert_eq!(info.interfaces[0].neighbour, 0);
        assert_eq!(info.interfaces[0].springs, [1, 1, 0, 0, 1]);
        let first = block_info(&m, &frame, &[[3.0, 4.0, 0.0]], 0).unwrap();
        assert_eq!(first.state, BlockState::Cracked);
        // Elastic, cracked (0.1) and fractured (1) springs of equal area.
        assert!((first.index - 1.1 / 3.0).abs() < 1e-6, "{}", first.index);
        assert_eq!(first.speed, 5.0);
        assert!(block_info(&m, &frame, &[], 9).is_none());
    }
}
