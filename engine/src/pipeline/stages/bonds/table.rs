//! The bond stage's read-only copy of the spring inputs, laid out for its
//! kernel: per interface, the index of its layout, and per layout slot the
//! position (as two flat arrays, structure of arrays, so the deformations of
//! a run of springs are computed lane by lane), the law as an index into a
//! table of the distinct laws, and the spring's entry in its law's history.
//!
//! A frame has tens of thousands of springs but only a few hundred distinct
//! laws (one per section cell and representative length), and its interfaces
//! repeat a few layouts (one per section and representative length): every
//! column interface of a storey has the same springs at the same places with
//! the same laws. So nothing per spring of the copy is read from memory each
//! step, only a 4-byte layout index per interface; the layouts and laws stay
//! in cache. Laws never change after the model is built (only states and
//! histories do, and those stay in [`SpringSet`]), so the copy is made once,
//! on the stage's first step.

use std::collections::HashMap;

use crate::bond::SpringLaw;
use crate::model::{InterfaceSet, SpringSet};

/// The layouts of the interfaces and the distinct laws.
#[derive(Clone, Debug, Default)]
pub struct SpringTable {
    /// Slots per layout (the spring set's stride).
    pub stride: usize,
    /// Layout of each interface: its slot `k` is the table's slot
    /// `layout * stride + k`.
    pub layout: Vec<u32>,
    /// Position of each layout slot along `t1` \[m\].
    pub y: Vec<f64>,
    /// Position of each layout slot along `t2` \[m\].
    pub z: Vec<f64>,
    /// Index of each layout slot's law in `laws`.
    pub law: Vec<u32>,
    /// Each layout slot's entry among its interface's springs of the same law
    /// (the `j` of [`crate::model::interfaces::HistoryStart`]).
    pub entry: Vec<u32>,
    /// The distinct laws.
    pub laws: Vec<SpringLaw>,
    /// Initial normal and shear stiffness of each law [N/m] (the dashpots').
    pub stiffness: Vec<(f64, f64)>,
    /// Slots of the spring set the table was made for.
    pub slots: usize,
}

impl SpringTable {
    /// The table of `springs` on the interfaces `ifs`. A slot's position in
    /// the stride (`k`) and its interface's representative length key the
    /// search for an equal law, and equality of the whole law decides, so any
    /// law, whatever its fields, is shared only with an identical one; two
    /// interfaces share a layout only when every slot has the same position
    /// bits and the same law.
    pub fn of(springs: &SpringSet, ifs: &InterfaceSet) -> Self {
        let stride = springs.stride;
        let mut t = SpringTable {
            stride,
            slots: springs.slots(),
            ..Default::default()
        };
        let mut seen: HashMap<(usize, u64), Vec<u32>> = HashMap::new();
        let mut layouts: HashMap<Vec<u64>, u32> = HashMap::new();
        let mut key = Vec::with_capacity(3 * stride);
        for i in 0..springs.slots().checked_div(stride).unwrap_or(0) {
            let l = ifs.l_r.get(i).map_or(0, |l| l.to_bits());
            key.clear();
            let mut laws = Vec::with_capacity(stride);
            for k in 0..stride {
                let s = i * stride + k;
                let law = &springs.law[s];
                let candidates = seen.entry((k, l)).or_default();
                let found = candidates
                    .iter()
                    .copied()
                    .find(|&c| t.laws[c as usize] == *law);
                let index = found.unwrap_or_else(|| {
                    let c = t.laws.len() as u32;
                    t.laws.push(*law);
                    t.stiffness.push(law.initial_stiffness());
                    candidates.push(c);
                    c
                });
                laws.push(index);
                let [y, z] = springs.local[s];
                key.extend([y.to_bits(), z.to_bits(), u64::from(index)]);
            }
            let next = layouts.len() as u32;
            let layout = *layouts.entry(key.clone()).or_insert(next);
            if layout == next {
                let (mut concrete, mut steel, mut padding) = (0, 0, 0);
                for (k, &index) in laws.iter().enumerate() {
                    let [y, z] = springs.local[i * stride + k];
                    let entry = match t.laws[index as usize] {
                        SpringLaw::Concrete { .. } => &mut concrete,
                        SpringLaw::Steel { .. } => &mut steel,
                        SpringLaw::Unused => &mut padding,
                    };
                    t.entry.push(*entry);
                    *entry += 1;
                    t.y.push(y);
                    t.z.push(z);
                    t.law.push(index);
                }
            }
            t.layout.push(layout);
        }
        t
    }

    /// Whether the table was made for a spring set of `slots` slots.
    pub fn fits(&self, slots: usize) -> bool {
        self.slots == slots
    }

    /// Bytes the kernel reads per interface from this table (the layouts and
    /// the distinct laws excluded: they stay in cache).
    pub const BYTES_PER_INTERFACE: usize = std::mem::size_of::<u32>();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    /// Every slot's position and law, looked up through its interface's
    /// layout, are the model's; each spring's entry numbers the springs of
    /// its law in order; and the frame's thousands of interfaces share a few
    /// dozen layouts and a few hundred laws.
    #[test]
    fn table_reproduces_every_spring_and_shares_layouts() {
        let text = crate::bench::frame_scene(3, 2);
        let scene = crate::scene::parse(&text, "table").unwrap();
        let model = Model::from_scene(&scene);
        let (sp, ifs) = (&model.springs, &model.interfaces);
        let t = SpringTable::of(sp, ifs);
        assert!(t.fits(sp.slots()));
        assert_eq!(t.layout.len(), ifs.len());
        for i in 0..ifs.len() {
            let ranges = sp.history_ranges(i);
            let (mut concrete, mut steel) = (ranges.concrete.start, ranges.steel.start);
            for k in 0..sp.stride {
                let (s, l) = (i * sp.stride + k, t.layout[i] as usize * t.stride + k);
                assert_eq!(
                    t.laws[t.law[l] as usize], sp.law[s],
                    "interface {i} slot {k}"
                );
                assert_eq!([t.y[l], t.z[l]], sp.local[s]);
                let entry = t.entry[l] as usize;
                match sp.law[s] {
                    SpringLaw::Concrete { .. } => {
                        assert_eq!(ranges.concrete.start + entry, concrete);
                        concrete += 1;
                    }
                    SpringLaw::Steel { .. } => {
                        assert_eq!(ranges.steel.start + entry, steel);
                        steel += 1;
                    }
                    SpringLaw::Unused => assert!(k >= ifs.spring_count[i] as usize),
                }
            }
            assert_eq!((concrete, steel), (ranges.concrete.end, ranges.steel.end));
        }
        let layouts = t.law.len() / t.stride;
        assert!(
            layouts * 20 < ifs.len(),
            "{layouts} layouts for {} interfaces",
            ifs.len()
        );
        assert!(
            t.laws.len() * 20 < sp.slots(),
            "{} laws for {} slots",
            t.laws.len(),
            sp.slots()
        );
    }
}
