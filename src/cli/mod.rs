//! Command-line interface: one module per subcommand.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod applied_motion;
pub mod bench;
mod capacity;
mod export;
mod inputs;
mod inspect;
mod intensity;
pub mod out;
mod outcome;
mod outputs;
mod paraview;
mod plot;
mod progress;
pub mod recording_check;
mod render;
pub mod run;
mod signals;
pub mod study;
mod sweep;
mod view;

#[derive(Parser, Debug)]
#[command(
    name = "rubble",
    version,
    about = "Collapse simulation of RC frames (DEM)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Simulate a scene to an HDF5 recording.
    Run(run::RunArgs),
    /// Measure engine throughput (spring updates per second).
    Bench(bench::BenchArgs),
    /// Studies over modelling choices; `accuracy`: error against wall time.
    Study {
        #[command(subcommand)]
        what: study::StudyCommand,
    },
    /// Print what a recording holds: model, frames, events and the run's summary.
    Inspect {
        /// The recording (.h5) to inspect.
        file: PathBuf,
    },
    /// Write a recording's histories, events and summary as CSV files, or its
    /// blocks as a ParaView time series.
    Export(export::ExportArgs),
    /// Show a recording in a window (or a scene, simulated live).
    View(view::ViewArgs),
    /// Draw a recording off-screen to PNG (one instant or a series, optionally a GIF).
    Render(render::RenderArgs),
    /// Many runs of a scene (records, intensities, IDA, any key) locally or on Slurm, with fragility.
    Sweep {
        #[command(subcommand)]
        what: sweep::SweepCommand,
    },
    /// Reads a recording through, in the child process of
    /// `recording_check` (not for users).
    #[command(name = "__check-recording", hide = true)]
    CheckRecording {
        file: PathBuf,
        #[arg(long)]
        follow: bool,
        #[arg(long)]
        checkpoints: bool,
    },
}

pub fn dispatch(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Inspect { file } => inspect::run(&file),
        Command::Study { what } => study::run(what),
        Command::Export(args) => export::run(args),
        Command::View(args) => view::run(args),
        Command::Render(args) => render::run(args),
        Command::Sweep { what } => sweep::run(what),
        Command::CheckRecording {
            file,
            follow,
            checkpoints,
        } => recording_check::run_child(&file, follow, checkpoints),
    }
}
