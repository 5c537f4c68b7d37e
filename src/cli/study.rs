//! `rubble study accuracy`: what accuracy costs in time. The sweep and the
//! tables are the engine's (`engine::study`); this writes them and the plot.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;

use engine::study::{self, Case, ExampleSource, Outcome, Sweep};

use super::outputs;
use super::plot;
use super::progress::Progress;

#[derive(clap::Subcommand, Debug)]
pub enum StudyCommand {
    /// Error against wall time over the time-step factor, blocks per member,
    /// lattice fineness, spring placement and impact law, on reference problems.
    Accuracy(AccuracyArgs),
    /// A ground-motion scene at increasing PGA levels until it collapses: PGA at
    /// first cracking, first yield and collapse, peak storey drifts, mechanism.
    Intensity(IntensityArgs),
}

#[derive(clap::Args, Debug)]
pub struct IntensityArgs {
    /// Scene with a [ground_motion] section, e.g. models/shaking-table-3storey.toml.
    pub scene: PathBuf,
    /// Without a `levels_g` protocol in the scene: PGA levels [g], one run
    /// each on the undamaged frame, in order until one collapses it.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.1,0.2,0.4,0.8,1.2,1.6,2.0,2.5,3.0,4.0"
    )]
    pub levels: Vec<f64>,
    /// Folder for the recordings (<scene>-protocol.h5 or <scene>-<pga>g.h5).
    #[arg(
        short = 'o',
        long = "output",
        alias = "record-dir",
        value_name = "DIR",
        default_value = "out"
    )]
    pub record_dir: PathBuf,
    /// Markdown table of the levels to write (printed in any case).
    #[arg(long)]
    pub table: Option<PathBuf>,
    /// No progress (bar on a terminal, plain lines otherwise).
    #[arg(short, long)]
    pub quiet: bool,
    /// Replace recordings and the table an earlier study left (each once the
    /// new one is complete).
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args, Debug)]
pub struct AccuracyArgs {
    /// Two values of each choice (about a minute) instead of the full sweep;
    /// with --examples, short runs of coarse models (a check, not a study).
    #[arg(long)]
    pub quick: bool,
    /// Sweep the two bundled examples (demolition, shaking table) against their
    /// finest runs instead of the reference problems: examples.md and
    /// examples.png (about 40 minutes on 2 cores).
    #[arg(long)]
    pub examples: bool,
    /// Folder of the bundled scenes, for --examples.
    #[arg(long, default_value = "models")]
    pub models: PathBuf,
    /// Folder for README.md and the plot (the published study is
    /// docs/accuracy-cost: `-o docs/accuracy-cost` replaces it).
    #[arg(
        short,
        long = "output",
        alias = "out",
        default_value = "out/accuracy-cost"
    )]
    pub out: PathBuf,
    /// No progress (bar on a terminal, plain lines otherwise).
    #[arg(short, long)]
    pub quiet: bool,
    /// Replace the report and plot an earlier study left in the folder (each
    /// once the new one is complete).
    #[arg(long)]
    pub force: bool,
}

/// Names of the plots beside the reports.
pub const PLOT: &str = "error-vs-time.png";
pub const EXAMPLES_PLOT: &str = "examples.png";

pub fn run(cmd: StudyCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        StudyCommand::Accuracy(args) => accuracy(args),
        StudyCommand::Intensity(args) => super::intensity::run(args),
    }
}

fn accuracy(args: AccuracyArgs) -> anyhow::Result<ExitCode> {
    // Fail before the sweep, not after it, if the plot cannot have text or
    // the report would replace an earlier one without --force.
    let font = plot::load_font()?;
    let (report, png) = if args.examples {
        (args.out.join("examples.md"), args.out.join(EXAMPLES_PLOT))
    } else {
        (args.out.join("README.md"), args.out.join(PLOT))
    };
    let overwrite = outputs::overwrite(args.force);
    outputs::check(&[&report, &png], &[], overwrite)?;
    let cases = if args.examples {
        study::examples::cases(args.quick)
    } else if args.quick {
        study::cases(Sweep::Quick)
    } else {
        study::cases(Sweep::Full)
    };
    let source = ExampleSource {
        models: args.models.clone(),
        quick: args.quick,
    };
    let started = Instant::now();
    let mut runs: Vec<(Case, Outcome)> = Vec::with_capacity(cases.len());
    let mut progress = Progress::new("study", args.quiet);
    for (k, case) in cases.iter().enumerate() {
        progress.update(
            k as f64 / cases.len() as f64,
            &format!("case {}/{}: {}", k + 1, cases.len(), case.problem.title()),
        );
        // A setting that two groups share (the base) runs once.
        let done = runs.iter().find(|(c, _)| c.same_run(case));
        let o = match done {
            Some((_, o)) => *o,
            None => match case.problem.run(&case.settings, &source) {
                Ok(o) => o,
                // A run that blows up is a result of the study, not its end.
                Err(e @ study::StudyError::Run { .. }) => {
                    progress.suspend(|| println!("        {e}"));
                    Outcome::stopped(case)
                }
                Err(e) => {
                    return Err(e).with_context(|| {
                        format!("{} with {}", case.problem.title(), case.settings.label())
                    });
                }
            },
        };
        let result = if !o.measured.is_finite() {
            "stopped: diverged".to_string()
        } else if case.problem.is_example() {
            let (_, unit) = case.problem.quantity();
            format!("{:>9.4} {unit:<2}", o.measured)
        } else {
            format!("error {:+9.4} %", o.error * 100.0)
        };
        progress.suspend(|| {
            println!(
                "[{:>2}/{}] {:<36} {:<44} {result}  {:7.2} s",
                k + 1,
                cases.len(),
                case.problem.title(),
                study::report::setting_of(case),
                o.wall_seconds
            )
        });
        runs.push((*case, o));
    }
    progress.update(1.0, &format!("{} cases run", cases.len()));
    progress.finish();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let command = format!(
        "cargo run --release --bin rubble -- study accuracy{}{} -o {}{}",
        if args.examples { " --examples" } else { "" },
        if args.quick { " --quick" } else { "" },
        args.out.display(),
        if args.force { " --force" } else { "" }
    );
    let md = if args.examples {
        study::examples::against_finest(&mut runs);
        study::report::examples_markdown(&runs, args.quick, &command, &machine(), EXAMPLES_PLOT)
    } else {
        study::report::markdown(&runs, &command, &machine(), PLOT)
    };
    outputs::write_atomically(&report, overwrite, |partial| {
        Ok(std::fs::write(partial, md)?)
    })?;
    outputs::write_atomically(&png, overwrite, |partial| {
        plot::error_against_time(&runs, partial, font)
    })?;
    println!(
        "{} runs in {:.0} s; wrote {} and {}",
        runs.len(),
        started.elapsed().as_secs_f64(),
        report.display(),
        png.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Cores, processor and memory of this machine, for the report.
fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cpu = read_field(Path::new("/proc/cpuinfo"), "model name");
    let mem = read_field(Path::new("/proc/meminfo"), "MemTotal")
        .and_then(|m| m.split_whitespace().next()?.parse::<f64>().ok())
        .map(|kb| format!(", {:.0} GiB memory", kb / 1024.0 / 1024.0));
    format!(
        "{cores} cores{}{}, {} rayon threads, release build",
        cpu.map(|c| format!(" ({c})")).unwrap_or_default(),
        mem.unwrap_or_default(),
        rayon::current_num_threads()
    )
}

fn read_field(file: &Path, key: &str) -> Option<String> {
    let text = std::fs::read_to_string(file).ok()?;
    text.lines()
        .find(|l| l.starts_with(key))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}
