//! Mass-proportional damping of deformation, plus the heavy settling damping
//! before t = 0. Dissipation is booked.
//!
//! The structural damping `α` acts on each block's velocity relative to the
//! rigid-body motion of the bonded piece it belongs to (the blocks joined to it
//! by active interfaces): `F = −α m (v − V − Ω × r)`, `T = −α (L − I Ω)`, with
//! `V`, `Ω` the velocity and spin of the piece as a rigid body and `r` the
//! block's offset from the piece's centre of mass. Summed over a piece the
//! force and the torque vanish, so a piece in free flight — a storey-removed
//! frame falling, a detached wall tumbling — falls and spins as if undamped,
//! while its vibration decays. A piece tied to a foundation moves rigidly only
//! with the ground, so there the damping is `−α m (v − v_ground)` as it always
//! was: every vibration mode of a standing frame decays as `e^{−α t / 2}`,
//! a damping ratio `ζ = α / (2 ω)` at circular frequency `ω`.
//!
//! Loose blocks (no active interface) are pieces of one block: not damped (their
//! energy goes in impacts and friction instead).
//!
//! The settling damping is the other kind on purpose: it brings the frame to
//! rest under the ramped static loads, so it acts on velocity relative to the
//! ground, `−α_s m (v − v_ground)`, on every block still bonded (or never
//! bonded), whatever moves it.

use nalgebra::{Matrix3, Vector3};

use crate::model::InterfaceSet;
use crate::pipeline::registry::{Effect, EffectId, EnergyLine, Placed, Setup, Slot};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::{Bodies, StepContext};

/// `[effects.damping] mass_proportional_per_s`, and the settling damping of
/// `[settling] damping_per_s` or of a load stage's `damping_per_s`.
pub const EFFECT: Effect = Effect {
    id: EffectId::Damping,
    scene_key: "effects.damping.mass_proportional_per_s",
    energy: &[EnergyLine::Damping],
    build,
};

fn build(s: &mut Setup<'_>) -> Result<Vec<Placed>, crate::scene::SceneError> {
    let alpha = s.scene.effects.mass_damping;
    let settling = s.scene.settling.is_some_and(|s| s.damping > 0.0)
        || s.scene.stages.iter().any(|s| s.damping > 0.0);
    Ok(if alpha > 0.0 || settling {
        vec![Placed::new(Slot::Dissipate, MassDamping::new(alpha))]
    } else {
        Vec::new()
    })
}

pub struct MassDamping {
    /// `α` [1/s] of the scene.
    pub alpha: f64,
    /// Scratch: bonded piece of each block (union–find roots, then piece index).
    parent: Vec<u32>,
    pieces: Vec<Piece>,
    /// Scratch: angular momentum and inertia of each piece about its centre.
    spin: Vec<(Vector3<f64>, Matrix3<f64>)>,
}

impl MassDamping {
    pub fn new(alpha: f64) -> Self {
        MassDamping {
            alpha,
            parent: Vec::new(),
            pieces: Vec::new(),
            spin: Vec::new(),
        }
    }
}

/// Rigid-body figures of one bonded piece.
#[derive(Clone, Copy, Debug, Default)]
struct Piece {
    mass: f64,
    /// Σ m x, then the centre of mass.
    moment: Vector3<f64>,
    /// Σ m v, then the velocity of the centre of mass.
    momentum: Vector3<f64>,
    /// Tied to a kinematic block: moves rigidly with the ground only.
    grounded: bool,
    spin: Vector3<f64>,
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let g = parent[parent[i as usize] as usize];
        parent[i as usize] = g;
        i = g;
    }
    i
}

impl MassDamping {
    /// Groups the blocks into pieces joined by active interfaces and computes each
    /// piece's rigid-body velocity and spin.
    fn pieces(&mut self, bodies: &Bodies, ifs: &InterfaceSet) {
        let b = &bodies.blocks;
        let n = b.len();
        self.parent.clear();
        self.parent.extend(0..n as u32);
        for i in 0..ifs.len() {
            if !ifs.active[i] {
                continue;
            }
            let ra = find(&mut self.parent, ifs.block_a[i]);
            let rb = find(&mut self.parent, ifs.block_b[i]);
            if ra != rb {
                self.parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
        self.pieces.clear();
        self.pieces.resize(n, Piece::default());
        for i in 0..n {
            let r = find(&mut self.parent, i as u32);
            self.parent[i] = r;
            let p = &mut self.pieces[r as usize];
            if b.kinematic[i] {
                p.grounded = true;
            } else if !bodies.removed[i] {
                p.mass += b.mass[i];
                p.moment += b.position[i] * b.mass[i];
                p.momentum += b.velocity[i] * b.mass[i];
            }
        }
        for p in self.pieces.iter_mut().filter(|p| p.mass > 0.0) {
            p.moment /= p.mass;
            p.momentum /= p.mass;
        }
        // Angular momentum and inertia of the free pieces about their centres.
        let ang = &mut self.spin;
        ang.clear();
        ang.resize(n, (Vector3::zeros(), Matrix3::zeros()));
        for i in 0..n {
            let p = &self.pieces[self.parent[i] as usize];
            if b.kinematic[i] || bodies.removed[i] || p.grounded {
                continue;
            }
            let r = b.position[i] - p.moment;
            let rot = &b.rotation[i];
            let own = rot * Matrix3::from_diagonal(&b.inertia[i]) * rot.transpose();
            let shift = (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * b.mass[i];
            let (l, j) = &mut ang[self.parent[i] as usize];
            *l += b.angular_momentum[i] + r.cross(&(b.velocity[i] - p.momentum)) * b.mass[i];
            *j += own + shift;
        }
        for (p, (l, j)) in self.pieces.iter_mut().zip(ang.iter()) {
            if !p.grounded && p.mass > 0.0 {
                // Blocks have volume, so a piece's inertia is never singular.
                p.spin = j.try_inverse().map_or(Vector3::zeros(), |ji| ji * l);
            }
        }
    }
}

impl Stage for MassDamping {
    fn name(&self) -> &'static str {
        "damping"
    }

    fn run(&mut self, ctx: &mut StepContext<'_>) -> Result<(), StageError> {
        let (alpha, settling) = (self.alpha, ctx.params.settling_damping);
        if alpha == 0.0 && settling == 0.0 {
            return Ok(());
        }
        if alpha > 0.0 {
            self.pieces(ctx.bodies, &ctx.topology.interfaces);
        }
        let vg = ctx.ground.velocity;
        let (adj, active) = (&ctx.topology.adjacency, &ctx.topology.interfaces.active);
        let b = &mut ctx.bodies.blocks;
        let mut power = 0.0;
        for i in 0..b.len() {
            if b.kinematic[i] || ctx.bodies.removed[i] {
                continue;
            }
            let mut f = Vector3::zeros();
            let mut t = Vector3::zeros();
            let links = adj.of(i);
            let bonded = links.iter().any(|&(k, _)| active[k as usize]);
            if settling > 0.0 && (links.is_empty() || bonded) {
                f -= (b.velocity[i] - vg) * (settling * b.mass[i]);
                t -= b.angular_momentum[i] * settling;
            }
            if alpha > 0.0 && bonded {
                let p = &self.pieces[self.parent[i] as usize];
                if p.grounded {
                    f -= (b.velocity[i] - vg) * (alpha * b.mass[i]);
                    t -= b.angular_momentum[i] * alpha;
                } else {
                    let r = b.position[i] - p.moment;
                    let rigid = p.momentum + p.spin.cross(&r);
                    f -= (b.velocity[i] - rigid) * (alpha * b.mass[i]);
                    let rot = &b.rotation[i];
                    let own_spin = rot * b.inertia[i].component_mul(&rot.tr_mul(&p.spin));
                    t -= (b.angular_momentum[i] - own_spin) * alpha;
                }
            }
            power += f.dot(&b.velocity[i]) + t.dot(&b.angular_velocity[i]);
            b.force[i] += f;
            b.torque[i] += t;
        }
        ctx.ledger.energies.damping -= power * ctx.params.dt;
        Ok(())
    }
}
