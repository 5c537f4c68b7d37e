//! Sleeping debris (docs/contact-and-ground-motion.md): an island of blocks in
//! contact whose every block has stayed slower than the sleep speed for the
//! sleep time falls asleep; sleepers are left out of detection and the solve
//! and held exactly in place. Sleepers that touched when they fell asleep form
//! one group, and a group wakes whole — as Rapier wakes a whole island — when a
//! block approaches one of its members fast, a new force or a velocity change
//! acts on one, or the ground moves: a block resting on a woken one is never
//! left hanging in the air.

use super::{ContactSolver, ContactStats, GROUND, STATIC};
use crate::contact::GroundPlane;
use crate::contact::PairFilter;
use crate::contact::narrow_phase::MAX_POINTS;
use crate::model::BlockSet;

/// Label meaning "none" in the scratch of [`Groups`].
const NONE: u32 = u32::MAX;

/// Sleeping groups: a label per block (meaningful while it sleeps) and a
/// union–find over the labels, so that groups merge when an island falls
/// asleep against sleepers of older groups.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub(super) struct Groups {
    label: Vec<u32>,
    parent: Vec<u32>,
    /// Scratch: the roots to wake, and each island's new label.
    #[serde(skip)]
    marked: Vec<bool>,
    #[serde(skip)]
    island_label: Vec<u32>,
}

impl Groups {
    pub(super) fn resize(&mut self, n: usize) {
        self.label.resize(n, 0);
    }

    fn root(&mut self, mut l: u32) -> u32 {
        while self.parent[l as usize] != l {
            let g = self.parent[self.parent[l as usize] as usize];
            self.parent[l as usize] = g;
            l = g;
        }
        l
    }

    fn new_group(&mut self) -> u32 {
        let l = self.parent.len() as u32;
        self.parent.push(l);
        l
    }

    fn join(&mut self, a: u32, b: u32) {
        let (a, b) = (self.root(a), self.root(b));
        if a != b {
            self.parent[a.max(b) as usize] = a.min(b);
        }
    }

    /// Renumbers the groups densely once their labels outnumber the blocks,
    /// so the union–find stays as small as the model.
    fn compact(&mut self, asleep: &[bool]) {
        if self.parent.len() <= 2 * asleep.len() + 64 {
            return;
        }
        let mut new_of_root = vec![NONE; self.parent.len()];
        let mut count = 0u32;
        let sleepers = asleep.iter().enumerate().filter(|(_, a)| **a);
        for i in sleepers.map(|(i, _)| i) {
            let r = self.root(self.label[i]) as usize;
            if new_of_root[r] == NONE {
                new_of_root[r] = count;
                count += 1;
            }
            self.label[i] = new_of_root[r];
        }
        self.parent.clear();
        self.parent.extend(0..count);
    }
}

impl ContactSolver {
    /// Whether block `i` sleeps.
    pub fn is_asleep(&self, i: usize) -> bool {
        self.asleep.get(i).copied().unwrap_or(false)
    }

    /// Marks for waking the sleepers that something disturbed: a velocity change
    /// (an event, a blast), a force or torque other than the one they fell asleep
    /// under (a load, gravity changed) large enough to bring them to the sleep
    /// speed within the sleep time, removal, or springs (a restored state from
    /// before a bonded block could no longer sleep). Undisturbed, a sleeper's
    /// velocity here is exactly the half-kick `½Δt F/m`.
    pub(super) fn wake_disturbed(&mut self, blocks: &BlockSet, filter: &PairFilter, dt: f64) {
        if !self.params.sleep {
            self.asleep.iter_mut().for_each(|a| *a = false);
            return;
        }
        let limit = self.params.sleep_speed;
        let horizon = self.params.sleep_time.max(dt);
        for i in 0..blocks.len() {
            if !self.asleep[i] {
                continue;
            }
            let inv_inertia = blocks.inv_inertia_world(i);
            let kick = blocks.force[i] * (0.5 * dt * blocks.inv_mass[i]);
            let spin = blocks.angular_velocity[i] - inv_inertia * (blocks.torque[i] * (0.5 * dt));
            let reach = blocks.half_extents[i].norm();
            let (f0, t0) = self.sleep_load[i];
            let pushed = (blocks.force[i] - f0).norm() * blocks.inv_mass[i] * horizon;
            let turned = (inv_inertia * (blocks.torque[i] - t0)).norm() * reach * horizon;
            if filter.is_removed(i)
                || self.held[i]
                || (blocks.velocity[i] - kick).norm() > limit
                || spin.norm() * reach > limit
                || pushed.max(turned) > limit
            {
                self.waking.push(i as u32);
            }
        }
    }

    /// Wakes every sleeper while the ground moves (faster than the sleep speed) or
    /// its velocity changes by more than a tenth of it in a step: a sleeper is
    /// held fixed in space, and a block resting on a moving ground (or on blocks
    /// that rest on it) does not stay put, it is carried, or it slides, rocks and
    /// overturns. Still-time counts restart, so nothing falls asleep while the
    /// ground shakes.
    pub(super) fn wake_on_shaking(&mut self, ground: &GroundPlane) {
        let previous = self.ground_velocity.replace(ground.velocity);
        if !self.params.sleep {
            return;
        }
        let limit = self.params.sleep_speed;
        let change = previous.map_or(0.0, |v| (ground.velocity - v).norm());
        if ground.velocity.norm() > limit || change > 0.1 * limit {
            self.asleep.iter_mut().for_each(|a| *a = false);
            self.still.iter_mut().for_each(|s| *s = 0.0);
        }
    }

    /// Marks for waking a sleeper that a moving block approaches faster than five
    /// times the sleep speed; slower contacts see it as fixed, so debris settling
    /// onto a sleeping pile does not wake the pile. Returns whether any was marked.
    pub(super) fn wake_hit(&mut self, blocks: &BlockSet, dt: f64) -> bool {
        let limit = 5.0 * self.params.sleep_speed;
        let before = self.waking.len();
        for (k, &(i, j)) in self.pairs.iter().enumerate() {
            let count = self.raw_count[k] as usize;
            if count == 0 || j == GROUND {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let (sleeper, mover, sign) = match (self.asleep[i], self.asleep[j]) {
                (true, false) => (i, j, 1.0),
                (false, true) => (j, i, -1.0),
                _ => continue,
            };
            if blocks.kinematic[mover] {
                continue;
            }
            let v =
                blocks.velocity[mover] + blocks.force[mover] * (0.5 * dt * blocks.inv_mass[mover]);
            let w = blocks.angular_velocity[mover];
            let hit = self.raw[k * MAX_POINTS..k * MAX_POINTS + count]
                .iter()
                .any(|c| {
                    let u = v + w.cross(&(c.point - blocks.position[mover]));
                    // Normal from body 1 (i) to body 2 (j): the mover approaches when it
                    // moves against the normal if it is body 2, along it if body 1.
                    sign * c.normal.dot(&u) < -limit
                });
            if hit {
                self.waking.push(sleeper as u32);
            }
        }
        self.waking.len() > before
    }

    /// Wakes the groups of the blocks marked for waking, every member with its
    /// still time restarted.
    pub(super) fn wake_groups(&mut self) {
        if self.waking.is_empty() {
            return;
        }
        let g = &mut self.groups;
        g.marked.clear();
        g.marked.resize(g.parent.len(), false);
        for &i in &self.waking {
            if self.asleep[i as usize] {
                let r = g.root(g.label[i as usize]);
                g.marked[r as usize] = true;
            }
        }
        self.waking.clear();
        for i in 0..self.asleep.len() {
            if self.asleep[i] {
                let r = g.root(g.label[i]);
                if g.marked[r as usize] {
                    self.asleep[i] = false;
                    self.still[i] = 0.0;
                }
            }
        }
    }

    /// Counts how long each block has been still (its fastest point slower than
    /// the sleep speed); an island whose blocks have all been still for
    /// `sleep_time` falls asleep, as one group with the sleepers it touches. A
    /// block still tied by springs is never still: its springs carry load, and
    /// holding it would hide the structure's motion and its failure. Sleepers get
    /// the velocity that the next half-kick cancels, so they do not drift: at rest
    /// they stay exactly put. The kinetic energy that takes from a block falling
    /// asleep is booked in `sleep_loss`.
    pub(super) fn update_sleep(
        &mut self,
        blocks: &mut BlockSet,
        dt: f64,
        stats: &mut ContactStats,
    ) {
        let p = self.params;
        let n = blocks.len();
        if p.sleep {
            for i in 0..n {
                if !self.asleep[i] && self.body_of_block[i] == STATIC {
                    self.still[i] = 0.0; // in flight
                }
            }
            let islands = self.island_start.len() - 1;
            self.island_still.clear();
            self.island_still.resize(islands, f64::INFINITY);
            for (k, b) in self.bodies.iter().enumerate() {
                let i = b.block as usize;
                let reach = blocks.half_extents[i].norm();
                let still = !self.held[i] && b.v.norm() + b.w.norm() * reach < p.sleep_speed;
                self.still[i] = if still { self.still[i] + dt } else { 0.0 };
                let isl = self.island_of_body[k] as usize;
                self.island_still[isl] = self.island_still[isl].min(self.still[i]);
            }
            let g = &mut self.groups;
            g.island_label.clear();
            g.island_label.resize(islands, NONE);
            let mut fell = false;
            for (k, b) in self.bodies.iter().enumerate() {
                let isl = self.island_of_body[k] as usize;
                if self.island_still[isl] >= p.sleep_time {
                    if g.island_label[isl] == NONE {
                        g.island_label[isl] = g.new_group();
                    }
                    let i = b.block as usize;
                    self.asleep[i] = true;
                    g.label[i] = g.island_label[isl];
                    self.sleep_load[i] = (blocks.force[i], blocks.torque[i]);
                    fell = true;
                }
            }
            if fell {
                // An island falling asleep on older sleepers joins their group.
                for (k, &(i, j)) in self.pairs.iter().enumerate() {
                    if self.raw_count[k] > 0
                        && j != GROUND
                        && self.asleep[i as usize]
                        && self.asleep[j as usize]
                    {
                        g.join(g.label[i as usize], g.label[j as usize]);
                    }
                }
                g.compact(&self.asleep);
            }
        }
        let kinetic = |b: &BlockSet, i: usize| {
            0.5 * (b.mass[i] * b.velocity[i].norm_squared()
                + b.angular_momentum[i].dot(&b.angular_velocity[i]))
        };
        let mut count = 0;
        for i in 0..n {
            if self.asleep[i] {
                count += 1;
                let before = kinetic(blocks, i);
                blocks.velocity[i] = -blocks.force[i] * (0.5 * dt * blocks.inv_mass[i]);
                blocks.angular_momentum[i] = -blocks.torque[i] * (0.5 * dt);
                blocks.refresh_angular_velocity(i);
                stats.sleep_loss += before - kinetic(blocks, i);
            }
        }
        stats.asleep = count;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Renumbering keeps every sleeper with the same companions and frees the
    /// labels of groups nobody sleeps in any more.
    #[test]
    fn compacting_keeps_the_groups() {
        let n = 4;
        let mut g = Groups::default();
        g.resize(n);
        // Many short-lived groups, then: blocks 0 and 2 together, 1 alone, 3 awake.
        for _ in 0..200 {
            g.new_group();
        }
        let (a, b, c) = (g.new_group(), g.new_group(), g.new_group());
        g.label[0] = a;
        g.label[1] = b;
        g.label[2] = c;
        g.join(c, a);
        let asleep = [true, true, true, false];
        g.compact(&asleep);
        assert_eq!(g.parent.len(), 2);
        let root = |g: &mut Groups, i: usize| {
            let l = g.label[i];
            g.root(l)
        };
        assert_eq!(root(&mut g, 0), root(&mut g, 2));
        assert_ne!(root(&mut g, 0), root(&mut g, 1));
    }
}
