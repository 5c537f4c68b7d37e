//! Debris benchmark: N cuboids 0.3 × 0.3 × 1.0 m,
//! density 2500, dropped from 1.5–3 m in random orientations onto the ground and
//! each other, 3 s at Δt = 1 ms; through rubble's production step (a scene's
//! `[[cuboids.pile]]` run by `Simulation`, `engine::bench::debris`) and through
//! Rapier on the same blocks, in one run. Prints body-steps per second and the
//! same stability figures for both.
//!
//! `cargo bench -p engine --bench debris` (sizes 1000 and 5000; others with
//! `-- 200 2000`; `DEBRIS_SECONDS=5` for a longer run).

use std::time::Instant;

use engine::bench::debris::{self, Outcome, Pose, Stability};
use nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude as rp;

/// Rubble's contact sweeps per island and step (`[contact] max_iterations`).
const SWEEPS: u32 = 50;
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

fn run_rapier(n: usize, seconds: f64) -> Outcome {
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

fn report(engine: &str, o: &Outcome) {
    let s: &Stability = &o.stability;
    println!(
        "{engine:<22} {:>6} {:>8.2} {:>12.0} {:>11.3e} {:>9.4} {:>9.4} {:>9.2e} {:>6} {:>6} {:>6}",
        o.blocks,
        o.wall,
        o.body_steps_per_second(),
        s.kinetic,
        s.below_ground,
        s.overlap,
        s.drift,
        s.asleep,
        o.cap_hits,
        o.cap_hits_at_rest,
    );
}

fn main() {
    let mut sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if sizes.is_empty() {
        // `cargo bench` passes --bench; `cargo test --all-targets` runs a smoke size.
        let benching = std::env::args().any(|a| a == "--bench");
        sizes = if benching { vec![1000, 5000] } else { vec![50] };
    }
    let seconds = std::env::var("DEBRIS_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3.0);
    println!(
        "debris: cuboids {:?} m, density {}, {seconds} s at {} s (rubble: production step, \
         {SWEEPS} sweeps per island; rapier: default solver); rayon threads {}",
        debris::SIZE,
        debris::DENSITY,
        debris::DT,
        rayon::current_num_threads()
    );
    println!(
        "{:<22} {:>6} {:>8} {:>12} {:>11} {:>9} {:>9} {:>9} {:>6} {:>6} {:>6}",
        "engine",
        "blocks",
        "wall s",
        "body-steps/s",
        "KE end J",
        "ground m",
        "overlap m",
        "drift m",
        "asleep",
        "caps",
        "caps@rest"
    );
    for n in sizes {
        let ours = debris::run(n, seconds, SWEEPS);
        report("rubble (all threads)", &ours);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let single = pool.install(|| debris::run(n, seconds, SWEEPS));
        report("rubble (1 thread)", &single);
        let theirs = run_rapier(n, seconds);
        report("rapier3d-f64 0.36", &theirs);
        println!(
            "  throughput rubble/rapier: {:.2} (all threads), {:.2} (1 thread); second core {:.2}x; \
             final KE rubble/rapier {:.2}",
            theirs.wall / ours.wall,
            theirs.wall / single.wall,
            single.wall / ours.wall,
            ours.stability.kinetic / theirs.stability.kinetic.max(1e-300)
        );
    }
}
