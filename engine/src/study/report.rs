//! The study's Markdown report: one table per swept choice, and the knee of
//! each error–cost curve.

use std::fmt::Write;

use super::{Case, Outcome};

/// How far from the best error a setting may be and still count as "as good"
/// at the knee: one percentage point.
pub const KNEE_TOLERANCE: f64 = 0.01;

/// The setting a row varies, in the words of the scene file.
pub fn setting_of(case: &Case) -> String {
    let s = &case.settings;
    match case.varies {
        "safety factor" => format!("safety_factor = {}", s.safety_factor),
        "blocks per member" => format!("{} blocks per member", s.blocks_per_member),
        "lattice" => format!(
            "{}, refinement {}",
            if s.moment_preserving {
                "moment-preserving"
            } else {
                "centroid"
            },
            s.refinement
        ),
        "impact law" => format!(
            "{}, safety_factor = {}",
            s.impact_law.label(),
            s.safety_factor
        ),
        "contact step" if s.contact_max_step > 0.0 => {
            format!("max_step_s = {}", s.contact_max_step)
        }
        "contact step" => "every step (single rate)".to_string(),
        "mass scaling" if s.mass_scaling_share > 0.0 => {
            format!("mass_scaling, max_added_share = {}", s.mass_scaling_share)
        }
        "mass scaling" => "no mass scaling".to_string(),
        _ => s.label(),
    }
}

/// Cheapest run whose |error| is within [`KNEE_TOLERANCE`] of the best of `runs`.
pub fn knee<'a>(runs: &[&'a (Case, Outcome)]) -> Option<&'a (Case, Outcome)> {
    let best = runs
        .iter()
        .map(|(_, o)| o.error.abs())
        .fold(f64::INFINITY, f64::min);
    runs.iter()
        .copied()
        .filter(|(_, o)| o.error.abs() <= best + KNEE_TOLERANCE)
        .min_by(|a, b| a.1.wall_seconds.total_cmp(&b.1.wall_seconds))
}

/// The report: `command` regenerates it, `machine` describes where it ran,
/// `plot` is the picture's file name beside it.
pub fn markdown(runs: &[(Case, Outcome)], command: &str, machine: &str, plot: &str) -> String {
    let mut md = String::new();
    let intro = format!(
        "Reference problems with known answers, run through the whole pipeline \
         (scene -> model -> simulation) while one modelling choice at a time is \
         varied around the engine's defaults (safety factor {}, {} blocks per \
         member, the paper's 8 + 8 lattices, moment-preserving placement, the \
         concrete impact law e(v)). Error = measured / expected − 1; wall time \
         covers model generation and the whole run (settling included). The two \
         examples, against their finest runs, are in [examples.md](examples.md).",
        super::Settings::DEFAULT.safety_factor,
        super::Settings::DEFAULT.blocks_per_member
    );
    let all: Vec<&(Case, Outcome)> = runs.iter().collect();
    opening(
        &mut md,
        "What accuracy costs in time",
        &intro,
        command,
        machine,
        (&all, "runs"),
        plot,
    );
    let _ = writeln!(md, "## Problems\n");
    let _ = writeln!(
        md,
        "* **cantilever tip deflection**: 4 m column, 500 × 500 mm, 8 bars of 22 mm, \
         linear springs, 20 kN tip load ramped in under damping; expected: \
         Timoshenko beam (bending + shear) to the load point at the top block's \
         centre.\n\
         * **cantilever first period**: the same column set swinging by initial \
         velocities in the first mode's shape, undamped; expected: Dunkerley's \
         combination of the bending and shear frequencies.\n\
         * **free fall of a storey-removed frame**: 2-storey 1-bay planar frame \
         (4.2 + 3.6 m, 6 m bay), settled under gravity, every ground-storey column \
         removed at t = 0, damping off, contacts on; measured: time of the first \
         impact of the upper structure; expected: rigid free fall from its lowest \
         point at t = 0, sqrt(2h/g) (with the small downward speed then).\n\
         * **drop-test rebound**: a 500 × 500 × 500 mm block released flat 1 m above \
         the ground; expected: e(v)² h with v = sqrt(2gh) and e from the impact \
         law. Once the block is free no spring limits the step, so the engine \
         takes its largest step (1 ms) whatever the safety factor.\n"
    );
    tables(&mut md, runs, "expected");
    let _ = writeln!(
        md,
        "## Recommended defaults

{RECOMMENDATION}"
    );
    md
}

/// The opening both reports share: title, introduction, the command that
/// regenerates it, the machine, how many runs (`noun`) took how long, the plot.
fn opening(
    md: &mut String,
    title: &str,
    intro: &str,
    command: &str,
    machine: &str,
    (runs, noun): (&[&(Case, Outcome)], &str),
    plot: &str,
) {
    let total: f64 = runs
        .iter()
        .map(|(_, o)| o.wall_seconds)
        .filter(|t| t.is_finite())
        .sum();
    let _ = writeln!(md, "# {title}\n");
    let _ = writeln!(md, "{intro}\n");
    let _ = writeln!(md, "Regenerate with\n\n```\n{command}\n```\n");
    let _ = writeln!(
        md,
        "Machine: {machine}. {} {noun}, {total:.0} s in all.\n",
        runs.len()
    );
    let _ = writeln!(md, "![error against wall time]({plot})\n");
}

/// One table per swept choice, with the knee of each problem's curve.
fn tables(md: &mut String, runs: &[(Case, Outcome)], reference: &str) {
    let mut groups: Vec<&str> = Vec::new();
    for (c, _) in runs {
        if !groups.contains(&c.varies) {
            groups.push(c.varies);
        }
    }
    for g in groups {
        let _ = writeln!(md, "## {}\n", capitalise(g));
        let _ = writeln!(
            md,
            "| problem | setting | {reference} | measured | error | wall [s] | steps |\n|---|---|---:|---:|---:|---:|---:|"
        );
        let rows: Vec<&(Case, Outcome)> = runs.iter().filter(|(c, _)| c.varies == g).collect();
        for (c, o) in &rows {
            let (_, unit) = c.problem.quantity();
            if !o.measured.is_finite() {
                let _ = writeln!(
                    md,
                    "| {} | {} | — | **stopped: diverged** | — | — | — |",
                    c.problem.title(),
                    setting_of(c)
                );
                continue;
            }
            let _ = writeln!(
                md,
                "| {} | {} | {:.4} {unit} | {:.4} {unit} | {:+.3} % | {:.2} | {} |",
                c.problem.title(),
                setting_of(c),
                o.expected,
                o.measured,
                o.error * 100.0,
                o.wall_seconds,
                o.steps
            );
        }
        let _ = writeln!(md);
        let mut problems: Vec<_> = rows.iter().map(|(c, _)| c.problem).collect();
        problems.dedup();
        for p in problems {
            let same: Vec<&(Case, Outcome)> = rows
                .iter()
                .copied()
                .filter(|(c, _)| c.problem == p)
                .collect();
            if same.len() < 2 {
                continue;
            }
            if let Some((c, o)) = knee(&same) {
                let _ = writeln!(
                    md,
                    "Knee for the {}: **{}** (error {:+.3} %, {:.2} s): the cheapest \
                     setting within {} percentage point of the best.\n",
                    p.title(),
                    setting_of(c),
                    o.error * 100.0,
                    o.wall_seconds,
                    KNEE_TOLERANCE * 100.0
                );
            }
        }
    }
}

/// The examples' report: each run against the finest run of its sweep.
pub fn examples_markdown(
    runs: &[(Case, Outcome)],
    quick: bool,
    command: &str,
    machine: &str,
    plot: &str,
) -> String {
    let mut md = String::new();
    // The base settings appear in every group but ran once.
    let mut distinct: Vec<&(Case, Outcome)> = Vec::new();
    for r in runs {
        if !distinct.iter().any(|d| d.0.same_run(&r.0)) {
            distinct.push(r);
        }
    }
    let (demolition_end, shaking_end) = super::examples::durations(quick);
    let b = super::examples::BASE;
    let intro = format!(
        "The bundled examples, with one modelling choice at a time varied around \
         their own settings (safety factor {}, {} blocks per member, 8 + 8 \
         moment-preserving lattices, the concrete impact law). They have no known \
         answer: each run is compared with the finest run of its sweep (most blocks, \
         smallest step, finest lattice; the constant impact law with e(v)). \
         Error = measured / finest − 1; wall time covers model generation and the \
         whole run (settling included). The reference problems with known answers \
         are in [README.md](README.md).",
        b.safety_factor, b.blocks_per_member
    );
    opening(
        &mut md,
        "What accuracy costs in time: the two examples",
        &intro,
        command,
        machine,
        (&distinct, "distinct runs"),
        plot,
    );
    let _ = writeln!(md, "## Examples\n");
    let _ = writeln!(
        md,
        "* **demolition debris reach**: `models/demolition-6storey.toml` to its end \
         ({}); measured: how far the debris lies beyond the front face, the \
         toppling side.\n\
         * **shaking-table peak drift**: `models/shaking-table-3storey.toml`, one \
         level of its protocol on the undamaged frame (El Centro 1940 at PGA {} g, \
         the first {} s of the time-scaled record); measured: the peak \
         inter-storey drift ratio of any storey.\n",
        demolition_end.map_or("8 s, collapse and settling of the debris".into(), |t| {
            format!("cut short at {t} s: a check of the study, not a result")
        }),
        super::examples::SHAKING_LEVEL_G,
        shaking_end,
    );
    tables(&mut md, runs, "finest run");
    md
}

/// What the knees above mean for the engine's defaults, which follow them.
const RECOMMENDATION: &str = "\
* **Blocks per member: 8** (the scene default of `blocks_per_column` and \
  `blocks_per_beam`). It is the knee of both cantilever problems: deflection and \
  period fall within 1 % of beam theory, while 4 blocks leave 3–4 % and 16 \
  blocks cost four times as much for a few tenths of a percent. The free fall \
  of a storey-removed frame converges already with 2 blocks, but the examples \
  ([examples.md](examples.md)) show that a collapse's outcome does not: the \
  demolition's debris reach is 31 % longer with 4 blocks than with 8, and the \
  shaking table's peak drift 3 % larger. The bundled examples and the benchmark \
  keep 4 blocks to stay affordable; a debris-field prediction should use the \
  default 8.
* **Safety factor: 0.5.** For the reference problems accuracy is flat over \
  0.1–1 where they run (within 0.02 % of their finest run); the examples are not: \
  at 1 the shaking table's peak drift is 4.8 % below its run at 0.25 and the \
  demolition's reach 2.7 % short, at 0.5 they are within 0.25 % and 1.6 %. \
  0.5 is the shaking table's knee, and it keeps a factor of two below the bound \
  the estimate proves, which impacts and damping can eat into. (The \
  storey-removed frame once diverged at 1: the run loop shortened steps onto \
  output instants; at a constant step it runs, see docs/validation.md.)
* **Lattice: the paper's 8 + 8 springs, moment-preserving.** Refining the \
  lattice changes nothing for the elastic cantilever once the springs preserve \
  the section's moment of inertia; centroid placement needs refinement 4 to \
  come near it. In the examples refinement 2 moves the results by 1–3 %, less \
  than the blocks per member and at 1.0–1.6 times the cost.
* **Impact law: the velocity-dependent concrete e(v).** Both laws reproduce \
  their own rebound to about 1 %; the choice between them is physical, not \
  numerical, and e(v) is the one fitted to concrete drop tests.
";

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{Problem, Settings};

    fn run(varies: &'static str, error: f64, wall: f64, sf: f64) -> (Case, Outcome) {
        let settings = Settings {
            safety_factor: sf,
            ..Settings::DEFAULT
        };
        (
            Case {
                varies,
                problem: Problem::CantileverPeriod,
                settings,
            },
            Outcome {
                problem: Problem::CantileverPeriod,
                settings,
                expected: 1.0,
                measured: 1.0 + error,
                error,
                wall_seconds: wall,
                steps: 10,
            },
        )
    }

    #[test]
    fn knee_is_the_cheapest_run_near_the_best_error() {
        let runs = [
            run("safety factor", 0.001, 10.0, 0.1),
            run("safety factor", 0.004, 2.0, 0.5),
            run("safety factor", 0.05, 1.0, 1.0),
        ];
        let refs: Vec<_> = runs.iter().collect();
        let k = knee(&refs).unwrap();
        assert_eq!(k.0.settings.safety_factor, 0.5);
        let md = markdown(&runs, "rubble study accuracy", "2 cores", "plot.png");
        assert!(md.contains("| cantilever first period | safety_factor = 0.5 |"));
        assert!(md.contains("Knee for the cantilever first period: **safety_factor = 0.5**"));
        assert!(md.contains("```\nrubble study accuracy\n```"));
    }
}
