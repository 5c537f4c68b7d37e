//! `rubble sweep collect`: the finished runs of a sweep gathered into
//! results.csv and results.md (one row per run), the fitted collapse
//! fragility (fragility.md, fragility.png) and the IDA curves (ida.png).

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use engine::sweep::fragility::{self, Fit, Stripe};
use engine::sweep::ida::State;
use engine::sweep::plan::{Level, Task, Work};
use engine::sweep::{Intensity, RunResult, Sweep, result};

/// The results of one task, and how its IDA ended.
pub struct Gathered {
    pub runs: Vec<RunResult>,
    /// For an IDA: where it stands (collapse bracketed, survived, or the
    /// level still to run).
    pub ida: Option<State>,
    /// Runs not finished yet (a task's next run, or its single run).
    pub missing: usize,
}

pub fn run(path: &Path) -> anyhow::Result<ExitCode> {
    let sweep = super::load(path)?;
    let plan = sweep.plan();
    let missing = write(&sweep, &plan)?;
    Ok(if missing == 0 {
        ExitCode::SUCCESS
    } else {
        println!("missing    {missing} run(s) not finished: run the sweep again to finish them");
        ExitCode::FAILURE
    })
}

/// The finished results of every task.
pub fn gather(sweep: &Sweep, plan: &[Task]) -> anyhow::Result<Vec<Gathered>> {
    let mut out = Vec::new();
    for task in plan {
        let mut g = Gathered {
            runs: Vec::new(),
            ida: None,
            missing: 0,
        };
        match task.work {
            Work::One(l) => {
                let (spec, _) = sweep.run(task, l)?;
                match result::done(&spec) {
                    Some(r) => g.runs.push(r),
                    None => g.missing = 1,
                }
            }
            Work::Ida(h) => {
                let mut history = Vec::new();
                loop {
                    let state = h.next(&history);
                    g.ida = Some(state);
                    let State::Run(x) = state else { break };
                    let (spec, _) = sweep.run(task, Level::Pga(x))?;
                    let Some(r) = result::done(&spec) else {
                        g.missing = 1;
                        break;
                    };
                    history.push((x, r.collapsed));
                    g.runs.push(r);
                }
            }
        }
        out.push(g);
    }
    Ok(out)
}

/// Writes the tables, the fragility and the plots; returns the runs missing.
pub fn write(sweep: &Sweep, plan: &[Task]) -> anyhow::Result<usize> {
    let font = super::super::plot::load_font()?;
    let gathered = gather(sweep, plan)?;
    let out = &sweep.output;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let runs: Vec<&RunResult> = gathered.iter().flat_map(|g| &g.runs).collect();
    let storeys = runs.iter().map(|r| r.peak_drift.len()).max().unwrap_or(0);
    let names: Vec<&str> = sweep.vary.iter().map(|a| a.name.as_str()).collect();
    let put = |name: &str, text: String| -> anyhow::Result<()> {
        let p = out.join(name);
        std::fs::write(&p, text).with_context(|| format!("cannot write {}", p.display()))?;
        println!("wrote      {}", p.display());
        Ok(())
    };
    put("results.csv", csv(&runs, &names, storeys))?;
    let fits = fits(sweep, &gathered);
    let mut md = markdown(sweep, &runs, &names, storeys);
    md.push_str(&fragility_text(sweep, &fits));
    put("results.md", md)?;
    put("fragility.md", fragility_text(sweep, &fits))?;
    super::plot::fragility(&fits, &out.join("fragility.png"), &font)?;
    println!("wrote      {}", out.join("fragility.png").display());
    if matches!(sweep.intensity, Intensity::Ida(_)) {
        super::plot::ida(&gathered, &out.join("ida.png"), &font)?;
        println!("wrote      {}", out.join("ida.png").display());
    }
    for f in &fits {
        match &f.fit {
            Some(fit) => println!(
                "fragility  {}median PGA {:.3} g, dispersion β {:.3} ({})",
                f.group
                    .as_ref()
                    .map(|g| format!("{g}: "))
                    .unwrap_or_default(),
                fit.median,
                fit.beta,
                f.method
            ),
            None => println!("fragility  not fitted: {}", f.method),
        }
    }
    Ok(gathered.iter().map(|g| g.missing).sum())
}

fn csv(runs: &[&RunResult], names: &[&str], storeys: usize) -> String {
    let mut s = String::from("run,record");
    for n in names {
        s.push_str(&format!(",{}", quote(n)));
    }
    s.push_str(",level,pga_g,collapsed,collapse_by,collapse_time_s");
    for k in 1..=storeys {
        s.push_str(&format!(",peak_drift_{k}"));
    }
    s.push_str(",max_drift,debris_reach_m,roof_drop_m,broken_springs,wall_s\n");
    for r in runs {
        let mut cells = vec![quote(&r.label), quote(&r.record)];
        cells.extend(r.values.iter().map(|v| quote(v)));
        cells.push(r.level().label());
        cells.push(format!("{:.4}", r.pga_g));
        cells.push(r.collapsed.to_string());
        cells.push(r.collapse_by.clone().unwrap_or_default());
        cells.push(
            r.collapse_time_s
                .map_or(String::new(), |t| format!("{t:.3}")),
        );
        for k in 0..storeys {
            cells.push(
                r.peak_drift
                    .get(k)
                    .map_or(String::new(), |d| format!("{d:.5}")),
            );
        }
        cells.push(format!("{:.5}", r.max_drift()));
        cells.push(
            r.debris_reach_m
                .map_or(String::new(), |d| format!("{d:.3}")),
        );
        cells.push(format!("{:.4}", r.roof_drop_m));
        cells.push(r.broken_springs.to_string());
        cells.push(format!("{:.2}", r.wall_s));
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn markdown(sweep: &Sweep, runs: &[&RunResult], names: &[&str], storeys: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# {}\n", sweep.name);
    let _ = writeln!(s, "{} run(s) of {}.\n", runs.len(), sweep.scene.display());
    let mut head = vec!["record".to_string()];
    head.extend(names.iter().map(|n| n.to_string()));
    head.extend([
        "level".into(),
        "PGA [g]".into(),
        "collapse".into(),
        "at [s]".into(),
    ]);
    head.extend((1..=storeys).map(|k| format!("drift {k} [%]")));
    head.extend(["debris reach [m]".into(), "wall [s]".into()]);
    let _ = writeln!(s, "| {} |", head.join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(head.len()));
    for r in runs {
        let mut cells = vec![r.record.clone()];
        cells.extend(r.values.iter().cloned());
        cells.push(r.level().label());
        cells.push(format!("{:.3}", r.pga_g));
        cells.push(match r.collapse_by.as_deref() {
            Some("drift") => "yes (drift)".into(),
            _ if r.collapsed => "yes".into(),
            _ => "no".into(),
        });
        cells.push(
            r.collapse_time_s
                .filter(|_| r.collapsed)
                .map_or("—".into(), |t| format!("{t:.2}")),
        );
        for k in 0..storeys {
            cells.push(
                r.peak_drift
                    .get(k)
                    .map_or("—".into(), |d| format!("{:.2}", d * 100.0)),
            );
        }
        cells.push(r.debris_reach_m.map_or("—".into(), |d| format!("{d:.2}")));
        cells.push(format!("{:.1}", r.wall_s));
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
    let _ = writeln!(s);
    s
}

/// A fitted fragility of one group of runs (one per combination of the
/// varied keys' values) with its empirical points.
pub struct GroupFit {
    pub group: Option<String>,
    pub fit: Option<Fit>,
    pub method: String,
    /// `(PGA [g], fraction collapsed)`.
    pub points: Vec<(f64, f64)>,
}

fn fits(sweep: &Sweep, gathered: &[Gathered]) -> Vec<GroupFit> {
    let mut groups: Vec<(Vec<String>, Vec<&Gathered>)> = Vec::new();
    for g in gathered {
        let Some(first) = g.runs.first() else {
            continue;
        };
        match groups.iter_mut().find(|(k, _)| *k == first.values) {
            Some((_, v)) => v.push(g),
            None => groups.push((first.values.clone(), vec![g])),
        }
    }
    groups
        .into_iter()
        .map(|(values, members)| {
            let group = (!values.is_empty()).then(|| {
                sweep
                    .vary
                    .iter()
                    .zip(&values)
                    .map(|(a, v)| format!("{} = {v}", a.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            });
            if matches!(sweep.intensity, Intensity::Ida(_)) {
                ida_fit(group, &members)
            } else {
                stripe_fit(group, &members)
            }
        })
        .collect()
}

fn ida_fit(group: Option<String>, members: &[&Gathered]) -> GroupFit {
    let mut caps = Vec::new();
    let mut survived = Vec::new();
    for g in members {
        match g.ida {
            Some(State::Collapsed { capacity, .. }) => caps.push(capacity),
            Some(State::Survived { max }) => survived.push(max),
            _ => {}
        }
    }
    caps.sort_by(f64::total_cmp);
    let n = (caps.len() + survived.len()) as f64;
    let points = caps
        .iter()
        .enumerate()
        .map(|(i, &c)| (c, (i + 1) as f64 / n))
        .collect();
    let fit = fragility::fit_capacities(&caps, &survived);
    let method = format!(
        "maximum likelihood on the collapse capacities of {} record(s){}",
        caps.len(),
        if survived.is_empty() {
            String::new()
        } else {
            format!(
                ", {} censored (no collapse up to the highest level)",
                survived.len()
            )
        }
    );
    GroupFit {
        group,
        fit,
        method,
        points,
    }
}

fn stripe_fit(group: Option<String>, members: &[&Gathered]) -> GroupFit {
    let mut stripes: Vec<Stripe> = Vec::new();
    for r in members.iter().flat_map(|g| &g.runs) {
        // Runs at the same target level form a stripe; scaled records each
        // stand at their own applied PGA.
        let x = match r.level() {
            Level::Pga(x) => x,
            _ => r.pga_g,
        };
        match stripes
            .iter_mut()
            .find(|s| (s.intensity - x).abs() <= 1e-9 * x)
        {
            Some(s) => {
                s.runs += 1;
                s.collapses += u32::from(r.collapsed);
            }
            None => stripes.push(Stripe {
                intensity: x,
                runs: 1,
                collapses: u32::from(r.collapsed),
            }),
        }
    }
    stripes.sort_by(|a, b| a.intensity.total_cmp(&b.intensity));
    let points = stripes
        .iter()
        .map(|s| (s.intensity, f64::from(s.collapses) / f64::from(s.runs)))
        .collect();
    let fit = fragility::fit_stripes(&stripes);
    let runs: u32 = stripes.iter().map(|s| s.runs).sum();
    let method = if fit.is_some() {
        format!(
            "binomial maximum likelihood over {} stripe(s), {runs} run(s)",
            stripes.len()
        )
    } else {
        format!("{runs} run(s) that all collapsed or all stood: no fit")
    };
    GroupFit {
        group,
        fit,
        method,
        points,
    }
}

fn fragility_text(sweep: &Sweep, fits: &[GroupFit]) -> String {
    let mut s = String::from("## Collapse fragility\n\n");
    let _ = writeln!(
        s,
        "P(collapse | PGA) = Φ(ln(PGA / θ) / β), fitted by maximum likelihood (Baker 2015).\n"
    );
    let _ = writeln!(s, "| group | median θ [g] | dispersion β | from |");
    let _ = writeln!(s, "|---|---:|---:|---|");
    for f in fits {
        let g = f.group.clone().unwrap_or_else(|| sweep.name.clone());
        match &f.fit {
            Some(fit) => {
                let _ = writeln!(
                    s,
                    "| {g} | {:.3} | {:.3} | {} |",
                    fit.median, fit.beta, f.method
                );
            }
            None => {
                let _ = writeln!(s, "| {g} | — | — | {} |", f.method);
            }
        }
    }
    s
}
