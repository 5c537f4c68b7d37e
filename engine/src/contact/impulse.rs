//! The impulse solve of one island: successive impacts with Newton restitution and
//! Coulomb friction, then a position correction that adds no kinetic energy
//! (docs/contact-and-ground-motion.md).
//!
//! Velocities are those the next drift will use: `w = v + ½Δt M⁻¹F` (velocity Verlet
//! applies the first half-kick of the next step before it drifts), so a resting
//! contact holds its block exactly and nothing sinks by `g Δt²/2` per step. The
//! impulses themselves are applied to the real velocities.

use nalgebra::{Matrix3, Vector3};

use super::params::ContactParams;

/// Index of a static body (the ground or a kinematic block) in a constraint.
pub const STATIC: u32 = u32::MAX;

/// A dynamic block taking part in contacts this step.
#[derive(Clone, Copy, Debug, Default)]
pub struct SolverBody {
    pub block: u32,
    pub inv_mass: f64,
    /// World inverse inertia, frozen for the step.
    pub inv_inertia: Matrix3<f64>,
    /// Drift velocity (linear, angular).
    pub v: Vector3<f64>,
    pub w: Vector3<f64>,
    /// Half-kick part of the drift velocity: `½Δt F/m` and `½Δt I⁻¹τ`.
    pub kick_v: Vector3<f64>,
    pub kick_w: Vector3<f64>,
    /// Angular impulse about the centre accumulated this step.
    pub angular_impulse: Vector3<f64>,
    /// Pseudo displacement and rotation of the position correction.
    pub dx: Vector3<f64>,
    pub dtheta: Vector3<f64>,
}

/// One direction (normal or tangent) of a contact point.
#[derive(Clone, Copy, Debug, Default)]
pub struct Row {
    pub dir: Vector3<f64>,
    /// `r × dir` for body 1 and body 2, and the same times the inverse inertia.
    pub ang1: Vector3<f64>,
    pub ang2: Vector3<f64>,
    pub iang1: Vector3<f64>,
    pub iang2: Vector3<f64>,
    /// Inverse effective mass along `dir`, and its inverse.
    pub k: f64,
    pub inv_k: f64,
    /// Accumulated impulse along `dir` this step.
    pub impulse: f64,
    /// Relative velocity from the static body's motion.
    pub stat: f64,
    /// Part of the relative velocity that is only the coming half-kick: subtracted to
    /// book energy on real velocities.
    pub offset: f64,
    /// Relative velocity along `dir` before any impulse of this step.
    pub u_start: f64,
}

/// A contact point between body 1 and body 2, normal from 1 to 2.
#[derive(Clone, Copy, Debug, Default)]
pub struct Constraint {
    pub b1: u32,
    pub b2: u32,
    pub rows: [Row; 3],
    /// Normal relative velocity the impulse aims at (restitution or speculative bound).
    pub target: f64,
    /// Pre-impact approach speed, fixed for the step.
    pub approach: f64,
    pub friction: f64,
    pub gap: f64,
    /// Pseudo displacement the position correction aims at along the normal.
    pub depth_target: f64,
    /// Accumulated pseudo impulse of the position correction.
    pub pos_impulse: f64,
    /// Whether this is an impact (approach above the resting speed).
    pub impact: bool,
    /// Contact point in body 2's frame (body 2 is always a block): how the contact
    /// is recognised next step for the warm start.
    pub local2: Vector3<f64>,
}

/// Energy and convergence figures of one island.
#[derive(Clone, Copy, Debug, Default)]
pub struct IslandStats {
    pub impact_loss: f64,
    pub friction_loss: f64,
    pub boundary_work: f64,
    pub sweeps: u32,
    pub cap_hit: bool,
}

/// Raw access to the solver bodies from parallel islands; islands share no body.
#[derive(Clone, Copy)]
pub struct BodiesPtr(pub *mut SolverBody);
// SAFETY: every island touches only its own bodies (union–find over its contacts),
// so concurrent islands never alias.
unsafe impl Send for BodiesPtr {}
unsafe impl Sync for BodiesPtr {}

impl BodiesPtr {
    /// # Safety
    /// `i` must be in bounds and owned by the calling island.
    #[allow(clippy::mut_from_ref)]
    unsafe fn get(&self, i: u32) -> &mut SolverBody {
        unsafe { &mut *self.0.add(i as usize) }
    }
}

#[inline]
fn rel_vel(bodies: BodiesPtr, c: &Constraint, r: &Row) -> f64 {
    let mut u = r.stat;
    // SAFETY: constraint bodies belong to this island.
    unsafe {
        if c.b2 != STATIC {
            let b = bodies.get(c.b2);
            u += r.dir.dot(&b.v) + r.ang2.dot(&b.w);
        }
        if c.b1 != STATIC {
            let b = bodies.get(c.b1);
            u -= r.dir.dot(&b.v) + r.ang1.dot(&b.w);
        }
    }
    u
}

#[inline]
fn apply(bodies: BodiesPtr, c: &Constraint, r: &Row, j: f64) {
    // SAFETY: as in `rel_vel`.
    unsafe {
        if c.b2 != STATIC {
            let b = bodies.get(c.b2);
            b.v += r.dir * (j * b.inv_mass);
            b.w += r.iang2 * j;
            b.angular_impulse += r.ang2 * j;
        }
        if c.b1 != STATIC {
            let b = bodies.get(c.b1);
            b.v -= r.dir * (j * b.inv_mass);
            b.w -= r.iang1 * j;
            b.angular_impulse -= r.ang1 * j;
        }
    }
}

/// Solves the velocity constraints of one island: successive impacts, one contact at a
/// time in order of decreasing pre-impact approach speed, velocities updated after
/// each; sweeps repeat until no contact approaches faster than its target (and
/// friction is settled) within `tolerance`, or `max_sweeps` is reached. Each contact's
/// accumulated normal impulse stays compressive, and its tangential impulse within
/// the Coulomb disc `μ jn`: a contact pushed too hard by an earlier one gives back,
/// which is what keeps a flat landing on four corners free of spin. The normal
/// impulses are settled first, alone, since friction bounded by unsettled normal
/// impulses only wanders; then normal and friction sweeps alternate.
pub fn solve_island(
    bodies: BodiesPtr,
    cs: &mut [Constraint],
    order: &mut [u32],
    params: &ContactParams,
) -> IslandStats {
    let mut st = IslandStats::default();
    let impact = cs.iter().any(|c| c.impact);
    let (tolerance, cap) = if impact {
        (params.impact_tolerance, params.max_impact_sweeps)
    } else {
        (params.tolerance, params.max_sweeps)
    };
    let cap = cap.max(2);
    if impact {
        order.sort_unstable_by(|&a, &b| {
            cs[b as usize]
                .approach
                .total_cmp(&cs[a as usize].approach)
                .then(a.cmp(&b))
        });
    }
    // Warm start: last step's impulses of persisting resting contacts go first.
    for &k in order.iter() {
        let c = &cs[k as usize];
        for r in &c.rows {
            if r.impulse != 0.0 {
                apply(bodies, c, r, r.impulse);
            }
        }
    }
    let mut friction_phase = false;
    let mut converged = false;
    for sweep in 0..cap {
        let mut residual = 0.0f64;
        for &k in order.iter() {
            let c = &mut cs[k as usize];
            let r = c.rows[0];
            let u = rel_vel(bodies, c, &r);
            let jn = (r.impulse + (c.target - u) * r.inv_k).max(0.0);
            let dj = jn - r.impulse;
            if dj != 0.0 {
                apply(bodies, c, &r, dj);
                c.rows[0].impulse = jn;
                residual = residual.max(dj.abs() * r.k);
            }
        }
        if !friction_phase {
            // Normal impulses settled (or half the budget spent): friction joins.
            friction_phase = residual < tolerance || 2 * sweep >= cap;
            if friction_phase {
                residual = f64::INFINITY;
            }
        }
        if friction_phase {
            for &k in order.iter() {
                let c = &mut cs[k as usize];
                if c.friction == 0.0 {
                    continue;
                }
                let limit = c.friction * c.rows[0].impulse;
                let (r1, r2) = (c.rows[1], c.rows[2]);
                let u1 = rel_vel(bodies, c, &r1);
                let u2 = rel_vel(bodies, c, &r2);
                let mut j1 = r1.impulse - u1 * r1.inv_k;
                let mut j2 = r2.impulse - u2 * r2.inv_k;
                let mag2 = j1 * j1 + j2 * j2;
                if mag2 > limit * limit {
                    let s = limit / mag2.sqrt();
                    j1 *= s;
                    j2 *= s;
                }
                let (d1, d2) = (j1 - r1.impulse, j2 - r2.impulse);
                if d1 != 0.0 {
                    apply(bodies, c, &r1, d1);
                    c.rows[1].impulse = j1;
                }
                if d2 != 0.0 {
                    apply(bodies, c, &r2, d2);
                    c.rows[2].impulse = j2;
                }
                if residual.is_finite() {
                    residual = residual.max(d1.abs() * r1.k).max(d2.abs() * r2.k);
                }
            }
        }
        st.sweeps = sweep + 1;
        if friction_phase && residual < tolerance {
            converged = true;
            break;
        }
    }
    st.cap_hit = !converged;
    book_energy(bodies, cs, &mut st);
    st
}

/// Books the energy of the island's impulses. With the inverse inertias frozen the
/// relative velocities respond linearly and symmetrically to the impulses
/// (`u_end = u_start + K J`), so the bodies' kinetic energy changes by exactly
/// `Σ J (ū − stat − offset)` over all rows, `ū` the mean of each row's relative
/// velocity at the start and the end of the solve: `−J (ū − offset)` is what the row
/// dissipated and `−J stat` the work of the static body (moving ground, kinematic
/// block). Normal rows give the impact loss, tangent rows the friction loss.
fn book_energy(bodies: BodiesPtr, cs: &[Constraint], st: &mut IslandStats) {
    for c in cs {
        for (k, r) in c.rows.iter().enumerate() {
            if r.impulse == 0.0 {
                continue;
            }
            let mean = 0.5 * (r.u_start + rel_vel(bodies, c, r)) - r.offset;
            let dissipated = -r.impulse * mean;
            if k == 0 {
                st.impact_loss += dissipated;
            } else {
                st.friction_loss += dissipated;
            }
            st.boundary_work -= r.impulse * r.stat;
        }
    }
}

#[inline]
fn rel_disp(bodies: BodiesPtr, c: &Constraint, r: &Row) -> f64 {
    let mut u = 0.0;
    // SAFETY: constraint bodies belong to this island.
    unsafe {
        if c.b2 != STATIC {
            let b = bodies.get(c.b2);
            u += r.dir.dot(&b.dx) + r.ang2.dot(&b.dtheta);
        }
        if c.b1 != STATIC {
            let b = bodies.get(c.b1);
            u -= r.dir.dot(&b.dx) + r.ang1.dot(&b.dtheta);
        }
    }
    u
}

/// Position correction of one island (split impulse): pseudo impulses move the
/// bodies apart along the normals by the depth targets without touching their
/// velocities, so removing a penetration adds no kinetic energy. Touching contacts
/// take part with a zero target, so pushing one block out never pushes it into
/// another.
pub fn correct_island(
    bodies: BodiesPtr,
    cs: &mut [Constraint],
    order: &[u32],
    params: &ContactParams,
) {
    if !cs.iter().any(|c| c.depth_target > 0.0) {
        return;
    }
    for _ in 0..params.correction_sweeps {
        let mut residual = 0.0f64;
        for &k in order {
            let c = &mut cs[k as usize];
            let r = c.rows[0];
            let target = if c.depth_target > 0.0 {
                c.depth_target
            } else {
                -c.gap.max(0.0)
            };
            let u = rel_disp(bodies, c, &r);
            let p = (c.pos_impulse + (target - u) * r.inv_k).max(0.0);
            let dp = p - c.pos_impulse;
            if dp != 0.0 {
                // SAFETY: constraint bodies belong to this island.
                unsafe {
                    if c.b2 != STATIC {
                        let b = bodies.get(c.b2);
                        b.dx += r.dir * (dp * b.inv_mass);
                        b.dtheta += r.iang2 * dp;
                    }
                    if c.b1 != STATIC {
                        let b = bodies.get(c.b1);
                        b.dx -= r.dir * (dp * b.inv_mass);
                        b.dtheta -= r.iang1 * dp;
                    }
                }
                c.pos_impulse = p;
                residual = residual.max(dp.abs() * r.k);
            }
        }
        if residual < 1e-9 {
            break;
        }
    }
}
