//! The bond stage's read-only copy of the spring inputs, laid out for its
//! kernel: positions as two flat arrays (structure of arrays, so the
//! deformations of a run of springs are computed lane by lane), and each
//! spring's law as a 4-byte index into a table of the distinct laws.
//!
//! A frame has tens of thousands of springs but only a few hundred distinct
//! laws (one per section cell and representative length), so the 80-byte law
//! of every slot, the largest thing the stage read per spring, becomes an index
//! into a table that stays in cache. Laws never change after the model is built
//! (only states and histories do, and those stay in [`SpringSet`]), so the copy
//! is made once, on the stage's first step.

use std::collections::HashMap;

use crate::bond::SpringLaw;
use crate::model::SpringSet;

/// Spring positions and law indices per slot, and the distinct laws.
#[derive(Clone, Debug, Default)]
pub struct SpringTable {
    /// Position of each slot along `t1` \[m\].
    pub y: Vec<f64>,
    /// Position of each slot along `t2` \[m\].
    pub z: Vec<f64>,
    /// Index of each slot's law in `laws`.
    pub law: Vec<u32>,
    /// The distinct laws.
    pub laws: Vec<SpringLaw>,
    /// Initial normal and shear stiffness of each law [N/m] (the dashpots').
    pub stiffness: Vec<(f64, f64)>,
}

impl SpringTable {
    /// The table of `springs`; a slot's position in the stride (`k`) and its
    /// interface's representative length key the search for an equal law, and
    /// equality of the whole law decides, so any law, whatever its fields, is
    /// shared only with an identical one.
    pub fn of(springs: &SpringSet, l_r: &[f64]) -> Self {
        let slots = springs.slots();
        let stride = springs.stride.max(1);
        let mut t = SpringTable {
            y: springs.local.iter().map(|p| p[0]).collect(),
            z: springs.local.iter().map(|p| p[1]).collect(),
            law: Vec::with_capacity(slots),
            ..Default::default()
        };
        let mut seen: HashMap<(usize, u64), Vec<u32>> = HashMap::new();
        for (s, law) in springs.law.iter().enumerate() {
            let l = l_r.get(s / stride).map_or(0, |l| l.to_bits());
            let candidates = seen.entry((s % stride, l)).or_default();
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
            t.law.push(index);
        }
        t
    }

    /// Whether the table was made for a spring set of `slots` slots.
    pub fn fits(&self, slots: usize) -> bool {
        self.law.len() == slots
    }

    /// Bytes the kernel reads per spring slot from this table (the distinct
    /// laws excluded: they stay in cache).
    pub const BYTES_PER_SLOT: usize = 2 * std::mem::size_of::<f64>() + std::mem::size_of::<u32>();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    /// Every slot's law, looked up through the table, is the model's law, and
    /// the frame's tens of thousands of slots share a few hundred laws.
    #[test]
    fn table_reproduces_every_law_and_shares_them() {
        let text = crate::bench::frame_scene(3, 2);
        let scene = crate::scene::parse(&text, "table").unwrap();
        let model = Model::from_scene(&scene);
        let sp = &model.springs;
        let t = SpringTable::of(sp, &model.interfaces.l_r);
        assert!(t.fits(sp.slots()));
        for s in 0..sp.slots() {
            assert_eq!(t.laws[t.law[s] as usize], sp.law[s], "slot {s}");
            assert_eq!([t.y[s], t.z[s]], sp.local[s]);
        }
        assert!(
            t.laws.len() * 20 < sp.slots(),
            "{} laws for {} slots",
            t.laws.len(),
            sp.slots()
        );
    }
}
