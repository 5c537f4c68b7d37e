//! Which block is under the cursor: a ray against every oriented box (slab test in
//! each box's own frame). Brute force is fine at 10 000 blocks per click.

use glam::{Quat, Vec3};

/// One box to pick from: centre, orientation, half-extents.
#[derive(Clone, Copy, Debug)]
pub struct PickBox {
    pub centre: Vec3,
    pub orientation: Quat,
    pub half_extents: Vec3,
}

/// Distance along the unit ray `dir` from `origin` to the box, `None` if missed.
pub fn ray_box(origin: Vec3, dir: Vec3, b: &PickBox) -> Option<f32> {
    let inv_rot = b.orientation.inverse();
    let o = inv_rot * (origin - b.centre);
    let d = inv_rot * dir;
    let mut t_near = f32::NEG_INFINITY;
    let mut t_far = f32::INFINITY;
    for k in 0..3 {
        let (ok, dk, h) = (o[k], d[k], b.half_extents[k]);
        if dk.abs() < 1e-12 {
            if ok.abs() > h {
                return None;
            }
        } else {
            let t1 = (-h - ok) / dk;
            let t2 = (h - ok) / dk;
            t_near = t_near.max(t1.min(t2));
            t_far = t_far.min(t1.max(t2));
            if t_near > t_far {
                return None;
            }
        }
    }
    if t_far < 0.0 {
        return None;
    }
    Some(t_near.max(0.0))
}

/// Index of the nearest box hit by the ray, boxes given with their indices.
pub fn pick(
    origin: Vec3,
    dir: Vec3,
    boxes: impl IntoIterator<Item = (usize, PickBox)>,
) -> Option<usize> {
    boxes
        .into_iter()
        .filter_map(|(i, b)| ray_box(origin, dir, &b).map(|t| (i, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(at: Vec3) -> PickBox {
        PickBox {
            centre: at,
            orientation: Quat::IDENTITY,
            half_extents: Vec3::splat(0.5),
        }
    }

    #[test]
    fn nearest_of_two_boxes_in_line_is_picked() {
        let boxes = [
            (0, unit(Vec3::new(5.0, 0.0, 0.0))),
            (1, unit(Vec3::new(2.0, 0.0, 0.0))),
        ];
        assert_eq!(pick(Vec3::ZERO, Vec3::X, boxes), Some(1));
        assert_eq!(pick(Vec3::ZERO, -Vec3::X, boxes), None);
        assert_eq!(pick(Vec3::new(0.0, 2.0, 0.0), Vec3::X, boxes), None);
        // A box left out (hidden) is seen through: the one behind it is picked.
        assert_eq!(pick(Vec3::ZERO, Vec3::X, [boxes[0]]), Some(0));
    }

    #[test]
    fn rotation_of_the_box_matters() {
        // A long thin box along x; rotated 90° about z it lies along y.
        let b = PickBox {
            centre: Vec3::ZERO,
            orientation: Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
            half_extents: Vec3::new(2.0, 0.1, 0.1),
        };
        let from_x = Vec3::new(-5.0, 1.5, 0.0);
        assert!(ray_box(from_x, Vec3::X, &b).is_some());
        let from_y = Vec3::new(1.5, -5.0, 0.0);
        assert!(ray_box(from_y, Vec3::Y, &b).is_none());
    }

    #[test]
    fn hit_distance_is_to_the_near_face() {
        let t = ray_box(Vec3::new(0.0, 0.0, 10.0), -Vec3::Z, &unit(Vec3::ZERO)).unwrap();
        assert!((t - 9.5).abs() < 1e-5);
        // Inside the box the hit is at the origin.
        assert_eq!(ray_box(Vec3::ZERO, Vec3::X, &unit(Vec3::ZERO)), Some(0.0));
    }
}
