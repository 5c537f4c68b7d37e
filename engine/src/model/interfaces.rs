//! Interfaces between adjacent blocks and the springs on them, structure of
//! arrays. Springs of interface `i` occupy the slots `i * stride ..` of the
//! spring arrays (fixed stride, so the bond stage can hand each interface its own
//! contiguous chunk in parallel without allocating).

use nalgebra::{Matrix3, Vector3};

use crate::bond::{SpringHistory, SpringLaw};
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

/// All spring slots (`interfaces.len() * stride`).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct SpringSet {
    pub stride: usize,
    /// Position in the interface plane along `(t1, t2)` \[m\].
    pub local: Vec<[f64; 2]>,
    pub kind: Vec<SpringKind>,
    pub area: Vec<f64>,
    pub law: Vec<SpringLaw>,
    pub history: Vec<SpringHistory>,
    pub state: Vec<SpringState>,
    /// State last reported as an event; differs from `state` right after a change.
    pub reported: Vec<SpringState>,
    /// Last force `[normal, t1, t2]` \[N\].
    pub force: Vec<[f64; 3]>,
}

impl SpringSet {
    pub fn slots(&self) -> usize {
        self.law.len()
    }

    /// Appends one interface's springs, padding to the stride.
    pub fn push_interface(&mut self, springs: &[(SpringKind, [f64; 2], f64, SpringLaw)]) {
        assert!(springs.len() <= self.stride, "stride too small");
        for k in 0..self.stride {
            let (kind, local, area, law) = springs.get(k).copied().unwrap_or((
                SpringKind::ConcreteShell,
                [0.0; 2],
                0.0,
                SpringLaw::Unused,
            ));
            self.local.push(local);
            self.kind.push(kind);
            self.area.push(area);
            self.law.push(law);
            self.history.push(SpringHistory::default());
            self.state.push(SpringState::Elastic);
            self.reported.push(SpringState::Elastic);
            self.force.push([0.0; 3]);
        }
    }
}
