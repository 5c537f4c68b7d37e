//! The plots under the timeline, drawn with egui_plot: energies and, where the
//! recording holds response histories, interstorey drifts and base shear. Each
//! has axes with ticks and units, a legend that hides series on click, the value
//! under the pointer, and the time cursor; a click in a plot moves the cursor.

use egui::{Color32, Ui};
use egui_plot::{HoverPosition, Legend, Line, Plot, PlotPoints, VLine};

use super::series::{NamedSeries, base_shear_series, drift_series, energy_series};
use super::state::ViewerState;

/// The energy plot, with the response plots beside it when the store has them
/// (a short note in their place when it does not).
pub fn timeline_plots(ui: &mut Ui, state: &mut ViewerState) {
    let Some(range) = state.store.time_range() else {
        return;
    };
    let energies = energy_series(state.store.times(), state.store.energies());
    let response = state.store.response().map(|h| {
        [
            ("drift_x", "drift x", "%", drift_series(h, 0)),
            ("drift_y", "drift y", "%", drift_series(h, 1)),
            ("base_shear", "base shear", "kN", base_shear_series(h)),
        ]
    });
    let response = response.filter(|plots| plots.iter().all(|p| !p.3.is_empty()));
    let Some(response) = response else {
        ui.small(if state.is_live() {
            "a live run sends no response histories (drift, base shear)"
        } else {
            "no response histories (drift, base shear) in this recording"
        });
        time_plot(ui, state, range, ("energies", "energy", "J"), &energies);
        return;
    };
    ui.columns(4, |columns| {
        let (first, rest) = columns.split_at_mut(1);
        time_plot(
            &mut first[0],
            state,
            range,
            ("energies", "energy", "J"),
            &energies,
        );
        for (ui, (id, quantity, unit, series)) in rest.iter_mut().zip(&response) {
            time_plot(ui, state, range, (id, quantity, unit), series);
        }
    });
}

/// Draws `series` against time over `range` \[s\] in a plot labelled
/// `quantity [unit]`, with the time cursor; a click scrubs to the time under
/// the pointer.
fn time_plot(
    ui: &mut Ui,
    state: &mut ViewerState,
    (start, end): (f64, f64),
    (id, quantity, unit): (&str, &str, &str),
    series: &[NamedSeries],
) {
    let cursor = state.time.time();
    let unit_owned = unit.to_string();
    let response = Plot::new(id)
        .height(ui.available_height().max(60.0))
        .legend(Legend::default())
        .x_axis_label("time [s]")
        .y_axis_label(format!("{quantity} [{unit}]"))
        .include_x(start)
        .include_x(end)
        .include_y(0.0)
        .allow_drag(false)
        .allow_boxed_zoom(false)
        .label_formatter(move |pos| match pos {
            HoverPosition::NearDataPoint {
                plot_name,
                position,
                ..
            } if !plot_name.is_empty() => Some(format!(
                "{plot_name}\nt = {:.4} s\n{:.4e} {unit_owned}",
                position.x, position.y
            )),
            HoverPosition::NearDataPoint { position, .. }
            | HoverPosition::Elsewhere { position } => Some(format!(
                "t = {:.4} s\n{:.4e} {unit_owned}",
                position.x, position.y
            )),
        })
        .show(ui, |plot| {
            for s in series {
                let points = PlotPoints::from(s.points.clone());
                plot.line(Line::new(s.name.clone(), points).color(s.colour).width(1.5));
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
