//! `rubble run SCENE [-o FILE]`: simulate a scene to an HDF5 recording.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::Context;

use engine::pipeline::Simulation;
use engine::record::{FrameSink, Overwrite, Recorder, RunStatus, RunSummary};

use super::outputs;
use super::progress::Progress;

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Scene file (TOML), e.g. models/frame-3storey-bcj.toml.
    pub scene: PathBuf,
    /// Recording to write (HDF5); default: out/<scene name>.h5, or
    /// out/<scene name>-2.h5, -3, ... when that is taken.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// No progress (bar on a terminal, plain lines otherwise).
    #[arg(short, long)]
    pub quiet: bool,
    /// Replace an existing recording (and debris map) once the new one is complete.
    #[arg(long)]
    pub force: bool,
    /// Largest estimated model memory accepted [GiB]; bigger models are refused
    /// before they are generated.
    #[arg(long, value_name = "GB", default_value_t = 8.0)]
    pub max_memory_gb: f64,
}

/// Default recording path for a scene file: `out/<stem>.h5`, numbered
/// (`out/<stem>-2.h5`, ...) so that it never replaces an earlier run.
pub fn default_output(scene: &Path) -> PathBuf {
    outputs::numbered_recording(scene)
}

/// Exit status of a run whose recording could not be written.
pub const EXIT_WRITE_FAILED: u8 = 3;

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let scene = engine::scene::load(&args.scene)?;
    let overwrite = outputs::overwrite(args.force);
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.scene));
    let map = outputs::debris_map_path(&output);
    let mut written = vec![output.as_path()];
    if scene.effects.contacts {
        written.push(&map);
    }
    outputs::check(
        &written,
        &outputs::scene_inputs(&args.scene, &scene),
        overwrite,
    )?;
    let max_bytes = (args.max_memory_gb.max(0.0) * (1u64 << 30) as f64) as u64;
    engine::model::size::check(&scene, max_bytes)?;
    let model = engine::model::Model::from_scene(&scene);
    let mut sim = Simulation::new(&scene, model)?;
    let recorder = create_recorder_with(&output, &sim, overwrite)?;
    let partial = recorder.partial_path().to_path_buf();
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(recorder)];

    let stop = stop_on_ctrl_c();
    print_header(&scene.name, &sim);
    let mut bar = Progress::new("run", args.quiet);
    let decimals = viewer::annotate::time_decimals(scene.output_interval);
    let summary = sim.run(&mut sinks, &stop, &mut |p| {
        let span = p.end_time - p.start_time;
        let rate = p.steps as f64 / p.wall_seconds.max(1e-9);
        bar.update(
            (p.time - p.start_time) / span,
            &format!(
                "{}  step {}  {:.0} steps/s  {} springs broken",
                viewer::annotate::format_time(p.time, decimals),
                p.steps,
                rate,
                p.broken_springs
            ),
        );
    });
    bar.finish();
    let mut finished = Ok(());
    for s in sinks {
        finished = finished.and(s.finish(&summary));
    }
    if let Err(e) = finished {
        // A write failure (full disk, I/O error): what was committed stays readable.
        print_summary(&sim, &summary, &partial);
        eprintln!("error: {e}");
        eprintln!(
            "the frames written before the failure are readable in {}",
            partial.display()
        );
        return Ok(ExitCode::from(EXIT_WRITE_FAILED));
    }
    report_with(&sim, &summary, &output, &scene, overwrite)?;
    Ok(exit_code(&summary.status))
}

/// A flag that Ctrl-C, SIGTERM and SIGHUP raise: the run then stops at the next
/// step with a complete, readable recording (see [`super::signals`]).
pub fn stop_on_ctrl_c() -> Arc<AtomicBool> {
    super::signals::stop_flag()
}

/// Creates the recording (and its folder) for a simulation; an existing file
/// at `output` is refused.
pub fn create_recorder(output: &Path, sim: &Simulation) -> anyhow::Result<Recorder> {
    create_recorder_with(output, sim, Overwrite::Refuse)
}

/// Creates the recording (and its folder); `overwrite` says whether an existing
/// file at `output` is replaced once the new one is complete.
pub fn create_recorder_with(
    output: &Path,
    sim: &Simulation,
    overwrite: Overwrite,
) -> anyhow::Result<Recorder> {
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    Ok(Recorder::create_with(output, sim.header(), overwrite)?)
}

/// The end-of-run report, with the collapse and debris figures when the scene
/// simulates contacts.
pub fn report(
    sim: &Simulation,
    summary: &RunSummary,
    output: &Path,
    scene: &engine::scene::Scene,
) -> anyhow::Result<()> {
    report_with(sim, summary, output, scene, Overwrite::Refuse)
}

/// [`report`], replacing an existing debris map under [`Overwrite::Replace`].
pub fn report_with(
    sim: &Simulation,
    summary: &RunSummary,
    output: &Path,
    scene: &engine::scene::Scene,
    overwrite: Overwrite,
) -> anyhow::Result<()> {
    print_summary(sim, summary, output);
    crate::cli::outcome::print_outcome(sim);
    if scene.effects.contacts {
        report_collapse(sim, output, &scene.name, overwrite)?;
    }
    Ok(())
}

/// Exit status: 0 completed, 2 non-finite, 3 recording failed, and for a run
/// stopped by a signal 128 + its number (130 Ctrl-C, 143 SIGTERM, 129 SIGHUP).
pub fn exit_code(status: &RunStatus) -> ExitCode {
    match status {
        RunStatus::Completed => ExitCode::SUCCESS,
        RunStatus::Interrupted { .. } => ExitCode::from(super::signals::exit_status()),
        RunStatus::NonFinite { .. } => ExitCode::from(2),
        RunStatus::RecordingFailed { .. } => ExitCode::from(EXIT_WRITE_FAILED),
    }
}

pub fn print_header(name: &str, sim: &Simulation) {
    let w = &sim.world;
    let kinds: Vec<String> = engine::record::MemberKind::ALL
        .iter()
        .filter_map(|&k| {
            let n = w.blocks.info.iter().filter(|i| i.kind == k).count();
            (n > 0).then(|| format!("{n} {}", k.name()))
        })
        .collect();
    let springs: u32 = w.interfaces.spring_count.iter().sum();
    println!("scene      {name}");
    println!("blocks     {} ({})", w.blocks.len(), kinds.join(", "));
    println!("interfaces {}   springs {springs}", w.interfaces.len());
    let est = sim.estimate();
    println!(
        "time step  {:.3e} s (critical {:.3e} s{})",
        sim.time_step(),
        est.critical,
        est.limiting_block
            .map(|b| format!(", set by {}", w.describe_block(b)))
            .unwrap_or_default()
    );
    println!("stages     {}", sim.stage_names().join(" -> "));
    super::applied_motion::print(sim.header().ground_motion.as_ref());
}

/// The debris figures and the top-view debris map next to the recording, for
/// a collapse.
fn report_collapse(
    sim: &Simulation,
    output: &Path,
    name: &str,
    overwrite: Overwrite,
) -> anyhow::Result<()> {
    if let Some(d) = sim.debris() {
        println!(
            "debris     beyond the footprint: +x {:.2} m, -x {:.2} m, +y {:.2} m, -y {:.2} m; max throw {:.2} m; pile {:.2} m",
            d.extent[0], d.extent[1], d.extent[2], d.extent[3], d.max_throw, d.max_height
        );
        let map = outputs::debris_map_path(output);
        outputs::write_atomically(&map, overwrite, |partial| {
            Ok(engine::metrics::map::draw(
                d,
                partial,
                &format!("Debris: {name}"),
            )?)
        })?;
        println!("debris map {}", map.display());
    }
    Ok(())
}

/// Energy-balance error above which the summary warns that the run is suspect.
const BALANCE_WARNING: f64 = 0.05;

/// The end-of-run report: status, figures, the energy balance, stage shares.
pub fn print_summary(sim: &Simulation, s: &RunSummary, output: &Path) {
    println!("status     {}", s.status.label());
    println!(
        "simulated  {:.3} s in {} steps, wall {:.2} s ({:.0} steps/s)",
        s.end_time,
        s.steps,
        s.wall_seconds,
        s.steps as f64 / s.wall_seconds.max(1e-9)
    );
    let springs: u32 = sim.world.interfaces.spring_count.iter().sum();
    let updates = springs as f64 * s.steps as f64 / s.wall_seconds.max(1e-9);
    println!("bonds      {:.1} M spring updates/s", updates / 1e6);
    println!(
        "damage     {} springs broken, {} interfaces separated",
        s.broken_springs, s.separations
    );
    let e = &sim.world.energies;
    println!(
        "energy     kinetic {:.3e} J, strain {:.3e} J, damage {:.3e} J, damping {:.3e} J, input {:.3e} J",
        e.kinetic,
        e.strain,
        e.damage(),
        e.damping,
        e.input_work
    );
    println!(
        "balance    error {:.3} % of the energy scale",
        s.energy_error * 100.0
    );
    if s.energy_error > BALANCE_WARNING {
        println!(
            "warning    the energy balance is off by more than {:.0} %: energy was made or \
             lost unaccounted, so the results are not to be trusted; try a smaller \
             [time_step] safety_factor",
            BALANCE_WARNING * 100.0
        );
    }
    for (name, value) in &s.metrics {
        println!("metric     {name} = {value:.4}");
    }
    let total: f64 = s.stages.iter().map(|t| t.seconds).sum::<f64>().max(1e-12);
    println!("stage timings:");
    for t in &s.stages {
        println!(
            "  {:<14} {:>9.3} s  {:>5.1} %  {:>9} calls",
            t.name,
            t.seconds,
            100.0 * t.seconds / total,
            t.calls
        );
    }
    println!("recording  {}", output.display());
}
