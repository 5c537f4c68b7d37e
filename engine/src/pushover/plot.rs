//! The capacity curve as a PNG: base shear against roof drift, with the
//! idealised bilinear curve and the yield, peak and ultimate points marked;
//! drawn with plotters (no GPU).

use std::path::Path;

use plotters::prelude::*;

use super::CapacityCurve;
use crate::chart::{legend, register_font};

#[derive(Debug, thiserror::Error)]
#[error("capacity plot {path}: {message}")]
pub struct PlotError {
    pub path: String,
    pub message: String,
}

/// Writes the plot of `curve` to `path`.
pub fn draw(curve: &CapacityCurve, path: &Path, title: &str) -> Result<(), PlotError> {
    let err = |e: &dyn std::fmt::Display| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    register_font().map_err(|e| err(&e))?;
    let pct = |u: f64| 100.0 * u / curve.height;
    let pts: Vec<(f64, f64)> = curve
        .points
        .iter()
        .map(|p| (100.0 * p.drift, p.base_shear / 1e3))
        .collect();
    let x_max = pts.iter().map(|p| p.0).fold(1e-6, f64::max);
    let y_max = pts.iter().map(|p| p.1).fold(1e-6, f64::max) * 1.15;
    let y_min = pts.iter().map(|p| p.1).fold(0.0, f64::min);
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(0.0..x_max, y_min..y_max)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("roof drift [%]")
        .y_desc("base shear [kN]")
        .draw()
        .map_err(|e| err(&e))?;
    chart
        .draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(2)))
        .map_err(|e| err(&e))?
        .label("capacity curve")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    if let Some(k) = curve.key_points() {
        let (uy, vy) = (pct(k.yield_displacement), k.yield_shear / 1e3);
        let end = k.ultimate_displacement.map_or(x_max, pct);
        chart
            .draw_series(LineSeries::new(
                [(0.0, 0.0), (uy, vy), (end, vy)],
                BLACK.stroke_width(1),
            ))
            .map_err(|e| err(&e))?
            .label("bilinear idealisation (Park)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        let mut marks = vec![
            ("yield", uy, vy, GREEN),
            ("peak", pct(k.peak_displacement), k.peak_shear / 1e3, RED),
        ];
        if let Some(u) = k.ultimate_displacement {
            let v = curve
                .points
                .iter()
                .find(|p| p.displacement == u)
                .map_or(0.8 * vy, |p| p.base_shear / 1e3);
            marks.push(("ultimate", pct(u), v, MAGENTA));
        }
        for (name, x, y, colour) in marks {
            chart
                .draw_series(std::iter::once(Circle::new((x, y), 6, colour.filled())))
                .map_err(|e| err(&e))?
                .label(format!("{name}: {x:.2} %, {y:.0} kN"))
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
        }
    }
    legend(&mut chart, SeriesLabelPosition::LowerRight, 14).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
