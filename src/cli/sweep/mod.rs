//! `rubble sweep`: many runs of one scene — records, intensities, any key —
//! planned, run over the local cores or as a Slurm job array, and gathered
//! into tables, a fitted collapse fragility and IDA curves (docs/sweeps.md).

mod collect;
mod local;
mod plan;
mod plot;
mod slurm;

use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Subcommand, Debug)]
pub enum SweepCommand {
    /// Print the runs a sweep file implies and their estimated cost.
    Plan {
        /// The sweep file (TOML).
        sweep: PathBuf,
    },
    /// Run the sweep over the local cores; finished runs are skipped, so an
    /// interrupted sweep continues where it stopped. Writes the results at the end.
    Run(RunArgs),
    /// Write a Slurm job array for the sweep and submit it with sbatch.
    Slurm(SlurmArgs),
    /// Gather the finished runs: results.csv, results.md, fragility.png, ida.png.
    Collect {
        /// The sweep file (TOML).
        sweep: PathBuf,
    },
}

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The sweep file (TOML).
    pub sweep: PathBuf,
    /// Runs at once (default: the number of cores).
    #[arg(short, long)]
    pub jobs: Option<usize>,
    /// Only the tasks of this Slurm array index (`[slurm] runs_per_task` tasks each).
    #[arg(long, value_name = "N")]
    pub array_index: Option<usize>,
    /// Do not write the results tables and plots at the end.
    #[arg(long)]
    pub no_report: bool,
}

#[derive(clap::Args, Debug)]
pub struct SlurmArgs {
    /// The sweep file (TOML).
    pub sweep: PathBuf,
    /// Write the job script only; do not submit it.
    #[arg(long)]
    pub dry_run: bool,
    /// Wait for the job array to end (sbatch --wait), then collect the results.
    #[arg(long)]
    pub wait: bool,
    /// The rubble executable the array tasks run (default: this one).
    #[arg(long)]
    pub rubble: Option<PathBuf>,
}

pub fn run(cmd: SweepCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        SweepCommand::Plan { sweep } => plan::run(&sweep),
        SweepCommand::Run(args) => local::run(args),
        SweepCommand::Slurm(args) => slurm::run(args),
        SweepCommand::Collect { sweep } => collect::run(&sweep),
    }
}

/// Reads the sweep file.
fn load(path: &std::path::Path) -> anyhow::Result<engine::sweep::Sweep> {
    Ok(engine::sweep::load(path)?)
}

/// `1h02m03s`, `4m05s`, `12s`.
fn duration(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match (s / 3600, (s / 60) % 60, s % 60) {
        (0, 0, sec) => format!("{sec}s"),
        (0, m, sec) => format!("{m}m{sec:02}s"),
        (h, m, sec) => format!("{h}h{m:02}m{sec:02}s"),
    }
}
