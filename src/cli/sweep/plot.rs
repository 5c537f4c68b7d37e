//! The sweep's pictures: the fitted collapse fragility with its empirical
//! points, and the IDA curves (PGA against peak storey drift) per record.

use std::path::Path;

use anyhow::Context;
use engine::chart::legend;
use engine::sweep::ida::State;
use plotters::prelude::*;

use super::super::plot::Font;
use super::collect::{Gathered, GroupFit};

type Drawn = Result<(), Box<dyn std::error::Error>>;

fn finish(r: Drawn, file: &Path) -> anyhow::Result<()> {
    r.map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| format!("cannot draw {}", file.display()))
}

/// P(collapse) against PGA: each group's fitted curve and empirical points.
pub fn fragility(fits: &[GroupFit], file: &Path, _font: &Font) -> anyhow::Result<()> {
    // The fitted curves out to two dispersions above their median, but not
    // past twice the largest intensity observed: a fit whose median lies
    // beyond every run is drawn where the data are.
    let observed = fits
        .iter()
        .flat_map(|f| f.points.iter().map(|p| p.0))
        .fold(0.1f64, f64::max);
    let fitted = fits
        .iter()
        .filter_map(|f| f.fit.map(|fit| fit.median * (2.0 * fit.beta).exp()))
        .fold(observed, f64::max);
    let hi = fitted.min(2.0 * observed) * 1.15;
    let draw = || -> Drawn {
        let root = BitMapBackend::new(file, (1000, 700)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .caption("Collapse fragility", ("sans-serif", 30))
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..hi, 0.0..1.0)?;
        chart
            .configure_mesh()
            .x_desc("peak ground acceleration [g]")
            .y_desc("probability of collapse")
            .label_style(("sans-serif", 18))
            .axis_desc_style(("sans-serif", 20))
            .draw()?;
        for (i, f) in fits.iter().enumerate() {
            let c = Palette99::pick(i).to_rgba();
            let name = f.group.clone().unwrap_or_default();
            chart
                .draw_series(f.points.iter().map(|&p| Circle::new(p, 6, c.filled())))?
                .label(format!(
                    "{name}{}observed",
                    if name.is_empty() { "" } else { ": " }
                ))
                .legend(move |(x, y)| Circle::new((x + 10, y), 6, c.filled()));
            if let Some(fit) = f.fit {
                let curve: Vec<(f64, f64)> = (1..=300)
                    .map(|k| {
                        let x = hi * k as f64 / 300.0;
                        (x, fit.probability(x))
                    })
                    .collect();
                chart
                    .draw_series(LineSeries::new(curve, c.stroke_width(3)))?
                    .label(format!(
                        "{name}{}lognormal θ = {:.3} g, β = {:.3}",
                        if name.is_empty() { "" } else { ": " },
                        fit.median,
                        fit.beta
                    ))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3))
                    });
            }
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight, 18)?;
        root.present()?;
        Ok(())
    };
    finish(draw(), file)
}

/// PGA against the peak storey drift of each run, one curve per record; a
/// record's collapse is drawn as the flat line at its capacity.
pub fn ida(gathered: &[Gathered], file: &Path, _font: &Font) -> anyhow::Result<()> {
    let stood = |g: &Gathered| -> Vec<(f64, f64)> {
        let mut p: Vec<(f64, f64)> = g
            .runs
            .iter()
            .filter(|r| !r.collapsed)
            .map(|r| (r.max_drift() * 100.0, r.level))
            .collect();
        p.sort_by(|a, b| a.1.total_cmp(&b.1));
        p
    };
    let x_hi = gathered
        .iter()
        .flat_map(|g| stood(g).into_iter().map(|p| p.0))
        .fold(0.5f64, f64::max)
        * 1.3;
    let y_hi = gathered
        .iter()
        .flat_map(|g| g.runs.iter().map(|r| r.level))
        .fold(0.1f64, f64::max)
        * 1.1;
    let draw = || -> Drawn {
        let root = BitMapBackend::new(file, (1000, 700)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .caption("Incremental dynamic analysis", ("sans-serif", 30))
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..x_hi, 0.0..y_hi)?;
        chart
            .configure_mesh()
            .x_desc("peak storey drift before collapse [%]")
            .y_desc("peak ground acceleration [g]")
            .label_style(("sans-serif", 18))
            .axis_desc_style(("sans-serif", 20))
            .draw()?;
        for (i, g) in gathered.iter().enumerate() {
            let Some(first) = g.runs.first() else {
                continue;
            };
            let c = Palette99::pick(i).to_rgba();
            let mut pts = vec![(0.0, 0.0)];
            pts.extend(stood(g));
            if let Some(State::Collapsed { capacity, .. }) = g.ida {
                let last = pts.last().copied().unwrap_or((0.0, 0.0));
                pts.push((last.0, capacity));
                pts.push((x_hi, capacity));
            }
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?
                .label(first.record.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            chart.draw_series(
                pts[1..]
                    .iter()
                    .filter(|p| p.0 < x_hi)
                    .map(|&p| Circle::new(p, 4, c.filled())),
            )?;
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight, 16)?;
        root.present()?;
        Ok(())
    };
    finish(draw(), file)
}
