//! `rubble inspect FILE`: what a recording holds, without reading its frames.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use engine::record::{EventCause, MemberKind, Recording, RunSummary, SpringKind};

pub fn run(file: &Path) -> anyhow::Result<ExitCode> {
    super::recording_check::check(file, super::recording_check::Use::Read)?;
    let recording = Recording::open(file).with_context(|| "cannot inspect the recording")?;
    print!("{}", report(&recording)?);
    Ok(ExitCode::SUCCESS)
}

/// The whole report as text.
fn report(rec: &Recording) -> anyhow::Result<String> {
    let mut out = String::new();
    let header = rec.header();
    let model = &header.model;
    let w = &mut out;
    writeln!(w, "recording        {}", rec.path().display())?;
    writeln!(
        w,
        "format           rubble-recording version {} (written by {})",
        rec.format_version(),
        rec.created_by()
    )?;
    writeln!(w, "scene            {}", header.scene_name)?;

    let kinematic = model.blocks.iter().filter(|b| b.kinematic).count();
    writeln!(
        w,
        "blocks           {} ({kinematic} kinematic)",
        model.blocks.len()
    )?;
    let by_kind = MemberKind::ALL.map(|k| {
        let n = model.blocks.iter().filter(|b| b.kind == k).count();
        (k.name(), n)
    });
    writeln!(w, "  by member kind {}", counts(&by_kind))?;
    writeln!(w, "members          {}", model.members.len())?;
    writeln!(w, "interfaces       {}", model.interfaces.len())?;
    writeln!(w, "springs          {}", model.springs.len())?;
    let by_kind = SpringKind::ALL.map(|k| {
        let n = model.springs.iter().filter(|s| s.kind == k).count();
        (k.name(), n)
    });
    writeln!(w, "  by kind        {}", counts(&by_kind))?;

    let times = rec.times();
    match (times.first(), times.last()) {
        (Some(first), Some(last)) => writeln!(
            w,
            "frames           {}, t = {first:.6} .. {last:.6} s",
            times.len()
        )?,
        _ => writeln!(w, "frames           0")?,
    }
    writeln!(w, "output interval  {} s", header.output_interval)?;

    let events = rec.events()?;
    let mut by_cause: BTreeMap<u8, usize> = BTreeMap::new();
    for e in &events {
        *by_cause.entry(e.cause as u8).or_default() += 1;
    }
    let by_cause: Vec<(&str, usize)> = EventCause::ALL
        .iter()
        .map(|c| (c.name(), by_cause.get(&(*c as u8)).copied().unwrap_or(0)))
        .collect();
    writeln!(w, "events           {}", events.len())?;
    if !events.is_empty() {
        writeln!(w, "  by cause       {}", counts(&by_cause))?;
    }

    if let Some(r) = rec.response()? {
        write_response(w, &r)?;
    }
    match rec.summary() {
        Some(summary) => write_summary(w, &summary)?,
        None => writeln!(
            w,
            "summary          none: the run did not finish (it crashed, was killed, \
             or is still running)"
        )?,
    }
    let stages = rec.load_stages()?;
    if !stages.is_empty() {
        writeln!(w, "load stages")?;
        for s in &stages {
            writeln!(w, "  {s}")?;
        }
    }
    Ok(out)
}

fn write_summary(w: &mut String, s: &RunSummary) -> anyhow::Result<()> {
    writeln!(w, "summary")?;
    writeln!(w, "  status         {}", s.status.label())?;
    writeln!(w, "  steps          {}", s.steps)?;
    writeln!(w, "  wall time      {:.3} s", s.wall_seconds)?;
    writeln!(w, "  time step      {:.4e} s", s.time_step)?;
    writeln!(w, "  end time       {} s", s.end_time)?;
    writeln!(w, "  broken springs {}", s.broken_springs)?;
    writeln!(w, "  separations    {}", s.separations)?;
    writeln!(
        w,
        "  energy error   {:.3e} (of the energy scale)",
        s.energy_error
    )?;
    if !s.stages.is_empty() {
        let total: f64 = s.stages.iter().map(|t| t.seconds).sum();
        let width = s
            .stages
            .iter()
            .map(|t| t.name.len())
            .max()
            .unwrap_or(0)
            .max(5);
        writeln!(
            w,
            "  {:<width$}  {:>10}  {:>10}  {:>6}",
            "stage", "seconds", "calls", "share"
        )?;
        for t in &s.stages {
            let share = if total > 0.0 {
                100.0 * t.seconds / total
            } else {
                0.0
            };
            writeln!(
                w,
                "  {:<width$}  {:>10.3}  {:>10}  {:>5.1}%",
                t.name, t.seconds, t.calls, share
            )?;
        }
    }
    if !s.metrics.is_empty() {
        writeln!(w, "  metrics")?;
        let width = s.metrics.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
        for (name, value) in &s.metrics {
            writeln!(w, "    {name:<width$}  {value}")?;
        }
    }
    Ok(())
}

/// Peaks of the response histories over the main phase (t >= 0).
fn write_response(w: &mut String, r: &engine::record::ResponseHistory) -> anyhow::Result<()> {
    writeln!(
        w,
        "response         peaks over t >= 0, relative to the ground"
    )?;
    for (k, h) in r.storey_height.iter().enumerate() {
        let drift = r.peak(0.0, |s| s.drift_ratio[k][0].hypot(s.drift_ratio[k][1]));
        let disp = r.peak(0.0, |s| {
            s.floor_displacement[k][0].hypot(s.floor_displacement[k][1])
        });
        writeln!(
            w,
            "  storey {} ({h:.2} m)  drift ratio {:.3} %, floor displacement {disp:.4} m",
            k + 1,
            drift * 100.0
        )?;
    }
    writeln!(
        w,
        "  base shear     x {:.1} kN, y {:.1} kN",
        r.peak(0.0, |s| s.base_shear[0]) / 1e3,
        r.peak(0.0, |s| s.base_shear[1]) / 1e3
    )?;
    writeln!(
        w,
        "  vertical reaction {:.1} kN",
        r.peak(0.0, |s| s.vertical_reaction) / 1e3
    )?;
    writeln!(
        w,
        "  roof acceleration {:.3} m/s2",
        r.peak(0.0, |s| s.roof_acceleration[0]
            .hypot(s.roof_acceleration[1]))
    )?;
    writeln!(
        w,
        "  ground         acceleration {:.3} m/s2, velocity {:.3} m/s, displacement {:.3} m",
        r.peak(0.0, |s| s.ground_acceleration[0]
            .hypot(s.ground_acceleration[1])),
        r.peak(0.0, |s| s.ground_velocity[0].hypot(s.ground_velocity[1])),
        r.peak(0.0, |s| s.ground_displacement[0]
            .hypot(s.ground_displacement[1]))
    )?;
    Ok(())
}

/// "column 12, beam 8, ..." leaving out kinds with none.
fn counts(items: &[(&str, usize)]) -> String {
    let shown: Vec<String> = items
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|(name, n)| format!("{name} {n}"))
        .collect();
    if shown.is_empty() {
        "none".into()
    } else {
        shown.join(", ")
    }
}
