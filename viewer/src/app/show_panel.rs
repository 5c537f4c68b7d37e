//! The side panel's "show" section: member kinds and storeys as checkboxes, the
//! section plane (axis, side, position), and the distance measure's reading.
//! Everything here edits [`ViewerState::filter`], which drawing, picking and the
//! screenshot all obey.

use egui::Ui;
use types::MemberKind;

use super::measure::format_length;
use super::state::ViewerState;
use crate::filter::{AXIS_NAMES, SectionPlane, kinds_of, storeys_of};

pub fn show_section(ui: &mut Ui, state: &mut ViewerState) {
    egui::CollapsingHeader::new("show")
        .default_open(true)
        .show(ui, |ui| {
            kinds(ui, state);
            storeys(ui, state);
            section(ui, state);
        });
}

fn kinds(ui: &mut Ui, state: &mut ViewerState) {
    let present = kinds_of(&state.store.header().model);
    ui.horizontal_wrapped(|ui| {
        for kind in MemberKind::ALL {
            if !present.contains(&kind) {
                continue;
            }
            let mut shown = !state.filter.hides_kind(kind);
            if ui.checkbox(&mut shown, kind.name()).changed() {
                state.filter.set_kind_shown(kind, shown);
            }
        }
    });
}

fn storeys(ui: &mut Ui, state: &mut ViewerState) {
    let all = storeys_of(&state.store.header().model);
    if all.len() < 2 {
        return;
    }
    ui.horizontal_wrapped(|ui| {
        ui.label("storeys");
        for &s in &all {
            let mut shown = state.filter.shows_storey(s);
            let label = if s == 0 {
                "0 (foundations)".to_owned()
            } else {
                s.to_string()
            };
            if ui.checkbox(&mut shown, label).changed() {
                state.filter.set_storey_shown(s, shown, &all);
            }
        }
        if state.filter.storeys.is_some() && ui.small_button("all").clicked() {
            state.filter.storeys = None;
        }
    });
}

fn section(ui: &mut Ui, state: &mut ViewerState) {
    let bounds = state.model_bounds();
    let mut on = state.filter.section.is_some();
    ui.horizontal(|ui| {
        if ui
            .checkbox(&mut on, "section plane")
            .on_hover_text("hide every block whose centre lies beyond a plane")
            .changed()
        {
            state.filter.section = on.then(|| SectionPlane {
                axis: 0,
                position: bounds.centre().x as f64,
                flipped: false,
            });
        }
        if let Some(s) = state.filter.section.as_mut() {
            for (k, name) in AXIS_NAMES.iter().enumerate() {
                if ui.selectable_label(s.axis == k, *name).clicked() && s.axis != k {
                    s.axis = k;
                    s.position = bounds.centre()[k] as f64;
                }
            }
            ui.checkbox(&mut s.flipped, "flip")
                .on_hover_text("hide the other side");
        }
    });
    if let Some(s) = state.filter.section.as_mut() {
        let (lo, hi) = (bounds.min[s.axis] as f64, bounds.max[s.axis] as f64);
        ui.add(
            egui::Slider::new(&mut s.position, lo..=hi.max(lo + 1e-3))
                .text(format!("{} [m]", AXIS_NAMES[s.axis]))
                .fixed_decimals(2),
        );
    }
}

/// The distance measure's reading, or how to take one.
pub fn measure_section(ui: &mut Ui, state: &mut ViewerState) {
    match (state.distance(), state.measure.blocks()) {
        (Some(d), _) => {
            let delta = d.delta();
            ui.strong(format!(
                "distance {}: blocks {} → {}",
                format_length(d.length()),
                d.from,
                d.to
            ));
            ui.label(format!(
                "Δx {} · Δy {} · Δz {}",
                format_length(delta.x),
                format_length(delta.y),
                format_length(delta.z)
            ));
        }
        (None, [a]) => {
            ui.label(format!(
                "measuring from block {a}: shift+click a second block"
            ));
        }
        _ => {
            ui.small("shift+click two blocks to measure the distance between them");
            return;
        }
    }
    if ui.small_button("clear measure (Esc)").clicked() {
        state.measure.clear();
    }
}
