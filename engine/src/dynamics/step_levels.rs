//! What a multi-rate step could save on a model: each block's own critical
//! step ([`timestep::block_step`]) in powers of two of the model's, and the
//! share of spring evaluations left if every interface were evaluated at the
//! rate of the finer of its two blocks (the scheme of subcycling explicit
//! integrators: a block steps at `2^k Δt`, `k` its level).
//!
//! rubble steps every block at the model's step; this is the measure of how
//! much bond work the blocks that set that step impose on the others, printed
//! at the start of `rubble run`.

use super::timestep;
use crate::pipeline::world::World;

/// Levels above this one are counted in it: a subcycling ratio of 2^6 = 64 is
/// beyond what such schemes use.
pub const MAX_LEVEL: usize = 6;

/// Dynamic blocks and live springs by level: level `k` holds the blocks whose
/// own critical step is in `[2^k, 2^(k+1))` times the model's (the last level
/// everything above), and the springs of the interfaces whose finer block is
/// at that level.
#[derive(Clone, Debug, PartialEq)]
pub struct StepLevels {
    /// The model's critical step, the smallest of the blocks' \[s\].
    pub critical: f64,
    pub blocks: [usize; MAX_LEVEL + 1],
    pub springs: [usize; MAX_LEVEL + 1],
}

impl StepLevels {
    /// Spring evaluations per unit of simulated time with each interface at
    /// its level's step, as a share of those at the model's step for all
    /// (1 when every spring is at level 0; 0 for a model without springs).
    pub fn bond_work_share(&self) -> f64 {
        let all: usize = self.springs.iter().sum();
        if all == 0 {
            return 0.0;
        }
        let work: f64 = self
            .springs
            .iter()
            .enumerate()
            .map(|(k, &n)| n as f64 / (1u32 << k) as f64)
            .sum();
        work / all as f64
    }
}

/// Level of a step `dt` against the model's `critical` step.
fn level(dt: f64, critical: f64) -> usize {
    // A relative tolerance keeps a block exactly at twice the step on level 1.
    let ratio = dt / critical * (1.0 + 1e-12);
    (ratio.log2().floor().max(0.0) as usize).min(MAX_LEVEL)
}

/// The levels of `w`'s dynamic blocks and live springs, for dashpot
/// coefficient `beta` \[s\].
pub fn of(w: &World, beta: f64) -> StepLevels {
    let steps: Vec<Option<f64>> = (0..w.bodies.blocks.len())
        .map(|b| timestep::block_step(w, b, beta))
        .collect();
    let critical = steps
        .iter()
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mut levels = StepLevels {
        critical,
        blocks: [0; MAX_LEVEL + 1],
        springs: [0; MAX_LEVEL + 1],
    };
    if !critical.is_finite() {
        return levels;
    }
    let level_of = |b: usize| steps[b].map(|dt| level(dt, critical));
    for b in 0..steps.len() {
        if let Some(k) = level_of(b) {
            levels.blocks[k] += 1;
        }
    }
    let ifs = &w.topology.interfaces;
    for i in 0..ifs.len() {
        if !ifs.active[i] {
            continue;
        }
        let (a, b) = (ifs.block_a[i] as usize, ifs.block_b[i] as usize);
        // A foundation moves with the ground: the interface follows its
        // dynamic block.
        let k = match (level_of(a), level_of(b)) {
            (Some(ka), Some(kb)) => ka.min(kb),
            (Some(k), None) | (None, Some(k)) => k,
            (None, None) => continue,
        };
        levels.springs[k] += ifs.alive[i] as usize;
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_octaves_of_the_model_step() {
        let dt = 1e-4;
        assert_eq!(level(dt, dt), 0);
        assert_eq!(level(1.99 * dt, dt), 0);
        assert_eq!(level(2.0 * dt, dt), 1);
        assert_eq!(level(7.9 * dt, dt), 2);
        assert_eq!(level(1e3 * dt, dt), MAX_LEVEL);
    }

    #[test]
    fn bond_work_halves_with_each_level() {
        let mut l = StepLevels {
            critical: 1e-4,
            blocks: [0; MAX_LEVEL + 1],
            springs: [0; MAX_LEVEL + 1],
        };
        assert_eq!(l.bond_work_share(), 0.0);
        l.springs[0] = 10;
        assert_eq!(l.bond_work_share(), 1.0);
        // 10 springs at Δt, 20 at 2Δt, 10 at 4Δt: (10 + 10 + 2.5) / 40.
        l.springs[1] = 20;
        l.springs[2] = 10;
        assert!((l.bond_work_share() - 22.5 / 40.0).abs() < 1e-15);
    }
}
