//! Progress of the live window's run: the simulated time against the end time,
//! and the steps per second over the last few seconds of wall clock (the engine
//! reports every 0.1 s; a rate over [`RATE_WINDOW`] reads steadily).

use std::collections::VecDeque;

use types::Progress;

/// Wall-clock span the step rate is measured over \[s\].
pub const RATE_WINDOW: f64 = 2.0;

#[derive(Clone, Debug, Default)]
pub struct RunProgress {
    /// Reports within [`RATE_WINDOW`] of the newest, oldest first.
    recent: VecDeque<Progress>,
}

impl RunProgress {
    /// Takes a report from the engine.
    pub fn push(&mut self, p: Progress) {
        // A report older than the newest (it never happens) would break the rate.
        if self
            .recent
            .back()
            .is_some_and(|last| p.wall_seconds < last.wall_seconds)
        {
            return;
        }
        self.recent.push_back(p);
        while self
            .recent
            .front()
            .is_some_and(|first| p.wall_seconds - first.wall_seconds > RATE_WINDOW)
            && self.recent.len() > 2
        {
            self.recent.pop_front();
        }
    }

    /// The newest report.
    pub fn latest(&self) -> Option<&Progress> {
        self.recent.back()
    }

    /// Share of the run done, 0..1, settling included.
    pub fn fraction(&self) -> Option<f64> {
        let p = self.latest()?;
        let span = p.end_time - p.start_time;
        Some(if span > 0.0 {
            ((p.time - p.start_time) / span).clamp(0.0, 1.0)
        } else {
            1.0
        })
    }

    /// Steps per second of wall clock over the recent reports; `None` until two
    /// reports some time apart have come.
    pub fn steps_per_second(&self) -> Option<f64> {
        let (first, last) = (self.recent.front()?, self.recent.back()?);
        let wall = last.wall_seconds - first.wall_seconds;
        (wall > 1e-6).then(|| last.steps.saturating_sub(first.steps) as f64 / wall)
    }

    /// `t = 1.23 / 5.00 s · 45 %` and the rate, with the time to `decimals`.
    pub fn label(&self, decimals: usize) -> Option<String> {
        let p = self.latest()?;
        let mut s = format!(
            "t = {:.decimals$} / {:.decimals$} s · {:.0} %",
            p.time,
            p.end_time,
            self.fraction().unwrap_or(0.0) * 100.0
        );
        if let Some(rate) = self.steps_per_second() {
            s.push_str(&format!(" · {} steps/s", thousands(rate.round() as u64)));
        }
        Some(s)
    }
}

/// `12345` as `12 345`: digits in groups of three read at a glance.
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(time: f64, steps: u64, wall: f64) -> Progress {
        Progress {
            time,
            end_time: 5.0,
            start_time: -1.0,
            steps,
            broken_springs: 0,
            wall_seconds: wall,
        }
    }

    #[test]
    fn fraction_counts_from_the_start_of_settling() {
        let mut p = RunProgress::default();
        assert_eq!(p.fraction(), None);
        assert_eq!(p.label(2), None);
        p.push(report(-1.0, 0, 0.0));
        assert_eq!(p.fraction(), Some(0.0));
        assert_eq!(p.steps_per_second(), None);
        p.push(report(2.0, 3000, 1.0));
        assert_eq!(p.fraction(), Some(0.5));
        assert_eq!(
            p.label(2).unwrap(),
            "t = 2.00 / 5.00 s · 50 % · 3 000 steps/s"
        );
    }

    #[test]
    fn the_rate_is_over_the_last_two_seconds() {
        let mut p = RunProgress::default();
        // 1000 steps/s for 10 s, then 4000 steps/s.
        let mut steps = 0;
        for k in 0..=100 {
            p.push(report(0.0, steps, k as f64 * 0.1));
            steps += 100;
        }
        assert!((p.steps_per_second().unwrap() - 1000.0).abs() < 1e-6);
        for k in 101..=130 {
            p.push(report(0.0, steps, k as f64 * 0.1));
            steps += 400;
        }
        assert!((p.steps_per_second().unwrap() - 4000.0).abs() < 1e-6);
        // Out-of-order reports are ignored.
        p.push(report(0.0, 0, 1.0));
        assert_eq!(p.latest().unwrap().wall_seconds, 13.0);
        assert_eq!(thousands(1_234_567), "1 234 567");
        assert_eq!(thousands(999), "999");
    }
}
