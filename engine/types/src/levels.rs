//! The floor levels of a frame at rest: which blocks stand for each floor, the
//! storey heights, and which block is above which on each column line. Drift,
//! floor displacements and the collapse test are all measured on these blocks
//! (docs/results.md).

use crate::{MemberKind, ModelRecord};

/// One block as the level finder needs it.
#[derive(Clone, Copy, Debug)]
pub struct LevelBlock {
    pub kind: MemberKind,
    pub storey: u32,
    pub grid: [u32; 2],
    /// Top of the block at rest \[m\] (centre z plus half height).
    pub top: f64,
}

/// The levels of a frame: level 0 the foundations, then each floor bottom up.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Levels {
    /// Blocks that stand for each level: foundations, then the joints (or
    /// slab-column floor blocks) of each floor. A top storey without a floor
    /// (a bare column) is represented by the top block of each column line.
    pub blocks: Vec<Vec<usize>>,
    /// Mean top of each level's blocks at rest \[m\].
    pub top: Vec<f64>,
    /// Per storey (index k − 1 for the storey under level k): the column lines
    /// as `(block of level k, block of level k − 1, height at rest [m])`.
    pub lines: Vec<Vec<(usize, usize, f64)>>,
    /// The roof: every non-column block of the top level (beams included).
    pub roof: Vec<usize>,
}

impl Levels {
    /// Levels of a model as recorded (initial positions).
    pub fn of_model(m: &ModelRecord) -> Levels {
        let blocks: Vec<LevelBlock> = m
            .blocks
            .iter()
            .zip(&m.initial_positions)
            .map(|(b, p)| LevelBlock {
                kind: b.kind,
                storey: b.storey,
                grid: b.grid,
                top: p[2] + b.half_extents[2],
            })
            .collect();
        Levels::new(&blocks)
    }

    pub fn new(blocks: &[LevelBlock]) -> Levels {
        let top_storey = blocks.iter().map(|b| b.storey).max().unwrap_or(0) as usize;
        let mut by_storey: Vec<Vec<usize>> = vec![Vec::new(); top_storey + 1];
        for (i, b) in blocks.iter().enumerate() {
            match b.kind {
                MemberKind::Foundation => by_storey[0].push(i),
                MemberKind::Joint | MemberKind::Slab => by_storey[b.storey as usize].push(i),
                _ => {}
            }
        }
        let floored = by_storey.iter().rposition(|l| !l.is_empty()).unwrap_or(0);
        if top_storey > floored && !by_storey[0].is_empty() {
            // Columns rise above the last floor: their top blocks cap the frame.
            let mut caps: Vec<usize> = Vec::new();
            for (i, b) in blocks.iter().enumerate() {
                if b.kind != MemberKind::Column || b.storey as usize != top_storey {
                    continue;
                }
                match caps.iter_mut().find(|c| blocks[**c].grid == b.grid) {
                    Some(c) if blocks[*c].top < b.top => *c = i,
                    Some(_) => {}
                    None => caps.push(i),
                }
            }
            by_storey[top_storey] = caps;
        }
        let levels: Vec<Vec<usize>> = by_storey.into_iter().filter(|l| !l.is_empty()).collect();
        let mean_top = |l: &[usize]| l.iter().map(|&i| blocks[i].top).sum::<f64>() / l.len() as f64;
        let top: Vec<f64> = levels.iter().map(|l| mean_top(l)).collect();
        let lines = (1..levels.len())
            .map(|k| {
                levels[k]
                    .iter()
                    .filter_map(|&up| {
                        let grid = blocks[up].grid;
                        let down = *levels[k - 1].iter().find(|&&d| blocks[d].grid == grid)?;
                        Some((up, down, blocks[up].top - blocks[down].top))
                    })
                    .collect()
            })
            .collect();
        let roof = match levels.last() {
            Some(l) if levels.len() > 1 => {
                let s = blocks[l[0]].storey;
                let mut roof: Vec<usize> = (0..blocks.len())
                    .filter(|&i| {
                        blocks[i].storey == s
                            && matches!(
                                blocks[i].kind,
                                MemberKind::Beam | MemberKind::Joint | MemberKind::Slab
                            )
                    })
                    .collect();
                if roof.is_empty() {
                    roof = l.clone();
                }
                roof
            }
            _ => Vec::new(),
        };
        Levels {
            blocks: levels,
            top,
            lines,
            roof,
        }
    }

    /// Number of storeys (levels above the foundations).
    pub fn storeys(&self) -> usize {
        self.blocks.len().saturating_sub(1)
    }

    /// Height of each storey at rest \[m\], ground storey first.
    pub fn storey_heights(&self) -> Vec<f64> {
        self.top.windows(2).map(|w| w[1] - w[0]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(kind: MemberKind, storey: u32, grid: [u32; 2], top: f64) -> LevelBlock {
        LevelBlock {
            kind,
            storey,
            grid,
            top,
        }
    }

    #[test]
    fn a_portal_has_one_storey_of_its_joint_height() {
        let f = MemberKind::Foundation;
        let blocks = [
            block(f, 0, [0, 0], 0.0),
            block(f, 0, [1, 0], 0.0),
            block(MemberKind::Column, 1, [0, 0], 2.5),
            block(MemberKind::Column, 1, [1, 0], 2.5),
            block(MemberKind::Joint, 1, [0, 0], 3.0),
            block(MemberKind::Joint, 1, [1, 0], 3.0),
            block(MemberKind::Beam, 1, [0, 0], 3.0),
        ];
        let l = Levels::new(&blocks);
        assert_eq!(l.storeys(), 1);
        assert_eq!(l.storey_heights(), vec![3.0]);
        assert_eq!(l.lines[0], vec![(4, 0, 3.0), (5, 1, 3.0)]);
        assert_eq!(l.roof, vec![4, 5, 6]);
    }

    #[test]
    fn a_bare_column_is_capped_by_its_top_block() {
        let blocks = [
            block(MemberKind::Foundation, 0, [0, 0], 0.0),
            block(MemberKind::Column, 1, [0, 0], 2.0),
            block(MemberKind::Column, 1, [0, 0], 4.0),
        ];
        let l = Levels::new(&blocks);
        assert_eq!(l.blocks, vec![vec![0], vec![2]]);
        assert_eq!(l.storey_heights(), vec![4.0]);
        assert_eq!(l.roof, vec![2]);
    }
}
