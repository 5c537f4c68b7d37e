//! The energy plot under the timeline, drawn with egui_plot: axes with ticks and
//! units, a legend that hides series on click, the value under the pointer, and
//! the time cursor; a click in the plot moves the cursor there.

use egui::{Color32, Ui};
use egui_plot::{HoverPosition, Legend, Line, Plot, PlotPoints, VLine};

use super::state::ViewerState;

type Series = (&'static str, Color32, fn(&engine::record::Energies) -> f64);

const SERIES: [Series; 6] = [
    ("kinetic", Color32::from_rgb(90, 170, 255), |e| e.kinetic),
    ("potential", Color32::from_rgb(120, 220, 120), |e| {
        e.potential
    }),
    ("strain", Color32::from_rgb(240, 200, 60), |e| e.strain),
    ("damage", Color32::from_rgb(240, 90, 60), |e| e.damage()),
    ("impact", Color32::from_rgb(200, 120, 230), |e| e.impact),
    ("input", Color32::from_rgb(200, 200, 200), |e| e.input_work),
];

/// At most this many points per series: more than a plot's width of pixels.
const MAX_POINTS: usize = 4000;

pub fn energy_plot(ui: &mut Ui, state: &mut ViewerState) {
    let Some((start, end)) = state.store.time_range() else {
        return;
    };
    let times = state.store.times();
    let energies = state.store.energies();
    let n = times.len().min(energies.len());
    let stride = (n / MAX_POINTS).max(1);
    let lines: Vec<Line> = SERIES
        .iter()
        .map(|(name, colour, f)| {
            let points: PlotPoints = (0..n)
                .step_by(stride)
                .map(|i| [times[i], f(&energies[i])])
                .filter(|p| p[1].is_finite())
                .collect();
            Line::new(*name, points).color(*colour).width(1.5)
        })
        .collect();
    let cursor = state.time.time();
    let response = Plot::new("energies")
        .height(ui.available_height().max(60.0))
        .legend(Legend::default())
        .x_axis_label("time [s]")
        .y_axis_label("energy [J]")
        .include_x(start)
        .include_x(end)
        .include_y(0.0)
        .allow_drag(false)
        .allow_boxed_zoom(false)
        .label_formatter(|pos| match pos {
            HoverPosition::NearDataPoint {
                plot_name,
                position,
                ..
            } if !plot_name.is_empty() => Some(format!(
                "{plot_name}\nt = {:.4} s\n{:.4e} J",
                position.x, position.y
            )),
            HoverPosition::NearDataPoint { position, .. }
            | HoverPosition::Elsewhere { position } => {
                Some(format!("t = {:.4} s\n{:.4e} J", position.x, position.y))
            }
        })
        .show(ui, |plot| {
            for line in lines {
                plot.line(line);
            }
            plot.vline(VLine::new("now", cursor).color(Color32::WHITE).width(1.5));
            plot.pointer_coordinate()
        });
    if response.response.clicked()
        && let Some(p) = response.inner
    {
        state.time.scrub(p.x, Some((start, end)));
    }
}
