//! The springs of one interface: deformation, law, dashpot, resultant.
//!
//! Springs are taken in runs of [`LANES`]. For a run, the deformations
//! `δ = d0 + y D1 + z D2` (and their rates) are first computed axis by axis
//! over the flat position arrays of [`SpringTable`]: straight-line loops of
//! multiply-adds on contiguous `f64`s that the compiler turns into packed SIMD
//! instructions. The laws are then called spring by spring (each law is defined
//! once, in `crate::bond`, and its steady path is branch-light), and the
//! resultant is summed in spring order, so the forces are those of the
//! spring-at-a-time loop bit for bit.

use nalgebra::Vector3;

use super::table::SpringTable;
use crate::bond::SpringHistory;
use crate::record::SpringState;

/// Springs per run of the deformation pass.
pub const LANES: usize = 8;

/// The terms of `δ = d0 + y D1 + z D2` and of its rate, projected on the
/// interface frame `(n, t1, t2)`.
#[derive(Clone, Copy, Debug)]
pub struct Terms {
    pub d0: Vector3<f64>,
    pub d1: Vector3<f64>,
    pub d2: Vector3<f64>,
    pub w0: Vector3<f64>,
    pub w1: Vector3<f64>,
    pub w2: Vector3<f64>,
}

/// What the springs of one interface add up to, in the interface frame.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sums {
    /// `Σ f`, `Σ f y`, `Σ f z` \[N\], \[N m\].
    pub s0: Vector3<f64>,
    pub s1: Vector3<f64>,
    pub s2: Vector3<f64>,
    /// Elastic energy stored \[J\].
    pub strain: f64,
    /// Power dissipated by the dashpots \[W\].
    pub dashpot: f64,
    /// Some spring changed state.
    pub changed: bool,
}

/// Per-interface view of the spring arrays: slots `base..base + count`.
pub struct Slots<'a> {
    pub base: usize,
    pub count: usize,
    pub history: &'a mut [SpringHistory],
    pub state: &'a mut [SpringState],
    pub force: &'a mut [[f64; 3]],
}

/// `a + b y + c z` for each lane, one axis at a time (packed SIMD).
#[inline(always)]
fn project(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
    y: &[f64],
    z: &[f64],
    out: &mut [[f64; LANES]; 3],
) {
    for (axis, lanes) in out.iter_mut().enumerate() {
        let (a, b, c) = (a[axis], b[axis], c[axis]);
        for ((o, &y), &z) in lanes.iter_mut().zip(y).zip(z) {
            *o = a + b * y + c * z;
        }
    }
}

/// Evaluates the springs of one interface and returns their sums.
/// `linear`: linear elastic, unbreakable springs; `beta`: stiffness-
/// proportional dashpot coefficient \[s\] (0 for none).
#[inline]
pub fn evaluate(t: &Terms, table: &SpringTable, s: Slots<'_>, linear: bool, beta: f64) -> Sums {
    let mut sums = Sums::default();
    let damped = beta > 0.0;
    let mut d = [[0.0; LANES]; 3];
    let mut r = [[0.0; LANES]; 3];
    let mut start = 0;
    while start < s.count {
        let m = LANES.min(s.count - start);
        let run = s.base + start..s.base + start + m;
        let (y, z) = (&table.y[run.clone()], &table.z[run.clone()]);
        project(&t.d0, &t.d1, &t.d2, y, z, &mut d);
        if damped {
            project(&t.w0, &t.w1, &t.w2, y, z, &mut r);
        }
        let laws = &table.law[run];
        for j in 0..m {
            let k = start + j;
            let st = &mut s.state[k];
            if st.is_removed() {
                continue;
            }
            let li = laws[j] as usize;
            let law = &table.laws[li];
            let before = *st;
            let (f, e) = law.update([d[0][j], d[1][j], d[2][j]], &mut s.history[k], st, linear);
            let mut f = Vector3::new(f[0], f[1], f[2]);
            if damped && !st.is_removed() {
                let rate = Vector3::new(r[0][j], r[1][j], r[2][j]);
                let (kn, ks) = table.stiffness[li];
                let fd = Vector3::new(kn * rate.x, ks * rate.y, ks * rate.z) * beta;
                sums.dashpot += fd.dot(&rate);
                f += fd;
            }
            sums.changed |= *st != before;
            s.force[k] = [f.x, f.y, f.z];
            sums.strain += e;
            let (yk, zk) = (y[j], z[j]);
            sums.s0 += f;
            sums.s1 += f * yk;
            sums.s2 += f * zk;
        }
        start += m;
    }
    sums
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bond::{ShearLaw, SpringLaw, SteelLaw};

    /// Eleven linear springs (more than one run of lanes), the fourth removed,
    /// under a uniform normal opening `δ` and a rotation about t1: the sums are
    /// `Σ k δ_k (1, y_k, z_k)` over the live springs, and every live spring's
    /// force is its own.
    #[test]
    fn sums_over_runs_of_lanes_skip_removed_springs() {
        let (kn, ks) = (2.0e8, 5.0e7);
        let law = SpringLaw::Steel {
            normal: SteelLaw {
                k0: kn,
                p_y: 1e9,
                h: 0.0,
                d_su: 1.0,
                buckling: None,
            },
            shear: ShearLaw {
                k: ks,
                cohesion: 1e9,
                friction: 0.0,
            },
        };
        let n = 11;
        let ys: Vec<f64> = (0..n).map(|k| 0.1 * k as f64 - 0.5).collect();
        let zs: Vec<f64> = (0..n).map(|k| 0.05 * (k % 3) as f64).collect();
        let table = SpringTable {
            y: ys.clone(),
            z: zs.clone(),
            law: vec![0; n],
            laws: vec![law],
            stiffness: vec![(kn, ks)],
        };
        let (delta, tilt) = (1e-4, 2e-4);
        let zero = Vector3::zeros();
        let terms = Terms {
            d0: Vector3::new(delta, 0.0, 0.0),
            d1: zero,
            d2: Vector3::new(tilt, 0.0, 0.0),
            w0: zero,
            w1: zero,
            w2: zero,
        };
        let mut history = vec![SpringHistory::default(); n];
        let mut state = vec![SpringState::Elastic; n];
        state[3] = SpringState::Fractured;
        let mut force = vec![[9.0; 3]; n];
        let slots = Slots {
            base: 0,
            count: n,
            history: &mut history,
            state: &mut state,
            force: &mut force,
        };
        let sums = evaluate(&terms, &table, slots, true, 0.0);
        let (mut s0, mut s1, mut s2, mut e) = (0.0, 0.0, 0.0, 0.0);
        for k in (0..n).filter(|&k| k != 3) {
            let d = delta + tilt * zs[k];
            let f = kn * d;
            assert!((force[k][0] - f).abs() <= 1e-12 * f.abs(), "spring {k}");
            assert_eq!([force[k][1], force[k][2]], [0.0, 0.0]);
            s0 += f;
            s1 += f * ys[k];
            s2 += f * zs[k];
            e += 0.5 * f * d;
        }
        assert_eq!(force[3], [9.0; 3], "a removed spring is not evaluated");
        assert!((sums.s0.x - s0).abs() <= 1e-12 * s0.abs());
        assert!((sums.s1.x - s1).abs() <= 1e-9 * s0.abs());
        assert!((sums.s2.x - s2).abs() <= 1e-9 * s0.abs());
        assert_eq!((sums.s0.y, sums.s0.z), (0.0, 0.0));
        assert!((sums.strain - e).abs() <= 1e-12 * e);
        assert_eq!(sums.dashpot, 0.0);
        assert!(!sums.changed);
    }
}
