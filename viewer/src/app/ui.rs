//! The egui panels: inspector (colouring, views, counters, picked block, live
//! controls), timeline with the energy and response plots, and the 3-D viewport's input.

use egui::{Color32, Rect, Sense, Ui};

use super::controls::{self, Icon, icon_button};
use super::selection::{block_info, column_blocks, member_blocks, storey_columns};
use super::state::ViewerState;
use crate::camera::NamedView;
use crate::colour::{ColourMode, legend};
use crate::time_control::SPEEDS;

/// Draws all panels and returns the viewport rectangle (in points) left for 3-D.
pub fn draw(ui: &mut Ui, state: &mut ViewerState) -> Rect {
    controls::handle_keys(ui, state);
    egui::Panel::right("inspector")
        .default_size(270.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| inspector(ui, state));
        });
    egui::Panel::bottom("timeline")
        .default_size(240.0)
        .show(ui, |ui| timeline(ui, state));
    let mut viewport = Rect::NOTHING;
    egui::CentralPanel::no_frame().show(ui, |ui| {
        viewport = ui.max_rect();
        viewport_input(ui, state, viewport);
    });
    controls::help_overlay(ui, state, viewport);
    if viewport.is_positive() {
        let px = viewport.size() * ui.ctx().pixels_per_point();
        state.viewport_pixels = (px.x, px.y);
    }
    viewport
}

fn swatch(ui: &mut Ui, srgb: [u8; 3], label: &str) {
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), Sense::hover());
        ui.painter()
            .rect_filled(rect, 2.0, Color32::from_rgb(srgb[0], srgb[1], srgb[2]));
        ui.label(label);
    });
}

fn inspector(ui: &mut Ui, state: &mut ViewerState) {
    let aspect = state.viewport_aspect;
    ui.heading(state.store.header().scene_name.clone());
    ui.horizontal(|ui| {
        for v in NamedView::ALL {
            if ui.button(v.name()).clicked() {
                state.set_view(v, aspect);
            }
        }
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.camera.orthographic, "orthographic")
            .on_hover_text(
                "parallel projection: no perspective, for front, side and top views (O)",
            );
        if ui
            .selectable_label(state.follow_debris, "follow debris")
            .on_hover_text(
                "the camera target tracks the free and moving blocks (F); a pan stops it",
            )
            .clicked()
        {
            state.toggle_follow();
        }
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.edges, "block edges");
        if ui
            .button("screenshot")
            .on_hover_text("write the view, annotated as by `rubble render`, to out/")
            .clicked()
        {
            let path = state.screenshot_path();
            let (w, h) = state.viewport_pixels;
            let (w, h) = ((w.round() as u32).max(16), (h.round() as u32).max(16));
            state.message = Some(match state.screenshot(&path, w, h) {
                Ok(()) => format!("wrote {}", path.display()),
                Err(e) => e.to_string(),
            });
        }
        if ui
            .button("help")
            .on_hover_text("keyboard shortcuts (F1)")
            .clicked()
        {
            state.show_help = !state.show_help;
        }
    });
    ui.separator();
    egui::ComboBox::from_id_salt("colour")
        .selected_text(format!("colour: {}", state.colour.name()))
        .show_ui(ui, |ui| {
            for m in ColourMode::ALL {
                ui.selectable_value(&mut state.colour, m, m.name());
            }
        });
    let max_storey = state
        .store
        .header()
        .model
        .blocks
        .iter()
        .map(|b| b.storey)
        .max()
        .unwrap_or(0);
    for entry in legend(state.colour, max_storey) {
        swatch(ui, entry.srgb, &entry.label);
    }
    ui.separator();
    if let Some(s) = &state.snapshot {
        let c = s.frame.counters;
        ui.label(format!("broken springs: {}", c.broken_springs));
        ui.label(format!("separations: {}", c.separations));
        ui.label(format!("contacts: {}", c.contacts));
        ui.label(format!("blocks: {}", s.block_count()));
    }
    if let Some(summary) = state.store.summary() {
        ui.label(format!("run {}", summary.status.label()));
    }
    ui.separator();
    super::show_panel::show_section(ui, state);
    ui.separator();
    picked(ui, state);
    ui.separator();
    super::show_panel::measure_section(ui, state);
    if state.is_live() {
        ui.separator();
        live_controls(ui, state);
    }
    if let Some(m) = &state.message {
        ui.separator();
        ui.colored_label(Color32::from_rgb(200, 60, 40), m);
    }
}

fn picked(ui: &mut Ui, state: &mut ViewerState) {
    let (Some(block), Some(s)) = (state.picked, &state.snapshot) else {
        ui.label("click a block to inspect it");
        return;
    };
    let model = &state.store.header().model;
    let Some(info) = block_info(model, &s.frame, &s.velocities, block) else {
        return;
    };
    ui.strong(format!("block {}", info.block));
    ui.label(format!("member: {}", info.member));
    ui.label(format!(
        "{} · storey {} · grid ({}, {})",
        info.kind.name(),
        info.storey,
        info.grid[0],
        info.grid[1]
    ));
    ui.label(format!(
        "damage index: {:.1} % of capacity lost",
        info.index * 100.0
    ));
    ui.label(format!(
        "worst spring: {} · springs removed {:.0} %",
        info.state.name(),
        info.damage * 100.0
    ));
    ui.label(format!("speed {:.2} m/s", info.speed));
    ui.label(format!("interfaces: {}", info.interfaces.len()));
    for f in info.interfaces.iter().take(12) {
        let names = ["el", "cr", "yi", "cru", "fr"];
        let counts: Vec<String> = f
            .springs
            .iter()
            .zip(names)
            .filter(|(n, _)| **n > 0)
            .map(|(n, name)| format!("{name} {n}"))
            .collect();
        ui.small(format!("→ block {}: {}", f.neighbour, counts.join(", ")));
    }
}

fn live_controls(ui: &mut Ui, state: &mut ViewerState) {
    ui.strong("live run");
    run_progress(ui, state);
    ui.horizontal(|ui| {
        if state.simulation_paused {
            if ui.button("resume simulation").clicked() {
                state.resume_simulation();
            }
        } else if ui.button("pause simulation").clicked() {
            state.pause_simulation();
        }
        if ui.button("stop").clicked() {
            state.stop_simulation();
        }
    });
    let model = &state.store.header().model;
    if let Some(b) = state
        .picked
        .and_then(|i| model.blocks.get(i).map(|b| (i, b.clone())))
    {
        let (i, block) = b;
        ui.horizontal(|ui| {
            if ui.button("select member").clicked() {
                state.selected.extend(member_blocks(model, i));
            }
            if ui.button("select column").clicked() {
                state
                    .selected
                    .extend(column_blocks(model, block.grid, None));
            }
        });
        ui.horizontal(|ui| {
            if ui.button("column in storey").clicked() {
                state
                    .selected
                    .extend(column_blocks(model, block.grid, Some(block.storey)));
            }
            if ui
                .button(format!("storey {} columns", block.storey))
                .clicked()
            {
                state.selected.extend(storey_columns(model, block.storey));
            }
        });
    } else {
        ui.small("pick a block to select its column or storey");
    }
    ui.horizontal(|ui| {
        ui.label(format!("selected: {}", state.selected.len()));
        if ui.button("clear").clicked() {
            state.selected.clear();
        }
        if ui
            .add_enabled(!state.selected.is_empty(), egui::Button::new("remove"))
            .clicked()
        {
            state.remove_selected();
        }
    });
}

fn timeline(ui: &mut Ui, state: &mut ViewerState) {
    let range = state.store.time_range();
    let times = state.store.times().to_vec();
    ui.horizontal(|ui| {
        if icon_button(ui, Icon::First, "first frame (Home)").clicked() {
            controls::apply(state, controls::Action::First);
        }
        if icon_button(ui, Icon::StepBack, "previous frame (Left)").clicked() {
            state.time.step(&times, false);
        }
        let (icon, hover) = if state.time.is_playing() {
            (Icon::Pause, "pause (Space)")
        } else {
            (Icon::Play, "play (Space)")
        };
        if icon_button(ui, icon, hover).clicked() {
            state.time.toggle_play();
        }
        if icon_button(ui, Icon::StepForward, "next frame (Right)").clicked() {
            state.time.step(&times, true);
        }
        if icon_button(ui, Icon::Last, "last frame (End)").clicked() {
            controls::apply(state, controls::Action::Last);
        }
        let mut speed = state.time.speed();
        egui::ComboBox::from_id_salt("speed")
            .selected_text(format!("×{speed}"))
            .width(70.0)
            .show_ui(ui, |ui| {
                for s in SPEEDS {
                    ui.selectable_value(&mut speed, s, format!("×{s}"));
                }
            });
        state.time.set_speed(speed);
        let mut looping = state.time.is_looping();
        ui.checkbox(&mut looping, "loop");
        state.time.set_looping(looping);
        if state.store.is_growing() || state.is_live() {
            let mut follow = state.time.is_following();
            ui.checkbox(&mut follow, "follow newest");
            state.time.set_follow(follow);
        }
        let frame = state.snapshot.as_ref().map_or(0, |s| s.frame_index);
        let decimals = crate::annotate::time_decimals(state.store.header().output_interval);
        ui.monospace(format!(
            "{}   frame {}/{}",
            crate::annotate::format_time(state.time.time(), decimals + 1),
            frame + usize::from(!times.is_empty()),
            times.len()
        ));
    });
    if let Some((start, end)) = range {
        let mut t = state.time.time();
        let slider = egui::Slider::new(&mut t, start..=end.max(start + 1e-9))
            .show_value(false)
            .text("time");
        ui.spacing_mut().slider_width = ui.available_width() - 60.0;
        if ui.add(slider).changed() {
            state.time.scrub(t, range);
        }
    }
    super::plots::timeline_plots(ui, state);
}

/// The live run's progress bar: simulated time against end time, steps per second.
fn run_progress(ui: &mut Ui, state: &ViewerState) {
    let decimals = crate::annotate::time_decimals(state.store.header().output_interval);
    let (Some(fraction), Some(mut label)) = (
        state.progress.fraction(),
        state.progress.label(decimals.max(2)),
    ) else {
        ui.small("waiting for the first progress report");
        return;
    };
    if let Some(summary) = state.store.summary() {
        label = format!("{label} · {}", summary.status.label());
    } else if state.simulation_paused {
        label.push_str(" · paused");
    }
    ui.add(egui::ProgressBar::new(fraction as f32).text(label));
}

/// Mouse in the 3-D viewport: left drag orbits, right (or shift + left) drag pans
/// (and stops following the debris), the wheel zooms, a click picks, a
/// shift+click picks an end of the distance measure.
fn viewport_input(ui: &mut Ui, state: &mut ViewerState, rect: Rect) {
    let response = ui.allocate_rect(rect, Sense::click_and_drag());
    let shift = ui.input(|i| i.modifiers.shift);
    let delta = response.drag_delta();
    if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (shift && response.dragged_by(egui::PointerButton::Primary))
    {
        state.camera.pan(delta.x, delta.y, rect.height());
        state.follow_debris = false;
    } else if response.dragged_by(egui::PointerButton::Primary) {
        state.camera.orbit(delta.x, delta.y);
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            state.camera.zoom(scroll / 50.0);
        }
    }
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
    {
        let local = p - rect.min;
        if shift {
            state.pick_for_measure(local.x, local.y, rect.width(), rect.height());
        } else {
            state.pick(local.x, local.y, rect.width(), rect.height());
        }
    }
    super::overlay::paint(ui, state, rect);
}
