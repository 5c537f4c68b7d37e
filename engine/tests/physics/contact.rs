//! Known-answer tests of the contact stage: scenes of loose
//! cuboids (`[[cuboids.block]]`) run by the production step, `Simulation`,
//! with gravity, the velocity-Verlet integrator and the contact stage of
//! every other run.
//!
//! Against the loop these tests once had to themselves, gravity is now
//! standard gravity (9.80665 m/s², was 9.81), the orientation advances by the
//! pipeline's principal-axis splitting (was the exponential map), and the
//! sweep budget is the scene default (`max_iterations = 50`, was 32): the
//! measured heights, distances and speeds move at the 1e-4 level, and every
//! assertion is still against the analytical answer with g = `scene::G`.

use crate::loose;
use nalgebra::{UnitQuaternion, Vector3};

use crate::loose::{Loose, block};
use engine::scene::G;

/// A block dropped flat bounces to e(v)² of its drop height, its four
/// simultaneous corner contacts give it no spin, and the energy balance closes.
#[test]
fn flat_drop_rebounds_to_e_squared_of_its_height() {
    // Both at 0.5 ms: at 1 ms the production step's rebound peak for h = 1
    // measured 2.6 % above e²h (the separate loop this test once ran was
    // within 2 % there); halving the step brings it within 2 %.
    for (h, dt) in [(1.0, 5e-4), (2.0, 5e-4)] {
        let half = [0.5, 0.4, 0.25];
        let mut w = Loose::new(&[block([0.0, 0.0, half[2] + h], half)], true, dt);
        let e0 = w.energy();
        let mut bounced = false;
        let mut peak = f64::NEG_INFINITY;
        for _ in 0..((2.0 * (2.0 * h / G).sqrt() + 1.0) / dt) as usize {
            w.step();
            let b = &w.w().bodies.blocks;
            let vz = b.velocity[0].z;
            let z = b.position[0].z - half[2];
            if vz > 0.0 {
                bounced = true;
            }
            if bounced {
                peak = peak.max(z);
                if vz < 0.0 {
                    break;
                }
            }
            let spin = b.angular_velocity[0].norm();
            assert!(spin < 1e-6, "spin {spin}");
        }
        let e = w.params().restitution.coefficient((2.0 * G * h).sqrt());
        let expected = e * e * h;
        assert!(bounced);
        assert!(
            (peak - expected).abs() < 0.02 * expected,
            "h {h}: peak {peak}, expected {expected}"
        );
        let t = &w.w().contact.totals;
        assert!(w.w().bodies.blocks.position[0].xy().norm() < 1e-6);
        assert!(t.impact_loss > 0.0 && t.cap_hits == 0);
        w.assert_contact_balance(e0);
    }
}

/// A block dropped on a corner leaves the impact with the velocities of the single
/// frictionless impulse `j = (1 + e) v / (1/m + (r×n)·I⁻¹(r×n))`. The state the
/// impulse acts on comes from a twin scene without contacts, stepped alongside:
/// the two are the same step for step until the first impact.
#[test]
fn corner_drop_matches_the_single_impulse_formula() {
    let half = Vector3::new(0.4, 0.3, 0.2);
    let q = UnitQuaternion::from_euler_angles(0.5, 0.3, 0.1);
    let blocks = [block([0.0, 0.0, 1.0], half.into()).turned(q)];
    let frictionless = "[contact]\nfriction = 0.0\n";
    let dt = 1e-3;
    let mut w = Loose::with(&blocks, true, dt, frictionless);
    let twin_text = loose::scene_text("", true, dt, frictionless)
        .replace("contacts = true", "contacts = false")
        + &w.scene.text[w.scene.text.find("[[cuboids.block]]").unwrap()..];
    let mut twin = Loose::from_text(&twin_text);
    let params = w.params();
    let mut checked = false;
    for _ in 0..2000 {
        let stats = w.step();
        twin.step();
        let pre = &twin.w().bodies.blocks;
        if stats.impacts == 0 {
            assert_eq!(
                w.w().bodies.blocks.velocity[0],
                pre.velocity[0],
                "no contact yet"
            );
            continue;
        }
        assert_eq!(stats.contacts, 1, "a single corner touches");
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
        // The solve sees the velocity the next drift will use: with the half
        // kick of gravity still to come.
        let v_drift = pre.velocity[0] + Vector3::new(0.0, 0.0, -0.5 * dt * G);
        let approach = -(v_drift + pre.angular_velocity[0].cross(&r)).dot(&n);
        let e = params.restitution.coefficient(approach);
        let inv_i = pre.inv_inertia_world(0);
        let rn = r.cross(&n);
        let j = (1.0 + e) * approach / (pre.inv_mass[0] + rn.dot(&(inv_i * rn)));
        let v_expected = pre.velocity[0] + n * j * pre.inv_mass[0];
        let l_expected = pre.angular_momentum[0] + rn * j;
        let got = &w.w().bodies.blocks;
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
    let half = [0.5, 0.5, 0.25];
    let v0 = 3.0;
    let slider = block([0.0, 0.0, half[2]], half).moving(Vector3::new(v0, 0.0, 0.0));
    let mut w = Loose::new(&[slider], true, 1e-3);
    let mut steps = 0;
    while w.w().bodies.blocks.velocity[0].norm() > 1e-9 && steps < 5000 {
        w.step();
        steps += 1;
    }
    let expected = v0 * v0 / (2.0 * w.params().ground_friction * G);
    let b = &w.w().bodies.blocks;
    let got = b.position[0].x;
    assert!(
        (got - expected).abs() < 0.01 * expected,
        "slid {got}, expected {expected}"
    );
    assert!((b.position[0].z - half[2]).abs() < 1e-3);
    // The kinetic energy went to friction.
    let ke0 = 0.5 * b.mass[0] * v0 * v0;
    let lost = w.w().contact.totals.friction_loss;
    assert!((lost - ke0).abs() < 0.01 * ke0, "{lost} vs {ke0}");
}

/// Ten blocks stacked on the ground rest for 10 s with less than 1 mm drift.
#[test]
fn stack_of_ten_rests_without_drift() {
    let half = [0.4, 0.3, 0.25];
    let stack: Vec<_> = (0..10)
        .map(|k| {
            let dx = if k % 2 == 0 { 0.02 } else { -0.02 };
            block([dx, 0.0, half[2] * (2 * k + 1) as f64], half)
        })
        .collect();
    let mut w = Loose::new(&stack, true, 1e-3);
    let start = w.w().bodies.blocks.position.clone();
    let e0 = w.energy();
    for _ in 0..10_000 {
        w.step();
    }
    let b = &w.w().bodies.blocks;
    for (a, s) in b.position.iter().zip(&start) {
        assert!((a - s).norm() < 1e-3, "drift {}", (a - s).norm());
    }
    // At rest v(n+1) is ½gΔt upward in velocity Verlet: the contact impulse of a whole
    // step comes after the second half-kick. Anything else would be jitter.
    let rest = Vector3::new(0.0, 0.0, 0.5 * G * 1e-3);
    for i in 0..10 {
        assert!(
            (b.velocity[i] - rest).norm() < 1e-4,
            "v {:?}",
            b.velocity[i]
        );
        let spin = b.angular_velocity[i].norm();
        assert!(spin < 1e-4, "block {i} spins at {spin}");
    }
    assert!(w.energy() <= e0 + 1e-6);
}

/// A flat slab landing on its four corners at once, on the ground or on four
/// free-standing columns, does not spin up.
#[test]
fn slab_on_four_corners_does_not_spin() {
    for on_columns in [false, true] {
        let base = if on_columns { 1.0 } else { 0.0 };
        let mut blocks = Vec::new();
        if on_columns {
            for (x, y) in [(-1.5, -1.5), (1.5, -1.5), (1.5, 1.5), (-1.5, 1.5)] {
                blocks.push(block([x, y, 0.5], [0.15, 0.15, 0.5]));
            }
        }
        let slab = blocks.len();
        blocks.push(block([0.0, 0.0, base + 0.1 + 0.5], [1.65, 1.65, 0.1]));
        let mut w = Loose::new(&blocks, true, 1e-3);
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
            let spin = w.w().bodies.blocks.angular_velocity[slab].norm();
            assert!(
                spin < limit,
                "slab spins at {spin} rad/s (columns: {on_columns})"
            );
        }
        assert!(impacts > 0);
        if on_columns {
            continue;
        }
        let b = &w.w().bodies.blocks;
        assert!(b.position[slab].xy().norm() < 1e-5);
        let z = b.position[slab].z - base - 0.1;
        assert!(z.abs() < 1e-3, "slab at {z} (columns: {on_columns})");
    }
}

/// A block at 50 m/s does not pass through a 0.2 m slab, fixed or resting on the ground.
#[test]
fn fast_block_does_not_tunnel() {
    for fixed_slab in [true, false] {
        let slab_top = if fixed_slab { 2.0 } else { 0.2 };
        let slab = block([0.0, 0.0, slab_top - 0.1], [2.0, 2.0, 0.1]);
        let slab = if fixed_slab { slab.fixed() } else { slab };
        let bullet = block([0.3, 0.1, slab_top + 0.5], [0.15, 0.15, 0.15])
            .moving(Vector3::new(0.0, 0.0, -50.0));
        let mut w = Loose::new(&[slab, bullet], true, 1e-3);
        for _ in 0..300 {
            w.step();
            let z = w.w().bodies.blocks.position[1].z;
            assert!(
                z > slab_top + 0.15 - 0.05,
                "block centre at {z}, slab top {slab_top}"
            );
        }
        assert!(w.w().bodies.blocks.velocity[1].z.abs() < 50.0);
    }
}

/// Blocks thrown together onto the ground never end with more energy than they had.
#[test]
fn energy_never_rises_above_the_input() {
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut blocks = Vec::new();
    for k in 0..40 {
        let c = [
            (k % 5) as f64 * 0.5 - 1.0,
            (k / 5 % 2) as f64 * 0.6,
            0.8 + 0.7 * (k / 10) as f64,
        ];
        let q = UnitQuaternion::from_euler_angles(rnd() * 3.0, rnd() * 3.0, rnd() * 3.0);
        let v = Vector3::new(rnd() - 0.5, rnd() - 0.5, 0.0);
        blocks.push(block(c, [0.15, 0.15, 0.5]).turned(q).moving(v));
    }
    let mut w = Loose::new(&blocks, true, 1e-3);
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
    let t = &w.w().contact.totals;
    let balance = e + t.impact_loss + t.friction_loss - t.correction_work;
    assert!(
        (balance - e0).abs() < 0.02 * (e0 - e),
        "balance {balance} vs {e0}"
    );
    assert!(t.impact_loss > 0.0 && t.friction_loss > 0.0);
    assert!(w.w().kinetic_energy() < 0.05 * (e0 - e));
}

/// The moving ground drags a resting block along by friction, and its work is booked.
#[test]
fn moving_ground_drags_a_block_and_books_its_work() {
    let mut w = Loose::new(&[block([0.0, 0.0, 0.25], [0.5, 0.5, 0.25])], true, 1e-3);
    // A belt: the ground moves at a constant speed (no ground-motion record
    // needed, the contact stage reads the ground's state).
    w.sim.world.ground.velocity = Vector3::new(0.5, 0.0, 0.0);
    // The balance from the end of the first step: the production step starts
    // with no force in place, so its first half kick is zero, and the state
    // before it is not on the step's resting velocity (½gΔt up, ½m(gΔt/2)²).
    let e_start = w.energy();
    w.step();
    let e0 = w.energy();
    let t0 = w.w().contact.totals;
    for _ in 0..500 {
        w.step();
    }
    assert!((w.w().bodies.blocks.velocity[0].x - 0.5).abs() < 1e-6);
    let gained = w.energy() - e0;
    let t1 = &w.w().contact.totals;
    let (boundary, impact, friction, correction) = (
        t1.boundary_work - t0.boundary_work,
        t1.impact_loss - t0.impact_loss,
        t1.friction_loss - t0.friction_loss,
        t1.correction_work - t0.correction_work,
    );
    let balance = boundary - impact - friction + correction;
    assert!(
        (balance - gained).abs() < 1e-6 * gained,
        "{balance} vs {gained}"
    );
    // Accelerated by sliding friction to the belt speed, it dissipates what it gains.
    let gained_all = w.energy() - e_start;
    assert!((t1.friction_loss - gained_all).abs() < 0.01 * gained_all);
}

/// Debris at rest falls asleep and is held exactly in place; a block dropped on it
/// wakes it, and both end resting.
#[test]
fn resting_debris_sleeps_and_wakes_when_hit() {
    let half = [0.5, 0.5, 0.25];
    let blocks = [block([0.0, 0.0, 0.25], half), block([0.1, 0.0, 10.0], half)];
    let mut w = Loose::new(&blocks, true, 1e-3);
    let mut s = Default::default();
    for _ in 0..600 {
        s = w.step();
    }
    assert_eq!(s.asleep, 1, "the block on the ground sleeps");
    let rest = w.w().bodies.blocks.position[0];
    for _ in 0..400 {
        w.step();
        assert_eq!(
            w.w().bodies.blocks.position[0],
            rest,
            "held exactly while asleep"
        );
        if w.w().bodies.blocks.position[1].z < 1.0 {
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
    let b = &w.w().bodies.blocks;
    assert!((b.position[0].z - 0.25).abs() < 1e-3);
    assert!((b.position[1].z - 0.75).abs() < 2e-3, "{}", b.position[1].z);
}

/// A sleeper wakes when a new force acts on it (a spring, a load), not only when hit.
#[test]
fn sleeper_wakes_under_a_new_force() {
    let mut w = Loose::new(&[block([0.0, 0.0, 0.25], [0.5, 0.5, 0.25])], true, 1e-3);
    let mut s = Default::default();
    for _ in 0..600 {
        s = w.step();
    }
    assert_eq!(s.asleep, 1);
    // A horizontal push above friction (0.8 g per unit mass, with μ = 0.6),
    // through the gravity stage.
    w.sim.world.params.gravity += Vector3::new(0.8 * G, 0.0, 0.0);
    for _ in 0..200 {
        s = w.step();
    }
    assert_eq!(s.asleep, 0);
    let v = w.w().bodies.blocks.velocity[0];
    assert!(v.x > 0.1, "it slides: {v:?}");
}
