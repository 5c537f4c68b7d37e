//! `rubble study intensity`: a ground-motion scene at increasing PGA levels
//! until it collapses, either by the scene's shaking-table protocol
//! (`[ground_motion] levels_g`, one run) or one run per `--levels` entry.

use std::fmt::Write as _;
use std::process::ExitCode;

use anyhow::Context;
use engine::record::{FrameSink, Recorder, RecordingHeader};
use engine::study::intensity::{self, FirstYield, Level, Outcome};

use super::progress::{Progress, ProgressSink};
use super::study::IntensityArgs;

pub fn run(args: IntensityArgs) -> anyhow::Result<ExitCode> {
    let scene = engine::scene::load(&args.scene)?;
    let overwrite = super::outputs::overwrite(args.force);
    let inputs = super::outputs::scene_inputs(&args.scene, &scene);
    if let Some(t) = &args.table {
        super::outputs::check(&[t], &inputs, overwrite)?;
    }
    std::fs::create_dir_all(&args.record_dir)
        .with_context(|| format!("cannot create {}", args.record_dir.display()))?;
    let stem = args
        .scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let mut recorded = Vec::new();
    let mut recorder = |header: &RecordingHeader, label: &str| {
        let path = args.record_dir.join(format!("{stem}-{label}.h5"));
        println!("running    {label} -> {}", path.display());
        let r = Recorder::create_with(&path, header, overwrite)?;
        recorded.push(path);
        let progress = Progress::new(label, args.quiet);
        let progress = ProgressSink::new(progress, scene.end_time, header.output_interval);
        Ok(vec![Box::new(r) as Box<dyn FrameSink>, Box::new(progress)])
    };
    let outcome = intensity::run(&scene, &args.levels, &mut recorder)?;
    let md = table(&outcome);
    println!("\n{md}");
    println!(
        "{} levels, {} recording(s), {:.0} s of runs",
        outcome.levels.len(),
        recorded.len(),
        outcome.wall_seconds
    );
    if let Some(t) = &args.table {
        super::outputs::write_atomically(t, overwrite, |partial| {
            Ok(std::fs::write(partial, &md)?)
        })?;
        println!("table      {}", t.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn time(t: Option<f64>) -> String {
    t.map_or("—".into(), |t| format!("{t:.2} s"))
}

fn place(y: &Option<FirstYield>) -> String {
    y.as_ref()
        .map_or("—".into(), |y| format!("{:.2} s, {}", y.time, y.place))
}

/// The levels as a Markdown table, then the thresholds and the mechanism.
pub fn table(o: &Outcome) -> String {
    let levels = &o.levels;
    let mut s = String::new();
    let n = levels.first().map_or(0, |l| l.peak_drift.len());
    let storeys: Vec<String> = (1..=n).map(|k| format!("drift {k} [%]")).collect();
    let _ = writeln!(
        s,
        "| PGA [g] | window [s] | first crack | first yield | first column-end yield | broken springs | separations | {} | roof drop [m] | collapsed |",
        storeys.join(" | ")
    );
    let _ = writeln!(s, "|{}", "---:|".repeat(9 + n));
    for l in levels {
        let cells: Vec<String> = l
            .peak_drift
            .iter()
            .map(|d| format!("{:.2}", d * 100.0))
            .collect();
        let window = match (l.window.0, l.window.1.is_finite()) {
            (_, true) => format!("{:.1}–{:.1}", l.window.0, l.window.1),
            (t, false) if t > 0.0 => format!("{t:.1}–end"),
            _ => "own run".into(),
        };
        let _ = writeln!(
            s,
            "| {:.2} | {window} | {} | {} | {} | {} | {} | {} | {:.3} | {} |",
            l.pga_g,
            time(l.first_crack),
            place(&l.first_yield),
            place(&l.first_column_yield),
            l.broken_springs,
            l.separations,
            cells.join(" | "),
            l.roof_drop,
            if l.collapsed { "yes" } else { "no" },
        );
    }
    let first = |f: &dyn Fn(&Level) -> bool| {
        levels
            .iter()
            .find(|l| f(l))
            .map_or("not reached".into(), |l| format!("{:.2} g", l.pga_g))
    };
    let _ = writeln!(s);
    if o.cracked_by_gravity {
        let _ = writeln!(s, "* cracks already open under gravity, before any shaking");
    }
    let _ = writeln!(
        s,
        "* first cracking in shaking at PGA {}",
        first(&|l| l.first_crack.is_some())
    );
    let _ = writeln!(
        s,
        "* first yield at PGA {}",
        first(&|l| l.first_yield.is_some())
    );
    let _ = writeln!(
        s,
        "* first column-end yield at PGA {}",
        first(&|l| l.first_column_yield.is_some())
    );
    let _ = writeln!(s, "* collapse at PGA {}", first(&|l| l.collapsed));
    let peak = levels
        .iter()
        .flat_map(|l| {
            l.peak_drift
                .iter()
                .enumerate()
                .map(move |(k, d)| (k + 1, *d))
        })
        .fold((0, 0.0f64), |a, b| if b.1 > a.1 { b } else { a });
    let _ = writeln!(
        s,
        "* largest storey drift before collapse: {:.2} % in storey {}",
        peak.1 * 100.0,
        peak.0
    );
    if let Some(l) = levels.iter().find(|l| l.collapsed) {
        let seq: Vec<String> = o
            .collapse
            .storey_failures
            .iter()
            .filter(|(_, t)| *t >= l.window.0)
            .map(|(k, t)| format!("storey {k} at {t:.2} s"))
            .collect();
        if seq.is_empty() {
            let _ = writeln!(
                s,
                "* no storey lost its height at a column line: the frame came down in one piece, hinged at its column ends"
            );
        } else {
            let _ = writeln!(
                s,
                "* storeys failing in the collapse level: {}",
                seq.join(", ")
            );
        }
        let c = &o.collapse;
        let _ = writeln!(
            s,
            "* at the end: roof down {:.2} m and moved {:.2} m towards {:.0}°, columns tilted {:.0}°",
            c.roof_drop, c.roof_drift, c.overturning_direction_deg, c.overturning_angle_deg
        );
        if let Some(d) = &o.debris {
            let _ = writeln!(
                s,
                "* debris beyond the footprint: +x {:.2} m, −x {:.2} m, +y {:.2} m, −y {:.2} m; pile {:.2} m",
                d.extent[0], d.extent[1], d.extent[2], d.extent[3], d.max_height
            );
        }
    }
    s
}
