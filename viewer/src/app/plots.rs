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

#[cfg(test)]
mod tests {
    use engine::record::{FrameSink, Recorder, RecordingSource};
    use types::{ResponseSample, RunStatus, RunSummary};

    use super::*;
    use crate::store::{FrameStore, MemorySource};

    /// Runs two egui frames of the whole window layout over `store` without a
    /// renderer; returns the state afterwards.
    fn draw(store: FrameStore) -> ViewerState {
        let mut state = ViewerState::new(store, None, false);
        state.update(0.0, 1.5);
        let ctx = egui::Context::default();
        for _ in 0..2 {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(1600.0, 900.0),
                )),
                ..Default::default()
            };
            let mut output = ctx.run_ui(input, |ui| {
                super::super::ui::draw(ui, &mut state);
            });
            output.textures_delta.clear();
        }
        state
    }

    #[test]
    fn the_window_draws_with_and_without_response_histories() {
        let header = crate::synthetic::building(1, 3, 1);
        let frames = crate::synthetic::collapse(&header, 4, 0.8);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.h5");
        let storeys = types::Levels::of_model(&header.model)
            .storey_heights()
            .len();
        let mut rec: Box<dyn FrameSink> = Box::new(Recorder::create(&path, &header).unwrap());
        for (k, f) in frames.iter().enumerate() {
            rec.response(&ResponseSample {
                time: f.time,
                floor_displacement: vec![[0.0; 2]; storeys],
                drift_ratio: vec![[1e-3 * k as f64, 0.0]; storeys],
                base_shear: [1e3 * k as f64, 0.0],
                ..ResponseSample::default()
            })
            .unwrap();
            rec.frame(f.clone()).unwrap();
        }
        rec.finish(&RunSummary {
            status: RunStatus::Completed,
            steps: 4,
            wall_seconds: 0.0,
            time_step: 1e-4,
            end_time: frames.last().unwrap().time,
            broken_springs: 0,
            separations: 0,
            energy_error: 0.0,
            stages: Vec::new(),
            metrics: Vec::new(),
            debris: None,
        })
        .unwrap();
        let with = draw(FrameStore::new(Box::new(
            RecordingSource::open(&path, false).unwrap(),
        )));
        assert!(with.store.response().is_some());
        assert!(with.message.is_none(), "{:?}", with.message);
        let without = draw(FrameStore::new(Box::new(MemorySource::new(header, frames))));
        assert!(without.store.response().is_none());
        assert!(without.message.is_none(), "{:?}", without.message);
    }
}
