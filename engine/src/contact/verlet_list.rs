//! Candidate pairs kept between steps (a Verlet list, as in DEM and molecular
//! dynamics codes): the broad phase runs over boxes grown by a skin, and its pairs
//! serve every later step until some block has moved, since then, farther than the
//! skin allows. An intact or slowly moving frame of thousands of blocks then pays
//! one pass over a short list per step instead of hashing every block.

use nalgebra::{UnitQuaternion, Vector3};

use super::broad_phase::{Aabb, BroadPhase};
use crate::model::BlockSet;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct VerletList {
    /// Scratch of the rebuild (checkpoints leave it out).
    #[serde(skip)]
    broad: BroadPhase,
    /// Pairs whose skin-grown boxes overlapped at the last rebuild, sorted.
    pairs: Vec<(u32, u32)>,
    /// Poses at the last rebuild.
    position: Vec<Vector3<f64>>,
    orientation: Vec<UnitQuaternion<f64>>,
    /// How far each block may move (plus its travel in a step) before the list
    /// is stale: the skin, or four times its travel at the rebuild if that is more,
    /// so a block faster than a skin per step is still covered.
    reach: Vec<f64>,
    #[serde(skip)]
    grown: Vec<Aabb>,
    valid: bool,
    /// Rebuilds so far.
    pub rebuilds: u64,
}

impl VerletList {
    /// The candidate pairs for this step: every pair `(i, j)`, `i < j`, whose
    /// current boxes `aabbs` (each grown by its block's travel in a step, `travel`)
    /// may overlap, among the blocks with `include` (fixed between rebuilds: it may
    /// only drop blocks), filtered by `accept` and the present boxes' overlap.
    #[allow(clippy::too_many_arguments)]
    pub fn find_pairs(
        &mut self,
        blocks: &BlockSet,
        aabbs: &[Aabb],
        travel: &[f64],
        skin: f64,
        include: impl Fn(usize) -> bool,
        accept: impl Fn(usize, usize) -> bool,
        out: &mut Vec<(u32, u32)>,
    ) {
        if !self.valid || self.moved_beyond(blocks, travel) {
            self.rebuild(blocks, aabbs, travel, skin, &include);
        }
        out.clear();
        out.extend(self.pairs.iter().copied().filter(|&(i, j)| {
            let (i, j) = (i as usize, j as usize);
            aabbs[i].overlaps(&aabbs[j]) && include(i) && include(j) && accept(i, j)
        }));
    }

    /// Whether some block's points may have moved, since the rebuild, plus the
    /// distance it can travel in this step, by more than its reach.
    fn moved_beyond(&self, blocks: &BlockSet, travel: &[f64]) -> bool {
        (0..blocks.len()).any(|i| {
            let shift = (blocks.position[i] - self.position[i]).norm();
            let turn = self.orientation[i].angle_to(&blocks.orientation[i]);
            shift + turn * blocks.half_extents[i].norm() + travel[i] > self.reach[i]
        })
    }

    fn rebuild(
        &mut self,
        blocks: &BlockSet,
        aabbs: &[Aabb],
        travel: &[f64],
        skin: f64,
        include: &impl Fn(usize) -> bool,
    ) {
        // The boxes without this step's travel, grown by the reach: any box the
        // block can occupy before the next rebuild lies inside.
        self.reach.clear();
        self.reach.extend(travel.iter().map(|&t| skin.max(4.0 * t)));
        self.grown.clear();
        self.grown.extend(
            aabbs
                .iter()
                .zip(travel)
                .zip(&self.reach)
                .map(|((b, &t), &r)| {
                    let grow = Vector3::repeat(r - t);
                    Aabb {
                        min: b.min - grow,
                        max: b.max + grow,
                    }
                }),
        );
        let kin = &blocks.kinematic;
        self.broad.find_pairs(
            &self.grown,
            include,
            |i, j| !(kin[i] && kin[j]),
            &mut self.pairs,
        );
        self.position.clone_from(&blocks.position);
        self.orientation.clone_from(&blocks.orientation);
        self.valid = true;
        self.rebuilds += 1;
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;
    use crate::model::BlockInfo;
    use crate::record::MemberKind;

    /// Blocks drifting and tumbling through one another, some faster than a skin
    /// per step: on every step the list gives exactly the pairs a fresh broad
    /// phase finds, while rebuilding on only some of the steps.
    #[test]
    #[allow(clippy::needless_range_loop)] // structure-of-arrays blocks
    fn reused_pairs_are_the_fresh_broad_phase_pairs() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let info = BlockInfo {
            kind: MemberKind::Beam,
            member: 0,
            storey: 0,
            grid: [0, 0],
        };
        let mut blocks = BlockSet::default();
        let mut velocity = Vec::new();
        for k in 0..300 {
            let c = Vector3::new(rnd() * 12.0, rnd() * 12.0, rnd() * 4.0);
            let h = Vector3::new(0.3 + 0.2 * rnd(), 0.25, 0.6 + 0.4 * rnd());
            blocks.push(c, h, 100.0, k % 50 == 0, info);
            // A few faster than a skin per step.
            let speed = if k % 23 == 0 { 40.0 } else { 2.0 };
            velocity.push(Vector3::new(rnd(), rnd(), rnd()) * speed);
        }
        let n = blocks.len();
        let (dt, skin) = (2e-3, 0.05);
        let spin = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.2, 0.5) * dt);
        let (mut list, mut fresh) = (VerletList::default(), BroadPhase::new());
        let (mut got, mut want) = (Vec::new(), Vec::new());
        let (mut aabbs, mut travel) = (vec![], vec![]);
        let include = |i: usize| i % 37 != 5;
        let accept = |i: usize, j: usize| !(i + j).is_multiple_of(11);
        for _ in 0..400 {
            aabbs.clear();
            travel.clear();
            for i in 0..n {
                let half = blocks.rotation[i].abs() * blocks.half_extents[i];
                let t = velocity[i].norm() * dt + 0.5 * blocks.half_extents[i].norm() * dt;
                let grow = half + Vector3::repeat(t + 1e-3);
                aabbs.push(Aabb {
                    min: blocks.position[i] - grow,
                    max: blocks.position[i] + grow,
                });
                travel.push(t);
            }
            list.find_pairs(&blocks, &aabbs, &travel, skin, include, accept, &mut got);
            fresh.find_pairs(
                &aabbs,
                include,
                |i, j| !(blocks.kinematic[i] && blocks.kinematic[j]) && accept(i, j),
                &mut want,
            );
            assert_eq!(got, want);
            for i in 0..n {
                if !blocks.kinematic[i] {
                    blocks.position[i] += velocity[i] * dt;
                    blocks.orientation[i] = spin * blocks.orientation[i];
                    blocks.rotation[i] = blocks.orientation[i].to_rotation_matrix().into_inner();
                }
            }
        }
        assert!(
            list.rebuilds > 5 && list.rebuilds < 200,
            "{}",
            list.rebuilds
        );
    }
}
