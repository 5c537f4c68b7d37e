//! `rubble sweep plan`: the tasks and runs a sweep implies, each checked (its
//! scene validated, its model sized, its time step estimated) and costed.

use std::path::Path;
use std::process::ExitCode;

use engine::sweep::plan::Work;

use super::duration;

pub fn run(path: &Path) -> anyhow::Result<ExitCode> {
    let sweep = super::load(path)?;
    let plan = sweep.plan();
    let est = sweep.estimate(&plan)?;
    println!("sweep      {}", sweep.name);
    println!("scene      {}", sweep.scene.display());
    println!("output     {}", sweep.output.display());
    println!(
        "axes       {} record(s){}, {}",
        sweep.records.len().max(1),
        if sweep.records.is_empty() {
            " (the scene's own)"
        } else {
            ""
        },
        intensity(&sweep.intensity)
    );
    for a in &sweep.vary {
        let labels: Vec<&str> = a.values.iter().map(|(l, _)| l.as_str()).collect();
        println!("           {}: {}", a.name, labels.join(", "));
    }
    println!();
    println!(
        "{:>5}  {:<48} {:>5} {:>7} {:>8} {:>9} {:>10}",
        "task", "runs", "n", "blocks", "springs", "steps/run", "est. cost"
    );
    for (t, e) in plan.iter().zip(&est) {
        let (spec, _) = sweep.first_run(t)?;
        let what = match t.work {
            Work::One(_) => spec.label.clone(),
            Work::Ida(h) => {
                let first = spec.label.rsplit_once(" / ").map_or("", |(a, _)| a);
                format!("{first} / IDA {:.3}..{:.3} g", h.start, h.max)
            }
        };
        println!(
            "{:>5}  {:<48} {:>5} {:>7} {:>8} {:>9} {:>10}",
            t.index,
            what,
            if matches!(t.work, Work::Ida(_)) {
                format!("≤{}", e.runs)
            } else {
                e.runs.to_string()
            },
            e.blocks,
            e.springs,
            e.steps,
            duration(e.seconds())
        );
    }
    let runs: usize = est.iter().map(|e| e.runs).sum();
    let total: f64 = est.iter().map(|e| e.seconds()).sum();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let bound = if matches!(sweep.intensity, engine::sweep::Intensity::Ida(_)) {
        "at most "
    } else {
        ""
    };
    println!();
    println!(
        "{} task(s), {bound}{runs} run(s): {bound}{} of one core at {:.0} M spring updates/s \
         ([cost] spring_updates_per_s; `rubble bench` measures it), about {} on {cores} cores",
        plan.len(),
        duration(total),
        sweep.rate / 1e6,
        duration(total / cores.min(plan.len()).max(1) as f64)
    );
    let done = plan
        .iter()
        .filter_map(|t| match t.work {
            Work::One(l) => sweep.run(t, l).ok(),
            Work::Ida(_) => None,
        })
        .filter(|(s, _)| engine::sweep::result::done(s).is_some())
        .count();
    if done > 0 {
        println!(
            "{done} run(s) already finished in {} (skipped by `rubble sweep run`)",
            sweep.output.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn intensity(i: &engine::sweep::Intensity) -> String {
    use engine::sweep::Intensity::*;
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match i {
        Base => "the scene's own intensity".into(),
        Pga(v) => format!("PGA {} g", list(v)),
        Scale(v) => format!("scale {}", list(v)),
        Ida(h) => format!(
            "IDA from {} g in steps of {} g (x{} each), up to {} g, bisected to {} g",
            h.start, h.step, h.growth, h.max, h.tolerance
        ),
    }
}
