//! Broad phase: a hashed uniform grid over world AABBs (docs/contact-and-ground-motion.md).
//!
//! Sweep-and-prune along one axis degrades to O(n²) once debris spreads over a plan
//! (every block of a strip overlaps along x), so the broad phase hashes AABBs into
//! cubic cells sized to the typical block. Each overlapping pair is reported once: by
//! the cell that holds the lower corner of the overlap. Blocks spanning very many
//! cells (long beams) are tested against everything instead. All scratch memory is
//! kept between calls.

use nalgebra::Vector3;

/// World-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl Aabb {
    pub fn overlaps(&self, other: &Aabb) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
            && self.min.z <= other.max.z
            && other.min.z <= self.max.z
    }

    fn extent(&self) -> f64 {
        (self.max - self.min).max()
    }
}

/// Objects spanning more cells than this go to the brute-force list.
const MAX_CELLS_PER_OBJECT: i64 = 64;

#[derive(Clone, Copy, Debug)]
struct Entry {
    cell: [i64; 3],
    object: u32,
}

/// Scratch memory of the grid broad phase.
#[derive(Clone, Debug, Default)]
pub struct BroadPhase {
    entries: Vec<Entry>,
    slots: Vec<u32>,
    starts: Vec<u32>,
    sorted: Vec<Entry>,
    large: Vec<u32>,
    is_large: Vec<bool>,
}

impl BroadPhase {
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends to `pairs` every pair `(i, j)`, `i < j`, of overlapping boxes among
    /// those with `include[i]`, for which `accept(i, j)` holds; sorted on return.
    pub fn find_pairs(
        &mut self,
        aabbs: &[Aabb],
        include: impl Fn(usize) -> bool,
        accept: impl Fn(usize, usize) -> bool,
        pairs: &mut Vec<(u32, u32)>,
    ) {
        pairs.clear();
        self.entries.clear();
        self.large.clear();
        self.is_large.clear();
        self.is_large.resize(aabbs.len(), false);
        let Some(cell) = cell_size(aabbs, &include) else {
            return;
        };
        let inv = 1.0 / cell;
        self.bin(aabbs, &include, inv);
        let n_slots = self.sort_by_slot();
        self.bucket_pairs(aabbs, inv, n_slots, &accept, pairs);
        self.large_pairs(aabbs, &include, &accept, pairs);
        pairs.sort_unstable();
    }

    /// An entry per cell each included box covers; boxes over more than
    /// [`MAX_CELLS_PER_OBJECT`] cells go to the large list instead.
    fn bin(&mut self, aabbs: &[Aabb], include: &impl Fn(usize) -> bool, inv: f64) {
        for (i, b) in aabbs.iter().enumerate() {
            if !include(i) {
                continue;
            }
            let lo = cell_of(&b.min, inv);
            let hi = cell_of(&b.max, inv);
            let span = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
            if span > MAX_CELLS_PER_OBJECT {
                self.large.push(i as u32);
                self.is_large[i] = true;
                continue;
            }
            for x in lo[0]..=hi[0] {
                for y in lo[1]..=hi[1] {
                    for z in lo[2]..=hi[2] {
                        self.entries.push(Entry {
                            cell: [x, y, z],
                            object: i as u32,
                        });
                    }
                }
            }
        }
    }

    /// Counting sort of the entries by hash slot into `sorted`, with `starts`
    /// the first entry of each slot; returns the number of slots.
    fn sort_by_slot(&mut self) -> usize {
        let n_slots = (2 * self.entries.len()).next_power_of_two().max(16);
        let mask = n_slots as u64 - 1;
        self.starts.clear();
        self.starts.resize(n_slots + 1, 0);
        self.slots.clear();
        for e in &self.entries {
            let s = (hash(e.cell) & mask) as u32;
            self.slots.push(s);
            self.starts[s as usize + 1] += 1;
        }
        for s in 0..n_slots {
            self.starts[s + 1] += self.starts[s];
        }
        self.sorted.clear();
        self.sorted.resize(
            self.entries.len(),
            Entry {
                cell: [0; 3],
                object: 0,
            },
        );
        // `starts[s]` is used as the insertion cursor, then restored.
        for (e, &s) in self.entries.iter().zip(&self.slots) {
            let at = &mut self.starts[s as usize];
            self.sorted[*at as usize] = *e;
            *at += 1;
        }
        for s in (1..=n_slots).rev() {
            self.starts[s] = self.starts[s - 1];
        }
        self.starts[0] = 0;
        n_slots
    }

    /// Pairs of boxes sharing a cell, each pair once: in the cell that holds
    /// the lower corner of their overlap.
    fn bucket_pairs(
        &self,
        aabbs: &[Aabb],
        inv: f64,
        n_slots: usize,
        accept: &impl Fn(usize, usize) -> bool,
        pairs: &mut Vec<(u32, u32)>,
    ) {
        for s in 0..n_slots {
            let (a, b) = (self.starts[s] as usize, self.starts[s + 1] as usize);
            if b - a < 2 {
                continue;
            }
            let bucket = &self.sorted[a..b];
            for (k, ea) in bucket.iter().enumerate() {
                for eb in &bucket[k + 1..] {
                    if ea.cell != eb.cell || ea.object == eb.object {
                        continue;
                    }
                    let (i, j) = (ea.object as usize, eb.object as usize);
                    let (ba, bb) = (&aabbs[i], &aabbs[j]);
                    if !ba.overlaps(bb) {
                        continue;
                    }
                    if cell_of(&ba.min.sup(&bb.min), inv) != ea.cell {
                        continue;
                    }
                    let (i, j) = (i.min(j), i.max(j));
                    if accept(i, j) {
                        pairs.push((i as u32, j as u32));
                    }
                }
            }
        }
    }

    /// Pairs of a large box with every other included box it overlaps.
    fn large_pairs(
        &self,
        aabbs: &[Aabb],
        include: &impl Fn(usize) -> bool,
        accept: &impl Fn(usize, usize) -> bool,
        pairs: &mut Vec<(u32, u32)>,
    ) {
        for &l in &self.large {
            let l = l as usize;
            for (i, b) in aabbs.iter().enumerate() {
                // Large–large pairs once: from the lower index.
                if i == l || !include(i) || (self.is_large[i] && i < l) {
                    continue;
                }
                if aabbs[l].overlaps(b) {
                    let (a, c) = (i.min(l), i.max(l));
                    if accept(a, c) {
                        pairs.push((a as u32, c as u32));
                    }
                }
            }
        }
    }
}

/// Cell size: the largest included box, but no more than four times the
/// mean, so one long member does not coarsen the grid for all the debris;
/// `None` with fewer than two boxes.
fn cell_size(aabbs: &[Aabb], include: &impl Fn(usize) -> bool) -> Option<f64> {
    let (mut sum, mut count, mut largest) = (0.0, 0usize, 0.0f64);
    for (i, b) in aabbs.iter().enumerate() {
        if include(i) {
            let e = b.extent();
            sum += e;
            count += 1;
            largest = largest.max(e);
        }
    }
    (count >= 2).then(|| largest.min(4.0 * sum / count as f64).max(1e-6))
}

/// The grid cell holding point `p`, for cells of size `1 / inv`.
fn cell_of(p: &Vector3<f64>, inv: f64) -> [i64; 3] {
    let coord = |x: f64| (x * inv).floor() as i64;
    [coord(p.x), coord(p.y), coord(p.z)]
}

/// Cell hash, finished with the splitmix64 mixer: the low bits taken by the mask
/// must depend on all bits of all three coordinates, or neighbouring cells pile
/// into the same slots and buckets grow quadratic.
fn hash(c: [i64; 3]) -> u64 {
    let mut h = (c[0] as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (c[1] as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ (c[2] as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
    h = (h ^ (h >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    h ^ (h >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(c: [f64; 3], h: f64) -> Aabb {
        let c = Vector3::from(c);
        Aabb {
            min: c - Vector3::repeat(h),
            max: c + Vector3::repeat(h),
        }
    }

    /// The grid reports exactly the overlapping pairs that brute force finds, once each.
    #[test]
    fn grid_matches_brute_force() {
        let mut boxes = Vec::new();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..400 {
            let c = [rnd() * 10.0 - 5.0, rnd() * 10.0 - 5.0, rnd() * 3.0];
            boxes.push(cube(c, 0.2 + 0.4 * rnd()));
        }
        // One long member spanning the whole plan.
        boxes.push(Aabb {
            min: Vector3::new(-6.0, -0.1, 0.9),
            max: Vector3::new(6.0, 0.1, 1.1),
        });
        boxes.push(Aabb {
            min: Vector3::new(-0.1, -6.0, 0.9),
            max: Vector3::new(0.1, 6.0, 1.1),
        });
        let mut expected = Vec::new();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                if boxes[i].overlaps(&boxes[j]) && (i + j) % 7 != 0 {
                    expected.push((i as u32, j as u32));
                }
            }
        }
        let mut bp = BroadPhase::new();
        let mut pairs = Vec::new();
        for _ in 0..2 {
            bp.find_pairs(&boxes, |_| true, |i, j| (i + j) % 7 != 0, &mut pairs);
            assert_eq!(pairs, expected);
        }
        assert!(expected.len() > 100);
    }
}
