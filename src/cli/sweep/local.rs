//! `rubble sweep run`: the sweep's tasks over the local cores (or the tasks of
//! one Slurm array index), one progress line per run with the overall ETA.
//! Each worker thread runs one task at a time with its own share of the
//! engine's threads; runs already finished are read back, not run again.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Context;
use engine::sweep::execute::{Finished, execute};
use engine::sweep::ida::State;
use engine::sweep::plan::{Estimate, Level, Task, Work};
use engine::sweep::{RunResult, Sweep, result};

use super::{RunArgs, duration};

/// What happened to one run.
enum Outcome {
    Ran(Box<RunResult>),
    Skipped(Box<RunResult>),
    Failed(String),
    Stopped,
}

enum Msg {
    Run {
        task: usize,
        label: String,
        outcome: Outcome,
    },
    TaskEnd {
        task: usize,
    },
}

/// The tasks of Slurm array index `i`: `per` consecutive tasks.
pub fn chunk(tasks: usize, per: usize, i: usize) -> std::ops::Range<usize> {
    let start = (i * per).min(tasks);
    start..(start + per).min(tasks)
}

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let sweep = super::load(&args.sweep)?;
    let plan = sweep.plan();
    let est = sweep.estimate(&plan)?;
    let selected: Vec<usize> = match args.array_index {
        None => (0..plan.len()).collect(),
        Some(i) => {
            let r = chunk(plan.len(), sweep.slurm.runs_per_task as usize, i);
            if r.is_empty() {
                anyhow::bail!(
                    "array index {i} is past the sweep's {} task(s) ({} per array task)",
                    plan.len(),
                    sweep.slurm.runs_per_task
                );
            }
            r.collect()
        }
    };
    std::fs::create_dir_all(&sweep.output)
        .with_context(|| format!("cannot create {}", sweep.output.display()))?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = args.jobs.unwrap_or(cores).clamp(1, selected.len());
    let threads = (cores / jobs).max(1);
    println!(
        "sweep      {}: {} task(s), {jobs} at once, {threads} engine thread(s) each",
        sweep.name,
        selected.len()
    );
    let stop = super::super::signals::stop_flag();
    let started = Instant::now();
    let (tx, rx) = crossbeam_channel::unbounded::<Msg>();
    let next = AtomicUsize::new(0);
    let mut tally = Tally::new(&selected, &est, jobs);
    std::thread::scope(|s| -> anyhow::Result<()> {
        for _ in 0..jobs {
            let tx = tx.clone();
            let (sweep, plan, selected, next, stop) = (&sweep, &plan, &selected, &next, &*stop);
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .context("cannot start the engine's threads")?;
            s.spawn(move || {
                pool.install(|| {
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(&t) = selected.get(k) else { break };
                        if stop.load(Ordering::Relaxed) {
                            break;
                        }
                        work(sweep, &plan[t], stop, &tx);
                        let _ = tx.send(Msg::TaskEnd { task: t });
                    }
                })
            });
        }
        drop(tx);
        for msg in rx.iter() {
            tally.take(msg, started.elapsed().as_secs_f64());
        }
        Ok(())
    })?;
    let wall = started.elapsed().as_secs_f64();
    println!(
        "done       {} run(s) in {}: {} ran (serial sum {}, {:.2}x over serial), {} finished before{}",
        tally.ran + tally.skipped,
        duration(wall),
        tally.ran,
        duration(tally.serial),
        tally.serial / wall.max(1e-9),
        tally.skipped,
        if tally.failed.is_empty() {
            String::new()
        } else {
            format!(", {} failed", tally.failed.len())
        }
    );
    for f in &tally.failed {
        println!("failed     {f}");
    }
    if tally.stopped || stop.load(Ordering::Relaxed) {
        println!("stopped    rerun the same command to continue: finished runs are kept");
        return Ok(ExitCode::from(super::super::signals::exit_status()));
    }
    if !args.no_report && args.array_index.is_none() {
        super::collect::write(&sweep, &plan)?;
    }
    Ok(if tally.failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Runs one task: its single run, or its IDA until collapse is bracketed.
fn work(sweep: &Sweep, task: &Task, stop: &AtomicBool, tx: &crossbeam_channel::Sender<Msg>) {
    let mut history: Vec<(f64, bool)> = Vec::new();
    loop {
        let level = match task.work {
            Work::One(l) if history.is_empty() => l,
            Work::One(_) => return,
            Work::Ida(h) => match h.next(&history) {
                State::Run(x) => Level::Pga(x),
                _ => return,
            },
        };
        let value = match level {
            Level::Pga(x) | Level::Scale(x) => x,
            Level::Base => 0.0,
        };
        let send = |label: String, outcome| {
            let _ = tx.send(Msg::Run {
                task: task.index,
                label,
                outcome,
            });
        };
        let (spec, scene) = match sweep.run(task, level) {
            Ok(v) => v,
            Err(e) => {
                return send(
                    format!("task {}", task.index),
                    Outcome::Failed(e.to_string()),
                );
            }
        };
        if let Some(r) = result::done(&spec) {
            history.push((value, r.collapsed));
            send(spec.label.clone(), Outcome::Skipped(Box::new(r)));
            continue;
        }
        match execute(&spec, &scene, sweep.keep, stop, &mut |_| {}) {
            Ok(Finished::Done(r)) => {
                history.push((value, r.collapsed));
                send(spec.label.clone(), Outcome::Ran(r));
            }
            Ok(Finished::Stopped) => return send(spec.label.clone(), Outcome::Stopped),
            Err(e) => return send(spec.label.clone(), Outcome::Failed(e)),
        }
    }
}

/// Counts, the serial sum and the ETA over the messages of the workers.
struct Tally<'a> {
    est: &'a [Estimate],
    /// Runs finished per task, and whether the task has ended.
    runs: Vec<usize>,
    ended: Vec<bool>,
    selected: Vec<bool>,
    jobs: usize,
    ran: usize,
    skipped: usize,
    /// Wall time of the runs made here \[s\], and their estimated cost.
    serial: f64,
    estimated: f64,
    failed: Vec<String>,
    stopped: bool,
}

impl<'a> Tally<'a> {
    fn new(selected: &[usize], est: &'a [Estimate], jobs: usize) -> Tally<'a> {
        let mut sel = vec![false; est.len()];
        for &t in selected {
            sel[t] = true;
        }
        Tally {
            est,
            runs: vec![0; est.len()],
            ended: vec![false; est.len()],
            selected: sel,
            jobs,
            ran: 0,
            skipped: 0,
            serial: 0.0,
            estimated: 0.0,
            failed: Vec::new(),
            stopped: false,
        }
    }

    /// Runs expected in all: finished ones, plus the most that can remain.
    fn expected(&self) -> usize {
        (0..self.est.len())
            .filter(|&t| self.selected[t])
            .map(|t| {
                if self.ended[t] {
                    self.runs[t]
                } else {
                    self.runs[t].max(self.est[t].runs)
                }
            })
            .sum()
    }

    /// Seconds left: the estimates of the runs that may remain, corrected by
    /// how the runs made so far compared with their estimates.
    fn eta(&self) -> f64 {
        let left: f64 = (0..self.est.len())
            .filter(|&t| self.selected[t] && !self.ended[t])
            .map(|t| {
                self.est[t].runs.saturating_sub(self.runs[t]) as f64 * self.est[t].seconds_per_run
            })
            .sum();
        let factor = if self.estimated > 0.0 {
            self.serial / self.estimated
        } else {
            1.0
        };
        left * factor / self.jobs as f64
    }

    fn take(&mut self, msg: Msg, elapsed: f64) {
        let (task, label, outcome) = match msg {
            Msg::TaskEnd { task } => {
                self.ended[task] = true;
                return;
            }
            Msg::Run {
                task,
                label,
                outcome,
            } => (task, label, outcome),
        };
        let text = match &outcome {
            Outcome::Ran(r) | Outcome::Skipped(r) => {
                self.runs[task] += 1;
                let what = match r.collapse_time_s {
                    _ if r.collapse_by.as_deref() == Some("drift") => {
                        format!("collapse (drift {:.1} %)", r.max_drift() * 100.0)
                    }
                    Some(t) if r.collapsed => format!("collapse at {t:.2} s"),
                    _ if r.collapsed => "collapse".to_string(),
                    _ => "no collapse".to_string(),
                };
                let how = if let Outcome::Ran(r) = &outcome {
                    self.ran += 1;
                    self.serial += r.wall_s;
                    self.estimated += self.est[task].seconds_per_run;
                    format!("{:.1} s", r.wall_s)
                } else {
                    self.skipped += 1;
                    "finished before".to_string()
                };
                format!(
                    "{what:<20} peak drift {:>6.2} %  {how}",
                    r.max_drift() * 100.0
                )
            }
            Outcome::Failed(e) => {
                self.failed.push(format!("{label}: {e}"));
                format!("FAILED: {e}")
            }
            Outcome::Stopped => {
                self.stopped = true;
                "stopped".to_string()
            }
        };
        let done = self.ran + self.skipped;
        println!(
            "[{done:>4}/{:<4}] {label:<44} {text}  | {} elapsed, ETA {}",
            self.expected(),
            duration(elapsed),
            duration(self.eta())
        );
    }
}
