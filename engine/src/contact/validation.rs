//! Known-answer tests of the contact stage (issue 3 item 7), each driving the
//! velocity-Verlet loop of `free_flight` with gravity and the contact solver.

use nalgebra::{UnitQuaternion, Vector3};

use super::free_flight::{kinetic_energy, potential_energy, step};
use super::*;
use crate::model::{BlockInfo, BlockSet};
use crate::record::MemberKind;

const G: f64 = 9.81;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -G)
}

fn info() -> BlockInfo {
    BlockInfo {
        kind: MemberKind::Column,
        member: 0,
        storey: 0,
        grid: [0, 0],
    }
}

/// Adds a dynamic concrete block (density 2500) and returns its index.
fn add(blocks: &mut BlockSet, centre: [f64; 3], half: [f64; 3]) -> usize {
    let h = Vector3::from(half);
    let mass = 2500.0 * 8.0 * h.x * h.y * h.z;
    blocks.push(Vector3::from(centre), h, mass, false, info())
}

fn set_orientation(blocks: &mut BlockSet, i: usize, q: UnitQuaternion<f64>) {
    blocks.orientation[i] = q;
    blocks.rotation[i] = q.to_rotation_matrix().into_inner();
    blocks.refresh_angular_velocity(i);
}

struct World {
    blocks: BlockSet,
    solver: ContactSolver,
    filter: PairFilter,
    ground: GroundPlane,
    total: ContactStats,
    dt: f64,
}

impl World {
    fn new(blocks: BlockSet, params: ContactParams, dt: f64) -> Self {
        let n = blocks.len();
        World {
            blocks,
            solver: ContactSolver::new(params),
            filter: PairFilter::all_free(n),
            ground: GroundPlane::at(0.0),
            total: ContactStats::default(),
            dt,
        }
    }

    fn step(&mut self) -> ContactStats {
        let (solver, filter, ground) = (&mut self.solver, &self.filter, &self.ground);
        let mut last = ContactStats::default();
        step(&mut self.blocks, &gravity(), self.dt, |b| {
            last = solver.step(b, filter, ground, self.dt);
        });
        self.total.accumulate(&last);
        last
    }

    fn energy(&self) -> f64 {
        kinetic_energy(&self.blocks) + potential_energy(&self.blocks, &gravity())
    }
}

/// A block dropped flat bounces to e(v)² of its drop height, and its four
/// simultaneous corner contacts give it no spin.
#[test]
fn flat_drop_rebounds_to_e_squared_of_its_height() {
    for (h, dt) in [(1.0, 1e-3), (2.0, 5e-4)] {
        let mut blocks = BlockSet::default();
        let half = [0.5, 0.4, 0.25];
        add(&mut blocks, [0.0, 0.0, half[2] + h], half);
        let params = ContactParams::default();
        let mut w = World::new(blocks, params, dt);
        let mut bounced = false;
        let mut peak = f64::NEG_INFINITY;
        for _ in 0..((2.0 * (2.0 * h / G).sqrt() + 1.0) / dt) as usize {
            w.step();
            let vz = w.blocks.velocity[0].z;
            let z = w.blocks.position[0].z - half[2];
            if vz > 0.0 {
                bounced = true;
            }
            if bounced {
                peak = peak.max(z);
                if vz < 0.0 {
                    break;
                }
            }
            let spin = w.blocks.angular_velocity[0].norm();
            assert!(spin < 1e-6, "spin {spin}");
        }
        let e = params.restitution.coefficient((2.0 * G * h).sqrt());
        let expected = e * e * h;
        assert!(bounced);
        assert!(
            (peak - expected).abs() < 0.02 * expected,
            "h {h}: peak {peak}, expected {expected}"
        );
        assert!(w.blocks.position[0].xy().norm() < 1e-6);
        assert!(w.total.impact_loss > 0.0 && w.total.cap_hits == 0);
    }
}

/// A block dropped on a corner leaves the impact with the velocities of the single
/// frictionless impulse `j = (1 + e) v / (1/m + (r×n)·I⁻¹(r×n))`.
#[test]
fn corner_drop_matches_the_single_impulse_formula() {
    let mut blocks = BlockSet::default();
    let half = Vector3::new(0.4, 0.3, 0.2);
    add(&mut blocks, [0.0, 0.0, 1.0], [half.x, half.y, half.z]);
    let q = UnitQuaternion::from_euler_angles(0.5, 0.3, 0.1);
    set_orientation(&mut blocks, 0, q);
    let params = ContactParams {
        friction: 0.0,
        ground_friction: 0.0,
        ..Default::default()
    };
    let dt = 1e-3;
    let mut w = World::new(blocks, params, dt);
    let mut checked = false;
    for _ in 0..2000 {
        let before = w.blocks.clone();
        let (solver, filter, ground) = (&mut w.solver, &w.filter, &w.ground);
        let mut stats = ContactStats::default();
        let mut pre = None;
        step(&mut w.blocks, &gravity(), dt, |b| {
            pre = Some(b.clone());
            stats = solver.step(b, filter, ground, dt);
        });
        let _ = before;
        if stats.impacts == 0 {
            continue;
        }
        assert_eq!(stats.contacts, 1, "a single corner touches");
        let pre = pre.unwrap();
        // The lowest vertex and the solver's contact point halfway across the gap.
        let (mut low, mut lz) = (Vector3::zeros(), f64::INFINITY);
        for k in 0..8 {
            let s = Vector3::new(
                if k & 1 == 0 { -half.x } else { half.x },
                if k & 2 == 0 { -half.y } else { half.y },
                if k & 4 == 0 { -half.z } else { half.z },
            );
            let v = pre.position[0] + pre.rotation[0] * s;
            if v.z < lz {
                lz = v.z;
                low = v;
            }
        }
        let point = Vector3::new(low.x, low.y, 0.5 * low.z);
        let r = point - pre.position[0];
        let n = Vector3::z();
        let kick = 0.5 * dt * -G;
        let v_drift = pre.velocity[0] + Vector3::new(0.0, 0.0, kick);
        let approach = -(v_drift + pre.angular_velocity[0].cross(&r)).dot(&n);
        let e = params.restitution.coefficient(approach);
        let inv_i = pre.inv_inertia_world(0);
        let rn = r.cross(&n);
        let j = (1.0 + e) * approach / (pre.inv_mass[0] + rn.dot(&(inv_i * rn)));
        let v_expected = pre.velocity[0] + n * j * pre.inv_mass[0];
        let l_expected = pre.angular_momentum[0] + rn * j;
        let got = &w.blocks;
        assert!((got.velocity[0] - v_expected).norm() < 1e-9 * v_expected.norm().max(1.0));
        assert!((got.angular_momentum[0] - l_expected).norm() < 1e-9 * l_expected.norm().max(1.0));
        assert!(
            got.angular_velocity[0].norm() > 0.5,
            "the arm gives it spin"
        );
        checked = true;
        break;
    }
    assert!(checked, "the block never hit the ground");
}

/// A block sliding on the ground stops at `v0² / (2 μ g)`.
#[test]
fn sliding_block_stops_at_the_friction_distance() {
    let mut blocks = BlockSet::default();
    let half = [0.5, 0.5, 0.25];
    add(&mut blocks, [0.0, 0.0, half[2]], half);
    let v0 = 3.0;
    blocks.velocity[0].x = v0;
    let params = ContactParams::default();
    let mut w = World::new(blocks, params, 1e-3);
    let mut steps = 0;
    while w.blocks.velocity[0].norm() > 1e-9 && steps < 5000 {
        w.step();
        steps += 1;
    }
    let expected = v0 * v0 / (2.0 * params.ground_friction * G);
    let got = w.blocks.position[0].x;
    assert!(
        (got - expected).abs() < 0.01 * expected,
        "slid {got}, expected {expected}"
    );
    assert!((w.blocks.position[0].z - half[2]).abs() < 1e-3);
    // The kinetic energy went to friction.
    let ke0 = 0.5 * w.blocks.mass[0] * v0 * v0;
    assert!(
        (w.total.friction_loss - ke0).abs() < 0.01 * ke0,
        "{} vs {ke0}",
        w.total.friction_loss
    );
}

/// Ten blocks stacked on the ground rest for 10 s with less than 1 mm drift.
#[test]
fn stack_of_ten_rests_without_drift() {
    let mut blocks = BlockSet::default();
    let half = [0.4, 0.3, 0.25];
    for k in 0..10 {
        let dx = if k % 2 == 0 { 0.02 } else { -0.02 };
        add(&mut blocks, [dx, 0.0, half[2] * (2 * k + 1) as f64], half);
    }
    let start = blocks.position.clone();
    let mut w = World::new(blocks, ContactParams::default(), 1e-3);
    let e0 = w.energy();
    for _ in 0..10_000 {
        w.step();
    }
    for (a, b) in w.blocks.position.iter().zip(&start) {
        assert!((a - b).norm() < 1e-3, "drift {}", (a - b).norm());
    }
    // At rest v(n+1) is ½gΔt upward in velocity Verlet: the contact impulse of a whole
    // step comes after the second half-kick. Anything else would be jitter.
    let rest = Vector3::new(0.0, 0.0, 0.5 * G * 1e-3);
    for i in 0..10 {
        assert!(
            (w.blocks.velocity[i] - rest).norm() < 1e-4,
            "v {:?}",
            w.blocks.velocity[i]
        );
        let spin = w.blocks.angular_velocity[i].norm();
        assert!(spin < 1e-4, "block {i} spins at {spin}");
    }
    assert!(w.energy() <= e0 + 1e-6);
}

/// A flat slab landing on its four corners at once, on the ground or on four
/// columns, does not spin up.
#[test]
fn slab_on_four_corners_does_not_spin() {
    for on_columns in [false, true] {
        let mut blocks = BlockSet::default();
        let base = if on_columns { 1.0 } else { 0.0 };
        if on_columns {
            for (x, y) in [(-1.5, -1.5), (1.5, -1.5), (1.5, 1.5), (-1.5, 1.5)] {
                add(&mut blocks, [x, y, 0.5], [0.15, 0.15, 0.5]);
            }
        }
        let slab = add(&mut blocks, [0.0, 0.0, base + 0.1 + 0.5], [1.65, 1.65, 0.1]);
        let mut w = World::new(blocks, ContactParams::default(), 1e-3);
        let mut impacts = 0;
        // Corner speed from spin below 1e-4 of the impact speed (3.1 m/s); sequential
        // impulses without accumulated clamping give spin of order 1 rad/s here.
        let limit = 1e-4 * 3.1 / 2.3;
        for _ in 0..1500 {
            let s = w.step();
            if s.impacts >= 4 {
                impacts += 1;
            }
            // Free-standing columns rock after the first blow, so later landings on
            // them are not symmetric any more: only the first is checked there.
            if on_columns && impacts > 1 {
                break;
            }
            let spin = w.blocks.angular_velocity[slab].norm();
            assert!(
                spin < limit,
                "slab spins at {spin} rad/s (columns: {on_columns})"
            );
        }
        assert!(impacts > 0);
        if on_columns {
            continue;
        }
        assert!(w.blocks.position[slab].xy().norm() < 1e-5);
        let z = w.blocks.position[slab].z - base - 0.1;
        assert!(z.abs() < 1e-3, "slab at {z} (columns: {on_columns})");
    }
}

/// A block at 50 m/s does not pass through a 0.2 m slab, fixed or resting on the ground.
#[test]
fn fast_block_does_not_tunnel() {
    for kinematic_slab in [true, false] {
        let mut blocks = BlockSet::default();
        let slab_top = if kinematic_slab { 2.0 } else { 0.2 };
        let h = Vector3::new(2.0, 2.0, 0.1);
        let mass = 2500.0 * 8.0 * h.x * h.y * h.z;
        blocks.push(
            Vector3::new(0.0, 0.0, slab_top - 0.1),
            h,
            mass,
            kinematic_slab,
            info(),
        );
        let b = add(&mut blocks, [0.3, 0.1, slab_top + 0.5], [0.15, 0.15, 0.15]);
        blocks.velocity[b] = Vector3::new(0.0, 0.0, -50.0);
        let mut w = World::new(blocks, ContactParams::default(), 1e-3);
        for _ in 0..300 {
            w.step();
            let z = w.blocks.position[b].z;
            assert!(
                z > slab_top + 0.15 - 0.05,
                "block centre at {z}, slab top {slab_top}"
            );
        }
        assert!(w.blocks.velocity[b].z.abs() < 50.0);
    }
}

/// Blocks thrown together onto the ground never end with more energy than they had.
#[test]
fn energy_never_rises_above_the_input() {
    let mut blocks = BlockSet::default();
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..40 {
        let i = add(
            &mut blocks,
            [
                (k % 5) as f64 * 0.5 - 1.0,
                (k / 5 % 2) as f64 * 0.6,
                0.8 + 0.7 * (k / 10) as f64,
            ],
            [0.15, 0.15, 0.5],
        );
        let q = UnitQuaternion::from_euler_angles(rnd() * 3.0, rnd() * 3.0, rnd() * 3.0);
        set_orientation(&mut blocks, i, q);
        blocks.velocity[i] = Vector3::new(rnd() - 0.5, rnd() - 0.5, 0.0);
    }
    let mut w = World::new(blocks, ContactParams::default(), 1e-3);
    let e0 = w.energy();
    let mut max_e = e0;
    for _ in 0..3000 {
        w.step();
        max_e = max_e.max(w.energy());
    }
    let e = w.energy();
    assert!(
        max_e <= e0 + 1e-9 * e0.abs(),
        "energy rose to {max_e} from {e0}"
    );
    let balance = e + w.total.impact_loss + w.total.friction_loss - w.total.correction_work;
    assert!(
        (balance - e0).abs() < 0.02 * (e0 - e),
        "balance {balance} vs {e0}"
    );
    assert!(w.total.impact_loss > 0.0 && w.total.friction_loss > 0.0);
    assert!(kinetic_energy(&w.blocks) < 0.05 * (e0 - e));
}

/// While no interface has separated the stage does no work, even on overlapping blocks.
#[test]
fn inactive_filter_does_nothing() {
    let mut blocks = BlockSet::default();
    add(&mut blocks, [0.0, 0.0, 0.2], [0.5, 0.5, 0.25]);
    add(&mut blocks, [0.0, 0.0, 0.6], [0.5, 0.5, 0.25]);
    blocks.velocity[1].z = -1.0;
    let mut filter = PairFilter::new(2);
    filter.bond(0, 1);
    let mut solver = ContactSolver::new(ContactParams::default());
    let before = blocks.clone();
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert_eq!(s, ContactStats::default());
    assert_eq!(blocks.velocity, before.velocity);
    // Separated from its neighbour, the block is stopped by it and the ground.
    filter.separate(0, 1);
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert!(s.contacts > 0 && s.impacts > 0);
}

/// Bonded neighbours are never tested, even when they overlap.
#[test]
fn bonded_pairs_are_not_tested() {
    let mut blocks = BlockSet::default();
    add(&mut blocks, [0.0, 0.0, 2.0], [0.5, 0.5, 0.25]);
    add(&mut blocks, [0.0, 0.0, 2.45], [0.5, 0.5, 0.25]);
    add(&mut blocks, [5.0, 0.0, 2.0], [0.5, 0.5, 0.25]);
    let mut filter = PairFilter::new(3);
    filter.bond(0, 1);
    filter.activate();
    let mut solver = ContactSolver::new(ContactParams::default());
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert_eq!(s.contacts, 0);
    filter.separate(0, 1);
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert_eq!(s.contacts, 4);
}

/// The moving ground drags a resting block along by friction, and its work is booked.
#[test]
fn moving_ground_drags_a_block_and_books_its_work() {
    let mut blocks = BlockSet::default();
    add(&mut blocks, [0.0, 0.0, 0.25], [0.5, 0.5, 0.25]);
    let mut w = World::new(blocks, ContactParams::default(), 1e-3);
    w.ground.velocity = Vector3::new(0.5, 0.0, 0.0);
    let e0 = w.energy();
    for _ in 0..500 {
        w.step();
    }
    assert!((w.blocks.velocity[0].x - 0.5).abs() < 1e-6);
    let gained = w.energy() - e0;
    let t = &w.total;
    let balance = t.boundary_work - t.impact_loss - t.friction_loss + t.correction_work;
    assert!(
        (balance - gained).abs() < 1e-6 * gained,
        "{balance} vs {gained}"
    );
    // Accelerated by sliding friction to the belt speed, it dissipates what it gains.
    assert!((t.friction_loss - gained).abs() < 0.01 * gained);
}

/// Debris at rest falls asleep and is held exactly in place; a block dropped on it
/// wakes it, and both end resting.
#[test]
fn resting_debris_sleeps_and_wakes_when_hit() {
    let mut blocks = BlockSet::default();
    let half = [0.5, 0.5, 0.25];
    add(&mut blocks, [0.0, 0.0, 0.25], half);
    add(&mut blocks, [0.1, 0.0, 10.0], half);
    let mut w = World::new(blocks, ContactParams::default(), 1e-3);
    let mut s = ContactStats::default();
    for _ in 0..600 {
        s = w.step();
    }
    assert_eq!(s.asleep, 1, "the block on the ground sleeps");
    let rest = w.blocks.position[0];
    for _ in 0..400 {
        s = w.step();
        assert_eq!(w.blocks.position[0], rest, "held exactly while asleep");
        if w.blocks.position[1].z < 1.0 {
            break;
        }
    }
    // Falling from ~9.5 m it hits at ~13 m/s: the sleeper wakes and is pushed down.
    let mut woke = false;
    for _ in 0..3000 {
        s = w.step();
        woke |= s.asleep == 0;
    }
    assert!(woke);
    assert_eq!(s.asleep, 2, "both at rest in the end");
    assert!((w.blocks.position[0].z - 0.25).abs() < 1e-3);
    assert!(
        (w.blocks.position[1].z - 0.75).abs() < 2e-3,
        "{}",
        w.blocks.position[1].z
    );
}

/// A sleeper wakes when a new force acts on it (a spring, a load), not only when hit.
#[test]
fn sleeper_wakes_under_a_new_force() {
    let mut blocks = BlockSet::default();
    add(&mut blocks, [0.0, 0.0, 0.25], [0.5, 0.5, 0.25]);
    let mut w = World::new(blocks, ContactParams::default(), 1e-3);
    let mut s = ContactStats::default();
    for _ in 0..600 {
        s = w.step();
    }
    assert_eq!(s.asleep, 1);
    // A horizontal push above friction (0.8 g per unit mass, with μ = 0.6).
    let pushed = gravity() + Vector3::new(0.8 * G, 0.0, 0.0);
    let (solver, filter, ground, dt) = (&mut w.solver, &w.filter, &w.ground, w.dt);
    for _ in 0..200 {
        step(&mut w.blocks, &pushed, dt, |b| {
            s = solver.step(b, filter, ground, dt);
        });
    }
    assert_eq!(s.asleep, 0);
    assert!(
        w.blocks.velocity[0].x > 0.1,
        "it slides: {:?}",
        w.blocks.velocity[0]
    );
}
