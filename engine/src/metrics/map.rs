//! Top view of the debris field as a PNG: pile height per cell and the
//! footprint outline, drawn with plotters (no GPU).

use std::path::Path;

use plotters::prelude::*;

use super::DebrisReport;
use crate::chart::{legend, register_font};

#[derive(Debug, thiserror::Error)]
#[error("debris map {path}: {message}")]
pub struct MapError {
    pub path: String,
    pub message: String,
}

/// Heights from 0 to `max` on a white–yellow–red–brown scale.
fn colour(t: f64) -> RGBColor {
    let stops = [
        (255.0, 255.0, 255.0),
        (255.0, 220.0, 90.0),
        (220.0, 60.0, 30.0),
        (90.0, 20.0, 20.0),
    ];
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let k = (t.floor() as usize).min(stops.len() - 2);
    let f = t - k as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f) as u8;
    RGBColor(
        mix(stops[k].0, stops[k + 1].0),
        mix(stops[k].1, stops[k + 1].1),
        mix(stops[k].2, stops[k + 1].2),
    )
}

/// Writes the map of `report` to `path`.
pub fn draw(report: &DebrisReport, path: &Path, title: &str) -> Result<(), MapError> {
    let err = |e: &dyn std::fmt::Display| MapError {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    register_font().map_err(|e| err(&e))?;
    let (x0, y0) = (report.origin[0], report.origin[1]);
    let (x1, y1) = (
        x0 + report.nx as f64 * report.cell,
        y0 + report.ny as f64 * report.cell,
    );
    // Keep metres square: the plot area follows the field's aspect ratio.
    let aspect = (y1 - y0) / (x1 - x0);
    let width = 900u32;
    let height = ((width as f64 - 120.0) * aspect + 160.0).clamp(300.0, 1600.0) as u32;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let max = report.max_height.max(1e-6);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .light_line_style(WHITE)
        .draw()
        .map_err(|e| err(&e))?;
    let cells = (0..report.ny).flat_map(|cy| (0..report.nx).map(move |cx| (cx, cy)));
    chart
        .draw_series(cells.filter_map(|(cx, cy)| {
            let h = report.heights[cy * report.nx + cx];
            (h > 0.0).then(|| {
                let x = x0 + cx as f64 * report.cell;
                let y = y0 + cy as f64 * report.cell;
                Rectangle::new(
                    [(x, y), (x + report.cell, y + report.cell)],
                    colour(h / max).filled(),
                )
            })
        }))
        .map_err(|e| err(&e))?;
    let fp = report.footprint;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(fp.min[0], fp.min[1]), (fp.max[0], fp.max[1])],
            BLUE.stroke_width(2),
        )))
        .map_err(|e| err(&e))?
        .label("footprint")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], BLUE.stroke_width(2)));
    // Colour key as legend entries.
    for k in 1..=4 {
        let h = max * k as f64 / 4.0;
        chart
            .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
            .map_err(|e| err(&e))?
            .label(format!("pile {h:.1} m"))
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 15, y + 5)], colour(h / max).filled())
            });
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight, 14).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
