//! The hunt-and-fill rule of an incremental dynamic analysis (after
//! Vamvatsikos and Cornell 2004): run one record at rising intensities — a
//! first step, then steps growing by a factor — until the frame collapses,
//! then bisect between the last level it survived and the first that brought
//! it down until the two are within a tolerance. Each run is on the undamaged
//! frame. The next level depends only on the levels run so far and their
//! outcomes, so an interrupted analysis resumes from its finished runs.

/// The rule, intensities in g.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hunt {
    pub start: f64,
    pub step: f64,
    /// Factor on the step after each hunting run (1: constant steps).
    pub growth: f64,
    /// Highest level run: a record that has not collapsed the frame there is
    /// censored (its capacity is above it).
    pub max: f64,
    /// Bisection stops when the bracket is this narrow.
    pub tolerance: f64,
}

/// Where an analysis stands after the runs so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum State {
    /// Run this level next.
    Run(f64),
    /// Collapse bracketed within the tolerance: survived `below` (0 when
    /// the first level collapsed it), collapsed at `capacity`.
    Collapsed { below: f64, capacity: f64 },
    /// Survived every level up to `max`.
    Survived { max: f64 },
}

impl Hunt {
    /// The next step, given the levels run so far in order and whether each
    /// collapsed the frame.
    pub fn next(&self, runs: &[(f64, bool)]) -> State {
        let mut level = self.start;
        let mut step = self.step;
        let mut below = 0.0f64;
        let mut capacity: Option<f64> = None;
        for &(x, collapsed) in runs {
            match (capacity, collapsed) {
                (None, true) => capacity = Some(x),
                (None, false) => {
                    below = x;
                    if x >= self.max {
                        return State::Survived { max: x };
                    }
                    level = (x + step).min(self.max);
                    step *= self.growth;
                }
                (Some(c), true) => capacity = Some(c.min(x)),
                (Some(_), false) => below = below.max(x),
            }
        }
        match capacity {
            None => State::Run(level),
            Some(c) if c - below <= self.tolerance * (1.0 + 1e-9) => {
                State::Collapsed { below, capacity: c }
            }
            Some(c) => State::Run(0.5 * (below + c)),
        }
    }

    /// Levels of the hunt up to `max` (the runs of a record that survives them
    /// all).
    pub fn hunt_levels(&self) -> Vec<f64> {
        let mut out = vec![self.start];
        let mut step = self.step;
        while let Some(&x) = out.last() {
            if x >= self.max || out.len() > 10_000 {
                break;
            }
            out.push((x + step).min(self.max));
            step *= self.growth;
        }
        out
    }

    /// Most runs one record can take: the whole hunt, or a hunt stopped by a
    /// collapse and then the bisection of the widest step.
    pub fn most_runs(&self) -> usize {
        let levels = self.hunt_levels();
        let widest = levels
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(self.start, f64::max);
        let fill = (widest / self.tolerance).log2().ceil().max(0.0) as usize;
        levels.len().max(levels.len().saturating_sub(1) + fill + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rule() -> Hunt {
        Hunt {
            start: 0.2,
            step: 0.2,
            growth: 1.5,
            max: 4.0,
            tolerance: 0.02,
        }
    }

    /// Drives the rule against a frame that collapses at and above `c`.
    fn analyse(h: &Hunt, c: f64) -> (Vec<(f64, bool)>, State) {
        let mut runs = Vec::new();
        loop {
            match h.next(&runs) {
                State::Run(x) => runs.push((x, x >= c)),
                done => return (runs, done),
            }
        }
    }

    #[test]
    fn brackets_a_known_capacity_within_the_tolerance() {
        let h = rule();
        for c in [0.15, 0.31, 0.777, 1.9, 3.99] {
            let (runs, state) = analyse(&h, c);
            let State::Collapsed { below, capacity } = state else {
                panic!("{c}: {state:?}");
            };
            assert!(below < c && c <= capacity, "{c}: {below}..{capacity}");
            assert!(capacity - below <= h.tolerance + 1e-12);
            assert!(runs.len() <= h.most_runs(), "{c}: {} runs", runs.len());
        }
    }

    #[test]
    fn hunt_steps_grow_by_the_factor_then_stop_at_max() {
        let h = rule();
        let levels = h.hunt_levels();
        // 0.2, +0.2, +0.3, +0.45, +0.675, ... capped at 4.0.
        let expect = [0.2, 0.4, 0.7, 1.15, 1.825, 2.8375, 4.0];
        assert_eq!(levels.len(), expect.len());
        for (a, b) in levels.iter().zip(expect) {
            assert!((a - b).abs() < 1e-12, "{levels:?}");
        }
        let (runs, state) = analyse(&h, 10.0);
        assert_eq!(state, State::Survived { max: 4.0 });
        assert_eq!(runs.len(), levels.len());
    }

    #[test]
    fn resumes_from_any_prefix_of_its_runs() {
        let h = rule();
        let (runs, end) = analyse(&h, 1.234);
        for k in 0..runs.len() {
            assert_eq!(h.next(&runs[..k]), State::Run(runs[k].0));
        }
        assert_eq!(h.next(&runs), end);
    }
}
