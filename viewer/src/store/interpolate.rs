//! Poses between recorded frames: positions linearly, orientations by slerp along
//! the shorter arc, so slow motion of a recording sampled at the output interval
//! stays smooth.

use glam::{DQuat, DVec3};
use types::Frame;

/// The two frames around an instant and how far between them it lies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bracket {
    pub earlier: usize,
    pub later: usize,
    /// 0 at `earlier`, 1 at `later`.
    pub alpha: f64,
}

/// Finds the frames around `time` in increasing `times`; clamps to the ends.
pub fn bracket(times: &[f64], time: f64) -> Option<Bracket> {
    let last = times.len().checked_sub(1)?;
    let after = times.partition_point(|&t| t <= time);
    if after == 0 {
        return Some(Bracket {
            earlier: 0,
            later: 0,
            alpha: 0.0,
        });
    }
    let earlier = after - 1;
    let later = (earlier + 1).min(last);
    let span = times[later] - times[earlier];
    let alpha = if later == earlier || span <= 0.0 {
        0.0
    } else {
        ((time - times[earlier]) / span).clamp(0.0, 1.0)
    };
    Some(Bracket {
        earlier,
        later,
        alpha,
    })
}

/// Per-block positions, orientations (quaternions) and velocities.
pub type Poses = (Vec<[f64; 3]>, Vec<[f64; 4]>, Vec<[f64; 3]>);

/// Positions, orientations and velocities a fraction `alpha` of the way from `a` to `b`.
pub fn interpolate_poses(a: &Frame, b: &Frame, alpha: f64) -> Poses {
    let lerp3 = |p: &[f64; 3], q: &[f64; 3]| -> [f64; 3] {
        DVec3::from_array(*p)
            .lerp(DVec3::from_array(*q), alpha)
            .to_array()
    };
    let positions = a
        .positions
        .iter()
        .zip(&b.positions)
        .map(|(p, q)| lerp3(p, q))
        .collect();
    let orientations = a
        .orientations
        .iter()
        .zip(&b.orientations)
        .map(|(p, q)| slerp(*p, *q, alpha))
        .collect();
    let velocities = if a.velocities.len() == b.velocities.len() {
        a.velocities
            .iter()
            .zip(&b.velocities)
            .map(|(p, q)| lerp3(p, q))
            .collect()
    } else {
        a.velocities.clone()
    };
    (positions, orientations, velocities)
}

/// Slerp of two `(x, y, z, w)` quaternions, robust to unnormalised input.
fn slerp(p: [f64; 4], q: [f64; 4], alpha: f64) -> [f64; 4] {
    let p = normalised(p);
    let q = normalised(q);
    p.slerp(q, alpha).normalize().to_array()
}

fn normalised(q: [f64; 4]) -> DQuat {
    let v = DQuat::from_array(q);
    let len = v.length();
    if len.is_finite() && len > 1e-12 {
        DQuat::from_xyzw(q[0] / len, q[1] / len, q[2] / len, q[3] / len)
    } else {
        DQuat::IDENTITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bracket_finds_neighbours_and_fraction() {
        let t = [0.0, 1.0, 3.0];
        assert_eq!(
            bracket(&t, 2.0),
            Some(Bracket {
                earlier: 1,
                later: 2,
                alpha: 0.5
            })
        );
        assert_eq!(bracket(&t, 3.0).unwrap().earlier, 2);
        assert_eq!(bracket(&t, -1.0).unwrap().earlier, 0);
        assert_eq!(bracket(&[], 0.0), None);
    }

    #[test]
    fn orientation_halfway_is_half_the_angle() {
        let a = DQuat::IDENTITY.to_array();
        let b = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2).to_array();
        let mid = DQuat::from_array(slerp(a, b, 0.5));
        let (axis, angle) = mid.to_axis_angle();
        assert!((angle - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
        assert!((axis.z - 1.0).abs() < 1e-9);
    }

    #[test]
    fn slerp_takes_the_short_way_for_opposite_signs() {
        // q and -q are the same rotation: halfway must be that rotation, not a flip.
        let q = DQuat::from_rotation_x(0.3);
        let mid = DQuat::from_array(slerp(q.to_array(), (-q).to_array(), 0.5));
        assert!(mid.angle_between(q) < 1e-9);
    }
}
