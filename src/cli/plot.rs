//! The accuracy study's picture: |error| against wall time, log axes, one
//! colour per reference problem, the engine's defaults ringed.

use std::path::Path;

use anyhow::Context;
use plotters::prelude::*;

use engine::chart::legend;
use engine::study::{Case, Outcome, Problem, Settings};

/// A registered font, proof that the plot can draw text.
pub struct Font(());

/// Registers the plots' font, or says how to get one.
pub fn load_font() -> anyhow::Result<Font> {
    engine::chart::register_font().map_err(|e| anyhow::anyhow!(e))?;
    Ok(Font(()))
}

fn colour(p: Problem) -> RGBColor {
    match p {
        Problem::CantileverDeflection => RGBColor(31, 119, 180),
        Problem::CantileverPeriod => RGBColor(255, 127, 14),
        Problem::FreeFall => RGBColor(44, 160, 44),
        Problem::Rebound => RGBColor(214, 39, 40),
        Problem::Demolition => RGBColor(148, 103, 189),
        Problem::ShakingTable => RGBColor(140, 86, 75),
    }
}

/// Smallest |error| drawn [%]: exact answers sit on the bottom edge.
const FLOOR: f64 = 1e-4;

/// Writes the PNG of `runs` to `file`.
pub fn error_against_time(
    runs: &[(Case, Outcome)],
    file: &Path,
    _font: Font,
) -> anyhow::Result<()> {
    // Runs that stopped (diverged) have no error to draw.
    let runs: Vec<(Case, Outcome)> = runs
        .iter()
        .filter(|(_, o)| o.error.is_finite() && o.wall_seconds.is_finite())
        .copied()
        .collect();
    let runs = &runs[..];
    let pct = |o: &Outcome| (o.error.abs() * 100.0).max(FLOOR);
    let examples = runs.iter().any(|(c, _)| c.problem.is_example());
    let (mut t_lo, mut t_hi, mut e_hi) = (f64::INFINITY, 0.0f64, FLOOR * 10.0);
    for (_, o) in runs {
        t_lo = t_lo.min(o.wall_seconds);
        t_hi = t_hi.max(o.wall_seconds);
        e_hi = e_hi.max(pct(o));
    }
    if runs.is_empty() {
        (t_lo, t_hi) = (0.01, 1.0);
    }
    let x = (t_lo / 2.0).max(1e-4)..(t_hi * 2.0);
    let y = FLOOR / 2.0..e_hi * 3.0;
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(file, (1200, 800)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .caption("What accuracy costs in time", ("sans-serif", 30))
            .x_label_area_size(60)
            .y_label_area_size(90)
            .build_cartesian_2d(x.log_scale(), y.log_scale())?;
        chart
            .configure_mesh()
            .x_desc("wall time per run [s] (release build)")
            .y_desc(if examples {
                "|error| against the finest run [%]"
            } else {
                "|error| against the known answer [%]"
            })
            .x_label_formatter(&|v| format!("{v:.3}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style(("sans-serif", 18))
            .axis_desc_style(("sans-serif", 20))
            .draw()?;
        let mut problems: Vec<Problem> = runs.iter().map(|(c, _)| c.problem).collect();
        problems.sort();
        problems.dedup();
        for p in problems {
            let c = colour(p);
            let pts: Vec<(f64, f64)> = runs
                .iter()
                .filter(|(case, _)| case.problem == p)
                .map(|(_, o)| (o.wall_seconds, pct(o)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            chart
                .draw_series(pts.iter().map(|&pt| Circle::new(pt, 6, c.filled())))?
                .label(p.title())
                .legend(move |(x, y)| Circle::new((x + 10, y), 6, c.filled()));
        }
        let defaults: Vec<(f64, f64)> = runs
            .iter()
            .filter(|(case, _)| {
                let base = if case.problem.is_example() {
                    engine::study::examples::BASE
                } else {
                    Settings::DEFAULT
                };
                case.settings == base
            })
            .map(|(_, o)| (o.wall_seconds, pct(o)))
            .collect();
        chart
            .draw_series(
                defaults
                    .iter()
                    .map(|&pt| Circle::new(pt, 11, BLACK.stroke_width(2))),
            )?
            .label(if examples {
                "the examples' settings"
            } else {
                "engine defaults"
            })
            .legend(|(x, y)| Circle::new((x + 10, y), 8, BLACK.stroke_width(2)));
        legend(&mut chart, SeriesLabelPosition::UpperRight, 18)?;
        root.present()?;
        Ok(())
    };
    draw()
        .map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| format!("cannot draw {}", file.display()))
}
