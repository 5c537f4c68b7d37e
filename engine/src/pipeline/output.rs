//! Output instants: frames for the sinks, the energy reference at t = 0 and the
//! energy balance checked at each of them (`balance`).

use std::time::{Duration, Instant};

use super::balance::Balance;
use super::world::World;
use crate::record::{BlockState, Frame, FrameSink, SinkError, SpringState, StageTiming};

#[derive(Default, serde::Serialize, serde::Deserialize)]
pub struct Output {
    /// The energy balance, from the start of the run.
    balance: Balance,
    /// Wall time: kept out of checkpoints, which hold only what the run computes.
    #[serde(skip)]
    elapsed: Duration,
    calls: u64,
    /// Springs each block had at the start, for its damage fraction.
    springs_of_block: Vec<u32>,
}

impl Output {
    pub fn begin(&mut self, w: &mut World, spring_failure: bool) {
        self.springs_of_block = (0..w.bodies.blocks.len())
            .map(|b| {
                w.topology
                    .adjacency
                    .of(b)
                    .iter()
                    .map(|&(i, _)| w.topology.interfaces.spring_count[i as usize])
                    .sum()
            })
            .collect();
        w.bodies.reference_position = w.bodies.blocks.position.clone();
        self.update_energies(w);
        self.balance = Balance::begin(w, spring_failure);
    }

    /// t = 0: the settled state becomes the energy reference; settling's
    /// artificial damping and ramped loads are not part of the balance.
    pub fn start_main(&mut self, w: &mut World) {
        self.update_energies(w);
        self.balance.hand_over(w);
        let e = &mut w.ledger.energies;
        e.damping = 0.0;
        e.input_work = 0.0;
        e.impact = 0.0;
        e.friction = 0.0;
        w.bodies.reference_position = w.bodies.blocks.position.clone();
        self.update_energies(w);
    }

    fn update_energies(&mut self, w: &mut World) {
        w.ledger.energies.kinetic = w.kinetic_energy();
        w.ledger.energies.potential = w.potential_energy();
    }

    /// Largest balance error over the run, relative (see `balance`).
    pub fn energy_error(&self) -> f64 {
        self.balance.worst()
    }

    /// The message of a run to stop, when the last check found the balance broken.
    pub fn balance_failure(&self, time: f64) -> Option<String> {
        self.balance.failure(time)
    }

    /// Checks the balance at the state of `w` without recording a frame (the
    /// state a run stopped in).
    pub fn check_balance(&mut self, w: &mut World) {
        self.update_energies(w);
        self.balance.check(w);
    }

    pub fn emit(
        &mut self,
        w: &mut World,
        sinks: &mut [Box<dyn FrameSink>],
    ) -> Result<(), SinkError> {
        let t0 = Instant::now();
        self.update_energies(w);
        let balance_error = self.balance.check(w);
        let mut frame = self.frame(w);
        frame.balance_error = balance_error;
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
        if !w.log.events.is_empty() {
            for s in sinks.iter_mut() {
                s.events(&w.log.events)?;
            }
            w.log.events.clear();
        }
        Ok(())
    }

    fn frame(&self, w: &World) -> Frame {
        let b = &w.bodies.blocks;
        let ifs = &w.topology.interfaces;
        let sp = &w.topology.springs;
        let n = b.len();
        let mut block_damage = vec![0.0f32; n];
        let mut block_state = vec![BlockState::Intact as u8; n];
        for blk in 0..n {
            if w.bodies.removed[blk] {
                block_state[blk] = BlockState::Removed as u8;
                block_damage[blk] = 1.0;
                continue;
            }
            let adj = w.topology.adjacency.of(blk);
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
        let counters = w.log.counters;
        Frame {
            time: w.clock.time,
            positions: b.position.iter().map(|p| [p.x, p.y, p.z]).collect(),
            orientations: b.orientation.iter().map(|q| [q.i, q.j, q.k, q.w]).collect(),
            velocities: b.velocity.iter().map(|v| [v.x, v.y, v.z]).collect(),
            block_damage,
            block_state,
            spring_states,
            energies: w.ledger.energies,
            counters,
            balance_error: 0.0,
        }
    }

    /// Sets the wall time spent so far (a run resumed from a checkpoint).
    pub fn restore_elapsed(&mut self, elapsed: Duration) {
        self.elapsed = elapsed;
    }

    pub fn timing(&self) -> StageTiming {
        StageTiming {
            name: "output".into(),
            seconds: self.elapsed.as_secs_f64(),
            calls: self.calls,
        }
    }
}
