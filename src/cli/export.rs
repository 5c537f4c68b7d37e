//! `rubble export FILE.h5 --csv DIR`: the response histories, the energies and
//! counters per frame, the events and the summary metrics as CSV files with the
//! units in the headers, for spreadsheets and pandas (docs/results.md).
//! `--paraview DIR` (or `--vtk`) writes the blocks as a ParaView time series
//! ([`super::paraview`], docs/paraview.md).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use engine::record::{Energies, Overwrite, Recording};

use super::outputs;

#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The recording (.h5) to export.
    pub file: PathBuf,
    /// Folder to write the CSV files into (created if missing).
    #[arg(long, value_name = "DIR", required_unless_present = "paraview")]
    pub csv: Option<PathBuf>,
    /// Folder to write a ParaView time series into (created if missing):
    /// <name>.pvd, one .vtu of hexahedra per frame (docs/paraview.md).
    #[arg(long, visible_alias = "vtk", value_name = "DIR")]
    pub paraview: Option<PathBuf>,
    /// Replace files an earlier export left (each once the new one is complete).
    #[arg(long)]
    pub force: bool,
}

/// File names written, in order.
pub const FILES: [&str; 4] = ["histories.csv", "events.csv", "summary.csv", "storeys.csv"];

pub fn run(args: ExportArgs) -> anyhow::Result<ExitCode> {
    super::recording_check::check(&args.file, super::recording_check::Use::Read)?;
    let rec = Recording::open(&args.file).with_context(|| "cannot export the recording")?;
    let overwrite = outputs::overwrite(args.force);
    let inputs = [args.file.clone()];
    // Every name is checked before anything is written: a refusal leaves the
    // folders as they were.
    let csv_files: Option<Vec<PathBuf>> = args
        .csv
        .as_ref()
        .map(|dir| FILES.iter().map(|name| dir.join(name)).collect());
    if let Some(files) = &csv_files {
        let refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
        outputs::check(&refs, &inputs, overwrite)?;
    }
    let series = args
        .paraview
        .as_ref()
        .map(|dir| super::paraview::Series::of(&rec, dir));
    if let Some(series) = &series {
        let files = series.files();
        let refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
        outputs::check(&refs, &inputs, overwrite)?;
    }
    if let (Some(dir), Some(files)) = (&args.csv, &csv_files) {
        csv(&rec, dir, files, overwrite)?;
    }
    if let Some(series) = &series {
        let (pvd, frames) = series.export(&rec, overwrite)?;
        println!(
            "wrote {} ({frames} time steps, {} blocks each)",
            pvd.display(),
            rec.header().model.blocks.len()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The CSV files of [`FILES`] in `dir` (`paths`: their paths there), each
/// written under a temporary name and moved into place when complete.
fn csv(rec: &Recording, dir: &Path, paths: &[PathBuf], overwrite: Overwrite) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let texts = [histories(rec)?, events(rec)?, summary(rec), storeys(rec)?];
    for (path, text) in paths.iter().zip(texts) {
        outputs::write_atomically(path, overwrite, |partial| {
            Ok(std::fs::write(partial, &text)?)
        })?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Shortest text that reads back as the same `f64`.
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// One row per frame: time, energies, counters, then the response histories.
fn histories(rec: &Recording) -> anyhow::Result<String> {
    let times = rec.times();
    let energies = rec.energies_all()?;
    let counters = rec.counters_all()?;
    let response = rec.response()?;
    let storeys = response.as_ref().map_or(0, |r| r.storey_height.len());
    let mut head: Vec<String> = vec!["time [s]".into()];
    head.extend(Energies::NAMES.iter().map(|n| format!("{n} energy [J]")));
    head.extend(["broken_springs [1]", "separations [1]", "contacts [1]"].map(String::from));
    if response.is_some() {
        for k in 1..=storeys {
            for a in ["x", "y"] {
                head.push(format!("floor_{k}_displacement_{a} [m]"));
            }
        }
        for k in 1..=storeys {
            for a in ["x", "y"] {
                head.push(format!("storey_{k}_drift_ratio_{a} [1]"));
            }
        }
        head.extend(
            [
                "base_shear_x [N]",
                "base_shear_y [N]",
                "vertical_reaction [N]",
                "roof_acceleration_x [m/s^2]",
                "roof_acceleration_y [m/s^2]",
                "roof_acceleration_z [m/s^2]",
            ]
            .map(String::from),
        );
        for (what, unit) in [
            ("acceleration", "m/s^2"),
            ("velocity", "m/s"),
            ("displacement", "m"),
        ] {
            for a in ["x", "y", "z"] {
                head.push(format!("ground_{what}_{a} [{unit}]"));
            }
        }
    }
    let mut out = head.join(",") + "\n";
    for (i, t) in times.iter().enumerate() {
        let mut row: Vec<String> = vec![num(*t)];
        if let Some(e) = energies.get(i) {
            row.extend(e.to_array().map(num));
        }
        if let Some(c) = counters.get(i) {
            row.extend([c.broken_springs, c.separations, c.contacts].map(|v| v.to_string()));
        }
        if let Some(s) = response.as_ref().and_then(|r| r.samples.get(i)) {
            row.extend(s.floor_displacement.iter().flatten().map(|v| num(*v)));
            row.extend(s.drift_ratio.iter().flatten().map(|v| num(*v)));
            row.extend([s.base_shear[0], s.base_shear[1], s.vertical_reaction].map(num));
            row.extend(s.roof_acceleration.map(num));
            for v in [
                s.ground_acceleration,
                s.ground_velocity,
                s.ground_displacement,
            ] {
                row.extend(v.map(num));
            }
        }
        let _ = writeln!(out, "{}", row.join(","));
    }
    Ok(out)
}

/// The failure sequence, with the members of each interface.
fn events(rec: &Recording) -> anyhow::Result<String> {
    let m = &rec.header().model;
    let mut out = String::from("time [s],cause,interface,spring,member_a,member_b\n");
    let label = |blk: u32| {
        m.blocks
            .get(blk as usize)
            .and_then(|b| m.members.get(b.member as usize))
            .map_or(String::new(), |r| quote(&r.label))
    };
    for e in rec.events()? {
        let iface = m.interfaces.get(e.interface as usize);
        let spring = if e.spring == u32::MAX {
            String::new()
        } else {
            e.spring.to_string()
        };
        let _ = writeln!(
            out,
            "{},{},{},{spring},{},{}",
            num(e.time),
            e.cause.name(),
            e.interface,
            iface.map_or(String::new(), |i| label(i.block_a)),
            iface.map_or(String::new(), |i| label(i.block_b)),
        );
    }
    Ok(out)
}

/// Unit of a metric from its name's suffix (docs/results.md).
fn unit_of(name: &str) -> &'static str {
    const SUFFIXES: [(&str, &str); 7] = [
        ("_m_s2", "m/s^2"),
        ("_m_s", "m/s"),
        ("_s", "s"),
        ("_m", "m"),
        ("_n", "N"),
        ("_j", "J"),
        ("_deg", "deg"),
    ];
    SUFFIXES
        .iter()
        .find(|(s, _)| name.ends_with(s))
        .map_or("1", |(_, u)| u)
}

/// Summary figures: status, steps, times, and every named metric.
fn summary(rec: &Recording) -> String {
    let mut out = String::from("name,value,unit\n");
    let Some(s) = rec.summary() else {
        out.push_str("status,unfinished,\n");
        return out;
    };
    let _ = writeln!(out, "status,{},", quote(&s.status.label()));
    let _ = writeln!(out, "steps,{},1", s.steps);
    let _ = writeln!(out, "end_time,{},s", num(s.end_time));
    let _ = writeln!(out, "time_step,{},s", num(s.time_step));
    let _ = writeln!(out, "wall_seconds,{},s", num(s.wall_seconds));
    let _ = writeln!(out, "broken_springs,{},1", s.broken_springs);
    let _ = writeln!(out, "separations,{},1", s.separations);
    let _ = writeln!(out, "energy_error,{},1", num(s.energy_error));
    for (name, value) in &s.metrics {
        let _ = writeln!(out, "{name},{},{}", num(*value), unit_of(name));
    }
    out
}

/// Storey heights at rest.
fn storeys(rec: &Recording) -> anyhow::Result<String> {
    let mut out = String::from("storey,height [m]\n");
    if let Some(r) = rec.response()? {
        for (k, h) in r.storey_height.iter().enumerate() {
            let _ = writeln!(out, "{},{}", k + 1, num(*h));
        }
    }
    Ok(out)
}

/// A CSV field, quoted when it holds a comma, quote or line break.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
