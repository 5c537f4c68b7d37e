//! Progress of a long command (`run`, `study`, `render --every`) on stderr.
//!
//! On a terminal it is indicatif's bar. When stderr is not a terminal (a log
//! file, a pipe, CI) indicatif draws nothing at all, so a long run would look
//! dead: there it is plain lines instead, one at every tenth of the work and
//! at least one every [`PLAIN_EVERY`] of wall time, each with the share done,
//! the caller's message (simulated time, step), the elapsed time and an ETA.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use engine::record::{Event, Frame, FrameSink, RunSummary, SinkError};
use indicatif::{ProgressBar, ProgressStyle};

/// Longest wall time between two plain progress lines.
pub const PLAIN_EVERY: Duration = Duration::from_secs(5);

/// Ticks of the bar: the share done in thousandths.
const TICKS: u64 = 1000;

/// A progress report: a bar, plain lines, or nothing (`quiet`).
pub struct Progress {
    label: String,
    bar: ProgressBar,
    plain: Option<Plain>,
}

/// State of the plain lines.
struct Plain {
    started: Instant,
    last_line: Instant,
    /// Tenths of the work reported so far; `None` before the first line.
    tenths: Option<u64>,
}

impl Progress {
    /// A progress report labelled `label` (e.g. "run"), drawn as a bar on a
    /// terminal and as plain lines elsewhere; nothing at all when `quiet`.
    pub fn new(label: &str, quiet: bool) -> Progress {
        let terminal = std::io::stderr().is_terminal();
        Self::with_terminal(label, quiet, terminal)
    }

    fn with_terminal(label: &str, quiet: bool, terminal: bool) -> Progress {
        let now = Instant::now();
        let (bar, plain) = if quiet {
            (ProgressBar::hidden(), None)
        } else if terminal {
            let bar = ProgressBar::new(TICKS);
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {percent:>3}%  eta {eta:>4}  {msg}")
                    .expect("static template")
                    .progress_chars("=> "),
            );
            (bar, None)
        } else {
            let plain = Plain {
                started: now,
                last_line: now,
                tenths: None,
            };
            (ProgressBar::hidden(), Some(plain))
        };
        Progress {
            label: label.to_string(),
            bar,
            plain,
        }
    }

    /// Reports `done` (0..1 of the work) with `message`.
    pub fn update(&mut self, done: f64, message: &str) {
        let done = if done.is_finite() {
            done.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.bar.set_position((done * TICKS as f64) as u64);
        self.bar.set_message(message.to_string());
        if let Some(line) = self.plain_line(done, message, Instant::now()) {
            eprintln!("{line}");
        }
    }

    /// The plain line due at `now`, if one is.
    fn plain_line(&mut self, done: f64, message: &str, now: Instant) -> Option<String> {
        let p = self.plain.as_mut()?;
        // A step short of the end (round-off in the frame times) counts as done.
        let tenths = (done * 10.0 + 1e-3).floor() as u64;
        let quiet_spell = now.duration_since(p.last_line) >= PLAIN_EVERY;
        if p.tenths.is_some_and(|t| tenths <= t) && !quiet_spell {
            return None;
        }
        p.tenths = Some(p.tenths.map_or(tenths, |t| t.max(tenths)));
        p.last_line = now;
        let elapsed = now.duration_since(p.started).as_secs_f64();
        let eta = if done > 0.0 {
            format!("{:.0} s", elapsed * (1.0 - done) / done)
        } else {
            "?".into()
        };
        Some(format!(
            "{:<8} {:>3.0} %  {message}  elapsed {elapsed:.0} s  eta {eta}",
            self.label,
            done * 100.0
        ))
    }

    /// Runs `f` (which prints to stdout) without the bar drawn over it.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.bar.suspend(f)
    }

    /// Removes the bar; in plain lines, says that the work ended and after
    /// how long (the last update may come a little before the end).
    pub fn finish(&self) {
        self.bar.finish_and_clear();
        if let Some(p) = &self.plain {
            eprintln!(
                "{:<8} done in {:.0} s",
                self.label,
                p.started.elapsed().as_secs_f64()
            );
        }
    }
}

/// A frame sink that reports the simulated time of the frames it gets as
/// progress from the first frame's time to `end` \[s\] (for runs driven by
/// the engine's studies, whose steps the command does not see).
pub struct ProgressSink {
    progress: Progress,
    start: Option<f64>,
    end: f64,
    decimals: usize,
}

impl ProgressSink {
    pub fn new(progress: Progress, end: f64, output_interval: f64) -> Self {
        ProgressSink {
            progress,
            start: None,
            end,
            decimals: viewer::annotate::time_decimals(output_interval),
        }
    }
}

impl FrameSink for ProgressSink {
    fn frame(&mut self, frame: Frame) -> Result<(), SinkError> {
        let start = *self.start.get_or_insert(frame.time);
        let span = (self.end - start).max(1e-12);
        let message = viewer::annotate::format_time(frame.time, self.decimals);
        self.progress.update((frame.time - start) / span, &message);
        Ok(())
    }

    fn events(&mut self, _events: &[Event]) -> Result<(), SinkError> {
        Ok(())
    }

    fn finish(self: Box<Self>, _summary: &RunSummary) -> Result<(), SinkError> {
        self.progress.finish();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_come_at_each_tenth_and_after_a_quiet_spell() {
        let mut p = Progress::with_terminal("run", false, false);
        let t0 = p.plain.as_ref().unwrap().started;
        let at = |s: f64| t0 + Duration::from_secs_f64(s);
        // The first report gives a line: the log shows the work has started.
        let line = p.plain_line(0.0, "t = 0.0 s", at(0.0)).unwrap();
        assert_eq!(line, "run        0 %  t = 0.0 s  elapsed 0 s  eta ?");
        // 5 % after one second: neither a new tenth nor a quiet spell.
        assert_eq!(p.plain_line(0.05, "t = 0.1 s", at(1.0)), None);
        // 10 % after two seconds: a line, with the ETA from the rate so far.
        let line = p.plain_line(0.10, "t = 0.2 s", at(2.0)).unwrap();
        assert_eq!(line, "run       10 %  t = 0.2 s  elapsed 2 s  eta 18 s");
        assert_eq!(p.plain_line(0.15, "t = 0.3 s", at(3.0)), None);
        // No new tenth, but PLAIN_EVERY since the last line.
        let line = p.plain_line(0.16, "t = 0.3 s", at(7.5)).unwrap();
        assert!(line.starts_with("run       16 %"), "{line}");
        // A jump over several tenths gives one line.
        assert!(p.plain_line(0.45, "", at(8.0)).is_some());
        assert_eq!(p.plain_line(0.46, "", at(8.5)), None);
        // Round-off short of the end still reports the end.
        assert!(
            p.plain_line(0.99999, "", at(9.0))
                .unwrap()
                .contains("100 %")
        );
    }

    #[test]
    fn quiet_and_terminal_reports_print_no_plain_lines() {
        for (quiet, terminal) in [(true, false), (true, true), (false, true)] {
            let mut p = Progress::with_terminal("run", quiet, terminal);
            assert_eq!(p.plain_line(1.0, "", Instant::now()), None);
        }
    }
}
