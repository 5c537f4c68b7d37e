//! Known-answer tests of sleeping debris (docs/contact-and-ground-motion.md):
//! loose cuboids at rest fall asleep after the sleep time and are then held
//! exactly in place; a group of sleepers wakes whole when a block hits one of
//! them, when a blast gives one a velocity, or when the ground moves; the
//! kinetic energy that sleeping takes is booked in the energy ledger.

use crate::loose;
use nalgebra::Vector3;

use crate::loose::{Loose, block};
use engine::pipeline::{GroundState, Stage, StageError, StepContext, World};
use engine::scene::G;

const DT: f64 = 1e-3;
const HALF: [f64; 3] = [0.5, 0.5, 0.25];

/// The drift velocity of block `i`: its velocity after the next half-kick,
/// which is what moves it. A sleeper's is exactly zero.
fn drift(w: &World, i: usize) -> (Vector3<f64>, Vector3<f64>) {
    let b = &w.bodies.blocks;
    let v = b.velocity[i] + b.force[i] * (0.5 * w.params.dt * b.inv_mass[i]);
    let l = b.angular_momentum[i] + b.torque[i] * (0.5 * w.params.dt);
    (v, l)
}

/// A block resting on the ground is still from the first step: it falls asleep
/// at the step its still time reaches `sleep_time_s`, and from then on it stays
/// exactly put, with a drift velocity of exactly zero; with `sleep = false` it
/// never sleeps.
#[test]
fn resting_block_sleeps_after_the_sleep_time_and_stays_exactly_put() {
    let t_sleep = 0.2;
    let contact = format!("[contact]\nsleep_time_s = {t_sleep}\n");
    let mut w = Loose::with(&[block([0.0, 0.0, HALF[2]], HALF)], true, DT, &contact);
    let onset = (t_sleep / DT).round() as usize;
    for _ in 0..onset - 2 {
        assert_eq!(w.step().asleep, 0, "awake before the sleep time");
    }
    let mut fell = None;
    for k in onset - 2..onset + 2 {
        if w.step().asleep == 1 {
            fell = Some(k + 1);
            break;
        }
    }
    let fell = fell.expect("asleep at the sleep time");
    assert!(fell.abs_diff(onset) <= 1, "asleep after {fell} steps");
    let (x, q) = (
        w.w().bodies.blocks.position[0],
        w.w().bodies.blocks.orientation[0],
    );
    for _ in 0..1000 {
        assert_eq!(w.step().asleep, 1);
        let b = &w.w().bodies.blocks;
        assert_eq!(b.position[0], x, "held exactly");
        assert_eq!(b.orientation[0], q);
        let (v, l) = drift(w.w(), 0);
        assert_eq!((v, l), (Vector3::zeros(), Vector3::zeros()));
    }
    // Asleep, the block is skipped by the solve: no contact points at all.
    assert_eq!(w.w().contact.step.contacts, 0);

    let off = "[contact]\nsleep = false\n";
    let mut w = Loose::with(&[block([0.0, 0.0, HALF[2]], HALF)], true, DT, off);
    for _ in 0..1000 {
        assert_eq!(w.step().asleep, 0);
    }
}

/// A stack of five blocks falls asleep as one group and, asleep for 5 s, does
/// not move at all: no drift, no energy change.
#[test]
fn sleeping_stack_stays_exactly_in_place() {
    let stack: Vec<_> = (0..5)
        .map(|k| block([0.0, 0.0, HALF[2] * (2 * k + 1) as f64], HALF))
        .collect();
    let mut w = Loose::new(&stack, true, DT);
    let mut steps = 0;
    while w.step().asleep < 5 {
        steps += 1;
        assert!(steps < 2000, "the stack falls asleep");
    }
    let start = w.w().bodies.blocks.position.clone();
    let e0 = w.energy();
    for _ in 0..5000 {
        assert_eq!(w.step().asleep, 5);
    }
    assert_eq!(w.w().bodies.blocks.position, start, "no drift while asleep");
    assert_eq!(w.energy(), e0);
}

/// Velocity of block `i`'s centre along z just before it first moves upward
/// after a fall, and just after: (impact speed, rebound speed).
fn bounce(w: &mut Loose, i: usize, steps: usize, mut each: impl FnMut(&Loose)) -> (f64, f64) {
    let mut approach = 0.0f64;
    for _ in 0..steps {
        let vz = w.w().bodies.blocks.velocity[i].z;
        w.step();
        each(w);
        let after = w.w().bodies.blocks.velocity[i].z;
        if vz < -1.0 && after > 0.0 {
            approach = -vz;
            return (approach, after);
        }
    }
    (approach, 0.0)
}

/// A block dropped onto a sleeping two-block stack wakes the whole group (the
/// bottom block too, which it never touches), and rebounds as from a block
/// held by the ground: at e(v)·v of its impact speed v, as it does when the
/// stack below it is awake; the stack stays in place and sleeps again.
#[test]
fn dropped_block_wakes_the_sleeping_stack_and_rebounds_at_e_of_its_speed() {
    let blocks = [
        block([0.0, 0.0, HALF[2]], HALF),
        block([0.0, 0.0, 3.0 * HALF[2]], HALF),
        block([0.05, 0.0, 4.0], HALF),
    ];
    let rebound = |sleep: bool| {
        let contact = format!("[contact]\nsleep = {sleep}\n");
        let mut w = Loose::with(&blocks, true, DT, &contact);
        let mut asleep = Vec::new();
        let (v, up) = bounce(&mut w, 2, 2000, |w| asleep.push(w.w().contact.step.asleep));
        (w, v, up, asleep)
    };
    let (mut w, v, up, asleep) = rebound(true);
    let (_, v_awake, up_awake, _) = rebound(false);
    // The stack slept until the falling block reached it, then woke whole.
    let hit = asleep.len() - 1;
    assert_eq!(asleep[hit], 0, "awake at the impact");
    assert_eq!(asleep[hit - 10], 2, "asleep just before: {asleep:?}");
    // The stack slept before the hit: 0.3 s of rest, the fall takes ~0.8 s.
    assert!(v > 7.0, "impact at {v} m/s");
    let e = w.params().restitution.coefficient(v);
    assert!(
        (up - e * v).abs() < 0.02 * e * v,
        "rebound {up}, e v = {}",
        e * v
    );
    assert!(
        (up - up_awake).abs() < 0.01 * up_awake,
        "{up} vs {up_awake}"
    );
    assert!((v - v_awake).abs() < 1e-9 * v_awake);
    let mut asleep = 0;
    for _ in 0..3000 {
        asleep = w.step().asleep;
    }
    assert_eq!(asleep, 3, "all at rest again");
    let b = &w.w().bodies.blocks;
    for k in 0..2 {
        let z = HALF[2] * (2 * k + 1) as f64;
        assert!((b.position[k].z - z).abs() < 2e-3, "{}", b.position[k].z);
        assert!(b.position[k].xy().norm() < 2e-3);
    }
    assert!((b.position[2].z - 5.0 * HALF[2]).abs() < 3e-3);
}

/// A blast velocity on a sleeper (an `impulse` event) wakes it, and it slides
/// the friction distance v²/(2μg) as a block that never slept does.
#[test]
fn blast_velocity_wakes_a_sleeper_that_then_slides_the_friction_distance() {
    let v0 = 2.0;
    let event = format!(
        "[[events]]\nat_s = 0.5\naction = \"impulse\"\nvelocity_m_s = [{v0:?}, 0.0, 0.0]\n\
         select = {{ blocks = [0] }}\n"
    );
    let mut w = Loose::with(&[block([0.0, 0.0, HALF[2]], HALF)], true, DT, &event);
    while w.w().clock.time < 0.45 {
        w.step();
    }
    assert_eq!(w.w().contact.step.asleep, 1);
    let x0 = w.w().bodies.blocks.position[0].x;
    let mut woke = false;
    for _ in 0..1500 {
        woke |= w.step().asleep == 0;
    }
    assert!(woke);
    let slid = w.w().bodies.blocks.position[0].x - x0;
    let expected = v0 * v0 / (2.0 * w.params().ground_friction * G);
    assert!(
        (slid - expected).abs() < 0.01 * expected,
        "slid {slid}, expected {expected}"
    );
    assert_eq!(
        w.w().contact.step.asleep,
        1,
        "asleep again where it stopped"
    );
}

/// A run's summary counts the blocks asleep at its end.
#[test]
fn the_summary_counts_the_blocks_asleep_at_the_end() {
    let text = loose::scene_text(
        "[[cuboids.block]]\nsize_m = [1.0, 1.0, 0.5]\nposition_m = [0.0, 0.0, 0.25]\n\
         [[cuboids.block]]\nsize_m = [1.0, 1.0, 0.5]\nposition_m = [3.0, 0.0, 0.25]\n\
         velocity_m_s = [0.0, 0.0, 3.0]\n",
        true,
        DT,
        "",
    )
    .replace("end_time_s = 100.0", "end_time_s = 0.5")
    .replace("output_interval_s = 1.0", "output_interval_s = 0.1");
    let mut w = Loose::from_text(&text);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = w.sim.run(&mut Vec::new(), &stop, &mut |_| {});
    let asleep = summary
        .metrics
        .iter()
        .find(|(n, _)| n == "contact_blocks_asleep")
        .map(|(_, v)| *v);
    // One rests from the start; the other was thrown up and is still in flight.
    assert_eq!(asleep, Some(1.0));
}

/// Ground velocity `v` along x from `start` on (a step in velocity).
struct Carry {
    v: f64,
    start: f64,
}

impl Stage for Carry {
    fn name(&self) -> &'static str {
        "carry"
    }

    fn run(&mut self, w: &mut StepContext<'_>) -> Result<(), StageError> {
        let t = (w.clock.time - self.start).max(0.0);
        let on = w.clock.time > self.start;
        *w.ground = GroundState {
            displacement: Vector3::new(self.v * t, 0.0, 0.0),
            velocity: Vector3::new(if on { self.v } else { 0.0 }, 0.0, 0.0),
            acceleration: Vector3::zeros(),
        };
        Ok(())
    }
}

/// The ground starting to move under a sleeping stack wakes it, and friction
/// drags both blocks along: a sleeper is not left hanging in space.
#[test]
fn moving_ground_wakes_a_sleeping_stack() {
    let stack = [
        block([0.0, 0.0, HALF[2]], HALF),
        block([0.0, 0.0, 3.0 * HALF[2]], HALF),
    ];
    let mut w = Loose::new(&stack, true, DT);
    // Before the force stages, as a ground-motion record sets the ground.
    w.sim
        .insert_stage(Box::new(Carry { v: 0.5, start: 0.6 }), false);
    while w.w().clock.time < 0.58 {
        w.step();
    }
    assert_eq!(w.w().contact.step.asleep, 2);
    while w.w().clock.time < 0.62 {
        w.step();
    }
    while w.w().clock.time < 1.6 {
        assert_eq!(w.step().asleep, 0, "awake while the ground moves");
    }
    // Carried at the ground's speed after the friction has caught up.
    let b = &w.w().bodies.blocks;
    for i in 0..2 {
        assert!((b.velocity[i].x - 0.5).abs() < 1e-3, "{:?}", b.velocity[i]);
    }
}

/// A frictionless block gliding at 5 mm/s, below the sleep speed, falls
/// asleep after the sleep time, having glided v·t; the ½mv² that sleeping
/// takes is booked with friction, and the energy balance closes.
#[test]
fn sleeping_books_the_kinetic_energy_it_takes() {
    let v0 = 0.005;
    let glider = block([0.0, 0.0, HALF[2]], HALF).moving(Vector3::new(v0, 0.0, 0.0));
    let mut w = Loose::with(&[glider], true, DT, "[contact]\nfriction = 0.0\n");
    let e0 = w.energy();
    let mut steps = 0;
    while w.step().asleep == 0 {
        steps += 1;
        assert!(steps < 1000);
    }
    let t = w.w().clock.time;
    let b = &w.w().bodies.blocks;
    assert!((b.position[0].x - v0 * t).abs() < 0.02 * v0 * t);
    let m = b.mass[0];
    let taken = w.w().contact.totals.sleep_loss;
    let expected = 0.5 * m * v0 * v0;
    assert!(
        (taken - expected).abs() < 1e-6 * expected,
        "{taken} vs {expected}"
    );
    let e = &w.w().ledger.energies;
    assert!((e.friction - taken).abs() < 1e-12 * expected.max(1.0));
    let lost = e.friction + e.impact;
    // What stays is the resting block's ½gΔt upward at the end of a step
    // (velocity Verlet; see `Loose::ceiling`), asleep or not.
    let rest = 0.5 * m * (0.5 * G * DT).powi(2);
    let balance = w.energy() + lost - e0;
    assert!(
        (balance - rest).abs() < 1e-3 * expected,
        "balance {balance} J, rest {rest} J"
    );
}
