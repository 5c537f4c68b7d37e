//! When frames are recorded and when settling hands over to the main phase, on
//! a step that output never changes.
//!
//! Velocity Verlet with a constant step is symplectic: it keeps a modified
//! energy close to the true one for ever, which is what the stability estimate
//! promises. The loop used to shorten single steps to land on output instants
//! (and on t = 0); each such step is still a Verlet step, but the step length
//! then varies periodically with the output interval, and the product of the
//! one-step maps of two different lengths is not the map of any constant step:
//! a mode whose frequency meets the period of the switching is pumped
//! (parametric resonance), and an undamped elastic frame gained energy with an
//! e-folding time of a few hundredths of a second. So output never touches the
//! step: a frame is recorded at the step nearest each output instant and
//! carries that step's true time.

/// Output instants `start + k·interval`, each answered by the nearest step.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct Schedule {
    start: f64,
    interval: f64,
    /// Index of the next instant to answer.
    next: u64,
}

impl Schedule {
    pub fn new(start: f64, interval: f64) -> Self {
        Schedule {
            start,
            interval,
            next: 0,
        }
    }

    fn instant(&self) -> f64 {
        self.start + self.next as f64 * self.interval
    }

    /// Whether the step ending at `time` is the one nearest the next instant:
    /// the step after it, `dt` later, would be farther from it.
    pub fn due(&self, time: f64, dt: f64) -> bool {
        time >= self.instant() - 0.5 * dt
    }

    /// Moves past every instant the step at `time` answered (one, as long as
    /// the interval is at least the step, which scene validation requires).
    pub fn advance(&mut self, time: f64, dt: f64) {
        while self.due(time, dt) {
            self.next += 1;
        }
    }
}

/// Whether the step ending at `time` is the nearest to `end`, where the run stops.
pub fn reached(time: f64, end: f64, dt: f64) -> bool {
    time >= end - 0.5 * dt
}

/// Number of constant steps of settling: the phase starts at `-n dt` and the
/// n-th step ends at t = 0, so the hand-over needs no shortened step. Settling
/// lasts `n dt`, at most one step longer than asked for.
pub fn settling_steps(duration: f64, dt: f64) -> u64 {
    ((duration / dt) * (1.0 - 1e-12)).ceil().max(1.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frames at the steps nearest the instants, never two for one instant,
    /// none skipped, for intervals just above, at, and off multiples of the step.
    #[test]
    fn each_instant_is_answered_once_by_its_nearest_step() {
        let dt = 1e-4;
        for ratio in [1.0, 1.001, 1.5, 1.999, 2.0, 2.37, 10.0] {
            let interval = ratio * dt;
            let mut s = Schedule::new(0.0, interval);
            let mut times = Vec::new();
            for k in 0..10_000u64 {
                let t = k as f64 * dt;
                if s.due(t, dt) {
                    times.push(t);
                    s.advance(t, dt);
                }
            }
            let last = *times.last().unwrap();
            let expected = (last / interval).round() as usize + 1;
            assert_eq!(times.len(), expected, "ratio {ratio}");
            for (k, t) in times.iter().enumerate() {
                let instant = k as f64 * interval;
                assert!(
                    (t - instant).abs() <= 0.5 * dt * (1.0 + 1e-9),
                    "{ratio} {k}"
                );
            }
        }
    }

    #[test]
    fn settling_ends_on_zero_with_whole_steps() {
        assert_eq!(settling_steps(1.0, 0.25), 4);
        assert_eq!(settling_steps(1.0, 0.3), 4);
        assert_eq!(settling_steps(1e-5, 1.0), 1);
        let dt = 7.3e-6;
        let n = settling_steps(0.2, dt);
        assert!(n as f64 * dt >= 0.2 && (n - 1) as f64 * dt < 0.2);
    }
}
