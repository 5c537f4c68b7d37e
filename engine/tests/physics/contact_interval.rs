//! The contact solve at its own, longer step (`[contact] max_step_s`): the
//! contact known answers with the integrator at a tenth of the contact step.

use nalgebra::Vector3;

use crate::loose::{Loose, block};
use engine::scene::G;

/// Integrator step of these tests \[s\], a tenth of the longest contact step.
const DT: f64 = 1e-4;
const MULTI_RATE: &str = "[contact]\nmax_step_s = 1e-3\n";

/// Dropped flat from 1 m, a block rebounds to e(v)² of its height with the
/// solve on every tenth step or less often, and the energy balance closes.
#[test]
fn drop_rebounds_to_e_squared_with_the_longer_contact_step() {
    let h = 1.0;
    let half = [0.5, 0.4, 0.25];
    let mut w = Loose::with(
        &[block([0.0, 0.0, half[2] + h], half)],
        true,
        DT,
        MULTI_RATE,
    );
    let e0 = w.energy();
    let (mut bounced, mut peak, mut steps) = (false, f64::NEG_INFINITY, 0u64);
    for _ in 0..((2.0 * (2.0 * h / G).sqrt() + 1.0) / DT) as usize {
        w.step();
        steps += 1;
        let b = &w.w().bodies.blocks;
        let (vz, z) = (b.velocity[0].z, b.position[0].z - half[2]);
        bounced |= vz > 0.0;
        if bounced {
            peak = peak.max(z);
            if vz < 0.0 {
                break;
            }
        }
    }
    let e = w.params().restitution.coefficient((2.0 * G * h).sqrt());
    let expected = e * e * h;
    assert!(bounced);
    assert!(
        (peak - expected).abs() < 0.02 * expected,
        "peak {peak}, expected {expected}"
    );
    let t = &w.w().contact.totals;
    // Solves ran on at most every 10th step in flight (at 4.4 m/s a step
    // of 1 ms moves the block 4.4 mm, within a quarter of the 20 mm skin).
    assert!(
        t.broad_phase_runs * 5 < steps,
        "{} solves in {steps} steps",
        t.broad_phase_runs
    );
    w.assert_contact_balance(e0);
}

/// A pile of ten blocks stays where it was put, without spin, for 3 s, with
/// the solve once every 1 ms.
#[test]
fn resting_pile_stays_at_rest_with_the_longer_contact_step() {
    let half = [0.4, 0.3, 0.25];
    let stack: Vec<_> = (0..10)
        .map(|k| {
            let dx = if k % 2 == 0 { 0.02 } else { -0.02 };
            block([dx, 0.0, half[2] * (2 * k + 1) as f64], half)
        })
        .collect();
    let mut w = Loose::with(&stack, true, DT, MULTI_RATE);
    let start = w.w().bodies.blocks.position.clone();
    let e0 = w.energy();
    let steps = 30_000;
    for _ in 0..steps {
        w.step();
    }
    let b = &w.w().bodies.blocks;
    for (a, s) in b.position.iter().zip(&start) {
        assert!((a - s).norm() < 1e-3, "drift {}", (a - s).norm());
    }
    // Between solves a resting block's velocity swings by gΔt_c about zero.
    for i in 0..10 {
        let v = b.velocity[i].norm();
        assert!(v < 0.5 * G * 1e-3 + 1e-4, "block {i} at {v} m/s");
        let spin = b.angular_velocity[i].norm();
        assert!(spin < 1e-4, "block {i} spins at {spin}");
    }
    // What velocity Verlet shows at rest, with the contact step in place of
    // the step: a resting block leaves a solve at up to ½gΔt_c upward.
    let slack: f64 = (0..10)
        .map(|i| 0.5 * b.mass[i] * (0.5 * G * 1e-3).powi(2))
        .sum();
    assert!(w.energy() <= e0 + slack + 1e-9 * e0.abs());
    let solves = w.w().contact.totals.broad_phase_runs;
    assert!(solves <= steps / 10 + 1, "{solves} solves in {steps} steps");
}

/// A block at 50 m/s does not pass through a 0.2 m slab: the contact step
/// shortens to the integrator's when a block is this fast.
#[test]
fn fast_block_does_not_tunnel_with_the_longer_contact_step() {
    for fixed_slab in [true, false] {
        let slab_top = if fixed_slab { 2.0 } else { 0.2 };
        let slab = block([0.0, 0.0, slab_top - 0.1], [2.0, 2.0, 0.1]);
        let slab = if fixed_slab { slab.fixed() } else { slab };
        let bullet = block([0.3, 0.1, slab_top + 0.5], [0.15, 0.15, 0.15])
            .moving(Vector3::new(0.0, 0.0, -50.0));
        let mut w = Loose::with(&[slab, bullet], true, DT, MULTI_RATE);
        for _ in 0..3000 {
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
