//! Mass-proportional damping on velocity relative to the ground (DESIGN §3.4),
//! plus the heavy settling damping before t = 0. Dissipation is booked.
//!
//! It damps the vibration of the bonded structure only: a block whose every
//! interface is gone is free debris, and slowing its fall would be a drag that
//! does not exist; its energy goes in impacts and friction instead.

use crate::pipeline::stage::{Stage, StageError};
use crate::pipeline::world::World;

pub struct MassDamping {
    /// `α` [1/s] of the scene (the settling damping adds to it before t = 0).
    pub alpha: f64,
}

impl Stage for MassDamping {
    fn name(&self) -> &'static str {
        "damping"
    }

    fn run(&mut self, w: &mut World) -> Result<(), StageError> {
        let alpha = self.alpha + w.settling_damping;
        if alpha == 0.0 {
            return Ok(());
        }
        let vg = w.ground.velocity;
        let b = &mut w.blocks;
        let (adj, active) = (&w.adjacency, &w.interfaces.active);
        let mut power = 0.0;
        for i in 0..b.len() {
            if b.kinematic[i] || w.removed[i] {
                continue;
            }
            let links = adj.of(i);
            if !links.is_empty() && !links.iter().any(|&(f, _)| active[f as usize]) {
                continue;
            }
            let f = -(b.velocity[i] - vg) * (alpha * b.mass[i]);
            let t = -b.angular_momentum[i] * alpha;
            power -= f.dot(&b.velocity[i]) + t.dot(&b.angular_velocity[i]);
            b.force[i] += f;
            b.torque[i] += t;
        }
        w.energies.damping += power * w.dt;
        Ok(())
    }
}
