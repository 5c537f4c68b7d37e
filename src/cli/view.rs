//! `rubble view`: the window, over a recording (optionally one still being
//! written), or over a scene simulated live and steered from the window.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::Ordering;

use anyhow::anyhow;
use clap::Args;
use engine::pipeline::Simulation;
use engine::record::{ChannelSink, FrameSink, SinkError};
use viewer::app::{WindowOptions, run_live, run_replay};

use super::run as batch;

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
    /// Live mode: where the run is recorded; default out/<scene name>.h5.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Draw this many frames, then exit (checks that the window works).
    #[arg(long, value_name = "FRAMES")]
    pub smoke_test: Option<u32>,
    /// What to hide at the start (the "show" panel changes it later).
    #[command(flatten)]
    pub show: super::render::FilterArgs,
}

pub fn run(args: ViewArgs) -> anyhow::Result<ExitCode> {
    let mut options = WindowOptions {
        title: "rubble".into(),
        follow: args.follow,
        frames: args.smoke_test,
        filter: viewer::filter::BlockFilter::default(),
    };
    let Some(file) = args.file else {
        let header = viewer::synthetic::building(3, 4, 2);
        let frames = viewer::synthetic::collapse(&header, 40, 2.0);
        let store =
            viewer::FrameStore::new(Box::new(viewer::store::MemorySource::new(header, frames)));
        options.title = "rubble — demo".into();
        options.filter = args.show.filter_for(&store)?;
        run_replay(store, options)?;
        return Ok(ExitCode::SUCCESS);
    };
    options.title = format!("rubble — {}", file.display());
    if file.extension().is_some_and(|e| e == "toml") {
        return live(&file, args.output, &args.show, options);
    }
    let store = super::inputs::open_store(&file, args.follow)?;
    options.filter = args.show.filter_for(&store)?;
    run_replay(store, options)?;
    Ok(ExitCode::SUCCESS)
}

/// Simulates `scene` on a thread, recording it and streaming it to the window;
/// the window sends pause, resume, removals and stop back. Closing the window
/// stops the run; the recording is complete up to that instant.
fn live(
    scene: &Path,
    output: Option<PathBuf>,
    show: &super::render::FilterArgs,
    mut options: WindowOptions,
) -> anyhow::Result<ExitCode> {
    let scene_file = scene;
    let scene = engine::scene::load(scene_file)?;
    let model = engine::model::Model::from_scene(&scene);
    let mut sim = Simulation::new(&scene, model)?;
    options.filter = show.filter();
    options
        .filter
        .check(&sim.header().model)
        .map_err(|e| anyhow!("--storeys: {e}"))?;
    let output = output.unwrap_or_else(|| batch::default_output(scene_file));
    let recorder = batch::create_recorder(&output, &sim)?;
    let (frames_tx, frames_rx) = crossbeam_channel::unbounded();
    let (commands_tx, commands_rx) = crossbeam_channel::unbounded();
    let (progress_tx, progress_rx) = crossbeam_channel::unbounded();
    sim.listen(commands_rx);
    let sink = ChannelSink::new(frames_tx, sim.header())?;
    batch::print_header(&scene.name, &sim);
    let flag = batch::stop_on_ctrl_c();
    let (report_scene, report_output) = (scene.clone(), output.clone());
    let engine = std::thread::spawn(move || {
        let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(recorder), Box::new(sink)];
        // For the window's progress bar; it is gone once the window closes.
        let summary = sim.run(&mut sinks, &flag, &mut |p| {
            let _ = progress_tx.send(*p);
        });
        let mut finished = Ok(());
        for s in sinks {
            match s.finish(&summary) {
                // The window may close first: only the recording must finish.
                Ok(()) | Err(SinkError::Disconnected) => {}
                Err(e) => finished = Err(e),
            }
        }
        if flag.load(Ordering::Relaxed) {
            // Ctrl-C in the terminal ends the whole program, window included.
            let _ = finished
                .map_err(anyhow::Error::from)
                .and_then(|()| batch::report(&sim, &summary, &report_output, &report_scene));
            std::process::exit(130);
        }
        (sim, summary, finished)
    });
    let shown = run_live(frames_rx, commands_tx, progress_rx, options);
    let (sim, summary, finished) = engine
        .join()
        .map_err(|_| anyhow!("the simulation thread panicked"))?;
    finished?;
    batch::report(&sim, &summary, &output, &scene)?;
    shown?;
    // Closing the window is the normal end of a live run, whether or not the
    // simulation had reached its end time.
    Ok(match summary.status {
        engine::record::RunStatus::NonFinite { .. } => ExitCode::from(2),
        _ => ExitCode::SUCCESS,
    })
}
