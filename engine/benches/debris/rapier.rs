//! The debris benchmark's blocks through Rapier (rapier3d-f64), with the same
//! stability figures as rubble's run.

use std::time::Instant;

use engine::bench::debris::{self, Outcome, Pose};
use nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude as rp;

/// Restitution Rapier is given: the concrete law's value near the 5 m/s of
/// the first impacts (rubble's law falls with speed; Rapier's is constant).
const RESTITUTION: f64 = 0.25;

fn rapier_pose(b: &rp::RigidBody) -> Pose {
    let t = b.translation();
    let q = b.rotation();
    Pose {
        centre: Vector3::new(t.x, t.y, t.z),
        orientation: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
    }
}

pub fn run(n: usize, seconds: f64) -> Outcome {
    let cuboids = debris::cuboids(n);
    let mut world = rp::PhysicsWorld::new();
    world.gravity = rp::Vector::new(0.0, 0.0, -engine::scene::G);
    world.integration_parameters.dt = debris::DT;
    world.insert_collider(
        rp::ColliderBuilder::cuboid(1000.0, 1000.0, 1.0)
            .translation(rp::Vector::new(0.0, 0.0, -1.0))
            .friction(debris::FRICTION)
            .restitution(RESTITUTION),
        None,
    );
    let half = Vector3::from(debris::SIZE) * 0.5;
    let mut handles = Vec::with_capacity(n);
    for c in &cuboids {
        let axis = c.orientation.scaled_axis();
        let body = rp::RigidBodyBuilder::dynamic()
            .translation(rp::Vector::new(c.position.x, c.position.y, c.position.z))
            .rotation(rp::Vector::new(axis.x, axis.y, axis.z))
            .linvel(rp::Vector::new(c.velocity.x, c.velocity.y, c.velocity.z));
        let collider = rp::ColliderBuilder::cuboid(half.x, half.y, half.z)
            .density(c.density)
            .friction(debris::FRICTION)
            .restitution(RESTITUTION);
        handles.push(world.insert(body, collider).0);
    }
    let steps = (seconds / debris::DT).round() as u64;
    let window = (debris::REST_WINDOW / debris::DT).round() as u64;
    let mut before = Vec::new();
    let t0 = Instant::now();
    for k in 0..steps {
        if k + window == steps {
            before = handles
                .iter()
                .map(|h| rapier_pose(&world.bodies[*h]))
                .collect();
        }
        world.step();
    }
    let wall = t0.elapsed().as_secs_f64();
    let mut kinetic = 0.0;
    let mut asleep = 0;
    let i_body = Vector3::new(
        half.y * half.y + half.z * half.z,
        half.x * half.x + half.z * half.z,
        half.x * half.x + half.y * half.y,
    ) / 3.0;
    let after: Vec<Pose> = handles
        .iter()
        .map(|h| {
            let b = &world.bodies[*h];
            let (v, w) = (b.linvel(), b.angvel());
            let m = b.mass();
            let p = rapier_pose(b);
            // Rotational energy with the principal inertia of the block.
            let wb = p.orientation.inverse() * Vector3::new(w.x, w.y, w.z);
            kinetic += 0.5 * m * v.length_squared() + 0.5 * m * wb.component_mul(&i_body).dot(&wb);
            asleep += usize::from(b.is_sleeping());
            p
        })
        .collect();
    Outcome {
        blocks: n,
        steps,
        wall,
        stability: debris::stability(&before, &after, &half, kinetic, asleep),
        cap_hits: 0,
        cap_hits_at_rest: 0,
    }
}
