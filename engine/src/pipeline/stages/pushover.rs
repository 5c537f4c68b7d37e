//! Displacement-controlled pushover (`scene::pushover`). After settling, the
//! control point is driven from its settled place to the target, reaching it
//! at the end time (with load stages: over the duration of the stage that
//! runs the push, from where the earlier stages left it, and held at the
//! target after), at a constant rate after a smooth start ([`push_path`]:
//! the rate rises as half a cosine over the first tenth of the push, so the
//! frame is not kicked into motion — a rate starting at once would make the
//! stiff servo accelerate the whole frame within a few steps, a spike of
//! inertial load at zero drift mistaken for capacity): a stiff, critically
//! damped servo spring
//! between the control point and its target sets the size of the lateral
//! load, and the pattern spreads it over the floors (within a floor, in
//! proportion to the blocks' masses). Because the load is whatever holds the
//! control point on its path, the push follows the curve past its peak, down
//! the softening branch, where a load-controlled push would run away.
//!
//! The servo's period is 50 steps, on the mass of the control blocks (the
//! lightest mass it could act on alone, so the explicit scheme stays stable);
//! its stiffness is then orders of magnitude above a frame's lateral
//! stiffness, so the control point lags its target by a negligible amount.
//!
//! Each step the stage books the load's work (input work, for the energy
//! balance) and, sampled 2 000 times over the push, the capacity curve: the
//! base shear (the load, which the foundations carry in static equilibrium),
//! the foundations' horizontal reaction (the bonds' forces on them this step:
//! the stage runs after the bonds), the control displacement, the kinetic
//! energy and the work so far.

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use crate::model::BlockSet;
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::StepContext;
use crate::pushover::{CapacityCurve, CapacityPoint};
use crate::record::MemberKind;
use crate::scene::SceneError;
use crate::scene::pushover::{Control, Pattern, PushoverSpec};

/// `[pushover]`: the lateral load of a displacement-controlled push, among
/// the step's forces; its work is booked as input work by the stage.
pub const EFFECT: Effect = Effect {
    id: EffectId::Pushover,
    scene_key: "pushover",
    energy: &[EnergyLine::Input],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, SceneError> {
    let Some(p) = &s.scene.pushover else {
        return Ok(Vec::new());
    };
    let (stage, curve) = Pushover::new(
        &s.world.bodies.blocks,
        p,
        s.scene.frame.storeys.len(),
        s.scene.end_time,
    )?;
    s.capacity = Some(curve);
    Ok(vec![Placed::new(Slot::Force, stage)])
}

/// Samples of the capacity curve over the push.
const SAMPLES: f64 = 2000.0;
/// Servo period in steps.
const SERVO_STEPS: f64 = 50.0;

pub struct Pushover {
    axis: usize,
    /// Control blocks and their weights (summing to 1).
    control: Vec<(usize, f64)>,
    /// Loaded blocks and their shares of the load (summing to 1).
    loads: Vec<(usize, f64)>,
    /// Target displacement \[m\] and the time it is reached \[s\].
    target: f64,
    end_time: f64,
    /// Mass the servo is tuned on \[kg\].
    servo_mass: f64,
    /// Control point and loaded point at t = 0, load and its point last step.
    start: Option<f64>,
    last: Option<(f64, f64)>,
    work: f64,
    /// Time of the next sample of the curve, from the push's start.
    next_sample: Option<f64>,
    curve: Arc<Mutex<CapacityCurve>>,
}

/// The blocks of the top floor of a frame of `storeys` storeys (the
/// pushover's roof control point); none without storeys.
pub fn roof(b: &BlockSet, storeys: usize) -> Vec<usize> {
    if storeys == 0 {
        Vec::new()
    } else {
        floor(b, storeys as u32)
    }
}

/// The blocks of floor `s`: its beams, joints and slabs, or where the storey
/// has none, the top block of each of its columns.
fn floor(b: &BlockSet, s: u32) -> Vec<usize> {
    let of_storey = |i: usize| b.info[i].storey == s && !b.kinematic[i];
    let floor: Vec<usize> = (0..b.len())
        .filter(|&i| of_storey(i) && b.info[i].kind != MemberKind::Column)
        .collect();
    if !floor.is_empty() {
        return floor;
    }
    let mut tops: Vec<usize> = Vec::new();
    for i in (0..b.len()).filter(|&i| of_storey(i) && b.info[i].kind == MemberKind::Column) {
        // Blocks of a member are numbered from its bottom to its top.
        match tops
            .iter_mut()
            .find(|t| b.info[**t].member == b.info[i].member)
        {
            Some(t) => *t = (*t).max(i),
            None => tops.push(i),
        }
    }
    tops
}

impl Pushover {
    /// The stage for `spec` on the model's `blocks`, pushing to the target by
    /// `end_time`; returns the stage and the curve it fills.
    pub fn new(
        b: &BlockSet,
        spec: &PushoverSpec,
        storeys: usize,
        end_time: f64,
    ) -> Result<(Self, Arc<Mutex<CapacityCurve>>), SceneError> {
        let mass = |ids: &[usize]| ids.iter().map(|&i| b.mass[i]).sum::<f64>();
        let floors: Vec<Vec<usize>> = (1..=storeys as u32).map(|s| floor(b, s)).collect();
        let weigh = |ids: &[usize]| -> Vec<(usize, f64)> {
            let m = mass(ids);
            ids.iter().map(|&i| (i, b.mass[i] / m)).collect()
        };
        let control = match spec.control {
            Control::Roof => weigh(floors.last().map_or(&[][..], |f| &f[..])),
            Control::Block(id) => {
                let i = id as usize;
                if i >= b.len() || b.kinematic[i] {
                    return Err(spec.origin.error(format!(
                        "control_block {id} is not a block that moves (the model has {} blocks, \
                         foundations do not move)",
                        b.len()
                    )));
                }
                vec![(i, 1.0)]
            }
        };
        if control.is_empty() {
            return Err(spec.origin.error("the top storey has no blocks to control"));
        }
        let height = control
            .iter()
            .map(|&(i, w)| w * b.position[i].z)
            .sum::<f64>();
        if !(height.is_finite() && height > 0.0) {
            return Err(spec
                .origin
                .error("the control point is not above the foundations"));
        }
        let floor_weight = |s: usize, f: &[usize]| -> f64 {
            let m = mass(f);
            let z = f.iter().map(|&i| b.mass[i] * b.position[i].z).sum::<f64>() / m;
            match &spec.pattern {
                Pattern::Uniform => m,
                Pattern::Triangular => m * z,
                Pattern::PerStorey(w) => w[s],
            }
        };
        let weights: Vec<f64> = floors
            .iter()
            .enumerate()
            .map(|(s, f)| {
                if f.is_empty() {
                    0.0
                } else {
                    floor_weight(s, f)
                }
            })
            .collect();
        let total: f64 = weights.iter().sum();
        let mut loads = Vec::new();
        for (f, w) in floors.iter().zip(&weights) {
            loads.extend(weigh(f).into_iter().map(|(i, s)| (i, s * w / total)));
        }
        let curve = Arc::new(Mutex::new(CapacityCurve {
            points: Vec::new(),
            height,
        }));
        let stage = Pushover {
            axis: spec.axis,
            servo_mass: control.iter().map(|&(i, _)| b.mass[i]).sum(),
            control,
            loads,
            target: spec.target_drift * height,
            end_time,
            start: None,
            last: None,
            work: 0.0,
            next_sample: None,
            curve: curve.clone(),
        };
        Ok((stage, curve))
    }

    fn weighted(&self, b: &BlockSet, set: &[(usize, f64)], velocity: bool) -> f64 {
        set.iter()
            .map(|&(i, s)| {
                let v = if velocity {
                    b.velocity[i]
                } else {
                    b.position[i]
                };
                s * v[self.axis]
            })
            .sum()
    }
}

/// Share of the push done at `tau`, the share of the push time gone: zero
/// rate at the start, rising as half a cosine over the first [`RAMP`] of the
/// time to a constant rate that reaches 1 at `tau = 1`; continuous in value
/// and rate, so the control point never jumps in velocity.
pub fn push_path(tau: f64) -> f64 {
    let tau = tau.clamp(0.0, 1.0);
    // Constant rate after the ramp, such that the whole path ends at 1.
    let rate = 1.0 / (1.0 - RAMP / 2.0);
    if tau < RAMP {
        rate * (tau / 2.0 - RAMP / (2.0 * PI) * (PI * tau / RAMP).sin())
    } else {
        rate * (tau - RAMP / 2.0)
    }
}

/// Share of the push time over which the rate rises from zero.
pub const RAMP: f64 = 0.1;

impl Stage for Pushover {
    fn name(&self) -> &'static str {
        "pushover"
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        // Without load stages, the main phase; else the push's stage on.
        let Some((t0, span)) = ctx.staging.push_window(ctx.params.phase, self.end_time) else {
            return Ok(());
        };
        let x = self.weighted(&ctx.bodies.blocks, &self.control, false);
        let start = *self.start.get_or_insert(x);
        let u = x - start;
        let goal = push_path((ctx.clock.time - t0) / span) * self.target;
        let omega = 2.0 * PI / (SERVO_STEPS * ctx.params.dt);
        let (k, c) = (
            self.servo_mass * omega * omega,
            2.0 * self.servo_mass * omega,
        );
        let v = self.weighted(&ctx.bodies.blocks, &self.control, true);
        // Damping on the control point's own velocity: the load starts from
        // zero (damping against the push rate would kick the frame at the
        // start); in steady motion the point lags its target by `c rate / k`,
        // a fraction of a millimetre.
        let load = k * (goal - u) - c * v;
        let axis = self.axis;
        for &(i, s) in &self.loads {
            ctx.bodies.blocks.force[i][axis] += s * load;
        }
        // Work of the load: trapezoidal over the step, on the loaded point.
        let at = self.weighted(&ctx.bodies.blocks, &self.loads, false);
        if let Some((last_load, last_at)) = self.last {
            let work = 0.5 * (load + last_load) * (at - last_at);
            self.work += work;
            ctx.ledger.energies.input_work += work;
        }
        self.last = Some((load, at));
        let next_sample = self.next_sample.get_or_insert(t0);
        if ctx.clock.time + 1e-12 >= *next_sample {
            *next_sample += span / SAMPLES;
            let b = &ctx.bodies.blocks;
            let reaction: f64 = (0..b.len())
                .filter(|&i| b.kinematic[i])
                .map(|i| b.force[i][axis])
                .sum();
            let kinetic = ctx.kinetic_energy();
            let mut curve = self
                .curve
                .lock()
                .map_err(|_| StageError::Failed("capacity curve lock".into()))?;
            let height = curve.height;
            curve.points.push(CapacityPoint {
                displacement: u,
                drift: u / height,
                base_shear: load,
                reaction,
                kinetic,
                work: self.work,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod path_tests {
    use super::{RAMP, push_path};

    /// The path starts at rest, ends at the target, and has no jump in value
    /// or rate at the end of the ramp; after it the rate is constant.
    #[test]
    fn the_push_starts_at_rest_and_ends_on_the_target() {
        assert_eq!(push_path(0.0), 0.0);
        assert!((push_path(1.0) - 1.0).abs() < 1e-15);
        let h = 1e-7;
        let rate = |t: f64| (push_path(t + h) - push_path(t - h)) / (2.0 * h);
        assert!(rate(h) < 1e-5, "rate at the start {}", rate(h));
        let steady = 1.0 / (1.0 - RAMP / 2.0);
        assert!((rate(RAMP - 2.0 * h) - steady).abs() < 1e-4);
        assert!((rate(RAMP + 2.0 * h) - steady).abs() < 1e-6);
        assert!((rate(0.7) - steady).abs() < 1e-6);
        // Halfway through the ramp the rate is half the steady one.
        assert!((rate(RAMP / 2.0) - steady / 2.0).abs() < 1e-6);
        // Monotonic: the push never goes back.
        let mut last = 0.0;
        for k in 1..=1000 {
            let x = push_path(k as f64 / 1000.0);
            assert!(x > last);
            last = x;
        }
    }
}
