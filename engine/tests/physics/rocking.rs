//! A rigid block resting on the ground long enough to fall asleep, then hit by
//! a rectangular pulse of horizontal ground acceleration, rocks and overturns
//! as Housner's equations say (Housner 1963, Bull. Seismol. Soc. Am. 53, 403).
//!
//! For a block of half-width `b`, half-height `h`, `R = √(b² + h²)`,
//! slenderness `α = atan(b / h)` and `p² = 3 g / (4 R)`, a pulse of
//! acceleration `A` lasting `t₁` starts rocking when `A > g tan α` and, in the
//! linearised equations, overturns the block when
//! `A ≥ g α / (1 − e^{−p t₁})`.

use crate::loose;
use nalgebra::Vector3;

use engine::pipeline::{GroundState, Stage, StageError, StepContext};
use engine::scene::G;

/// Horizontal ground acceleration `a` along x from `start` for `length` seconds.
struct Pulse {
    a: f64,
    start: f64,
    length: f64,
}

impl Stage for Pulse {
    fn name(&self) -> &'static str {
        "pulse"
    }

    fn run(&mut self, w: &mut StepContext<'_>) -> Result<(), StageError> {
        let t = (w.clock.time - self.start).clamp(0.0, self.length);
        let tail = (w.clock.time - self.start - self.length).max(0.0);
        let on = w.clock.time > self.start && w.clock.time < self.start + self.length;
        *w.ground = GroundState {
            displacement: Vector3::new(
                0.5 * self.a * t * t + self.a * self.length * tail,
                0.0,
                0.0,
            ),
            velocity: Vector3::new(self.a * t, 0.0, 0.0),
            acceleration: Vector3::new(if on { self.a } else { 0.0 }, 0.0, 0.0),
        };
        Ok(())
    }
}

const HALF: [f64; 3] = [0.1, 0.4, 1.0];
const PULSE_START: f64 = 0.6;
const PULSE_LENGTH: f64 = 0.4;

/// Housner's linearised overturning acceleration for the block and pulse.
fn housner_minimum() -> f64 {
    let (b, h) = (HALF[0], HALF[2]);
    let r = (b * b + h * h).sqrt();
    let alpha = (b / h).atan();
    let p = (3.0 * G / (4.0 * r)).sqrt();
    G * alpha / (1.0 - (-p * PULSE_LENGTH).exp())
}

/// Runs the block under a pulse of `a`; returns (asleep before the pulse, the
/// largest tilt [rad], the tilt at the end).
fn rock(a: f64) -> (bool, f64, f64) {
    let block = loose::block([0.0, 0.0, HALF[2]], HALF);
    let mut s = loose::Loose::new(&[block], true, 5e-4);
    s.sim.world.bodies.reference_position = s.sim.world.bodies.blocks.position.clone();
    // The production step with the pulse setting the ground's state before
    // the force stages (as a ground-motion record does).
    s.sim.insert_stage(
        Box::new(Pulse {
            a,
            start: PULSE_START,
            length: PULSE_LENGTH,
        }),
        false,
    );
    let (mut asleep, mut max_tilt, mut tilt) = (false, 0.0f64, 0.0);
    while s.w().clock.time < PULSE_START + PULSE_LENGTH + 3.0 {
        s.step();
        let w = s.w();
        if w.clock.time < PULSE_START {
            asleep = w.contact.totals.asleep == 1;
        }
        // Angle of the block's axis from the vertical.
        tilt = (w.bodies.blocks.rotation[0] * Vector3::z())
            .z
            .clamp(-1.0, 1.0)
            .acos();
        max_tilt = max_tilt.max(tilt);
    }
    (asleep, max_tilt, tilt)
}

#[test]
fn resting_block_rocks_and_overturns_as_housner_says() {
    let a_min = housner_minimum();
    let slenderness = (HALF[0] / HALF[2]).atan();
    // Below: it rocks (the pulse is above g tan α) but comes back.
    let (asleep, max_tilt, end) = rock(0.9 * a_min);
    assert!(asleep, "the block fell asleep before the pulse");
    assert!(
        max_tilt > 0.1 * slenderness,
        "0.9 × {a_min:.3} m/s²: it rocks ({max_tilt:.4} rad)"
    );
    assert!(
        max_tilt < slenderness && end < slenderness,
        "0.9 × {a_min:.3} m/s²: stands (largest tilt {max_tilt:.4} rad, α = {slenderness:.4})"
    );
    // Above: it overturns.
    let (asleep, _, end) = rock(1.1 * a_min);
    assert!(asleep);
    assert!(
        end > 1.2,
        "1.1 × {a_min:.3} m/s²: overturned (tilt {end:.3} rad)"
    );
    // The simulated threshold, by bisection between the two.
    let (mut lo, mut hi) = (0.9 * a_min, 1.1 * a_min);
    for _ in 0..6 {
        let mid = 0.5 * (lo + hi);
        if rock(mid).2 > 1.2 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    println!(
        "Housner minimum overturning pulse {a_min:.4} m/s² ({:.4} g) for {} s; \
         simulated {:.4} m/s² ({:+.1} %)",
        a_min / G,
        PULSE_LENGTH,
        0.5 * (lo + hi),
        (0.5 * (lo + hi) / a_min - 1.0) * 100.0
    );
}
