//! Window controls: transport icons drawn as shapes (egui's built-in fonts lack the
//! media glyphs, which rendered as empty boxes), the keyboard shortcuts, and the
//! help overlay that lists them.

use egui::{Color32, Key, Pos2, Rect, Response, Sense, Shape, Stroke, Ui, vec2};

use super::state::ViewerState;
use crate::camera::NamedView;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Icon {
    First,
    StepBack,
    Play,
    Pause,
    StepForward,
    Last,
}

/// A button showing `icon`, painted with the button's own text colour.
pub fn icon_button(ui: &mut Ui, icon: Icon, hover: &str) -> Response {
    let (rect, response) = ui.allocate_exact_size(vec2(30.0, 22.0), Sense::click());
    if ui.is_rect_visible(rect) {
        let v = ui.style().interact(&response);
        ui.painter().rect(
            rect,
            v.corner_radius,
            v.bg_fill,
            v.bg_stroke,
            egui::StrokeKind::Inside,
        );
        paint_icon(
            ui.painter(),
            Rect::from_center_size(rect.center(), vec2(12.0, 12.0)),
            icon,
            v.fg_stroke.color,
        );
    }
    response.on_hover_text(hover)
}

fn paint_icon(p: &egui::Painter, r: Rect, icon: Icon, c: Color32) {
    // A triangle filling [x0, x1] × the rect's height, pointing right or left.
    let triangle = |x0: f32, x1: f32, right: bool| {
        let (base, tip) = if right { (x0, x1) } else { (x1, x0) };
        Shape::convex_polygon(
            vec![
                Pos2::new(base, r.top()),
                Pos2::new(tip, r.center().y),
                Pos2::new(base, r.bottom()),
            ],
            c,
            Stroke::NONE,
        )
    };
    let bar = |x0: f32, x1: f32| {
        Shape::rect_filled(Rect::from_x_y_ranges(x0..=x1, r.top()..=r.bottom()), 0.0, c)
    };
    let (l, w) = (r.left(), r.width());
    let shapes = match icon {
        Icon::Play => vec![triangle(l + 0.1 * w, l + w, true)],
        Icon::Pause => vec![bar(l + 0.1 * w, l + 0.4 * w), bar(l + 0.6 * w, l + 0.9 * w)],
        Icon::StepForward => vec![triangle(l, l + 0.7 * w, true), bar(l + 0.78 * w, l + w)],
        Icon::StepBack => vec![bar(l, l + 0.22 * w), triangle(l + 0.3 * w, l + w, false)],
        Icon::First => vec![
            bar(l, l + 0.16 * w),
            triangle(l + 0.16 * w, l + 0.58 * w, false),
            triangle(l + 0.58 * w, l + w, false),
        ],
        Icon::Last => vec![
            triangle(l, l + 0.42 * w, true),
            triangle(l + 0.42 * w, l + 0.84 * w, true),
            bar(l + 0.84 * w, l + w),
        ],
    };
    p.extend(shapes);
}

/// What a shortcut does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    TogglePlay,
    Step { forward: bool },
    First,
    Last,
    View(NamedView),
    ToggleOrthographic,
    ToggleFollow,
    ClearMeasure,
    ToggleHelp,
}

/// The shortcuts, as the help overlay lists them.
pub const SHORTCUTS: [(&str, &str); 10] = [
    ("Space", "play / pause"),
    ("Left, Right", "previous / next frame"),
    ("Home, End", "first / last frame"),
    ("1, 2, 3, 4", "iso, front, side, top view"),
    ("O", "orthographic / perspective"),
    ("F", "follow the debris (a pan stops it)"),
    ("Shift + click", "measure: the distance between two blocks"),
    ("Esc", "clear the measure"),
    ("F1 or H", "show / hide this help"),
    (
        "mouse",
        "left drag orbits, right drag pans, wheel zooms, click picks",
    ),
];

/// The actions of the keys pressed this frame.
pub fn actions(input: &egui::InputState) -> Vec<Action> {
    let keys = [
        (Key::Space, Action::TogglePlay),
        (Key::ArrowLeft, Action::Step { forward: false }),
        (Key::ArrowRight, Action::Step { forward: true }),
        (Key::Home, Action::First),
        (Key::End, Action::Last),
        (Key::Num1, Action::View(NamedView::Iso)),
        (Key::Num2, Action::View(NamedView::Front)),
        (Key::Num3, Action::View(NamedView::Side)),
        (Key::Num4, Action::View(NamedView::Top)),
        (Key::O, Action::ToggleOrthographic),
        (Key::F, Action::ToggleFollow),
        (Key::Escape, Action::ClearMeasure),
        (Key::F1, Action::ToggleHelp),
        (Key::H, Action::ToggleHelp),
    ];
    keys.into_iter()
        .filter(|(k, _)| input.key_pressed(*k))
        .map(|(_, a)| a)
        .collect()
}

pub fn apply(state: &mut ViewerState, action: Action) {
    let range = state.store.time_range();
    match action {
        Action::TogglePlay => state.time.toggle_play(),
        Action::Step { forward } => {
            let times = state.store.times().to_vec();
            state.time.step(&times, forward);
        }
        Action::First | Action::Last => {
            if let Some((start, end)) = range {
                state.time.pause();
                let t = if action == Action::First { start } else { end };
                state.time.scrub(t, range);
            }
        }
        Action::View(v) => state.set_view(v, state.viewport_aspect),
        Action::ToggleOrthographic => state.camera.orthographic = !state.camera.orthographic,
        Action::ToggleFollow => state.toggle_follow(),
        Action::ClearMeasure => state.measure.clear(),
        Action::ToggleHelp => state.show_help = !state.show_help,
    }
}

/// Reads the shortcuts unless a text field has the keyboard.
pub fn handle_keys(ui: &mut Ui, state: &mut ViewerState) {
    if ui.ctx().egui_wants_keyboard_input() {
        return;
    }
    for a in ui.input(actions) {
        apply(state, a);
    }
}

/// The help overlay over the 3-D view.
pub fn help_overlay(ui: &mut Ui, state: &mut ViewerState, viewport: Rect) {
    if !state.show_help {
        return;
    }
    let mut open = true;
    egui::Window::new("Keyboard and mouse")
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .default_pos(viewport.left_top() + vec2(20.0, 20.0))
        .show(ui.ctx(), |ui| {
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                for (keys, what) in SHORTCUTS {
                    ui.strong(keys);
                    ui.label(what);
                    ui.end_row();
                }
            });
        });
    if !open {
        state.show_help = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::tests::{frame, header};
    use crate::store::{FrameStore, MemorySource};

    fn state() -> ViewerState {
        let frames = (0..3)
            .map(|k| frame(k as f64 * 0.5, vec![[0.0, 0.0, 0.5]]))
            .collect();
        let store = FrameStore::new(Box::new(MemorySource::new(header(1), frames)));
        let mut s = ViewerState::new(store, None, false);
        s.update(0.0, 1.5);
        s
    }

    /// The actions egui reports for one frame of `keys` pressed.
    fn pressed(keys: &[Key]) -> Vec<Action> {
        let ctx = egui::Context::default();
        let input = egui::RawInput {
            events: keys
                .iter()
                .map(|&key| egui::Event::Key {
                    key,
                    physical_key: None,
                    pressed: true,
                    repeat: false,
                    modifiers: egui::Modifiers::NONE,
                })
                .collect(),
            ..Default::default()
        };
        let mut got = Vec::new();
        let mut output = ctx.run_ui(input, |ui| got = ui.input(actions));
        // No renderer here to take the font atlas.
        output.textures_delta.clear();
        got
    }

    #[test]
    fn keys_map_to_their_actions() {
        assert_eq!(pressed(&[Key::Space]), vec![Action::TogglePlay]);
        assert_eq!(
            pressed(&[Key::ArrowRight, Key::End]),
            vec![Action::Step { forward: true }, Action::Last]
        );
        assert_eq!(pressed(&[Key::Num4]), vec![Action::View(NamedView::Top)]);
        assert_eq!(pressed(&[Key::F]), vec![Action::ToggleFollow]);
        assert_eq!(pressed(&[Key::Escape]), vec![Action::ClearMeasure]);
        assert_eq!(pressed(&[Key::O]), vec![Action::ToggleOrthographic]);
        assert!(pressed(&[Key::Q]).is_empty());
    }

    #[test]
    fn shortcuts_drive_the_time_cursor_and_the_help() {
        let mut s = state();
        apply(&mut s, Action::TogglePlay);
        assert!(s.time.is_playing());
        apply(&mut s, Action::Step { forward: true });
        assert!(!s.time.is_playing());
        assert_eq!(s.time.time(), 0.5);
        apply(&mut s, Action::Last);
        assert_eq!(s.time.time(), 1.0);
        apply(&mut s, Action::Step { forward: false });
        assert_eq!(s.time.time(), 0.5);
        apply(&mut s, Action::First);
        assert_eq!(s.time.time(), 0.0);
        assert!(!s.show_help);
        apply(&mut s, Action::ToggleHelp);
        assert!(s.show_help);
        let before = s.camera;
        apply(&mut s, Action::View(NamedView::Top));
        assert_ne!(s.camera, before);
        apply(&mut s, Action::ToggleOrthographic);
        assert!(s.camera.orthographic);
        apply(&mut s, Action::ToggleFollow);
        assert!(s.follow_debris);
        apply(&mut s, Action::ToggleFollow);
        assert!(!s.follow_debris);
        s.measure.click(0);
        apply(&mut s, Action::ClearMeasure);
        assert!(s.measure.blocks().is_empty());
    }
}
