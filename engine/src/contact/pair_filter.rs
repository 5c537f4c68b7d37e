//! Which block pairs contact detection may test (docs/contact-and-ground-motion.md: only blocks that share
//! no interface). Bonded neighbours are held by their springs and never tested; the
//! pipeline calls [`PairFilter::separate`] when an interface loses its last spring.
//!
//! Second neighbours — two blocks bonded to a common third, like a beam end and
//! the column above the joint they both hang from — are not tested either (the
//! 1–3 exclusion of molecular dynamics): they touch along an edge from the start,
//! their relative motion is the springs' business, and testing them made an intact
//! frame's hundreds of joint edges the contact stage's main cost. The exclusion
//! lifts as soon as either of the two bonds to the common block separates.

/// Bonded block pairs, and whether contact detection has anything to do yet.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct PairFilter {
    /// Sorted bonded neighbours of each block (a handful each).
    neighbours: Vec<Vec<u32>>,
    /// Blocks taken out of the model (blast `remove`): never in contact.
    removed: Vec<bool>,
    /// Set at the first separation or removal: until then every block is held in
    /// place by its springs and contact detection does no work at all.
    active: bool,
}

impl PairFilter {
    /// A filter for `n_blocks` blocks with no bonds, inactive.
    pub fn new(n_blocks: usize) -> Self {
        PairFilter {
            neighbours: vec![Vec::new(); n_blocks],
            removed: vec![false; n_blocks],
            active: false,
        }
    }

    /// A filter that tests every pair from the first step (loose debris scenes).
    pub fn all_free(n_blocks: usize) -> Self {
        let mut filter = Self::new(n_blocks);
        filter.active = true;
        filter
    }

    pub fn len(&self) -> usize {
        self.neighbours.len()
    }

    pub fn is_empty(&self) -> bool {
        self.neighbours.is_empty()
    }

    /// Records that blocks `a` and `b` share an active interface.
    pub fn bond(&mut self, a: usize, b: usize) {
        if a == b {
            return;
        }
        for (i, j) in [(a, b), (b, a)] {
            let list = &mut self.neighbours[i];
            if let Err(at) = list.binary_search(&(j as u32)) {
                list.insert(at, j as u32);
            }
        }
    }

    /// The interface between `a` and `b` separated: from now on they meet only by
    /// impacts. Returns whether they were bonded. Activates contact detection.
    pub fn separate(&mut self, a: usize, b: usize) -> bool {
        self.active = true;
        let mut was = false;
        for (i, j) in [(a, b), (b, a)] {
            let list = &mut self.neighbours[i];
            if let Ok(at) = list.binary_search(&(j as u32)) {
                list.remove(at);
                was = true;
            }
        }
        was
    }

    /// Takes block `i` out of contact detection (removed by a blast) and drops its bonds.
    pub fn remove_block(&mut self, i: usize) {
        self.active = true;
        self.removed[i] = true;
        let list = std::mem::take(&mut self.neighbours[i]);
        for &j in &list {
            let other = &mut self.neighbours[j as usize];
            if let Ok(at) = other.binary_search(&(i as u32)) {
                other.remove(at);
            }
        }
    }

    /// Starts contact detection without a separation (e.g. a block pushed off its place).
    pub fn activate(&mut self) {
        self.active = true;
    }

    /// Whether contact detection has work to do.
    pub fn is_active(&self) -> bool {
        self.active
    }

    pub fn is_removed(&self, i: usize) -> bool {
        self.removed[i]
    }

    /// Whether block `i` is still tied to some neighbour by springs.
    pub fn has_bonds(&self, i: usize) -> bool {
        !self.neighbours[i].is_empty()
    }

    /// Whether `a` and `b` share an active interface.
    pub fn is_bonded(&self, a: usize, b: usize) -> bool {
        let (la, lb) = (&self.neighbours[a], &self.neighbours[b]);
        if la.len() <= lb.len() {
            la.binary_search(&(b as u32)).is_ok()
        } else {
            lb.binary_search(&(a as u32)).is_ok()
        }
    }

    /// Whether `a` and `b` are both bonded to some third block.
    pub fn share_neighbour(&self, a: usize, b: usize) -> bool {
        let (la, lb) = (&self.neighbours[a], &self.neighbours[b]);
        let (mut i, mut j) = (0, 0);
        while i < la.len() && j < lb.len() {
            match la[i].cmp(&lb[j]) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => return true,
            }
        }
        false
    }

    /// Whether contact detection may test the pair `(a, b)`: neither removed,
    /// neither bonded to the other nor both to a common block.
    pub fn may_touch(&self, a: usize, b: usize) -> bool {
        !self.removed[a] && !self.removed[b] && !self.is_bonded(a, b) && !self.share_neighbour(a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bonds_separate_and_activate() {
        let mut f = PairFilter::new(4);
        f.bond(0, 1);
        f.bond(1, 2);
        f.bond(2, 1);
        assert!(!f.is_active());
        assert!(f.is_bonded(1, 0) && f.is_bonded(2, 1));
        assert!(!f.may_touch(0, 1));
        // 0 and 2 both hang from 1.
        assert!(f.share_neighbour(0, 2) && !f.may_touch(0, 2));
        assert!(f.may_touch(0, 3));
        assert!(f.separate(1, 0));
        assert!(f.is_active());
        assert!(!f.is_bonded(0, 1) && f.may_touch(0, 1));
        assert!(!f.share_neighbour(0, 2) && f.may_touch(0, 2));
        assert!(!f.separate(0, 1));
        f.remove_block(2);
        assert!(!f.is_bonded(1, 2));
        assert!(!f.may_touch(1, 2) && !f.may_touch(2, 3));
    }
}
