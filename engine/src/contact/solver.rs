//! The contact stage: broad phase, narrow phase, impulse solve and position
//! correction over a [`BlockSet`] (docs/contact-and-ground-motion.md).
//!
//! Call [`ContactSolver::step`] right after the second half-kick of velocity Verlet,
//! while `force`/`torque` still hold the forces of the step just finished (the next
//! step's first half-kick uses them). The solver works on the drift velocities
//! `w = v + ½Δt M⁻¹F` so that what it enforces is what the next drift does, and
//! writes back the real velocities. Like Rapier's pipeline it owns only scratch
//! memory, reused from step to step: in steady state it allocates nothing.

use nalgebra::{UnitQuaternion, Vector3};
use rayon::prelude::*;

use super::broad_phase::Aabb;
use super::ground::GroundPlane;
use super::impulse::{
    BodiesPtr, Constraint, IslandStats, Row, STATIC, SolverBody, correct_island, solve_island,
};
use super::narrow_phase::{BoxPose, MAX_POINTS, RawContact, cuboid_cuboid, cuboid_ground};
use super::pair_filter::PairFilter;
use super::params::ContactParams;
use super::verlet_list::VerletList;
use crate::model::BlockSet;

mod sleep;

/// Second index of a block–ground pair.
const GROUND: u32 = u32::MAX;

/// What one contact step did; energies in J, for the energy balance (`Energies`).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactStats {
    /// Contact points in the solve.
    pub contacts: usize,
    /// Contact points that were impacts (approach above the resting speed).
    pub impacts: usize,
    /// Groups of blocks in mutual contact, solved independently.
    pub islands: usize,
    /// Kinetic energy lost by normal restitution (`Energies::impact`).
    pub impact_loss: f64,
    /// Energy dissipated by Coulomb friction (`Energies::friction`).
    pub friction_loss: f64,
    /// Work done on the blocks by the moving ground and kinematic blocks through
    /// contact impulses (`Energies::input_work`).
    pub boundary_work: f64,
    /// Potential energy added by the position correction, estimated as the work
    /// against the present forces, `−Σ (F·δx + τ·δθ)`; small, booked for honesty.
    pub correction_work: f64,
    /// Islands whose sweeps reached `max_sweeps` before converging.
    pub cap_hits: u32,
    /// Most sweeps any island needed.
    pub max_sweeps: u32,
    /// Deepest penetration found before correction \[m\].
    pub max_penetration: f64,
    /// Steps in which contact detection ran, through the broad phase or its
    /// Verlet list (zero while nothing is free).
    pub broad_phase_runs: u64,
    /// Blocks asleep after the step.
    pub asleep: usize,
    /// Kinetic energy taken from blocks as they fall asleep (their last speeds
    /// below the sleep speed), booked with friction (`Energies::friction`).
    #[serde(default)]
    pub sleep_loss: f64,
}

impl ContactStats {
    /// Adds `other` into `self` (totals over several steps; maxima stay maxima).
    pub fn accumulate(&mut self, other: &ContactStats) {
        self.contacts += other.contacts;
        self.impacts += other.impacts;
        self.islands += other.islands;
        self.impact_loss += other.impact_loss;
        self.friction_loss += other.friction_loss;
        self.boundary_work += other.boundary_work;
        self.correction_work += other.correction_work;
        self.cap_hits += other.cap_hits;
        self.max_sweeps = self.max_sweeps.max(other.max_sweeps);
        self.max_penetration = self.max_penetration.max(other.max_penetration);
        self.broad_phase_runs += other.broad_phase_runs;
        self.asleep = other.asleep;
        self.sleep_loss += other.sleep_loss;
    }
}

/// Last step's impulses of resting contacts, by pair key. A contact is recognised by
/// its point in body 2's frame, not by parry's feature ids, which flicker between
/// vertex and edge ids when faces are aligned.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
struct WarmCache {
    keys: Vec<u64>,
    local2: Vec<Vector3<f64>>,
    normal: Vec<f64>,
    tangent: Vec<Vector3<f64>>,
}

impl WarmCache {
    fn clear(&mut self) {
        self.keys.clear();
        self.local2.clear();
        self.normal.clear();
        self.tangent.clear();
    }

    /// The cached contact of pair `key` nearest to `local2`, within `tolerance`.
    fn find(&self, key: u64, local2: &Vector3<f64>, tolerance: f64) -> Option<usize> {
        let mut k = self.keys.partition_point(|&x| x < key);
        let mut best = (tolerance * tolerance, None);
        while k < self.keys.len() && self.keys[k] == key {
            let d = (self.local2[k] - local2).norm_squared();
            if d < best.0 {
                best = (d, Some(k));
            }
            k += 1;
        }
        best.1
    }
}

/// Wall time spent in each phase of [`ContactSolver::step`] so far \[s\]: bounds and
/// broad phase, narrow phase, islands, constraint set-up, solve, write-back.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    pub broad: f64,
    pub narrow: f64,
    pub islands: f64,
    pub build: f64,
    pub solve: f64,
    pub write_back: f64,
}

impl PhaseTimes {
    /// The phases with their names, in the order a step runs them (the
    /// write-back includes the sleep update and the warm-start cache).
    pub fn named(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("broad phase", self.broad),
            ("narrow phase", self.narrow),
            ("islands", self.islands),
            ("constraints", self.build),
            ("solve", self.solve),
            ("write-back", self.write_back),
        ]
    }
}

/// Contact detection and impact resolution between free blocks and the ground.
#[derive(Debug, Default)]
pub struct ContactSolver {
    pub params: ContactParams,
    /// Accumulated wall time per phase, for profiling.
    pub times: PhaseTimes,
    candidates: VerletList,
    aabbs: Vec<Aabb>,
    margins: Vec<f64>,
    pairs: Vec<(u32, u32)>,
    raw: Vec<RawContact>,
    raw_count: Vec<u8>,
    body_of_block: Vec<u32>,
    bodies: Vec<SolverBody>,
    /// Blocks still tied to a neighbour by springs: never moved by the position
    /// correction (a stiff spring would turn the shift into strain energy).
    held: Vec<bool>,
    parent: Vec<u32>,
    island_of_body: Vec<u32>,
    island_pair_start: Vec<u32>,
    pair_order: Vec<u32>,
    constraints: Vec<Constraint>,
    pair_constraints: Vec<(u32, u32)>,
    island_start: Vec<u32>,
    order: Vec<u32>,
    island_stats: Vec<IslandStats>,
    cache: WarmCache,
    next_cache: WarmCache,
    /// Sleeping debris, and how long each block has been still [s].
    asleep: Vec<bool>,
    still: Vec<f64>,
    /// Force and torque on each sleeper when it fell asleep.
    sleep_load: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Sleeping groups: each sleeper's group label, and the labels' union–find.
    groups: sleep::Groups,
    island_still: Vec<f64>,
    /// Blocks to wake with their whole group (scratch).
    waking: Vec<u32>,
    /// Ground velocity at the last step, to see the ground accelerate.
    ground_velocity: Option<Vector3<f64>>,
}

/// What the solver carries from one step to the next, for a checkpoint: the
/// Verlet list with its reference poses, the warm-start impulses, the sleep
/// state and the last ground velocity. Everything else is scratch that each
/// step rebuilds (or, like `body_of_block`, leaves as a fresh solver has it).
#[derive(serde::Serialize, serde::Deserialize)]
pub struct SolverState {
    candidates: VerletList,
    cache: WarmCache,
    asleep: Vec<bool>,
    still: Vec<f64>,
    sleep_load: Vec<(Vector3<f64>, Vector3<f64>)>,
    groups: sleep::Groups,
    ground_velocity: Option<Vector3<f64>>,
}

impl ContactSolver {
    /// A copy of the state carried between steps.
    pub fn state(&self) -> SolverState {
        SolverState {
            candidates: self.candidates.clone(),
            cache: self.cache.clone(),
            asleep: self.asleep.clone(),
            still: self.still.clone(),
            sleep_load: self.sleep_load.clone(),
            groups: self.groups.clone(),
            ground_velocity: self.ground_velocity,
        }
    }

    /// Continues from `state`, as if the steps that made it had run here.
    pub fn restore(&mut self, state: SolverState) {
        self.candidates = state.candidates;
        self.cache = state.cache;
        self.asleep = state.asleep;
        self.still = state.still;
        self.sleep_load = state.sleep_load;
        self.groups = state.groups;
        self.ground_velocity = state.ground_velocity;
    }
}

fn pair_key(p: (u32, u32)) -> u64 {
    ((p.0 as u64) << 32) | p.1 as u64
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let g = parent[parent[i as usize] as usize];
        parent[i as usize] = g;
        i = g;
    }
    i
}

/// Two unit tangents completing `n` to an orthonormal basis.
fn tangents(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if n.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = n.cross(&a).normalize();
    (t1, n.cross(&t1))
}

impl ContactSolver {
    pub fn new(params: ContactParams) -> Self {
        ContactSolver {
            params,
            ..Default::default()
        }
    }

    /// One contact step at the end of a time step of length `dt` (see module docs).
    /// Does nothing while `filter` says no interface has separated yet.
    pub fn step(
        &mut self,
        blocks: &mut BlockSet,
        filter: &PairFilter,
        ground: &GroundPlane,
        dt: f64,
    ) -> ContactStats {
        let mut stats = ContactStats::default();
        if !filter.is_active() || blocks.is_empty() {
            return stats;
        }
        stats.broad_phase_runs = 1;
        let n = blocks.len();
        let mut clock = std::time::Instant::now();
        let mut lap = |slot: &mut f64| {
            let now = std::time::Instant::now();
            *slot += (now - clock).as_secs_f64();
            clock = now;
        };
        self.asleep.resize(n, false);
        self.still.resize(n, 0.0);
        self.sleep_load
            .resize(n, (Vector3::zeros(), Vector3::zeros()));
        self.groups.resize(n);
        self.held.clear();
        self.held.extend((0..n).map(|i| filter.has_bonds(i)));
        self.wake_disturbed(blocks, filter, dt);
        self.wake_on_shaking(ground);
        self.wake_groups();
        self.bounds(blocks, filter, dt);
        lap(&mut self.times.broad);
        self.detect(blocks, filter, ground, dt);
        if self.wake_hit(blocks, dt) {
            // The woken groups' contacts with each other and the ground, left
            // out while they slept, are found again before the solve.
            self.wake_groups();
            self.detect(blocks, filter, ground, dt);
        }
        // `detect` books its own phases.
        lap(&mut 0.0);
        self.make_islands(blocks);
        lap(&mut self.times.islands);
        self.build_constraints(blocks, ground, dt, &mut stats);
        lap(&mut self.times.build);
        self.solve(&mut stats);
        lap(&mut self.times.solve);
        self.write_back(blocks, &mut stats);
        self.update_sleep(blocks, dt, &mut stats);
        self.store_cache();
        lap(&mut self.times.write_back);
        stats
    }

    /// Candidate pairs and their contact points: the broad phase (through the
    /// Verlet list), then block–ground candidates, in one sorted list, and the
    /// narrow phase over them. Pairs of blocks that cannot move (asleep or
    /// kinematic) are never candidates.
    fn detect(&mut self, blocks: &BlockSet, filter: &PairFilter, ground: &GroundPlane, dt: f64) {
        let start = std::time::Instant::now();
        let p = self.params;
        let kin = &blocks.kinematic;
        let asleep = &self.asleep;
        let frozen = |i: usize| kin[i] || asleep[i];
        self.candidates.find_pairs(
            blocks,
            &self.aabbs,
            &self.margins,
            p.skin,
            |i| !filter.is_removed(i),
            |i, j| !(frozen(i) && frozen(j)) && filter.may_touch(i, j),
            &mut self.pairs,
        );
        let ground_reach = ground.height + p.margin + ground.velocity.z.abs() * dt;
        for i in 0..blocks.len() {
            if !frozen(i) && !filter.is_removed(i) && self.aabbs[i].min.z <= ground_reach {
                self.pairs.push((i as u32, GROUND));
            }
        }
        self.pairs.sort_unstable();
        let narrow = std::time::Instant::now();
        self.times.broad += (narrow - start).as_secs_f64();
        self.narrow_phase(blocks, ground, dt);
        self.times.narrow += narrow.elapsed().as_secs_f64();
    }

    /// World AABBs grown by the distance each block can travel in a step.
    fn bounds(&mut self, blocks: &BlockSet, filter: &PairFilter, dt: f64) {
        let n = blocks.len();
        self.aabbs.resize(
            n,
            Aabb {
                min: Vector3::zeros(),
                max: Vector3::zeros(),
            },
        );
        self.margins.resize(n, 0.0);
        let half_margin = 0.5 * self.params.margin;
        let work = |i: usize| -> (Aabb, f64) {
            if filter.is_removed(i) {
                let z = Vector3::zeros();
                return (Aabb { min: z, max: z }, 0.0);
            }
            let r = &blocks.rotation[i];
            let h = &blocks.half_extents[i];
            let half = r.abs() * h;
            let kick = 0.5 * dt * blocks.inv_mass[i];
            let v = blocks.velocity[i] + blocks.force[i] * kick;
            let w = blocks.angular_velocity[i];
            let travel = (v.norm() + w.norm() * h.norm()) * dt;
            let grow = half + Vector3::repeat(travel + half_margin);
            let c = blocks.position[i];
            (
                Aabb {
                    min: c - grow,
                    max: c + grow,
                },
                travel,
            )
        };
        if n >= 2048 {
            self.aabbs
                .par_iter_mut()
                .zip(self.margins.par_iter_mut())
                .enumerate()
                .for_each(|(i, (a, m))| (*a, *m) = work(i));
        } else {
            for i in 0..n {
                (self.aabbs[i], self.margins[i]) = work(i);
            }
        }
    }

    fn narrow_phase(&mut self, blocks: &BlockSet, ground: &GroundPlane, dt: f64) {
        let np = self.pairs.len();
        self.raw.resize(np * MAX_POINTS, RawContact::default());
        self.raw_count.resize(np, 0);
        let margin = self.params.margin;
        let margins = &self.margins;
        let pose = |i: usize| BoxPose {
            centre: &blocks.position[i],
            orientation: &blocks.orientation[i],
            rotation: &blocks.rotation[i],
            half_extents: &blocks.half_extents[i],
        };
        let work = |(&(i, j), (out, count)): (&(u32, u32), (&mut [RawContact], &mut u8))| {
            let out: &mut [RawContact; MAX_POINTS] = out.try_into().expect("slot of MAX_POINTS");
            let (i, j) = (i as usize, j as usize);
            *count = if j == GROUND as usize {
                let reach = margin + margins[i] + ground.velocity.z.abs() * dt;
                cuboid_ground(&pose(i), ground.height, reach, out)
            } else {
                let reach = margin + margins[i] + margins[j];
                cuboid_cuboid(&pose(i), &pose(j), reach, out)
            } as u8;
        };
        if np >= 256 {
            self.pairs
                .par_iter()
                .zip(
                    self.raw
                        .par_chunks_mut(MAX_POINTS)
                        .zip(self.raw_count.par_iter_mut()),
                )
                .with_min_len(64)
                .for_each(work);
        } else {
            self.pairs
                .iter()
                .zip(
                    self.raw
                        .chunks_mut(MAX_POINTS)
                        .zip(self.raw_count.iter_mut()),
                )
                .for_each(work);
        }
    }

    /// Solver bodies for the dynamic blocks in contact, grouped into islands of blocks
    /// touching each other (the ground and kinematic blocks do not join islands).
    fn make_islands(&mut self, blocks: &BlockSet) {
        let n = blocks.len();
        for b in &self.bodies {
            self.body_of_block[b.block as usize] = STATIC;
        }
        self.body_of_block.resize(n, STATIC);
        self.bodies.clear();
        self.parent.clear();
        let asleep = &self.asleep;
        let dynamic = |i: u32| i != GROUND && !blocks.kinematic[i as usize] && !asleep[i as usize];
        for (k, &(i, j)) in self.pairs.iter().enumerate() {
            if self.raw_count[k] == 0 {
                continue;
            }
            let mut ids = [STATIC; 2];
            for (s, b) in [i, j].into_iter().enumerate() {
                if dynamic(b) {
                    let slot = &mut self.body_of_block[b as usize];
                    if *slot == STATIC {
                        *slot = self.bodies.len() as u32;
                        self.bodies.push(SolverBody {
                            block: b,
                            ..Default::default()
                        });
                        self.parent.push(*slot);
                    }
                    ids[s] = *slot;
                }
            }
            if ids[0] != STATIC && ids[1] != STATIC {
                let (a, b) = (
                    find(&mut self.parent, ids[0]),
                    find(&mut self.parent, ids[1]),
                );
                if a != b {
                    self.parent[a.max(b) as usize] = a.min(b);
                }
            }
        }
        // Island index per body: numbered by first appearance of their root.
        let nb = self.bodies.len();
        self.island_of_body.clear();
        self.island_of_body.resize(nb, STATIC);
        let mut islands = 0u32;
        for b in 0..nb as u32 {
            let r = find(&mut self.parent, b);
            if self.island_of_body[r as usize] == STATIC {
                self.island_of_body[r as usize] = islands;
                islands += 1;
            }
            self.island_of_body[b as usize] = self.island_of_body[r as usize];
        }
        // Pairs with points, counting-sorted by island.
        self.island_pair_start.clear();
        self.island_pair_start.resize(islands as usize + 1, 0);
        let island_of_pair = |k: usize, s: &Self| -> u32 {
            let (i, j) = s.pairs[k];
            let b = if dynamic(i) { i } else { j };
            s.island_of_body[s.body_of_block[b as usize] as usize]
        };
        for k in 0..self.pairs.len() {
            if self.raw_count[k] > 0 {
                let isl = island_of_pair(k, self);
                self.island_pair_start[isl as usize + 1] += 1;
            }
        }
        for s in 0..islands as usize {
            self.island_pair_start[s + 1] += self.island_pair_start[s];
        }
        let total = self.island_pair_start[islands as usize] as usize;
        self.pair_order.clear();
        self.pair_order.resize(total, 0);
        for k in 0..self.pairs.len() {
            if self.raw_count[k] > 0 {
                let isl = island_of_pair(k, self) as usize;
                let at = &mut self.island_pair_start[isl];
                self.pair_order[*at as usize] = k as u32;
                *at += 1;
            }
        }
        for s in (1..=islands as usize).rev() {
            self.island_pair_start[s] = self.island_pair_start[s - 1];
        }
        self.island_pair_start[0] = 0;
    }

    fn build_constraints(
        &mut self,
        blocks: &BlockSet,
        ground: &GroundPlane,
        dt: f64,
        stats: &mut ContactStats,
    ) {
        let p = self.params;
        // Drift velocities and frozen inertia of the solver bodies.
        let half = 0.5 * dt;
        for b in &mut self.bodies {
            let i = b.block as usize;
            let inv_inertia = blocks.inv_inertia_world(i);
            b.inv_mass = blocks.inv_mass[i];
            b.inv_inertia = inv_inertia;
            b.kick_v = blocks.force[i] * (half * b.inv_mass);
            b.kick_w = inv_inertia * (blocks.torque[i] * half);
            b.v = blocks.velocity[i] + b.kick_v;
            b.w = blocks.angular_velocity[i] + b.kick_w;
            b.angular_impulse = Vector3::zeros();
            b.dx = Vector3::zeros();
            b.dtheta = Vector3::zeros();
        }

        self.constraints.clear();
        self.pair_constraints.clear();
        self.pair_constraints.resize(self.pairs.len(), (0, 0));
        self.island_start.clear();
        let islands = self.island_pair_start.len() - 1;
        for isl in 0..islands {
            self.island_start.push(self.constraints.len() as u32);
            let (a, b) = (
                self.island_pair_start[isl] as usize,
                self.island_pair_start[isl + 1] as usize,
            );
            for o in a..b {
                let k = self.pair_order[o] as usize;
                let first = self.constraints.len() as u32;
                self.pair_constraints_for(k, blocks, ground, dt, &p, stats);
                self.pair_constraints[k] = (first, self.constraints.len() as u32);
            }
        }
        self.island_start.push(self.constraints.len() as u32);
        stats.contacts = self.constraints.len();
        stats.islands = islands;
    }

    /// The constraints of pair `k`'s contact points: Jacobian rows, starting
    /// velocities and each point's target (impact, speculative or resting).
    fn pair_constraints_for(
        &mut self,
        k: usize,
        blocks: &BlockSet,
        ground: &GroundPlane,
        dt: f64,
        p: &ContactParams,
        stats: &mut ContactStats,
    ) {
        let (i, j) = self.pairs[k];
        let key = pair_key((i, j));
        let on_ground = j == GROUND;
        // Body 1 is the ground in a block–ground pair; body 2 the block.
        let (blk1, blk2) = if on_ground {
            (None, i as usize)
        } else {
            (Some(i as usize), j as usize)
        };
        let b1 = blk1.map_or(STATIC, |b| self.body_of_block[b]);
        let b2 = self.body_of_block[blk2];
        let friction = if on_ground {
            p.ground_friction
        } else {
            p.friction
        };
        let thinnest = blocks.half_extents[blk2]
            .min()
            .min(blk1.map_or(f64::INFINITY, |b| blocks.half_extents[b].min()));
        let allowed = p.max_penetration_fraction * thinnest;
        let held = self.held[blk2] || blk1.is_some_and(|b| self.held[b]);
        let zero = Vector3::zeros();

        for rc in &self.raw[k * MAX_POINTS..k * MAX_POINTS + self.raw_count[k] as usize] {
            stats.max_penetration = stats.max_penetration.max(-rc.gap);
            let (t1, t2) = tangents(&rc.normal);
            // Arms, static velocities, inverse masses/inertias, half-kicks.
            let side = |blk: Option<usize>, body: u32| match blk {
                None => (zero, ground.velocity, None),
                Some(b) => {
                    let r = rc.point - blocks.position[b];
                    if body == STATIC && self.asleep[b] {
                        // A sleeper's velocity holds only the half-kicks that
                        // cancel over the next step: it does not drift.
                        (r, zero, None)
                    } else if body == STATIC {
                        (r, blocks.point_velocity(b, &rc.point), None)
                    } else {
                        (r, zero, Some(&self.bodies[body as usize]))
                    }
                }
            };
            let (r1, vs1, sb1) = side(blk1, b1);
            let (r2, vs2, sb2) = side(Some(blk2), b2);
            let rows = jacobian_rows([rc.normal, t1, t2], (r1, vs1, sb1), (r2, vs2, sb2));
            let mut c = Constraint {
                b1,
                b2,
                rows,
                friction,
                gap: rc.gap,
                local2: blocks.rotation[blk2].transpose() * r2,
                ..Default::default()
            };
            start_velocities(&mut c, sb1, sb2);
            let target = Target { dt, allowed, held };
            match target.set(&mut c, p) {
                Approach::Later => continue,
                Approach::Impact => stats.impacts += 1,
                Approach::Resting => {
                    if p.warm_start > 0.0 {
                        let tolerance = 0.1 * blocks.half_extents[blk2].min();
                        if let Some(w) = self.cache.find(key, &c.local2, tolerance) {
                            let s = p.warm_start;
                            c.rows[0].impulse = s * self.cache.normal[w];
                            c.rows[1].impulse = s * self.cache.tangent[w].dot(&t1);
                            c.rows[2].impulse = s * self.cache.tangent[w].dot(&t2);
                        }
                    }
                }
                Approach::Speculative => {}
            }
            self.constraints.push(c);
        }
    }

    fn solve(&mut self, stats: &mut ContactStats) {
        let islands = self.island_start.len() - 1;
        self.order.clear();
        for isl in 0..islands {
            let (a, b) = (self.island_start[isl], self.island_start[isl + 1]);
            self.order.extend(0..b - a);
        }
        self.island_stats.clear();
        self.island_stats.resize(islands, IslandStats::default());
        let bodies = BodiesPtr(self.bodies.as_mut_ptr());
        let cs = ConstraintsPtr(self.constraints.as_mut_ptr());
        let ord = OrderPtr(self.order.as_mut_ptr());
        let starts = &self.island_start;
        let p = self.params;
        let work = |(isl, st): (usize, &mut IslandStats)| {
            let (a, b) = (starts[isl] as usize, starts[isl + 1] as usize);
            // SAFETY: island ranges of constraints and order are disjoint, and so are
            // the bodies they refer to.
            let (cs, ord) = unsafe {
                (
                    std::slice::from_raw_parts_mut(cs.ptr().add(a), b - a),
                    std::slice::from_raw_parts_mut(ord.ptr().add(a), b - a),
                )
            };
            *st = solve_island(bodies, cs, ord, &p);
            correct_island(bodies, cs, ord, &p);
        };
        if self.constraints.len() >= 512 && islands > 1 {
            self.island_stats
                .par_iter_mut()
                .enumerate()
                .with_min_len(8)
                .for_each(work);
        } else {
            self.island_stats.iter_mut().enumerate().for_each(work);
        }
        // Summed in island order, so the totals do not depend on thread timing.
        for st in &self.island_stats {
            stats.impact_loss += st.impact_loss;
            stats.friction_loss += st.friction_loss;
            stats.boundary_work += st.boundary_work;
            stats.cap_hits += st.cap_hit as u32;
            stats.max_sweeps = stats.max_sweeps.max(st.sweeps);
        }
    }

    fn write_back(&mut self, blocks: &mut BlockSet, stats: &mut ContactStats) {
        for b in &self.bodies {
            let i = b.block as usize;
            blocks.velocity[i] = b.v - b.kick_v;
            blocks.angular_momentum[i] += b.angular_impulse;
            if b.dx != Vector3::zeros() || b.dtheta != Vector3::zeros() {
                stats.correction_work -=
                    blocks.force[i].dot(&b.dx) + blocks.torque[i].dot(&b.dtheta);
                blocks.position[i] += b.dx;
                let q = UnitQuaternion::from_scaled_axis(b.dtheta) * blocks.orientation[i];
                blocks.orientation[i] = q;
                blocks.rotation[i] = q.to_rotation_matrix().into_inner();
            }
            blocks.refresh_angular_velocity(i);
        }
    }

    /// Keeps the impulses of resting contacts for the next step's warm start.
    fn store_cache(&mut self) {
        self.next_cache.clear();
        for (k, &(a, b)) in self.pair_constraints.iter().enumerate() {
            let key = pair_key(self.pairs[k]);
            for c in &self.constraints[a as usize..b as usize] {
                if c.impact || c.rows[0].impulse <= 0.0 {
                    continue;
                }
                self.next_cache.keys.push(key);
                self.next_cache.local2.push(c.local2);
                self.next_cache.normal.push(c.rows[0].impulse);
                self.next_cache
                    .tangent
                    .push(c.rows[1].dir * c.rows[1].impulse + c.rows[2].dir * c.rows[2].impulse);
            }
        }
        std::mem::swap(&mut self.cache, &mut self.next_cache);
    }
}

/// One side of a contact point: arm from the block centre, the velocity of a
/// static side, and the solver body of a dynamic one.
type Side<'a> = (Vector3<f64>, Vector3<f64>, Option<&'a SolverBody>);

/// The normal and two tangent rows of a contact point between two sides.
fn jacobian_rows(dirs: [Vector3<f64>; 3], one: Side<'_>, two: Side<'_>) -> [Row; 3] {
    let zero = Vector3::zeros();
    let ((r1, vs1, sb1), (r2, vs2, sb2)) = (one, two);
    let mut rows = [Row::default(); 3];
    for (row, d) in rows.iter_mut().zip(dirs) {
        let ang1 = r1.cross(&d);
        let ang2 = r2.cross(&d);
        let (iang1, m1, off1) = sb1.map_or((zero, 0.0, 0.0), |b| {
            (
                b.inv_inertia * ang1,
                b.inv_mass,
                d.dot(&b.kick_v) + ang1.dot(&b.kick_w),
            )
        });
        let (iang2, m2, off2) = sb2.map_or((zero, 0.0, 0.0), |b| {
            (
                b.inv_inertia * ang2,
                b.inv_mass,
                d.dot(&b.kick_v) + ang2.dot(&b.kick_w),
            )
        });
        let kk = m1 + m2 + ang1.dot(&iang1) + ang2.dot(&iang2);
        *row = Row {
            dir: d,
            ang1,
            ang2,
            iang1,
            iang2,
            k: kk,
            inv_k: if kk > 0.0 { 1.0 / kk } else { 0.0 },
            impulse: 0.0,
            stat: d.dot(&(vs2 - vs1)),
            offset: off2 - off1,
            u_start: 0.0,
        };
    }
    rows
}

/// Relative velocity along each row at the start of the solve.
fn start_velocities(c: &mut Constraint, sb1: Option<&SolverBody>, sb2: Option<&SolverBody>) {
    for r in &mut c.rows {
        let mut u = r.stat;
        if let Some(b) = sb2 {
            u += r.dir.dot(&b.v) + r.ang2.dot(&b.w);
        }
        if let Some(b) = sb1 {
            u -= r.dir.dot(&b.v) + r.ang1.dot(&b.w);
        }
        r.u_start = u;
    }
}

/// What a contact point's approach calls for.
enum Approach {
    /// Touches next step at a shallow depth: left to that step.
    Later,
    /// An impact now.
    Impact,
    /// Open and closing slowly: may close the gap, not pass it.
    Speculative,
    /// In contact at rest: hold, correct the depth, warm-start.
    Resting,
}

/// The step's figures a contact point's target depends on.
struct Target {
    dt: f64,
    /// Deepest penetration a step may leave \[m\].
    allowed: f64,
    /// One of the blocks is held by its springs (no depth correction).
    held: bool,
}

impl Target {
    /// Sets the target normal velocity (and depth correction) of `c`.
    fn set(&self, c: &mut Constraint, p: &ContactParams) -> Approach {
        let u0 = c.rows[0].u_start;
        let approach = (-u0).max(0.0);
        c.approach = approach;
        let gap = c.gap;
        if approach > p.resting_speed {
            let e = p.restitution.coefficient(approach);
            let predicted = approach * self.dt - gap;
            if gap <= 0.0 {
                // Impact found after it happened: Newton restitution on the
                // pre-impact approach speed, and the correction reflects the
                // penetration, putting the block where the bounce would have.
                c.impact = true;
                c.target = e * approach;
                if !self.held {
                    c.depth_target = (1.0 + e) * (-gap);
                }
            } else if predicted > self.allowed {
                // Fast approach that would pass too deep: the impact happens now,
                // a little early, rather than tunnelling.
                c.impact = true;
                c.target = e * approach;
            } else {
                // Touches next step at a shallow depth: left to that step, so the
                // impact keeps its speed.
                return Approach::Later;
            }
            Approach::Impact
        } else if gap > 0.0 {
            c.target = -gap / self.dt;
            Approach::Speculative
        } else {
            c.target = 0.0;
            if !self.held {
                c.depth_target = p.correction * (-gap - p.slop).max(0.0);
            }
            Approach::Resting
        }
    }
}

#[derive(Clone, Copy)]
struct ConstraintsPtr(*mut Constraint);
// SAFETY: islands use disjoint ranges.
unsafe impl Send for ConstraintsPtr {}
unsafe impl Sync for ConstraintsPtr {}

impl ConstraintsPtr {
    // A method, so closures capture the whole (Send) wrapper, not the raw field.
    fn ptr(self) -> *mut Constraint {
        self.0
    }
}

#[derive(Clone, Copy)]
struct OrderPtr(*mut u32);
// SAFETY: islands use disjoint ranges.
unsafe impl Send for OrderPtr {}
unsafe impl Sync for OrderPtr {}

impl OrderPtr {
    fn ptr(self) -> *mut u32 {
        self.0
    }
}
