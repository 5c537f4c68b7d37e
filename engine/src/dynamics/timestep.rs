//! Critical time step of the explicit integration (docs/ARCHITECTURE.md, "The step").
//!
//! For each block, the 6 x 6 stiffness of its springs (neighbours held fixed) is
//! mass-normalised and its largest eigenvalue `λ_b` found. An interface's
//! stiffness `[[Kaa, Kab], [Kba, Kbb]]` is bounded by `2 diag(Kaa, Kbb)`, so the
//! assembled system's highest frequency obeys `ω² ≤ 2 max_b λ_b`: a true upper
//! bound, hence a step that is stable at safety factor 1. Stiffness-proportional
//! dashpots shrink it to `(2/ω)(√(1+ξ²) − ξ)`, `ξ = β ω / 2`.

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3};

use crate::pipeline::world::World;

/// Estimate of the stable step and the block that limits it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepEstimate {
    /// Critical step at safety factor 1 \[s\]; infinite with no springs.
    pub critical: f64,
    pub limiting_block: Option<usize>,
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Largest `ω²` of block `blk` with its neighbours fixed, from its live springs.
fn block_omega2(w: &World, blk: usize) -> f64 {
    let b = &w.bodies.blocks;
    let ifs = &w.topology.interfaces;
    let sp = &w.topology.springs;
    let mut k6 = Matrix6::<f64>::zeros();
    let mut any = false;
    for &(i, is_a) in w.topology.adjacency.of(blk) {
        let i = i as usize;
        if !ifs.active[i] {
            continue;
        }
        // Body frame of this block: anchors and axes are stored in it.
        let (anchor, axes) = if is_a {
            (ifs.anchor_a[i], ifs.axes_a[i])
        } else {
            (ifs.anchor_b[i], ifs.axes_b[i])
        };
        let (n, t1, t2) = (
            axes.column(0).into_owned(),
            axes.column(1).into_owned(),
            axes.column(2).into_owned(),
        );
        let nn = n * n.transpose();
        for k in 0..ifs.spring_count[i] as usize {
            let s = i * sp.stride + k;
            if sp.state[s].is_removed() {
                continue;
            }
            let (kn, ks) = sp.law[s].initial_stiffness();
            let kmat = nn * kn + (Matrix3::identity() - nn) * ks;
            let [y, z] = sp.local[s];
            let r = anchor + t1 * y + t2 * z;
            // J = [I, -[r]x]: point velocity from (v, ω).
            let rx = skew(&r);
            let kr = kmat * rx;
            k6.fixed_view_mut::<3, 3>(0, 0).add_assign(&kmat);
            k6.fixed_view_mut::<3, 3>(0, 3).add_assign(&(-kr));
            k6.fixed_view_mut::<3, 3>(3, 0)
                .add_assign(&(-(rx.transpose() * kmat)));
            k6.fixed_view_mut::<3, 3>(3, 3)
                .add_assign(&(rx.transpose() * kr));
            any = true;
        }
    }
    if !any {
        return 0.0;
    }
    let m = b.mass[blk];
    let inertia = b.inertia[blk];
    let scale = [m, m, m, inertia.x, inertia.y, inertia.z].map(|v| 1.0 / v.sqrt());
    for r in 0..6 {
        for c in 0..6 {
            k6[(r, c)] *= scale[r] * scale[c];
        }
    }
    SymmetricEigen::new(k6).eigenvalues.max()
}

use std::ops::AddAssign;

/// Bound `ω = √(2λ_b)` on the highest frequency block `blk` takes part in
/// \[rad/s\]; 0 for a block without springs.
pub fn block_omega(w: &World, blk: usize) -> f64 {
    (2.0 * block_omega2(w, blk)).max(0.0).sqrt()
}

/// Critical step of dynamic block `blk` alone, with its neighbours held, for
/// dashpot coefficient `beta` \[s\]; `None` for a foundation, a removed block
/// or one without springs.
pub fn block_step(w: &World, blk: usize, beta: f64) -> Option<f64> {
    if w.bodies.blocks.kinematic[blk] || w.bodies.removed[blk] {
        return None;
    }
    let omega = block_omega(w, blk);
    if omega <= 0.0 {
        return None;
    }
    let xi = 0.5 * beta * omega;
    Some(2.0 / omega * ((1.0 + xi * xi).sqrt() - xi))
}

/// Critical step over all dynamic blocks, for dashpot coefficient `beta` \[s\].
pub fn estimate(w: &World, beta: f64) -> StepEstimate {
    let mut best = StepEstimate {
        critical: f64::INFINITY,
        limiting_block: None,
    };
    for blk in 0..w.bodies.blocks.len() {
        if let Some(dt) = block_step(w, blk, beta)
            && dt < best.critical
        {
            best = StepEstimate {
                critical: dt,
                limiting_block: Some(blk),
            };
        }
    }
    best
}
