//! The damage index of a block: how much of the spring capacity of its interfaces
//! is lost, as one number from 0 (intact) to 1 (every spring gone).
//!
//! The worst spring state alone says little: one crushed corner spring turns a
//! block "crushed" although it keeps almost all its strength. The index instead
//! weights every spring of every interface of the block by its area and by how
//! much of its capacity its state has cost it ([`loss_weight`]), and divides by
//! the total area:
//!
//! ```text
//! D = Σ A_s · w(state_s) / Σ A_s     over the springs s of the block's interfaces
//! ```
//!
//! It is computed from what a recording holds (the model's spring areas and the
//! per-frame spring states), so recordings written before it existed get it too.

use types::{Frame, ModelRecord, SpringState};

/// Share of a spring's capacity its state has cost it.
///
/// - elastic: 0;
/// - cracked: 0.1 — a cracked concrete spring has lost its tensile strength
///   (f_t ≈ f_c / 10) but still carries compression;
/// - yielded: 0.5 — a yielded bar still carries its yield force but has used up
///   its elastic range and part of its ductility;
/// - crushed, fractured: 1 — the spring is removed from the model.
pub fn loss_weight(state: SpringState) -> f64 {
    match state {
        SpringState::Elastic => 0.0,
        SpringState::Cracked => CRACKED_LOSS,
        SpringState::Yielded => YIELDED_LOSS,
        SpringState::Crushed | SpringState::Fractured => 1.0,
    }
}

/// See [`loss_weight`].
pub const CRACKED_LOSS: f64 = 0.1;
/// See [`loss_weight`].
pub const YIELDED_LOSS: f64 = 0.5;

/// The index of every block at one frame, 0..1.
///
/// Blocks without interfaces get 0. When the frame holds no spring states for the
/// model (a stream that does not send them), the frame's own `block_damage` (the
/// share of springs removed, by count) stands in.
pub fn block_index(model: &ModelRecord, frame: &Frame) -> Vec<f32> {
    let n = model.blocks.len();
    if model.springs.is_empty() || frame.spring_states.len() != model.springs.len() {
        return (0..n)
            .map(|i| frame.block_damage.get(i).copied().unwrap_or(0.0))
            .map(|d| {
                if d.is_finite() {
                    d.clamp(0.0, 1.0)
                } else {
                    0.0
                }
            })
            .collect();
    }
    let mut lost = vec![0.0f64; n];
    let mut total = vec![0.0f64; n];
    for f in &model.interfaces {
        let start = f.spring_start as usize;
        let end = (start + f.spring_count as usize).min(model.springs.len());
        let (mut a_lost, mut a_total) = (0.0, 0.0);
        for s in start.min(end)..end {
            let area = model.springs[s].area;
            if !(area.is_finite() && area > 0.0) {
                continue;
            }
            let state = SpringState::from_u8(frame.spring_states[s]).unwrap_or_default();
            a_lost += area * loss_weight(state);
            a_total += area;
        }
        for b in [f.block_a as usize, f.block_b as usize] {
            if b < n {
                lost[b] += a_lost;
                total[b] += a_total;
            }
        }
    }
    lost.iter()
        .zip(&total)
        .map(|(&l, &t)| if t > 0.0 { (l / t) as f32 } else { 0.0 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use types::{BlockRecord, InterfaceRecord, MemberKind, SpringKind, SpringRecord};

    fn spring(interface: u32, kind: SpringKind, area: f64) -> SpringRecord {
        SpringRecord {
            interface,
            kind,
            local: [0.0, 0.0],
            area,
        }
    }

    /// Three blocks in a column: 0–1 joined by four springs, 1–2 by two.
    fn model() -> ModelRecord {
        let block = BlockRecord {
            half_extents: [0.2, 0.2, 0.5],
            mass: 1.0,
            kind: MemberKind::Column,
            member: 0,
            storey: 1,
            grid: [0, 0],
            kinematic: false,
        };
        ModelRecord {
            blocks: vec![block.clone(), block.clone(), block],
            interfaces: vec![
                InterfaceRecord {
                    block_a: 0,
                    block_b: 1,
                    spring_start: 0,
                    spring_count: 4,
                },
                InterfaceRecord {
                    block_a: 1,
                    block_b: 2,
                    spring_start: 4,
                    spring_count: 2,
                },
            ],
            springs: vec![
                spring(0, SpringKind::ConcreteShell, 0.02),
                spring(0, SpringKind::ConcreteShell, 0.02),
                spring(0, SpringKind::ConcreteCore, 0.05),
                spring(0, SpringKind::Steel, 0.001),
                spring(1, SpringKind::ConcreteCore, 0.03),
                spring(1, SpringKind::Steel, 0.002),
            ],
            ..ModelRecord::default()
        }
    }

    #[test]
    fn index_is_the_area_weighted_lost_share_by_hand() {
        let m = model();
        let frame = Frame {
            // shell crushed, shell cracked, core elastic, bar yielded | core fractured, bar elastic
            spring_states: vec![3, 1, 0, 2, 4, 0],
            ..Frame::default()
        };
        let d = block_index(&m, &frame);
        // Interface 0: lost 0.02·1 + 0.02·0.1 + 0 + 0.001·0.5 = 0.0225 of 0.091.
        // Interface 1: lost 0.03·1 = 0.03 of 0.032.
        let want0 = 0.0225 / 0.091;
        let want1 = (0.0225 + 0.03) / (0.091 + 0.032);
        let want2 = 0.03 / 0.032;
        for (got, want) in d.iter().zip([want0, want1, want2]) {
            assert!((*got as f64 - want).abs() < 1e-6, "{got} vs {want}");
        }
    }

    #[test]
    fn intact_is_zero_and_all_gone_is_one() {
        let m = model();
        let intact = Frame {
            spring_states: vec![0; 6],
            ..Frame::default()
        };
        assert_eq!(block_index(&m, &intact), vec![0.0; 3]);
        let gone = Frame {
            spring_states: vec![3, 3, 4, 4, 3, 4],
            ..Frame::default()
        };
        assert_eq!(block_index(&m, &gone), vec![1.0; 3]);
    }

    #[test]
    fn without_spring_states_the_removed_share_stands_in() {
        let m = model();
        let frame = Frame {
            block_damage: vec![0.25, f32::NAN],
            ..Frame::default()
        };
        assert_eq!(block_index(&m, &frame), vec![0.25, 0.0, 0.0]);
    }
}
