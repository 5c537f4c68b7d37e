//! Interfaces between adjacent blocks and the springs on them, structure of
//! arrays. Springs of interface `i` occupy the slots `i * stride ..` of the
//! spring arrays (fixed stride, so the bond stage can hand each interface its own
//! contiguous chunk in parallel without allocating).

use nalgebra::{Matrix3, Vector3};

use std::ops::Range;

use crate::bond::{ConcreteHistory, ShearHistory, SpringLaw, SteelHistory};
use crate::record::{SpringKind, SpringState};

/// All interfaces. Index `i` of every array describes interface `i`.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct InterfaceSet {
    pub block_a: Vec<u32>,
    pub block_b: Vec<u32>,
    /// Interface centre in the body frame of block A and of block B \[m\].
    pub anchor_a: Vec<Vector3<f64>>,
    pub anchor_b: Vec<Vector3<f64>>,
    /// Interface axes `(n, t1, t2)` as columns, in the body frames of A and B;
    /// `n` points from A to B.
    pub axes_a: Vec<Matrix3<f64>>,
    pub axes_b: Vec<Matrix3<f64>>,
    /// Representative length `l_r = (l1 + l2)/2`, paper eq (1) \[m\].
    pub l_r: Vec<f64>,
    /// Springs in use on the interface (the rest of its stride is padding).
    pub spring_count: Vec<u32>,
    /// Springs not yet removed; the interface separates when it reaches zero.
    pub alive: Vec<u32>,
    /// False once separated (or cut): the blocks meet only through contact.
    pub active: Vec<bool>,
    /// Index of the section the springs were made from.
    pub section: Vec<u32>,
    /// First spring of the interface in the compact numbering of recordings.
    pub first_spring: Vec<u32>,
}

impl InterfaceSet {
    pub fn len(&self) -> usize {
        self.block_a.len()
    }

    pub fn is_empty(&self) -> bool {
        self.block_a.is_empty()
    }
}

/// All spring slots (`interfaces.len() * stride`), and the springs' histories.
///
/// What the bond stage reads and writes every step is kept apart from what
/// only the model build and the recordings read (position, kind, area, law:
/// the stage keeps its own compact copy of those), and each law's history is
/// stored only for the springs of that law: one [`ConcreteHistory`] per
/// lattice spring, one [`SteelHistory`] per bar, one [`ShearHistory`] per
/// spring in use, interface by interface in spring order, with no entries for
/// padding slots.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct SpringSet {
    pub stride: usize,
    /// Position in the interface plane along `(t1, t2)` \[m\].
    pub local: Vec<[f64; 2]>,
    pub kind: Vec<SpringKind>,
    pub area: Vec<f64>,
    pub law: Vec<SpringLaw>,
    pub state: Vec<SpringState>,
    /// State last reported as an event; differs from `state` right after a change.
    pub reported: Vec<SpringState>,
    /// Last force `[normal, t1, t2]` \[N\].
    pub force: Vec<[f64; 3]>,
    /// Histories of the concrete springs.
    pub concrete: Vec<ConcreteHistory>,
    /// Histories of the bars.
    pub steel: Vec<SteelHistory>,
    /// Slip of every spring in use.
    pub shear: Vec<ShearHistory>,
    /// Per interface: where its springs' entries start in `concrete`, `steel`
    /// and `shear`.
    pub history_start: Vec<HistoryStart>,
}

/// First entries of one interface's springs in the history arrays of
/// [`SpringSet`]; its `j`-th concrete spring (in spring order) has the entry
/// `concrete + j`, its `j`-th bar `steel + j` and its spring `k` the slip
/// `shear + k`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct HistoryStart {
    pub concrete: u32,
    pub steel: u32,
    pub shear: u32,
}

/// The ranges of one interface's entries in the history arrays.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HistoryRanges {
    pub concrete: Range<usize>,
    pub steel: Range<usize>,
    pub shear: Range<usize>,
}

impl SpringSet {
    pub fn slots(&self) -> usize {
        self.law.len()
    }

    /// Appends one interface's springs, padding to the stride.
    pub fn push_interface(&mut self, springs: &[(SpringKind, [f64; 2], f64, SpringLaw)]) {
        assert!(springs.len() <= self.stride, "stride too small");
        let index = |n: usize| u32::try_from(n).expect("spring counts fit 32 bits");
        self.history_start.push(HistoryStart {
            concrete: index(self.concrete.len()),
            steel: index(self.steel.len()),
            shear: index(self.shear.len()),
        });
        for k in 0..self.stride {
            let (kind, local, area, law) = springs.get(k).copied().unwrap_or((
                SpringKind::ConcreteShell,
                [0.0; 2],
                0.0,
                SpringLaw::Unused,
            ));
            match law {
                SpringLaw::Concrete { .. } => self.concrete.push(ConcreteHistory::default()),
                SpringLaw::Steel { .. } => self.steel.push(SteelHistory::default()),
                SpringLaw::Unused => {}
            }
            if k < springs.len() {
                self.shear.push(ShearHistory::default());
            }
            self.local.push(local);
            self.kind.push(kind);
            self.area.push(area);
            self.law.push(law);
            self.state.push(SpringState::Elastic);
            self.reported.push(SpringState::Elastic);
            self.force.push([0.0; 3]);
        }
    }

    /// The entries of interface `i`'s springs in the history arrays.
    pub fn history_ranges(&self, i: usize) -> HistoryRanges {
        let start = self.history_start[i];
        let end = self
            .history_start
            .get(i + 1)
            .copied()
            .unwrap_or(HistoryStart {
                concrete: self.concrete.len() as u32,
                steel: self.steel.len() as u32,
                shear: self.shear.len() as u32,
            });
        let range = |a: u32, b: u32| a as usize..b as usize;
        HistoryRanges {
            concrete: range(start.concrete, end.concrete),
            steel: range(start.steel, end.steel),
            shear: range(start.shear, end.shear),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Interfaces of mixed springs: each law's histories hold exactly that
    /// law's springs, interface by interface, and none for padding.
    #[test]
    fn histories_are_stored_per_law_without_padding() {
        let (concrete, steel) = crate::bond::unit_laws();
        let c = (SpringKind::ConcreteShell, [0.0; 2], 1.0, concrete);
        let s = (SpringKind::Steel, [0.0; 2], 1.0, steel);
        let mut sp = SpringSet {
            stride: 5,
            ..Default::default()
        };
        sp.push_interface(&[c, s, c, c]);
        sp.push_interface(&[s, s]);
        sp.push_interface(&[c, s, c, s, c]);
        assert_eq!(sp.slots(), 15);
        assert_eq!(
            (sp.concrete.len(), sp.steel.len(), sp.shear.len()),
            (6, 5, 11)
        );
        let ranges: Vec<_> = (0..3).map(|i| sp.history_ranges(i)).collect();
        assert_eq!(
            ranges,
            [
                HistoryRanges {
                    concrete: 0..3,
                    steel: 0..1,
                    shear: 0..4
                },
                HistoryRanges {
                    concrete: 3..3,
                    steel: 1..3,
                    shear: 4..6
                },
                HistoryRanges {
                    concrete: 3..6,
                    steel: 3..5,
                    shear: 6..11
                },
            ]
        );
    }
}
