//! Bond forces: every active interface evaluates its springs in parallel
//! (docs/spring-laws.md). Geometry is exact for large rotations: the deformation of a
//! spring at `(y, z)` on the interface plane is `δ = d0 + y D1 + z D2`, with `d0`
//! the gap between the two anchor points and `D1, D2` the difference of the
//! rotated in-plane axes of the two blocks, so each spring costs a few scalar
//! multiply-adds and its law (`kernel`, over the layout of `table`).
//! Allocation-free: outputs go to arrays sized once.
//!
//! A step is four named passes: `evaluate_springs` (parallel over
//! interfaces), `gather_onto_blocks` (parallel over blocks, with the
//! trapezoidal work of the bonds), `book_energies` and
//! `report_changes` (serial, visiting only interfaces whose springs changed).

mod chunks;
mod kernel;
mod table;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rayon::prelude::*;

pub use table::SpringTable;

use crate::bond::{ConcreteHistory, ShearHistory, SpringLaw, SteelHistory};
use crate::model::interfaces::HistoryStart;
use crate::model::{BlockSet, InterfaceSet, SpringSet};
use crate::pipeline::checkpoint::{self, CheckpointError};
use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::StepContext;
use crate::record::{Event, EventCause, SpringState};
use kernel::{Slots, Sums, Terms};

/// Interfaces per rayon task.
const CHUNK: usize = 64;

/// Bytes the bond stage moves between memory and the cores per spring and
/// step, counted from the layouts of `springs` on `ifs`. Per spring: its
/// state (read), its force (written, and read first: a store to an uncached
/// line fetches it), its slip and its law's history, concrete or steel (read;
/// written back only on the rare steps that change them). Per interface,
/// shared by its springs: blocks, anchors, axes, spring count and flag, layout
/// index and history starts (read) and its result (written and read first).
/// Not counted: the layouts and laws, a few hundred entries that stay in
/// cache, and the blocks' poses, each read by the handful of interfaces
/// around it.
pub fn bytes_per_spring(springs: &SpringSet, ifs: &InterfaceSet) -> f64 {
    use std::mem::size_of;
    let count = springs.shear.len();
    if count == 0 {
        return 0.0;
    }
    let per_spring =
        size_of::<SpringState>() + 2 * size_of::<[f64; 3]>() + size_of::<ShearHistory>();
    let histories = springs.concrete.len() * size_of::<ConcreteHistory>()
        + springs.steel.len() * size_of::<SteelHistory>();
    let per_interface = 2 * size_of::<u32>()
        + 2 * size_of::<Vector3<f64>>()
        + 2 * size_of::<Matrix3<f64>>()
        + size_of::<bool>()
        + size_of::<u32>()
        + SpringTable::BYTES_PER_INTERFACE
        + size_of::<HistoryStart>()
        + 2 * size_of::<Out>();
    (count * per_spring + histories + ifs.len() * per_interface) as f64 / count as f64
}

/// Result of one interface for the gather pass.
#[derive(Clone, Copy, Debug, Default)]
struct Out {
    force_a: Vector3<f64>,
    torque_a: Vector3<f64>,
    torque_b: Vector3<f64>,
    /// Elastic energy stored in the interface's springs [J].
    strain: f64,
    /// Power dissipated by the dashpots [W].
    dashpot: f64,
    /// A spring changed state (event to report).
    changed: bool,
}

pub struct Bonds {
    /// Linear elastic, unbreakable springs (`spring_failure = false`).
    linear: bool,
    /// Stiffness-proportional dashpot coefficient `β` [s].
    beta: f64,
    /// Spring positions and laws in the kernel's layout, made on the first step.
    table: SpringTable,
    out: Vec<Out>,
    /// Per block: bond force/torque of the previous step and the pose then,
    /// for the trapezoidal work of the bonds.
    prev_force: Vec<Vector3<f64>>,
    prev_torque: Vec<Vector3<f64>>,
    prev_position: Vec<Vector3<f64>>,
    prev_orientation: Vec<UnitQuaternion<f64>>,
    started: bool,
}

impl Bonds {
    pub fn new(linear: bool, beta: f64, interfaces: usize, blocks: usize) -> Self {
        Bonds {
            linear,
            beta,
            table: SpringTable::default(),
            out: vec![Out::default(); interfaces],
            prev_force: vec![Vector3::zeros(); blocks],
            prev_torque: vec![Vector3::zeros(); blocks],
            prev_position: vec![Vector3::zeros(); blocks],
            prev_orientation: vec![UnitQuaternion::identity(); blocks],
            started: false,
        }
    }

    /// Evaluates every active interface's springs into `out` (parallel over
    /// interfaces; springs write their forces, states and histories in place).
    fn evaluate_springs(&mut self, w: &mut StepContext<'_>) {
        let (b, ifs) = (&w.bodies.blocks, &w.topology.interfaces);
        let sp = &mut w.topology.springs;
        if !self.table.fits(sp.slots()) {
            self.table = SpringTable::of(sp, ifs);
        }
        let stride = sp.stride;
        let (linear, beta, table) = (self.linear, self.beta, &self.table);
        let (springs, starts) = chunks::Springs::of(sp);
        let each = |i: usize, out: &mut Out, s: chunks::Springs<'_>| {
            *out = Out::default();
            if !ifs.active[i] {
                return;
            }
            let g = Geometry::of(b, ifs, i);
            let slots = Slots {
                layout: table.layout[i] as usize * stride,
                count: ifs.spring_count[i] as usize,
                state: s.state,
                force: s.force,
                concrete: s.concrete,
                steel: s.steel,
                shear: s.shear,
            };
            let sums = kernel::evaluate(&g.terms, table, slots, linear, beta);
            *out = g.resultant(&sums);
        };
        chunks::for_each_interface(starts, stride, 0, &mut self.out, springs, CHUNK, &each);
    }

    /// Adds each block's bond force and torque, and returns the work of the
    /// bonds on the blocks since the last step (trapezoidal rule) and the part
    /// of it done on foundations, the ground's input.
    fn gather_onto_blocks(&mut self, w: &mut StepContext<'_>) -> (f64, f64) {
        let out = &self.out;
        let adj = &w.topology.adjacency;
        let b = &mut w.bodies.blocks;
        let started = self.started;
        let sums = b
            .force
            .par_iter_mut()
            .zip(b.torque.par_iter_mut())
            .zip(self.prev_force.par_iter_mut())
            .zip(self.prev_torque.par_iter_mut())
            .zip(self.prev_position.par_iter_mut())
            .zip(self.prev_orientation.par_iter_mut())
            .enumerate()
            .with_min_len(256)
            .map(|(blk, (((((force, torque), pf), pt), px), pq))| {
                let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
                for &(i, is_a) in adj.of(blk) {
                    let o = &out[i as usize];
                    if is_a {
                        f += o.force_a;
                        t += o.torque_a;
                    } else {
                        f -= o.force_a;
                        t += o.torque_b;
                    }
                }
                *force += f;
                *torque += t;
                let x = b.position[blk];
                let q = b.orientation[blk];
                let mut work = 0.0;
                if started {
                    let dx = x - *px;
                    let dtheta = (q * pq.inverse()).scaled_axis();
                    work = 0.5 * ((f + *pf).dot(&dx) + (t + *pt).dot(&dtheta));
                }
                *pf = f;
                *pt = t;
                *px = x;
                *pq = q;
                // Work of bond forces on this block; on a foundation it is the
                // ground's input with the opposite sign.
                if b.kinematic[blk] {
                    (-work, -work)
                } else {
                    (-work, 0.0)
                }
            })
            .reduce(|| (0.0, 0.0), |a, c| (a.0 + c.0, a.1 + c.1));
        self.started = true;
        sums
    }

    /// Books the strain energy held now, the dashpots' loss and the work of
    /// the bonds and of the foundations.
    fn book_energies(&self, w: &mut StepContext<'_>, absorbed: f64, input: f64) {
        let (strain, dashpot) = self
            .out
            .iter()
            .fold((0.0, 0.0), |(s, d), o| (s + o.strain, d + o.dashpot));
        let dissipated = dashpot * w.params.dt;
        w.ledger.energies.strain = strain;
        w.ledger.energies.bond_work += absorbed - dissipated;
        w.ledger.energies.damping += dissipated;
        w.ledger.energies.input_work += input;
    }
}

/// Interface frame and the terms of `δ = d0 + y D1 + z D2` (and of its rate),
/// each projected on the frame `(n, t1, t2)`.
struct Geometry {
    frame: Matrix3<f64>,
    terms: Terms,
    /// Lever arms from each block centre to the interface centre, and the
    /// rotated in-plane axes, for the torques.
    arm_a: Vector3<f64>,
    arm_b: Vector3<f64>,
    ea: [Vector3<f64>; 2],
    eb: [Vector3<f64>; 2],
}

impl Geometry {
    /// The geometry of interface `i` at the blocks' present poses.
    #[inline]
    fn of(b: &BlockSet, ifs: &InterfaceSet, i: usize) -> Self {
        let (ia, ib) = (ifs.block_a[i] as usize, ifs.block_b[i] as usize);
        let (ra, rb) = (&b.rotation[ia], &b.rotation[ib]);
        let (xa, xb) = (b.position[ia], b.position[ib]);
        let axa = ra * ifs.axes_a[i];
        let axb = rb * ifs.axes_b[i];
        let n = (axa.column(0) + axb.column(0)).normalize();
        let t_sum = axa.column(1) + axb.column(1);
        let t1 = (t_sum - n * n.dot(&t_sum)).normalize();
        let t2 = n.cross(&t1);
        let frame = Matrix3::from_rows(&[n.transpose(), t1.transpose(), t2.transpose()]);
        let arm_a = ra * ifs.anchor_a[i];
        let arm_b = rb * ifs.anchor_b[i];
        let ea = [axa.column(1).into_owned(), axa.column(2).into_owned()];
        let eb = [axb.column(1).into_owned(), axb.column(2).into_owned()];
        let (oa, ob) = (b.angular_velocity[ia], b.angular_velocity[ib]);
        let terms = Terms {
            d0: frame * ((xb + arm_b) - (xa + arm_a)),
            d1: frame * (eb[0] - ea[0]),
            d2: frame * (eb[1] - ea[1]),
            w0: frame * (b.velocity[ib] + ob.cross(&arm_b) - b.velocity[ia] - oa.cross(&arm_a)),
            w1: frame * (ob.cross(&eb[0]) - oa.cross(&ea[0])),
            w2: frame * (ob.cross(&eb[1]) - oa.cross(&ea[1])),
        };
        Geometry {
            frame,
            terms,
            arm_a,
            arm_b,
            ea,
            eb,
        }
    }

    /// The force on block A and the torques on both blocks, in world axes,
    /// of springs that sum to `s`.
    #[inline]
    fn resultant(&self, s: &Sums) -> Out {
        // Back to world axes: rows of `frame` are (n, t1, t2).
        let to_world = self.frame.transpose();
        let (s0, s1, s2) = (to_world * s.s0, to_world * s.s1, to_world * s.s2);
        Out {
            force_a: s0,
            torque_a: self.arm_a.cross(&s0) + self.ea[0].cross(&s1) + self.ea[1].cross(&s2),
            torque_b: -(self.arm_b.cross(&s0) + self.eb[0].cross(&s1) + self.eb[1].cross(&s2)),
            strain: s.strain,
            dashpot: s.dashpot,
            changed: s.changed,
        }
    }
}

impl Stage for Bonds {
    fn name(&self) -> &'static str {
        "bonds"
    }

    /// The previous step's bond loads and poses (for the trapezoidal work).
    fn save(&self) -> Result<Vec<u8>, CheckpointError> {
        checkpoint::encode(&(
            &self.prev_force,
            &self.prev_torque,
            &self.prev_position,
            &self.prev_orientation,
            self.started,
        ))
    }

    fn restore(&mut self, state: &[u8]) -> Result<(), CheckpointError> {
        type Saved = (
            Vec<Vector3<f64>>,
            Vec<Vector3<f64>>,
            Vec<Vector3<f64>>,
            Vec<UnitQuaternion<f64>>,
            bool,
        );
        let (f, t, x, q, started): Saved = checkpoint::decode(state)?;
        for len in [f.len(), t.len(), x.len(), q.len()] {
            checkpoint::same_len("bond stage blocks", len, self.prev_force.len())?;
        }
        (self.prev_force, self.prev_torque) = (f, t);
        (self.prev_position, self.prev_orientation) = (x, q);
        self.started = started;
        Ok(())
    }

    fn run(&mut self, w: &mut StepContext<'_>) -> Result<(), StageError> {
        self.evaluate_springs(w);
        let (absorbed, input) = self.gather_onto_blocks(w);
        self.book_energies(w, absorbed, input);
        report_changes(w, &self.out);
        Ok(())
    }
}

/// Turns state changes into events and separations (serial; only interfaces
/// flagged by the parallel pass are visited).
fn report_changes(w: &mut StepContext<'_>, out: &[Out]) {
    let stride = w.topology.springs.stride;
    for (i, o) in out.iter().enumerate() {
        if !o.changed {
            continue;
        }
        for k in 0..w.topology.interfaces.spring_count[i] as usize {
            let s = i * stride + k;
            let (now, was) = (w.topology.springs.state[s], w.topology.springs.reported[s]);
            if now == was {
                continue;
            }
            w.topology.springs.reported[s] = now;
            let cause = match now {
                SpringState::Cracked => EventCause::Cracked,
                SpringState::Yielded => EventCause::Yielded,
                SpringState::Crushed => EventCause::Crushed,
                SpringState::Fractured => EventCause::Fractured,
                SpringState::Elastic => continue,
            };
            w.log.events.push(Event {
                time: w.clock.time,
                cause,
                interface: i as u32,
                spring: w.topology.interfaces.first_spring[i] + k as u32,
            });
            if now.is_removed() {
                remove_spring(w, i);
            }
        }
    }
}

/// Books a removed spring; separates the interface when it was the last.
pub fn remove_spring(w: &mut StepContext<'_>, i: usize) {
    w.log.counters.broken_springs += 1;
    w.changes.topology_changed = true;
    let alive = &mut w.topology.interfaces.alive[i];
    *alive = alive.saturating_sub(1);
    if *alive == 0 && w.topology.interfaces.active[i] {
        separate(w, i, EventCause::Separated);
    }
}

/// Deletes interface `i`: from now on its blocks meet only through contact.
pub fn separate(w: &mut StepContext<'_>, i: usize, cause: EventCause) {
    w.topology.interfaces.active[i] = false;
    w.log.counters.separations += 1;
    w.changes.topology_changed = true;
    w.changes.separated.push(i as u32);
    w.log.events.push(Event {
        time: w.clock.time,
        cause,
        interface: i as u32,
        spring: u32::MAX,
    });
}

/// Removes every remaining spring of interface `i` at once (blast `cut`/`remove`).
pub fn cut(w: &mut StepContext<'_>, i: usize) {
    if !w.topology.interfaces.active[i] {
        return;
    }
    let stride = w.topology.springs.stride;
    for k in 0..w.topology.interfaces.spring_count[i] as usize {
        let s = i * stride + k;
        if !w.topology.springs.state[s].is_removed() {
            w.ledger.released_strain +=
                stored_energy(&w.topology.springs.law[s], w.topology.springs.force[s]);
            w.topology.springs.state[s] = SpringState::Fractured;
            w.topology.springs.reported[s] = SpringState::Fractured;
            w.topology.springs.force[s] = [0.0; 3];
            w.log.counters.broken_springs += 1;
        }
    }
    w.topology.interfaces.alive[i] = 0;
    separate(w, i, EventCause::Removed);
}

/// Elastic energy a spring holds at force `f`, `½ fᵀ K₀⁻¹ f` (exact for the
/// linear springs of `spring_failure = false`), for the energy balance.
fn stored_energy(law: &SpringLaw, f: [f64; 3]) -> f64 {
    let (kn, ks) = law.initial_stiffness();
    if kn <= 0.0 || ks <= 0.0 {
        return 0.0;
    }
    0.5 * (f[0] * f[0] / kn + (f[1] * f[1] + f[2] * f[2]) / ks)
}

/// True when the law of a slot is a real spring (not padding).
pub fn is_spring(law: &SpringLaw) -> bool {
    !matches!(law, SpringLaw::Unused)
}

/// The springs of every interface; `[effects] spring_failure` chooses the
/// nonlinear laws, `[effects.damping] stiffness_proportional_s` the dashpots.
/// (The work of moving foundations is booked here too, from the spring forces.)
pub const EFFECT: crate::pipeline::registry::Effect = crate::pipeline::registry::Effect {
    id: crate::pipeline::registry::EffectId::Bonds,
    scene_key: "effects.spring_failure",
    energy: &[
        crate::pipeline::registry::EnergyLine::Springs,
        crate::pipeline::registry::EnergyLine::Damping,
        crate::pipeline::registry::EnergyLine::Input,
    ],
    build: build_effect,
};

fn build_effect(
    s: &mut crate::pipeline::registry::Setup<'_>,
) -> Result<Vec<crate::pipeline::registry::Placed>, crate::scene::SceneError> {
    let (n_ifaces, n_blocks) = (
        s.world.topology.interfaces.len(),
        s.world.bodies.blocks.len(),
    );
    let fx = &s.scene.effects;
    Ok(if n_ifaces > 0 {
        let stage = Bonds::new(!fx.spring_failure, fx.stiffness_damping, n_ifaces, n_blocks);
        vec![crate::pipeline::registry::Placed::new(
            crate::pipeline::registry::Slot::Force,
            stage,
        )]
    } else {
        Vec::new()
    })
}
