//! Debris benchmark (issue 3 item 8): N cuboids 0.3 × 0.3 × 1.0 m, density 2500,
//! dropped from 1.5–3 m in random orientations onto the ground and each other, 3 s
//! at Δt = 1 ms, through rubble's contact stage and through Rapier on the same
//! scene. Prints body-steps per second and stability figures for both.
//!
//! `cargo bench -p engine --bench debris` (sizes 1000 and 5000; others with
//! `-- 200 2000`).

use std::time::Instant;

use engine::contact::free_flight;
use engine::contact::{ContactParams, ContactSolver, GroundPlane, PairFilter};
use engine::model::{BlockInfo, BlockSet};
use engine::record::MemberKind;
use nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude as rp;

const DT: f64 = 1e-3;
const STEPS: usize = 3000;
const HALF: [f64; 3] = [0.15, 0.15, 0.5];
const DENSITY: f64 = 2500.0;
const G: f64 = 9.81;

/// Initial pose and velocity of one block.
struct Drop {
    centre: Vector3<f64>,
    orientation: UnitQuaternion<f64>,
    velocity: Vector3<f64>,
}

/// Blocks on a 1.2 m grid in two layers (centres at 1.5 m and 3.0 m), random
/// orientations and small random horizontal velocities; seeded, so every run and
/// both engines see the same scene.
fn scene(n: usize) -> Vec<Drop> {
    let per_layer = n.div_ceil(2);
    let side = (per_layer as f64).sqrt().ceil() as usize;
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|k| {
            let layer = k / per_layer;
            let cell = k % per_layer;
            let (i, j) = (cell % side, cell / side);
            let centre = Vector3::new(
                1.2 * i as f64 + 0.6 * layer as f64,
                1.2 * j as f64 + 0.6 * layer as f64,
                1.5 + 1.5 * layer as f64,
            );
            let orientation = UnitQuaternion::from_euler_angles(
                rnd() * std::f64::consts::TAU,
                rnd() * std::f64::consts::TAU,
                rnd() * std::f64::consts::TAU,
            );
            let velocity = Vector3::new(rnd() - 0.5, rnd() - 0.5, 0.0);
            Drop {
                centre,
                orientation,
                velocity,
            }
        })
        .collect()
}

/// Stability at the end: kinetic energy, deepest vertex below the ground, blocks
/// with a vertex more than 1 cm under it.
struct Stability {
    kinetic: f64,
    deepest: f64,
    sunk: usize,
}

fn lowest_vertex(c: &Vector3<f64>, q: &UnitQuaternion<f64>) -> f64 {
    let r = q.to_rotation_matrix();
    let m = r.matrix();
    c.z - (m[(2, 0)].abs() * HALF[0] + m[(2, 1)].abs() * HALF[1] + m[(2, 2)].abs() * HALF[2])
}

fn stability(
    poses: impl Iterator<Item = (Vector3<f64>, UnitQuaternion<f64>)>,
    kinetic: f64,
) -> Stability {
    let mut s = Stability {
        kinetic,
        deepest: 0.0,
        sunk: 0,
    };
    for (c, q) in poses {
        let z = lowest_vertex(&c, &q);
        s.deepest = s.deepest.min(z);
        if z < -0.01 {
            s.sunk += 1;
        }
    }
    s
}

struct Outcome {
    seconds: f64,
    stability: Stability,
    note: String,
}

fn run_rubble(drops: &[Drop]) -> Outcome {
    let mut blocks = BlockSet::default();
    let h = Vector3::from(HALF);
    let mass = DENSITY * 8.0 * h.x * h.y * h.z;
    let info = BlockInfo {
        kind: MemberKind::Column,
        member: 0,
        storey: 0,
        grid: [0, 0],
    };
    for d in drops {
        let i = blocks.push(d.centre, h, mass, false, info);
        blocks.orientation[i] = d.orientation;
        blocks.rotation[i] = d.orientation.to_rotation_matrix().into_inner();
        blocks.velocity[i] = d.velocity;
        blocks.refresh_angular_velocity(i);
    }
    let filter = PairFilter::all_free(blocks.len());
    let ground = GroundPlane::at(0.0);
    let mut params = ContactParams::default();
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(v) = env("DEBRIS_REST") {
        params.resting_speed = v;
    }
    if let Some(v) = env("DEBRIS_TOL") {
        params.tolerance = v;
    }
    if let Some(v) = env("DEBRIS_SWEEPS") {
        params.max_sweeps = v as u32;
    }
    let mut solver = ContactSolver::new(params);
    let gravity = Vector3::new(0.0, 0.0, -G);
    let mut caps = 0u64;
    let mut contacts = 0usize;
    let trace = std::env::var("DEBRIS_TRACE").is_ok();
    let t0 = Instant::now();
    for k in 0..STEPS {
        free_flight::step(&mut blocks, &gravity, DT, |b| {
            let s = solver.step(b, &filter, &ground, DT);
            caps += s.cap_hits as u64;
            contacts = s.contacts;
            if trace && k % 100 == 0 {
                println!(
                    "  step {k}: {} contacts, {} impacts, {} islands, {} caps, max sweeps {}, KE {:.3e}, wall {:.2} s",
                    s.contacts,
                    s.impacts,
                    s.islands,
                    s.cap_hits,
                    s.max_sweeps,
                    free_flight::kinetic_energy(b),
                    t0.elapsed().as_secs_f64()
                );
            }
        });
    }
    let seconds = t0.elapsed().as_secs_f64();
    let kinetic = free_flight::kinetic_energy(&blocks);
    Outcome {
        seconds,
        stability: stability(
            blocks
                .position
                .iter()
                .copied()
                .zip(blocks.orientation.iter().copied()),
            kinetic,
        ),
        note: format!(
            "{contacts} contacts at the end, {caps} island sweep caps; {:?}",
            solver.times
        ),
    }
}

fn run_rapier(drops: &[Drop]) -> Outcome {
    let mut world = rp::PhysicsWorld::new();
    world.gravity = rp::Vector::new(0.0, 0.0, -G);
    world.integration_parameters.dt = DT;
    world.insert_collider(
        rp::ColliderBuilder::cuboid(1000.0, 1000.0, 1.0)
            .translation(rp::Vector::new(0.0, 0.0, -1.0))
            .friction(0.6)
            .restitution(0.25),
        None,
    );
    let mut handles = Vec::with_capacity(drops.len());
    for d in drops {
        let axis = d.orientation.scaled_axis();
        let body = rp::RigidBodyBuilder::dynamic()
            .translation(rp::Vector::new(d.centre.x, d.centre.y, d.centre.z))
            .rotation(rp::Vector::new(axis.x, axis.y, axis.z))
            .linvel(rp::Vector::new(d.velocity.x, d.velocity.y, d.velocity.z));
        let collider = rp::ColliderBuilder::cuboid(HALF[0], HALF[1], HALF[2])
            .density(DENSITY)
            .friction(0.6)
            .restitution(0.25);
        handles.push(world.insert(body, collider).0);
    }
    let t0 = Instant::now();
    for _ in 0..STEPS {
        world.step();
    }
    let seconds = t0.elapsed().as_secs_f64();
    let mut kinetic = 0.0;
    let mut sleeping = 0;
    let poses: Vec<_> = handles
        .iter()
        .map(|h| {
            let b = &world.bodies[*h];
            let (v, w) = (b.linvel(), b.angvel());
            let m = b.mass();
            // Rotational energy with the principal inertia of the block.
            let q = b.rotation();
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
            let i_body = Vector3::new(
                HALF[1] * HALF[1] + HALF[2] * HALF[2],
                HALF[0] * HALF[0] + HALF[2] * HALF[2],
                HALF[0] * HALF[0] + HALF[1] * HALF[1],
            ) * (m / 3.0);
            let wb = q.inverse() * Vector3::new(w.x, w.y, w.z);
            kinetic += 0.5 * m * v.length_squared() + 0.5 * wb.component_mul(&i_body).dot(&wb);
            if b.is_sleeping() {
                sleeping += 1;
            }
            let t = b.translation();
            (Vector3::new(t.x, t.y, t.z), q)
        })
        .collect();
    Outcome {
        seconds,
        stability: stability(poses.into_iter(), kinetic),
        note: format!("{sleeping} bodies asleep at the end"),
    }
}

fn report(engine: &str, n: usize, o: &Outcome) {
    let rate = (n * STEPS) as f64 / o.seconds;
    println!(
        "{engine:<22} {n:>6} blocks  {:>8.2} s  {:>12.0} body-steps/s  KE {:>10.3e} J  deepest {:>8.4} m  sunk {:>4}  ({})",
        o.seconds, rate, o.stability.kinetic, o.stability.deepest, o.stability.sunk, o.note
    );
}

/// Times the broad phase alone on a flat random pile (`DEBRIS_BP=n`).
fn broad_phase_only(n: usize) {
    use engine::contact::broad_phase::{Aabb, BroadPhase};
    let mut seed = 1u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let side = (n as f64).sqrt() * 0.9;
    let boxes: Vec<Aabb> = (0..n)
        .map(|_| {
            let c = Vector3::new(rnd() * side, rnd() * side, 0.15);
            let h = Vector3::new(0.2 + 0.3 * rnd(), 0.2 + 0.3 * rnd(), 0.16);
            Aabb {
                min: c - h,
                max: c + h,
            }
        })
        .collect();
    let mut bp = BroadPhase::new();
    let mut pairs = Vec::new();
    let t0 = Instant::now();
    for _ in 0..200 {
        bp.find_pairs(&boxes, |_| true, |_, _| true, &mut pairs);
    }
    println!(
        "broad phase: {n} boxes, {} pairs, {:.3} ms per call",
        pairs.len(),
        t0.elapsed().as_secs_f64() * 5.0
    );
}

fn main() {
    if let Some(n) = std::env::var("DEBRIS_BP").ok().and_then(|v| v.parse().ok()) {
        broad_phase_only(n);
        return;
    }
    let mut sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if sizes.is_empty() {
        // `cargo bench` passes --bench; `cargo test --all-targets` runs a smoke size.
        let benching = std::env::args().any(|a| a == "--bench");
        sizes = if benching { vec![1000, 5000] } else { vec![50] };
    }
    println!(
        "debris: cuboids {}x{}x{} m, density {DENSITY}, {STEPS} steps of {DT} s; rayon threads {}",
        2.0 * HALF[0],
        2.0 * HALF[1],
        2.0 * HALF[2],
        rayon::current_num_threads()
    );
    for n in sizes {
        let drops = scene(n);
        let ours = run_rubble(&drops);
        report("rubble (all threads)", n, &ours);
        if std::env::var("DEBRIS_TRACE").is_ok() {
            continue;
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let single = pool.install(|| run_rubble(&drops));
        report("rubble (1 thread)", n, &single);
        let theirs = run_rapier(&drops);
        report("rapier3d-f64 0.36", n, &theirs);
        println!(
            "  throughput ratio rubble/rapier: {:.2} (all threads), {:.2} (1 thread)",
            theirs.seconds / ours.seconds,
            theirs.seconds / single.seconds
        );
    }
}
