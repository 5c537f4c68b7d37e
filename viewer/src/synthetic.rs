//! Synthetic scenes for tests, benchmarks and demos: a frame building of column,
//! beam and slab blocks, and a collapse of it that needs no engine.

use types::{
    BlockRecord, BlockState, Energies, Frame, MemberKind, MemberRecord, ModelRecord,
    RecordingHeader,
};

/// A regular frame: `bays`×`bays` bays of 5 m, `storeys` storeys of 3 m; each
/// column, beam and slab panel cut into `pieces` blocks along its length.
pub fn building(bays: u32, storeys: u32, pieces: u32) -> RecordingHeader {
    let mut blocks = Vec::new();
    let mut members = Vec::new();
    let mut positions = Vec::new();
    let (bay, height) = (5.0, 3.0);
    let pieces = pieces.max(1);
    let member = |kind: MemberKind, label: String, members: &mut Vec<MemberRecord>| {
        members.push(MemberRecord { kind, label });
        members.len() as u32 - 1
    };
    for s in 1..=storeys {
        let z0 = (s - 1) as f64 * height;
        for i in 0..=bays {
            for j in 0..=bays {
                let m = member(
                    MemberKind::Column,
                    format!("column C({i},{j}) storey {s}"),
                    &mut members,
                );
                let h = (height - 0.3) / pieces as f64;
                for k in 0..pieces {
                    blocks.push(BlockRecord {
                        half_extents: [0.2, 0.2, h / 2.0],
                        mass: 0.4 * 0.4 * h * 2400.0,
                        kind: MemberKind::Column,
                        member: m,
                        storey: s,
                        grid: [i, j],
                        kinematic: false,
                    });
                    positions.push([i as f64 * bay, j as f64 * bay, z0 + (k as f64 + 0.5) * h]);
                }
            }
        }
        let zf = s as f64 * height - 0.15;
        for i in 0..bays {
            for j in 0..bays {
                let m = member(
                    MemberKind::Slab,
                    format!("slab S({i},{j}) level {s}"),
                    &mut members,
                );
                let w = bay / pieces as f64;
                for a in 0..pieces {
                    for b in 0..pieces {
                        blocks.push(BlockRecord {
                            half_extents: [w / 2.0, w / 2.0, 0.15],
                            mass: w * w * 0.3 * 2400.0,
                            kind: MemberKind::Slab,
                            member: m,
                            storey: s,
                            grid: [i, j],
                            kinematic: false,
                        });
                        positions.push([
                            i as f64 * bay + (a as f64 + 0.5) * w,
                            j as f64 * bay + (b as f64 + 0.5) * w,
                            zf,
                        ]);
                    }
                }
            }
        }
    }
    RecordingHeader {
        scene_name: format!("synthetic {bays}x{bays} bays, {storeys} storeys"),
        scene_text: String::new(),
        model: ModelRecord {
            blocks,
            members,
            initial_positions: positions,
            ..ModelRecord::default()
        },
        output_interval: 0.1,
        ground_motion: None,
    }
}

/// A made-up collapse: the first storey's columns fail, everything above falls
/// (free fall, landing on the ground), blocks tumble and turn from intact to debris.
pub fn collapse(header: &RecordingHeader, frames: usize, duration: f64) -> Vec<Frame> {
    let model = &header.model;
    let g = 9.81;
    (0..frames.max(1))
        .map(|f| {
            let t = if frames > 1 {
                duration * f as f64 / (frames - 1) as f64
            } else {
                0.0
            };
            let mut frame = Frame {
                time: t,
                ..Frame::default()
            };
            for (i, (b, p)) in model
                .blocks
                .iter()
                .zip(&model.initial_positions)
                .enumerate()
            {
                let drop = if b.storey >= 1 { 0.5 * g * t * t } else { 0.0 };
                let floor = b.half_extents[2];
                let z = (p[2] - drop).max(floor + 0.01 * (i % 7) as f64);
                let fallen = p[2] - z;
                let angle = (fallen * 0.15 * ((i % 5) as f64 - 2.0)).clamp(-1.2, 1.2);
                let (s, c) = (angle * 0.5).sin_cos();
                let spread = 1.0 + 0.04 * fallen;
                frame.positions.push([p[0] * spread, p[1] * spread, z]);
                frame.orientations.push([s * 0.6, s * 0.8, 0.0, c]);
                let v = if z > floor + 0.02 { -g * t } else { 0.0 };
                frame.velocities.push([0.0, 0.0, v]);
                let state = match fallen {
                    x if x < 0.01 => BlockState::Intact,
                    x if x < 0.5 => BlockState::Cracked,
                    x if x < 1.5 => BlockState::Yielded,
                    x if x < 4.0 => BlockState::Broken,
                    _ => BlockState::FreeDebris,
                };
                frame.block_state.push(state as u8);
                frame.block_damage.push((fallen / 4.0).min(1.0) as f32);
            }
            let kinetic: f64 = model
                .blocks
                .iter()
                .zip(&frame.velocities)
                .map(|(b, v)| 0.5 * b.mass * v[2] * v[2])
                .sum();
            frame.energies = Energies {
                kinetic,
                ..Energies::default()
            };
            frame
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn building_counts_blocks_per_member() {
        let h = building(2, 3, 2);
        // Per storey: 9 columns × 2 + 4 slabs × 4.
        assert_eq!(h.model.blocks.len(), 3 * (9 * 2 + 4 * 4));
        assert_eq!(h.model.initial_positions.len(), h.model.blocks.len());
        let frames = collapse(&h, 5, 1.0);
        assert_eq!(frames.len(), 5);
        assert!(
            frames
                .iter()
                .all(|f| f.positions.len() == h.model.blocks.len())
        );
    }
}
