//! Velocity Verlet for rigid blocks (docs/ARCHITECTURE.md, "The step"): a half kick with the forces of
//! the last step and a drift (`Drift`), the force stages, then the second half
//! kick (`Kick`). Rotation integrates the world angular momentum, so free spin
//! conserves it exactly and the gyroscopic term needs no explicit treatment. The
//! orientation advances by the symmetric splitting of the free rigid body into
//! rotations about its principal axes (Dullweber, Leimkuhler & McLachlan 1997,
//! J. Chem. Phys. 107, 5840): each sub-rotation is exact and leaves the world
//! angular momentum unchanged, and the composition is symplectic and
//! time-reversible, so the rotational energy of a tumbling block stays bounded.
//! (Advancing by `exp(ω Δt)` with `ω` from the start of the step lets a block
//! spinning near its intermediate axis at `ω Δt = 0.1` gain 60 % energy.)

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::model::angular_velocity;
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::StepContext;

/// Velocity Verlet itself: every scene has it, in two slots.
pub const EFFECT: Effect = Effect {
    id: EffectId::Integrate,
    scene_key: "always",
    energy: &[EnergyLine::Kinetic],
    build,
};

fn build(_: &mut Setup<'_>) -> Result<Vec<Placed>, crate::scene::SceneError> {
    Ok(vec![
        Placed::new(Slot::Drift, Drift),
        Placed::new(Slot::Kick, Kick),
    ])
}

/// Blocks per rayon task: below this the pose update is not worth splitting.
const CHUNK: usize = 256;

/// `sin x` and `cos x`; by their Taylor series, exact to rounding, for the tiny
/// angles of blocks in a standing frame, where the library call dominated the step.
fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() < 1e-3 {
        let x2 = x * x;
        // Multiplications by the reciprocals: a division here costs a turn's worth.
        (
            x * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0))),
            1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0))),
        )
    } else {
        x.sin_cos()
    }
}

/// Orientation after a free rotation of `dt` with world angular momentum `l`
/// and principal inertia `inertia`: the splitting 1(½) 2(½) 3(1) 2(½) 1(½) of the
/// body-frame flow into exact rotations about the principal axes.
fn free_rotation(
    q: UnitQuaternion<f64>,
    l: &Vector3<f64>,
    inertia: &Vector3<f64>,
    dt: f64,
) -> UnitQuaternion<f64> {
    let mut body = q.inverse_transform_vector(l);
    let mut q = q.into_inner();
    let rate = inertia.map(|i| dt / i);
    turn::<0>(&mut q, &mut body, 0.5 * rate[0]);
    turn::<1>(&mut q, &mut body, 0.5 * rate[1]);
    turn::<2>(&mut q, &mut body, rate[2]);
    turn::<1>(&mut q, &mut body, 0.5 * rate[1]);
    turn::<0>(&mut q, &mut body, 0.5 * rate[0]);
    let mut q = UnitQuaternion::new_unchecked(q);
    q.renormalize_fast();
    q
}

/// One exact turn about body axis `K` by `rate · body[K]`, in closed form:
/// `q ← q (cos ½a + sin ½a e_K)`, and the body momentum turned back by `a` in the
/// plane of the other two axes. (A const axis: with a run-time one, the index
/// arithmetic cost as much as the rotation.)
#[inline(always)]
fn turn<const K: usize>(q: &mut Quaternion<f64>, body: &mut Vector3<f64>, rate: f64) {
    let angle = rate * body[K];
    if angle == 0.0 {
        return;
    }
    let (s, c) = sin_cos(0.5 * angle);
    let v = q.imag();
    let e = Vector3::ith(K, 1.0);
    let imag = v * c + e * (q.w * s) + v.cross(&e) * s;
    *q = Quaternion::from_parts(q.w * c - v[K] * s, imag);
    // Full angle from the half: cos a = c² − s², sin a = 2sc.
    let (sa, ca) = (2.0 * s * c, c * c - s * s);
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let (bi, bj) = (body[i], body[j]);
    body[i] = ca * bi + sa * bj;
    body[j] = ca * bj - sa * bi;
}

/// `v += F/m h`, `L += τ h`: half a kick of `h = Δt/2`.
#[inline(always)]
fn half_kick(
    v: &mut Vector3<f64>,
    l: &mut Vector3<f64>,
    f: &Vector3<f64>,
    t: &Vector3<f64>,
    inv_mass: f64,
    h: f64,
) {
    *v += f * (inv_mass * h);
    *l += t * h;
}

/// First half kick (`v += F/m Δt/2`, `L += τ Δt/2`), then drift of positions and
/// orientations, for the dynamic blocks, in one parallel pass; clears forces for
/// the force stages.
pub struct Drift;

impl Stage for Drift {
    fn name(&self) -> &'static str {
        "integrate"
    }

    fn timing_name(&self) -> &'static str {
        "drift"
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        let dt = ctx.params.dt;
        let h = 0.5 * dt;
        let b = &mut ctx.bodies.blocks;
        let pose = (
            &mut b.position,
            &mut b.orientation,
            &mut b.rotation,
            &mut b.velocity,
            &mut b.angular_momentum,
            &mut b.angular_velocity,
        );
        let load = (
            &mut b.force,
            &mut b.torque,
            &b.inv_mass,
            &b.inertia,
            &b.inv_inertia,
            &b.kinematic,
            &ctx.bodies.removed,
        );
        (pose.into_par_iter(), load.into_par_iter())
            .into_par_iter()
            .with_min_len(CHUNK)
            .for_each(
                |((x, q, r, v, l, om), (f, t, im, inertia, ii, &kin, &gone))| {
                    if !(kin || gone) {
                        half_kick(v, l, f, t, *im, h);
                        *x += *v * dt;
                        *q = free_rotation(*q, l, inertia, dt);
                        *r = q.to_rotation_matrix().into_inner();
                        *om = angular_velocity(r, l, ii);
                    }
                    f.fill(0.0);
                    t.fill(0.0);
                },
            );
        ctx.clock.time += dt;
        ctx.clock.step += 1;
        Ok(())
    }
}

/// Second half kick with the forces of this step.
pub struct Kick;

impl Stage for Kick {
    fn name(&self) -> &'static str {
        "integrate"
    }

    fn timing_name(&self) -> &'static str {
        "kick"
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        let h = 0.5 * ctx.params.dt;
        let b = &mut ctx.bodies.blocks;
        (
            &mut b.velocity,
            &mut b.angular_momentum,
            &mut b.angular_velocity,
            &b.force,
            &b.torque,
            &b.inv_mass,
            &b.rotation,
            &b.inv_inertia,
            &b.kinematic,
            &ctx.bodies.removed,
        )
            .into_par_iter()
            .with_min_len(CHUNK)
            .for_each(|(v, l, om, f, t, im, r, ii, &kin, &gone)| {
                if !(kin || gone) {
                    half_kick(v, l, f, t, *im, h);
                    *om = angular_velocity(r, l, ii);
                }
            });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The splitting composed with nalgebra's axis–angle rotations, as written
    /// in the paper of Dullweber et al.: the closed form must agree with it.
    fn reference(
        q: UnitQuaternion<f64>,
        l: &Vector3<f64>,
        inertia: &Vector3<f64>,
        dt: f64,
    ) -> UnitQuaternion<f64> {
        let mut q = q;
        let mut body = q.inverse_transform_vector(l);
        for (k, share) in [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)] {
            let turn = UnitQuaternion::from_axis_angle(
                &Vector3::ith_axis(k),
                share * dt * body[k] / inertia[k],
            );
            q *= turn;
            body = turn.inverse_transform_vector(&body);
        }
        q
    }

    #[test]
    fn closed_form_turns_match_axis_angle_rotations() {
        let q = UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0);
        let inertia = Vector3::new(2.0, 5.0, 9.0);
        // From a standing frame's creep (the series branch) to a fast tumble.
        for (scale, dt) in [(1e-6, 1e-4), (1e-2, 1e-4), (40.0, 1e-3), (900.0, 2e-3)] {
            let l = Vector3::new(1.0, -0.7, 0.4) * scale;
            let fast = free_rotation(q, &l, &inertia, dt);
            let slow = reference(q, &l, &inertia, dt);
            let gap = (fast.coords - slow.coords).norm();
            assert!(gap < 1e-14, "{scale}: {gap}");
        }
        for x in [1e-9, 3e-4, 9.99e-4, -9.99e-4] {
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 1e-19 && (c - x.cos()).abs() <= 2.3e-16);
        }
    }
}
