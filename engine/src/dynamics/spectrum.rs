//! The highest natural frequency of the bonded model, from its assembled
//! stiffness: a check of the per-block bound of `timestep`.
//!
//! Each live spring ties a point of block a to a point of block b with the
//! initial stiffness the step estimate uses (`k_n` along the interface normal,
//! `k_s` in its plane). With six coordinates per dynamic block (world velocity,
//! body-frame angular velocity about the principal axes) the relative motion
//! of the two points is `J_b q_b − J_a q_a`, `J = [I, −R [r]×]`, and the
//! stiffness is the sum of `Jᵀ K J` over the springs. Mass-normalised by
//! `M^{-1/2}`, its largest eigenvalue is `ω_max²`, found by Lanczos iteration on
//! the spring list (no matrix is stored); Verlet's true critical step is then
//! `2 / ω_max`. Foundations (kinematic blocks) hold their points fixed.

use nalgebra::{Matrix3, Matrix3x6, Vector3, Vector6};

use crate::pipeline::world::World;

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// One spring of the linearised model.
struct Link {
    a: Option<usize>,
    b: Option<usize>,
    /// Mass-normalised maps from each block's coordinates to the spring's
    /// point motion.
    ja: Matrix3x6<f64>,
    jb: Matrix3x6<f64>,
    k: Matrix3<f64>,
}

/// The mass-normalised stiffness of the bonded model as a list of springs.
pub struct Stiffness {
    links: Vec<Link>,
    n: usize,
}

impl Stiffness {
    /// Assembles the springs of `w` that are alive, at its current pose.
    pub fn of(w: &World) -> Self {
        let b = &w.bodies.blocks;
        let ifs = &w.topology.interfaces;
        let sp = &w.topology.springs;
        let mut dof = vec![None; b.len()];
        let mut n = 0;
        for (i, d) in dof.iter_mut().enumerate() {
            if !b.kinematic[i] && !w.bodies.removed[i] {
                *d = Some(n);
                n += 6;
            }
        }
        // J scaled by M^{-1/2} on the right.
        let map = |blk: usize, r: &Vector3<f64>| -> Matrix3x6<f64> {
            let rot = b.rotation[blk];
            let mut j = Matrix3x6::zeros();
            j.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(Matrix3::identity() / b.mass[blk].sqrt()));
            let mut rr = -(rot * skew(r));
            for c in 0..3 {
                let s = 1.0 / b.inertia[blk][c].sqrt();
                rr.column_mut(c).scale_mut(s);
            }
            j.fixed_view_mut::<3, 3>(0, 3).copy_from(&rr);
            j
        };
        let mut links = Vec::new();
        for i in 0..ifs.len() {
            if !ifs.active[i] {
                continue;
            }
            let (ia, ib) = (ifs.block_a[i] as usize, ifs.block_b[i] as usize);
            let (axa, axb) = (ifs.axes_a[i], ifs.axes_b[i]);
            let normal =
                (b.rotation[ia] * axa.column(0) + b.rotation[ib] * axb.column(0)).normalize();
            let nn = normal * normal.transpose();
            for k in 0..ifs.spring_count[i] as usize {
                let s = i * sp.stride + k;
                if sp.state[s].is_removed() {
                    continue;
                }
                let (kn, ks) = sp.law[s].initial_stiffness();
                let [y, z] = sp.local[s];
                let ra = ifs.anchor_a[i] + axa.column(1) * y + axa.column(2) * z;
                let rb = ifs.anchor_b[i] + axb.column(1) * y + axb.column(2) * z;
                links.push(Link {
                    a: dof[ia],
                    b: dof[ib],
                    ja: map(ia, &ra),
                    jb: map(ib, &rb),
                    k: nn * kn + (Matrix3::identity() - nn) * ks,
                });
            }
        }
        Stiffness { links, n }
    }

    /// Number of coordinates (six per dynamic block).
    pub fn dimension(&self) -> usize {
        self.n
    }

    /// `y = A x`, `A` the mass-normalised stiffness.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        let part = |at: Option<usize>| at.map(|o| Vector6::from_column_slice(&x[o..o + 6]));
        for l in &self.links {
            let mut d = Vector3::zeros();
            if let Some(q) = part(l.b) {
                d += l.jb * q;
            }
            if let Some(q) = part(l.a) {
                d -= l.ja * q;
            }
            let f = l.k * d;
            if let Some(o) = l.b {
                let g = l.jb.transpose() * f;
                y[o..o + 6]
                    .iter_mut()
                    .zip(g.iter())
                    .for_each(|(y, g)| *y += g);
            }
            if let Some(o) = l.a {
                let g = l.ja.transpose() * f;
                y[o..o + 6]
                    .iter_mut()
                    .zip(g.iter())
                    .for_each(|(y, g)| *y -= g);
            }
        }
    }

    /// The dense matrix (for small models and checks).
    pub fn dense(&self) -> nalgebra::DMatrix<f64> {
        let mut m = nalgebra::DMatrix::zeros(self.n, self.n);
        let mut e = vec![0.0; self.n];
        let mut col = vec![0.0; self.n];
        for c in 0..self.n {
            e.fill(0.0);
            e[c] = 1.0;
            self.apply(&e, &mut col);
            m.column_mut(c).copy_from_slice(&col);
        }
        m
    }

    /// Largest eigenvalue `ω_max²` [1/s²] by Lanczos iteration with full
    /// reorthogonalisation, to a residual `‖K y − θ y‖` of the largest Ritz
    /// pair under `tol θ` (or `max_steps` steps). The largest Ritz value
    /// approaches the largest eigenvalue from below, and the residual bounds
    /// its distance to an eigenvalue: unlike the change of a power iteration's
    /// Rayleigh quotient, which stalls short of the answer when the highest
    /// modes lie close together.
    pub fn largest_eigenvalue(&self, tol: f64, max_steps: usize) -> f64 {
        if self.n == 0 || self.links.is_empty() {
            return 0.0;
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let steps = max_steps.clamp(1, self.n);
        // A start with a part along every mode: deterministic, not symmetric.
        let mut q: Vec<f64> = (0..self.n)
            .map(|i| 1.0 + ((i * 7919) % 1013) as f64 / 1013.0)
            .collect();
        let norm = dot(&q, &q).sqrt();
        q.iter_mut().for_each(|v| *v /= norm);
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(steps);
        let (mut alpha, mut beta) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
        let mut w = vec![0.0; self.n];
        let mut theta = 0.0;
        for j in 0..steps {
            self.apply(&q, &mut w);
            alpha.push(dot(&q, &w));
            basis.push(q);
            // Twice against the whole basis: the three-term recurrence alone
            // loses orthogonality as soon as a Ritz value converges.
            for _ in 0..2 {
                for v in &basis {
                    let c = dot(&w, v);
                    w.iter_mut().zip(v).for_each(|(x, y)| *x -= c * y);
                }
            }
            let b = dot(&w, &w).sqrt();
            let last = j + 1 == steps;
            if j % 8 == 7 || last || b == 0.0 {
                let t = nalgebra::DMatrix::from_fn(j + 1, j + 1, |r, c| match r.abs_diff(c) {
                    0 => alpha[r],
                    1 => beta[r.min(c)],
                    _ => 0.0,
                });
                let eig = t.symmetric_eigen();
                let top = eig.eigenvalues.imax();
                theta = eig.eigenvalues[top];
                let residual = b * eig.eigenvectors[(j, top)].abs();
                if residual <= tol * theta.abs() || b == 0.0 {
                    break;
                }
            }
            beta.push(b);
            q = w.iter().map(|x| x / b).collect();
        }
        theta
    }
}
