//! Command-line interface: one module per subcommand.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod render;
mod view;

#[derive(Parser, Debug)]
#[command(name = "rubble", version, about = "Collapse simulation of RC frames (DEM)")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Show a recording in a window (or a scene, simulated live).
    View(view::ViewArgs),
    /// Draw a recording off-screen to PNG (one instant or a series, optionally a GIF).
    Render(render::RenderArgs),
}

pub fn dispatch(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::View(args) => view::run(args),
        Command::Render(args) => render::run(args),
    }
}
