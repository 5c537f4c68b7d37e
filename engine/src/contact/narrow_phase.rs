//! Narrow phase: contact points of cuboid–cuboid and cuboid–ground pairs (docs/contact-and-ground-motion.md).
//!
//! Cuboid–cuboid uses parry's separating-axis test and polygonal-feature clipping,
//! which give vertex–face, edge–edge and face–face manifolds. We call its pieces
//! directly on a manifold kept per thread instead of `contact_manifold_cuboid_cuboid`,
//! which clones the previous points on every call (an allocation per pair per step)
//! and reuses stale points while the pose changes little. parry's math is glam-based:
//! poses are converted here and nowhere else.

use std::cell::RefCell;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use parry3d_f64::glamx::{DQuat, DVec3};
use parry3d_f64::math::Pose;
use parry3d_f64::query::{ContactManifold, sat};
use parry3d_f64::shape::{Cuboid, PolygonalFeature};

/// Most contact points kept for one pair (face–face clipping gives up to eight).
pub const MAX_POINTS: usize = 8;

/// One contact point between body 1 and body 2 of a pair.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RawContact {
    /// World point midway between the two surfaces.
    pub point: Vector3<f64>,
    /// World unit normal from body 1 towards body 2.
    pub normal: Vector3<f64>,
    /// Signed distance along the normal; negative when penetrating.
    pub gap: f64,
    /// Identifies the pair of features in contact, stable from step to step.
    pub feature: u64,
}

/// Pose of a cuboid: centre, orientation and its rotation matrix.
#[derive(Clone, Copy, Debug)]
pub struct BoxPose<'a> {
    pub centre: &'a Vector3<f64>,
    pub orientation: &'a UnitQuaternion<f64>,
    pub rotation: &'a Matrix3<f64>,
    pub half_extents: &'a Vector3<f64>,
}

fn to_glam(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

fn from_glam(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn pose(b: &BoxPose) -> Pose {
    let q = b.orientation.quaternion();
    Pose::from_parts(to_glam(b.centre), DQuat::from_xyzw(q.i, q.j, q.k, q.w))
}

thread_local! {
    static MANIFOLD: RefCell<ContactManifold<(), ()>> = RefCell::new(ContactManifold::new());
}

/// Contacts between two cuboids whose gap is at most `prediction`; returns how many
/// were written to `out`. Body 1 is `a`, body 2 is `b`.
pub fn cuboid_cuboid(
    a: &BoxPose,
    b: &BoxPose,
    prediction: f64,
    out: &mut [RawContact; MAX_POINTS],
) -> usize {
    let (pose1, pose2) = (pose(a), pose(b));
    let pos12 = pose1.inv_mul(&pose2);
    let pos21 = pos12.inverse();
    let c1 = Cuboid::new(to_glam(a.half_extents));
    let c2 = Cuboid::new(to_glam(b.half_extents));

    // Separating-axis test: face normals of each box, then edge–edge axes.
    let sep1 = sat::cuboid_cuboid_find_local_separating_normal_oneway(&c1, &c2, &pos12);
    if sep1.0 > prediction {
        return 0;
    }
    let sep2 = sat::cuboid_cuboid_find_local_separating_normal_oneway(&c2, &c1, &pos21);
    if sep2.0 > prediction {
        return 0;
    }
    let sep3 = sat::cuboid_cuboid_find_local_separating_edge_twoway(&c1, &c2, &pos12);
    if sep3.0 > prediction {
        return 0;
    }
    let mut best = sep1;
    if sep2.0 > sep1.0 && sep2.0 > sep3.0 {
        best = (sep2.0, pos12.rotation * -sep2.1);
    } else if sep3.0 > sep1.0 {
        best = sep3;
    }
    let local_n2 = pos21.rotation * -best.1;
    let f1 = c1.support_feature(best.1);
    let f2 = c2.support_feature(local_n2);
    let normal = from_glam(pose1.rotation * best.1).normalize();
    let merge = 1e-3 * a.half_extents.min().min(b.half_extents.min());

    MANIFOLD.with(|m| {
        let mut manifold = m.borrow_mut();
        manifold.clear();
        PolygonalFeature::contacts(
            &pos12,
            &pos21,
            best.1,
            local_n2,
            &f1,
            &f2,
            &mut manifold,
            false,
        );
        let mut n = 0;
        for p in &manifold.points {
            if p.dist > prediction {
                continue;
            }
            let p1 = from_glam(pose1.transform_point(p.local_p1));
            let p2 = from_glam(pose2.transform_point(p.local_p2));
            n = push_point(
                out,
                n,
                RawContact {
                    point: (p1 + p2) * 0.5,
                    normal,
                    gap: p.dist,
                    feature: ((p.fid1.0 as u64) << 32) | p.fid2.0 as u64,
                },
                merge,
            );
        }
        reduce(out, n)
    })
}

/// Adds `c` unless it duplicates a point already in `out[..n]` (aligned faces report
/// coincident vertices once from each side); keeps the deeper of the two.
fn push_point(out: &mut [RawContact; MAX_POINTS], n: usize, c: RawContact, merge: f64) -> usize {
    for q in out[..n].iter_mut() {
        if (q.point - c.point).norm_squared() < merge * merge {
            if c.gap < q.gap {
                *q = c;
            }
            return n;
        }
    }
    if n < MAX_POINTS {
        out[n] = c;
        n + 1
    } else {
        n
    }
}

/// Keeps at most four points of a manifold: the deepest, the farthest from it, and the
/// two that span the largest area with them (as Bullet reduces manifolds). Four points
/// hold a face contact; more only slow the solve and flicker in and out.
fn reduce(out: &mut [RawContact; MAX_POINTS], n: usize) -> usize {
    if n <= 4 {
        return n;
    }
    let pts = *out;
    let pick = |score: &dyn Fn(&RawContact) -> f64, taken: &[usize]| -> usize {
        let mut best = (f64::NEG_INFINITY, 0);
        for (k, c) in pts[..n].iter().enumerate() {
            if !taken.contains(&k) {
                let s = score(c);
                if s > best.0 {
                    best = (s, k);
                }
            }
        }
        best.1
    };
    let a = pick(&|c| -c.gap, &[]);
    let pa = pts[a].point;
    let b = pick(&|c| (c.point - pa).norm_squared(), &[a]);
    let pb = pts[b].point;
    let area =
        |x: &Vector3<f64>, y: &Vector3<f64>, z: &Vector3<f64>| (y - x).cross(&(z - x)).norm();
    let c = pick(&|c| area(&pa, &pb, &c.point), &[a, b]);
    let pc = pts[c].point;
    let d = pick(
        &|c| area(&pa, &pb, &c.point) + area(&pb, &pc, &c.point) + area(&pc, &pa, &c.point),
        &[a, b, c],
    );
    for (slot, k) in [a, b, c, d].into_iter().enumerate() {
        out[slot] = pts[k];
    }
    4
}

/// Contacts between a cuboid (body 2) and the ground plane `z = height` (body 1):
/// the vertices within `prediction` of the plane, normal +z. The vertices below the
/// plane of a tilted box are its clipped manifold (one vertex, an edge or a face).
pub fn cuboid_ground(
    b: &BoxPose,
    height: f64,
    prediction: f64,
    out: &mut [RawContact; MAX_POINTS],
) -> usize {
    let r = b.rotation;
    let h = b.half_extents;
    // Lowest possible vertex first: skip the box if even that one is too high.
    let reach = r[(2, 0)].abs() * h.x + r[(2, 1)].abs() * h.y + r[(2, 2)].abs() * h.z;
    if b.centre.z - reach - height > prediction {
        return 0;
    }
    let mut n = 0;
    for k in 0..8u64 {
        let s = Vector3::new(
            if k & 1 == 0 { -h.x } else { h.x },
            if k & 2 == 0 { -h.y } else { h.y },
            if k & 4 == 0 { -h.z } else { h.z },
        );
        let v = b.centre + r * s;
        let gap = v.z - height;
        if gap <= prediction {
            out[n] = RawContact {
                point: Vector3::new(v.x, v.y, v.z - 0.5 * gap),
                normal: Vector3::z(),
                gap,
                feature: k,
            };
            n += 1;
        }
    }
    reduce(out, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed(
        c: Vector3<f64>,
        q: UnitQuaternion<f64>,
        h: Vector3<f64>,
    ) -> (
        Vector3<f64>,
        UnitQuaternion<f64>,
        Matrix3<f64>,
        Vector3<f64>,
    ) {
        (c, q, q.to_rotation_matrix().into_inner(), h)
    }

    fn call(
        a: &(
            Vector3<f64>,
            UnitQuaternion<f64>,
            Matrix3<f64>,
            Vector3<f64>,
        ),
        b: &(
            Vector3<f64>,
            UnitQuaternion<f64>,
            Matrix3<f64>,
            Vector3<f64>,
        ),
        prediction: f64,
    ) -> Vec<RawContact> {
        let pa = BoxPose {
            centre: &a.0,
            orientation: &a.1,
            rotation: &a.2,
            half_extents: &a.3,
        };
        let pb = BoxPose {
            centre: &b.0,
            orientation: &b.1,
            rotation: &b.2,
            half_extents: &b.3,
        };
        let mut out = [RawContact::default(); MAX_POINTS];
        let n = cuboid_cuboid(&pa, &pb, prediction, &mut out);
        out[..n].to_vec()
    }

    #[test]
    fn face_face_stack_gives_four_corners() {
        let h = Vector3::new(0.5, 0.5, 0.5);
        let a = boxed(Vector3::zeros(), UnitQuaternion::identity(), h);
        // Second box 1 mm into the first, shifted so only part of the face overlaps.
        let b = boxed(Vector3::new(0.2, 0.1, 0.999), UnitQuaternion::identity(), h);
        let c = call(&a, &b, 0.0);
        assert_eq!(c.len(), 4, "{c:?}");
        for p in &c {
            assert!((p.normal - Vector3::z()).norm() < 1e-12);
            assert!((p.gap + 1e-3).abs() < 1e-9);
            assert!((p.point.z - 0.4995).abs() < 1e-9);
        }
        // Far apart: nothing; within the prediction distance: speculative contacts.
        let far = boxed(Vector3::new(0.0, 0.0, 1.01), UnitQuaternion::identity(), h);
        assert!(call(&a, &far, 0.0).is_empty());
        let c = call(&a, &far, 0.02);
        assert_eq!(c.len(), 4);
        assert!(c.iter().all(|p| (p.gap - 0.01).abs() < 1e-9));
    }

    #[test]
    fn vertex_face_and_edge_edge() {
        let h = Vector3::new(0.5, 0.5, 0.5);
        let a = boxed(Vector3::zeros(), UnitQuaternion::identity(), h);
        // A cube balanced on its corner above the top face: one point.
        let tilt =
            UnitQuaternion::rotation_between(&Vector3::new(1.0, 1.0, 1.0), &Vector3::z()).unwrap();
        let reach = 0.5 * 3f64.sqrt();
        let b = boxed(Vector3::new(0.1, 0.0, 0.5 + reach - 0.002), tilt, h);
        let c = call(&a, &b, 0.0);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!((c[0].normal - Vector3::z()).norm() < 1e-9);
        assert!((c[0].gap + 0.002).abs() < 1e-9);
        // Two cubes rotated 45° about crossed horizontal axes meet edge on edge.
        let qa = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_4);
        let qb = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_4);
        let r = 0.5 * 2f64.sqrt();
        let a = boxed(Vector3::zeros(), qa, h);
        let b = boxed(Vector3::new(0.0, 0.0, 2.0 * r - 0.001), qb, h);
        let c = call(&a, &b, 0.0);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!((c[0].normal - Vector3::z()).norm() < 1e-6);
        assert!(c[0].point.xy().norm() < 1e-6);
        assert!((c[0].gap + 0.001).abs() < 1e-6);
    }

    #[test]
    fn ground_contacts_are_the_low_vertices() {
        let h = Vector3::new(0.5, 0.5, 0.5);
        let flat = boxed(Vector3::new(0.0, 0.0, 0.499), UnitQuaternion::identity(), h);
        let pose = BoxPose {
            centre: &flat.0,
            orientation: &flat.1,
            rotation: &flat.2,
            half_extents: &flat.3,
        };
        let mut out = [RawContact::default(); MAX_POINTS];
        assert_eq!(cuboid_ground(&pose, 0.0, 0.0, &mut out), 4);
        assert!(out[..4].iter().all(|c| (c.gap + 0.001).abs() < 1e-12));
        let q = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.3);
        let tilted = boxed(Vector3::new(0.0, 0.0, 0.6), q, h);
        let pose = BoxPose {
            centre: &tilted.0,
            orientation: &tilted.1,
            rotation: &tilted.2,
            half_extents: &tilted.3,
        };
        assert_eq!(cuboid_ground(&pose, 0.0, 0.0, &mut out), 2);
        assert_eq!(cuboid_ground(&pose, -1.0, 0.0, &mut out), 0);
    }
}
