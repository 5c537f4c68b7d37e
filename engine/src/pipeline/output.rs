//! Output instants: frames for the sinks, the energy reference at t = 0 and the
//! running balance error.

use std::time::{Duration, Instant};

use super::world::World;
use crate::record::{BlockState, Frame, FrameSink, SinkError, SpringState, StageTiming};

#[derive(Default)]
pub struct Output {
    /// Balance at t = 0, and the largest drift from it and energy scale since.
    balance_ref: f64,
    bond_work_ref: f64,
    max_drift: f64,
    max_scale: f64,
    main: bool,
    elapsed: Duration,
    calls: u64,
    /// Springs each block had at the start, for its damage fraction.
    springs_of_block: Vec<u32>,
}

impl Output {
    pub fn begin(&mut self, w: &mut World) {
        self.springs_of_block = (0..w.blocks.len())
            .map(|b| {
                w.adjacency
                    .of(b)
                    .iter()
                    .map(|&(i, _)| w.interfaces.spring_count[i as usize])
                    .sum()
            })
            .collect();
        w.reference_position = w.blocks.position.clone();
        self.main = false;
    }

    /// t = 0: the settled state becomes the energy reference; settling's
    /// artificial damping and ramped loads are not part of the balance.
    pub fn start_main(&mut self, w: &mut World) {
        let e = &mut w.energies;
        e.damping = 0.0;
        e.input_work = 0.0;
        e.impact = 0.0;
        e.friction = 0.0;
        w.reference_position = w.blocks.position.clone();
        self.main = true;
        self.update_energies(w);
        self.balance_ref = w.energies.balance();
        self.bond_work_ref = w.energies.bond_work;
        self.max_drift = 0.0;
        self.max_scale = 0.0;
    }

    fn update_energies(&mut self, w: &mut World) {
        w.energies.kinetic = w.kinetic_energy();
        w.energies.potential = w.potential_energy();
    }

    /// Largest balance drift over the main phase relative to the energy scale.
    pub fn energy_error(&self) -> f64 {
        if self.max_scale > 0.0 {
            self.max_drift / self.max_scale
        } else {
            0.0
        }
    }

    pub fn emit(
        &mut self,
        w: &mut World,
        sinks: &mut [Box<dyn FrameSink>],
    ) -> Result<(), SinkError> {
        let t0 = Instant::now();
        self.update_energies(w);
        if self.main {
            let e = &w.energies;
            let drift = (e.balance() - self.balance_ref).abs();
            let scale = e.kinetic
                + e.strain
                + e.potential.abs()
                + (e.bond_work - self.bond_work_ref).abs()
                + e.damping
                + e.impact
                + e.friction
                + e.input_work.abs();
            self.max_drift = self.max_drift.max(drift);
            self.max_scale = self.max_scale.max(scale);
        }
        let frame = self.frame(w);
        self.flush_events(w, sinks)?;
        for s in sinks.iter_mut() {
            s.frame(frame.clone())?;
        }
        self.elapsed += t0.elapsed();
        self.calls += 1;
        Ok(())
    }

    pub fn flush_events(
        &mut self,
        w: &mut World,
        sinks: &mut [Box<dyn FrameSink>],
    ) -> Result<(), SinkError> {
        if !w.events.is_empty() {
            for s in sinks.iter_mut() {
                s.events(&w.events)?;
            }
            w.events.clear();
        }
        Ok(())
    }

    fn frame(&self, w: &World) -> Frame {
        let b = &w.blocks;
        let ifs = &w.interfaces;
        let sp = &w.springs;
        let n = b.len();
        let mut block_damage = vec![0.0f32; n];
        let mut block_state = vec![BlockState::Intact as u8; n];
        for blk in 0..n {
            if w.removed[blk] {
                block_state[blk] = BlockState::Removed as u8;
                block_damage[blk] = 1.0;
                continue;
            }
            let adj = w.adjacency.of(blk);
            let mut alive = 0u32;
            let mut worst = SpringState::Elastic;
            let mut any_active = false;
            for &(i, _) in adj {
                let i = i as usize;
                alive += ifs.alive[i];
                any_active |= ifs.active[i];
                for k in 0..ifs.spring_count[i] as usize {
                    worst = worst.max(sp.state[i * sp.stride + k]);
                }
            }
            let total = self.springs_of_block[blk];
            if total > 0 {
                block_damage[blk] = 1.0 - alive as f32 / total as f32;
            }
            let state = if !adj.is_empty() && !any_active {
                BlockState::FreeDebris
            } else {
                match worst {
                    SpringState::Elastic => BlockState::Intact,
                    SpringState::Cracked => BlockState::Cracked,
                    SpringState::Yielded => BlockState::Yielded,
                    SpringState::Crushed | SpringState::Fractured => BlockState::Broken,
                }
            };
            block_state[blk] = state as u8;
        }
        let mut spring_states =
            Vec::with_capacity(ifs.spring_count.iter().map(|&c| c as usize).sum());
        for i in 0..ifs.len() {
            for k in 0..ifs.spring_count[i] as usize {
                spring_states.push(sp.state[i * sp.stride + k] as u8);
            }
        }
        let counters = w.counters;
        Frame {
            time: w.time,
            positions: b.position.iter().map(|p| [p.x, p.y, p.z]).collect(),
            orientations: b.orientation.iter().map(|q| [q.i, q.j, q.k, q.w]).collect(),
            velocities: b.velocity.iter().map(|v| [v.x, v.y, v.z]).collect(),
            block_damage,
            block_state,
            spring_states,
            energies: w.energies,
            counters,
        }
    }

    pub fn timing(&self) -> StageTiming {
        StageTiming {
            name: "output".into(),
            seconds: self.elapsed.as_secs_f64(),
            calls: self.calls,
        }
    }
}
