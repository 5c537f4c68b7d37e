//! The springs of one interface: deformation, law, dashpot, resultant.
//!
//! Springs are taken in runs of [`LANES`]. For a run, the deformations
//! `δ = d0 + y D1 + z D2` (and their rates) are first computed axis by axis
//! over the flat position arrays of [`SpringTable`]: straight-line loops of
//! multiply-adds on contiguous `f64`s that the compiler turns into packed SIMD
//! instructions. The laws are then called spring by spring (each law is defined
//! once, in `crate::bond`, and its steady path is branch-light) on the
//! histories of that law alone, and the resultant is summed in spring order,
//! so the forces are those of the spring-at-a-time loop bit for bit. A removed
//! spring costs its state byte: nothing else of it is read.

use nalgebra::Vector3;

use super::table::SpringTable;
use crate::bond::{
    ConcreteHistory, ShearHistory, SpringLaw, SteelHistory, concrete_spring, linear_spring,
    steel_spring,
};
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

/// Per-interface view of the spring arrays: its `count` springs' states and
/// forces (slots), their histories (the interface's entries in each law's
/// array), and where its layout starts in the table.
pub struct Slots<'a> {
    /// First slot of the interface's layout in [`SpringTable`].
    pub layout: usize,
    pub count: usize,
    pub state: &'a mut [SpringState],
    pub force: &'a mut [[f64; 3]],
    pub concrete: &'a mut [ConcreteHistory],
    pub steel: &'a mut [SteelHistory],
    pub shear: &'a mut [ShearHistory],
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
        let run = s.layout + start..s.layout + start + m;
        let (y, z) = (&table.y[run.clone()], &table.z[run.clone()]);
        project(&t.d0, &t.d1, &t.d2, y, z, &mut d);
        if damped {
            project(&t.w0, &t.w1, &t.w2, y, z, &mut r);
        }
        let (laws, entries) = (&table.law[run.clone()], &table.entry[run]);
        for j in 0..m {
            let k = start + j;
            let st = &mut s.state[k];
            if st.is_removed() {
                continue;
            }
            let li = laws[j] as usize;
            let before = *st;
            let dk = [d[0][j], d[1][j], d[2][j]];
            let (f, e) = if linear {
                let (kn, ks) = table.stiffness[li];
                linear_spring(kn, ks, dk)
            } else {
                let h = entries[j] as usize;
                match &table.laws[li] {
                    SpringLaw::Concrete { normal, shear } => {
                        concrete_spring(normal, shear, dk, &mut s.concrete[h], &mut s.shear[k], st)
                    }
                    SpringLaw::Steel { normal, shear } => {
                        steel_spring(normal, shear, dk, &mut s.steel[h], &mut s.shear[k], st)
                    }
                    SpringLaw::Unused => ([0.0; 3], 0.0),
                }
            };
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
    use crate::bond::{ConcreteLaw, ShearLaw, SpringHistory, SteelLaw};

    fn bar(kn: f64, ks: f64) -> SpringLaw {
        SpringLaw::Steel {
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
        }
    }

    /// A one-layout table of the springs `laws` at `(ys, zs)`.
    fn table(ys: &[f64], zs: &[f64], laws: &[SpringLaw]) -> SpringTable {
        let (mut concrete, mut steel) = (0, 0);
        let entry = laws
            .iter()
            .map(|l| {
                let n = if matches!(l, SpringLaw::Concrete { .. }) {
                    &mut concrete
                } else {
                    &mut steel
                };
                *n += 1;
                *n - 1
            })
            .collect();
        SpringTable {
            stride: laws.len(),
            layout: vec![0],
            y: ys.to_vec(),
            z: zs.to_vec(),
            law: (0..laws.len() as u32).collect(),
            entry,
            laws: laws.to_vec(),
            stiffness: laws.iter().map(SpringLaw::initial_stiffness).collect(),
            slots: laws.len(),
        }
    }

    fn terms(d0: [f64; 3], d2: [f64; 3]) -> Terms {
        let zero = Vector3::zeros();
        Terms {
            d0: Vector3::from(d0),
            d1: zero,
            d2: Vector3::from(d2),
            w0: zero,
            w1: zero,
            w2: zero,
        }
    }

    /// Eleven linear springs (more than one run of lanes), the fourth removed,
    /// under a uniform normal opening `δ` and a rotation about t1: the sums are
    /// `Σ k δ_k (1, y_k, z_k)` over the live springs, and every live spring's
    /// force is its own.
    #[test]
    fn sums_over_runs_of_lanes_skip_removed_springs() {
        let (kn, ks) = (2.0e8, 5.0e7);
        let n = 11;
        let ys: Vec<f64> = (0..n).map(|k| 0.1 * k as f64 - 0.5).collect();
        let zs: Vec<f64> = (0..n).map(|k| 0.05 * (k % 3) as f64).collect();
        let table = table(&ys, &zs, &vec![bar(kn, ks); n]);
        let (delta, tilt) = (1e-4, 2e-4);
        let terms = terms([delta, 0.0, 0.0], [tilt, 0.0, 0.0]);
        let mut steel = vec![SteelHistory::default(); n];
        let mut shear = vec![ShearHistory::default(); n];
        let mut state = vec![SpringState::Elastic; n];
        state[3] = SpringState::Fractured;
        let mut force = vec![[9.0; 3]; n];
        let slots = Slots {
            layout: 0,
            count: n,
            state: &mut state,
            force: &mut force,
            concrete: &mut [],
            steel: &mut steel,
            shear: &mut shear,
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

    /// Concrete lattices and bars interleaved, pushed through compression
    /// past the peak, unloading, opening past cracking and sliding: the
    /// kernel on the per-law history arrays gives every spring the force,
    /// state and history of the law evaluated on that spring alone, bit for
    /// bit, and reports the steps on which states change.
    #[test]
    fn per_law_histories_reproduce_the_spring_at_a_time_laws() {
        let concrete = SpringLaw::Concrete {
            normal: ConcreteLaw {
                k0: 6.0e8,
                d_ct: 3.35e-5,
                d_cy: 1.0e-3,
                d_cu: 1.65e-3,
                p_cy: 2.01e5,
                n: 1.5,
            },
            shear: ShearLaw {
                k: 2.0e8,
                cohesion: 2.0e4,
                friction: 0.6,
            },
        };
        let steel = SpringLaw::Steel {
            normal: SteelLaw {
                k0: 1.5e8,
                p_y: 1.27e5,
                h: 1.5e6,
                d_su: 0.05,
                buckling: None,
            },
            shear: ShearLaw {
                k: 6.0e7,
                cohesion: 7.3e4,
                friction: 0.0,
            },
        };
        let laws = [
            concrete, steel, concrete, concrete, steel, concrete, concrete, concrete, steel,
            concrete,
        ];
        let n = laws.len();
        let ys: Vec<f64> = (0..n).map(|k| 0.04 * k as f64 - 0.2).collect();
        let zs: Vec<f64> = (0..n).map(|k| 0.03 * (k % 4) as f64 - 0.045).collect();
        let table = table(&ys, &zs, &laws);
        let bars = laws
            .iter()
            .filter(|l| matches!(l, SpringLaw::Steel { .. }))
            .count();
        let mut concrete_h = vec![ConcreteHistory::default(); n - bars];
        let mut steel_h = vec![SteelHistory::default(); bars];
        let mut shear_h = vec![ShearHistory::default(); n];
        let mut state = vec![SpringState::Elastic; n];
        let mut force = vec![[0.0; 3]; n];
        let mut alone = vec![(SpringHistory::default(), SpringState::Elastic); n];
        // Normal deformation at the centre, its tilt along t2, and a slide.
        let path = [
            (-4e-4, 1e-3, 0.0),
            (-1.2e-3, 2e-3, 1e-4),
            (-8e-4, 2e-3, 2e-4),
            (1e-4, 1e-3, 4e-4),
            (6e-4, -2e-3, 1e-3),
            (-1.0e-3, 0.0, 2e-3),
        ];
        let mut changes = 0;
        for (step, &(u, tilt, slide)) in path.iter().enumerate() {
            let t = terms([u, slide, 0.5 * slide], [tilt, 0.0, 0.0]);
            let slots = Slots {
                layout: 0,
                count: n,
                state: &mut state,
                force: &mut force,
                concrete: &mut concrete_h,
                steel: &mut steel_h,
                shear: &mut shear_h,
            };
            let sums = evaluate(&t, &table, slots, false, 0.0);
            let (mut c, mut s, mut changed) = (0, 0, false);
            for k in 0..n {
                let (h, st) = &mut alone[k];
                let was = *st;
                let f = if st.is_removed() {
                    None
                } else {
                    let d = [u + tilt * zs[k], slide, 0.5 * slide];
                    Some(laws[k].update(d, h, st, false).0)
                };
                changed |= *st != was;
                assert_eq!(state[k], *st, "step {step} spring {k}");
                if let Some(f) = f {
                    assert_eq!(force[k], f, "step {step} spring {k}");
                }
                assert_eq!(shear_h[k], h.shear, "step {step} spring {k}");
                if matches!(laws[k], SpringLaw::Concrete { .. }) {
                    assert_eq!(concrete_h[c], h.concrete, "step {step} spring {k}");
                    c += 1;
                } else {
                    assert_eq!(steel_h[s], h.steel, "step {step} spring {k}");
                    s += 1;
                }
            }
            assert_eq!(sums.changed, changed, "step {step}");
            changes += usize::from(changed);
        }
        let states: Vec<_> = state.iter().collect();
        assert!(changes >= 2, "the path changes states: {states:?}");
        assert!(
            state.contains(&SpringState::Cracked) && state.contains(&SpringState::Yielded),
            "{states:?}"
        );
        assert!(concrete_h.iter().any(|h| h.d_cmax > 1e-3), "past the peak");
        assert!(shear_h.iter().any(|h| h.slip != [0.0; 2]), "slid");
    }
}
