//! `rubble view`: the window, over a recording (optionally one still being written).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::Args;
use viewer::app::{WindowOptions, run_replay};

#[derive(Args, Debug)]
pub struct ViewArgs {
    /// A recording (.h5) to replay, or a scene (.toml) to simulate live.
    #[arg(required_unless_present = "demo")]
    pub file: Option<PathBuf>,
    /// Show a made-up collapse of a small frame instead (no file needed).
    #[arg(long, conflicts_with = "file")]
    pub demo: bool,
    /// Follow a recording that a running `rubble run` is still writing.
    #[arg(long)]
    pub follow: bool,
    /// Draw this many frames, then exit (checks that the window works).
    #[arg(long, value_name = "FRAMES")]
    pub smoke_test: Option<u32>,
}

pub fn run(args: ViewArgs) -> anyhow::Result<ExitCode> {
    let mut options = WindowOptions {
        title: "rubble".into(),
        follow: args.follow,
        frames: args.smoke_test,
    };
    let Some(file) = args.file else {
        let header = viewer::synthetic::building(3, 4, 2);
        let frames = viewer::synthetic::collapse(&header, 40, 2.0);
        let store =
            viewer::FrameStore::new(Box::new(viewer::store::MemorySource::new(header, frames)));
        options.title = "rubble — demo".into();
        run_replay(store, options)?;
        return Ok(ExitCode::SUCCESS);
    };
    options.title = format!("rubble — {}", file.display());
    if file.extension().is_some_and(|e| e == "toml") {
        // Live viewing: run the simulation on a thread with a `ChannelSink`, then
        // `viewer::app::run_live(frames_rx, commands_tx, options)`.
        bail!(
            "{}: live viewing of a scene needs the simulation API; record it with `rubble run` and view the recording",
            file.display()
        );
    }
    let store = viewer::store::open_recording(&file, args.follow)
        .with_context(|| format!("opening {}", file.display()))?;
    run_replay(store, options)?;
    Ok(ExitCode::SUCCESS)
}
