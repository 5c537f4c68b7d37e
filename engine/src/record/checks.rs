//! Checks of a recording's content as it is read: a broken file (hand-made,
//! damaged, or from another program) gives an error naming the dataset instead
//! of a blank or wrong picture.

use super::layout as l;
use super::{Frame, ModelRecord};

/// The static model: extents and masses finite and positive, positions
/// finite, every block, interface and spring index in range. Returns what is
/// wrong, naming the dataset and the row.
pub fn model(m: &ModelRecord) -> Result<(), String> {
    let n = m.blocks.len();
    for (i, b) in m.blocks.iter().enumerate() {
        if !b.half_extents.iter().all(|x| x.is_finite() && *x > 0.0) {
            return Err(format!(
                "dataset `{}` row {i}: half extents {:?} are not finite and positive",
                l::BLOCK_HALF_EXTENTS,
                b.half_extents
            ));
        }
        if !(b.mass.is_finite() && b.mass > 0.0) {
            return Err(format!(
                "dataset `{}` row {i}: mass {} is not finite and positive",
                l::BLOCK_MASS,
                b.mass
            ));
        }
    }
    if let Some(i) = m
        .initial_positions
        .iter()
        .position(|p| !p.iter().all(|x| x.is_finite()))
    {
        return Err(format!(
            "dataset `{}` row {i}: position {:?} is not finite",
            l::BLOCK_INITIAL_POSITIONS,
            m.initial_positions[i]
        ));
    }
    let s = m.springs.len();
    for (i, f) in m.interfaces.iter().enumerate() {
        for (name, block) in [
            (l::INTERFACE_BLOCK_A, f.block_a),
            (l::INTERFACE_BLOCK_B, f.block_b),
        ] {
            if block as usize >= n {
                return Err(format!(
                    "dataset `{name}` row {i}: block {block} does not exist (the model has {n})"
                ));
            }
        }
        let end = u64::from(f.spring_start) + u64::from(f.spring_count);
        if end > s as u64 {
            return Err(format!(
                "dataset `{}` row {i}: springs {}..{end} do not exist (the model has {s})",
                l::INTERFACE_SPRING_START,
                f.spring_start
            ));
        }
    }
    let k = m.interfaces.len();
    if let Some(i) = m.springs.iter().position(|sp| sp.interface as usize >= k) {
        return Err(format!(
            "dataset `{}` row {i}: interface {} does not exist (the model has {k})",
            l::SPRING_INTERFACE,
            m.springs[i].interface
        ));
    }
    Ok(())
}

/// A frame read: positions, orientations and velocities finite.
pub fn frame(f: &Frame, index: usize) -> Result<(), String> {
    let bad = |name: &str, block: usize, v: &[f64]| {
        format!(
            "dataset `{name}` frame {index} (t = {} s) block {block}: {v:?} is not finite",
            f.time
        )
    };
    if let Some(b) = f.positions.iter().position(|v| !finite(v)) {
        return Err(bad(l::FRAME_POSITIONS, b, f.positions[b].as_slice()));
    }
    if let Some(b) = f.orientations.iter().position(|v| !finite(v)) {
        return Err(bad(l::FRAME_ORIENTATIONS, b, f.orientations[b].as_slice()));
    }
    if let Some(b) = f.velocities.iter().position(|v| !finite(v)) {
        return Err(bad(l::FRAME_VELOCITIES, b, f.velocities[b].as_slice()));
    }
    Ok(())
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}
