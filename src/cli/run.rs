//! `rubble run SCENE [-o FILE]`: simulate a scene to an HDF5 recording;
//! `rubble run SCENE --resume FILE`: continue a stopped run from its last
//! checkpoint into the same recording (`engine::pipeline::checkpoint`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::Context;

use engine::dynamics::step_levels::{MAX_LEVEL, StepLevels};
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
    #[arg(short, long, conflicts_with = "resume")]
    pub output: Option<PathBuf>,
    /// Continue the stopped run recorded in FILE (interrupted, killed, or
    /// stopped by --stop-at) from its last checkpoint, into the same
    /// recording; FILE may be the recording or its `.partial.h5` file.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Stop at this scene time [s] as an interrupt would, leaving a recording
    /// that --resume continues.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub stop_at: Option<f64>,
    /// Frames between two checkpoints in the recording (0: only when the run
    /// ends); a killed run resumes from the last one.
    #[arg(long, value_name = "FRAMES", default_value_t = DEFAULT_CHECKPOINT_EVERY)]
    pub checkpoint_every: u64,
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

/// Default of `--checkpoint-every`: a run killed outright loses at most the
/// 50 frames since its last checkpoint, while the state (larger than a
/// frame) is written once per 50 frames.
pub const DEFAULT_CHECKPOINT_EVERY: u64 = 50;

/// Exit status of a run whose recording could not be written.
pub const EXIT_WRITE_FAILED: u8 = 3;

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let scene = engine::scene::load(&args.scene)?;
    let overwrite = outputs::overwrite(args.force);
    if let Some(t) = args.stop_at.filter(|t| !t.is_finite()) {
        anyhow::bail!("--stop-at {t}: the time must be a finite number of seconds");
    }
    let output = match &args.resume {
        Some(file) => engine::record::resume::resume_target(file),
        None => args
            .output
            .clone()
            .unwrap_or_else(|| default_output(&args.scene)),
    };
    let map = outputs::debris_map_path(&output);
    let inputs = outputs::scene_inputs(&args.scene, &scene);
    // A resumed run writes its own recording again, and its debris map.
    let map_overwrite = if args.resume.is_some() {
        Overwrite::Replace
    } else {
        overwrite
    };
    let mut written = Vec::new();
    if args.resume.is_none() {
        written.push(output.as_path());
    }
    if scene.effects.contacts {
        written.push(&map);
    }
    let capacity = crate::cli::capacity::paths(&output);
    if scene.pushover.is_some() {
        written.extend(capacity.iter().map(|p| p.as_path()));
    }
    outputs::check(&written, &inputs, map_overwrite)?;
    let max_bytes = (args.max_memory_gb.max(0.0) * (1u64 << 30) as f64) as u64;
    engine::model::size::check(&scene, max_bytes)?;
    let model = engine::model::Model::from_scene(&scene);
    let mut sim = Simulation::new(&scene, model)?;
    sim.enable_checkpoints(args.checkpoint_every);
    if let Some(t) = args.stop_at {
        sim.stop_at(t);
    }
    let recorder = match &args.resume {
        Some(file) => resume_recorder(file, &mut sim, &inputs, overwrite)?,
        None => create_recorder_with(&output, &sim, overwrite)?,
    };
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
    report_with(&sim, &summary, &output, &scene, map_overwrite)?;
    if let RunStatus::Interrupted { time } = summary.status {
        println!(
            "stopped    at t = {time:.6} s; continue with: rubble run {} --resume {}",
            args.scene.display(),
            output.display()
        );
        // A stop asked for with --stop-at is the run doing what it was told.
        if super::signals::received().is_none() && args.stop_at.is_some() {
            return Ok(ExitCode::SUCCESS);
        }
    }
    Ok(exit_code(&summary.status))
}

/// Takes the last sound checkpoint of the recording `file` into `sim` and
/// opens the recording to go on from it; refuses (with the reason) a
/// recording that cannot be resumed by this scene.
fn resume_recorder(
    file: &Path,
    sim: &mut Simulation,
    inputs: &[PathBuf],
    overwrite: Overwrite,
) -> anyhow::Result<Recorder> {
    if let Some(input) = inputs
        .iter()
        .find(|i| engine::record::target::same_file(file, i))
    {
        anyhow::bail!(
            "{}: this is an input of the run ({}), not a recording",
            file.display(),
            input.display()
        );
    }
    super::recording_check::check(file, super::recording_check::Use::Resume)?;
    let (saved, notes) = engine::record::resume::latest_checkpoint(file, &sim.scene_sha256())?;
    for note in notes {
        eprintln!("warning: {}: {note}", file.display());
    }
    sim.restore(&saved.state, &saved.wall)
        .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    println!(
        "resuming   {} from t = {:.6} s (step {}, frame {})",
        file.display(),
        saved.time,
        saved.step,
        saved.rows.frames
    );
    Ok(Recorder::resume(file, sim.header(), &saved, overwrite)?)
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
    crate::cli::capacity::report(sim, output, &scene.name, overwrite)?;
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
            let n = w.bodies.blocks.info.iter().filter(|i| i.kind == k).count();
            (n > 0).then(|| format!("{n} {}", k.name()))
        })
        .collect();
    let springs: u32 = w.topology.interfaces.spring_count.iter().sum();
    println!("scene      {name}");
    println!(
        "blocks     {} ({})",
        w.bodies.blocks.len(),
        kinds.join(", ")
    );
    println!(
        "interfaces {}   springs {springs}",
        w.topology.interfaces.len()
    );
    let est = sim.estimate();
    println!(
        "time step  {:.3e} s (critical {:.3e} s{})",
        sim.time_step(),
        est.critical,
        est.limiting_block
            .map(|b| format!(", set by {}", w.describe_block(b)))
            .unwrap_or_default()
    );
    print_step_levels(&sim.step_levels());
    println!("stages     {}", sim.stage_names().join(" -> "));
    super::applied_motion::print(sim.header().ground_motion.as_ref());
}

/// The blocks by their own critical step, in octaves of the model's, and the
/// bond work left if each interface stepped at its finer block's rate.
fn print_step_levels(levels: &StepLevels) {
    let bins: Vec<String> = levels
        .blocks
        .iter()
        .zip(&levels.springs)
        .enumerate()
        .filter(|(_, (b, s))| **b + **s > 0)
        .map(|(k, (b, s))| {
            let at = if k == MAX_LEVEL {
                format!("≥{}×", 1u32 << k)
            } else {
                format!("{}–{}×", 1u32 << k, 1u32 << (k + 1))
            };
            format!("{at}: {b} blocks, {s} springs")
        })
        .collect();
    if bins.is_empty() {
        return;
    }
    println!(
        "own steps  {} (multi-rate bonds would do {:.1} % of the spring updates)",
        bins.join("; "),
        100.0 * levels.bond_work_share()
    );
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
    let springs: u32 = sim.world.topology.interfaces.spring_count.iter().sum();
    let updates = springs as f64 * s.steps as f64 / s.wall_seconds.max(1e-9);
    println!("bonds      {:.1} M spring updates/s", updates / 1e6);
    println!(
        "damage     {} springs broken, {} interfaces separated",
        s.broken_springs, s.separations
    );
    let e = &sim.world.ledger.energies;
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
    let stages = sim.load_stages();
    for s in stages {
        println!("load stage {s}");
    }
    for name in sim.load_stage_names().iter().skip(stages.len()) {
        println!("load stage {name}: not reached");
    }
    for (name, value) in &s.metrics {
        println!("metric     {name} = {value:.4}");
    }
    let total: f64 = s.stages.iter().map(|t| t.seconds).sum::<f64>().max(1e-12);
    println!("stage timings:");
    let phases = sim.stage_phases();
    for t in &s.stages {
        println!(
            "  {:<14} {:>9.3} s  {:>5.1} %  {:>9} calls",
            t.name,
            t.seconds,
            100.0 * t.seconds / total,
            t.calls
        );
        // The phases of the steps this process ran (a resumed run's stage
        // row also holds the time before its checkpoint), so each share is
        // of the phases' sum.
        let own = phases.iter().find(|(name, _)| *name == t.name);
        let own = own.map_or(&[][..], |(_, p)| p.as_slice());
        let sum: f64 = own.iter().map(|p| p.1).sum::<f64>().max(1e-12);
        for &(phase, seconds) in own {
            println!(
                "    {:<12} {:>9.3} s  {:>5.1} % of its phases",
                phase,
                seconds,
                100.0 * seconds / sum,
            );
        }
    }
    println!("recording  {}", output.display());
}
