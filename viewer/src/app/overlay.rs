//! Drawn over the 3-D view with egui's painter: the distance measure's line and
//! length, the outline of the section plane, and a cross on the debris centre
//! while the camera follows it.

use egui::{Color32, FontId, Pos2, Rect, Stroke, Ui};
use glam::Vec3;

use super::measure::format_length;
use super::state::ViewerState;
use crate::filter::SectionPlane;

const MEASURE: Color32 = Color32::from_rgb(255, 210, 40);
const SECTION: Color32 = Color32::from_rgb(230, 110, 20);
const FOLLOW: Color32 = Color32::from_rgb(250, 250, 250);

pub fn paint(ui: &Ui, state: &ViewerState, rect: Rect) {
    let painter = ui.painter_at(rect);
    let to_screen = |p: Vec3| {
        state
            .camera
            .project(p, rect.width(), rect.height())
            .map(|(x, y)| rect.min + egui::vec2(x, y))
    };
    if let Some(s) = state.filter.section {
        let corners = section_outline(&s, &state.model_bounds());
        for k in 0..4 {
            if let (Some(a), Some(b)) = (to_screen(corners[k]), to_screen(corners[(k + 1) % 4])) {
                painter.line_segment([a, b], Stroke::new(2.0, SECTION));
            }
        }
    }
    for &b in state.measure.blocks() {
        if let Some(p) = state
            .snapshot
            .as_ref()
            .and_then(|s| s.positions.get(b))
            .and_then(|p| to_screen(Vec3::from_array(p.map(|v| v as f32))))
        {
            painter.circle_stroke(p, 5.0, Stroke::new(2.0, MEASURE));
        }
    }
    if let Some(d) = state.distance()
        && let (Some(a), Some(b)) = (to_screen(d.a.as_vec3()), to_screen(d.b.as_vec3()))
    {
        painter.line_segment([a, b], Stroke::new(2.5, MEASURE));
        let mid = Pos2::new((a.x + b.x) * 0.5, (a.y + b.y) * 0.5);
        let text = format_length(d.length());
        let galley = painter.layout_no_wrap(text, FontId::proportional(16.0), Color32::BLACK);
        let bg = Rect::from_center_size(mid, galley.size() + egui::vec2(10.0, 6.0));
        painter.rect_filled(bg, 3.0, MEASURE);
        painter.galley(bg.min + egui::vec2(5.0, 3.0), galley, Color32::BLACK);
    }
    if state.follow_debris
        && let Some(p) = state.debris_centre().and_then(to_screen)
    {
        let r = 7.0;
        let stroke = Stroke::new(1.5, FOLLOW);
        painter.line_segment([p - egui::vec2(r, 0.0), p + egui::vec2(r, 0.0)], stroke);
        painter.line_segment([p - egui::vec2(0.0, r), p + egui::vec2(0.0, r)], stroke);
    }
}

/// The four corners of the section plane across `bounds` (a little beyond them),
/// in order round the rectangle.
pub fn section_outline(s: &SectionPlane, bounds: &crate::camera::Bounds) -> [Vec3; 4] {
    let (u, v) = ((s.axis + 1) % 3, (s.axis + 2) % 3);
    let margin = 0.05 * (bounds.max - bounds.min).max_element().max(1.0);
    let (min, max) = (bounds.min - margin, bounds.max + margin);
    let corner = |a: f32, b: f32| {
        let mut p = Vec3::ZERO;
        p[s.axis] = s.position as f32;
        p[u] = a;
        p[v] = b;
        p
    };
    [
        corner(min[u], min[v]),
        corner(max[u], min[v]),
        corner(max[u], max[v]),
        corner(min[u], max[v]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Bounds;

    #[test]
    fn the_outline_lies_in_the_plane_and_spans_the_model() {
        let b = Bounds {
            min: Vec3::new(0.0, 0.0, 0.0),
            max: Vec3::new(10.0, 6.0, 9.0),
        };
        let s = SectionPlane {
            axis: 1,
            position: 2.5,
            flipped: false,
        };
        let c = section_outline(&s, &b);
        assert!(c.iter().all(|p| p.y == 2.5));
        let (lo, hi) = (c[0], c[2]);
        assert!(lo.x < 0.0 && lo.z < 0.0 && hi.x > 10.0 && hi.z > 9.0);
        // Consecutive corners differ in one coordinate: a rectangle, not a bow tie.
        for k in 0..4 {
            let d = c[(k + 1) % 4] - c[k];
            assert_eq!([d.x, d.y, d.z].iter().filter(|v| **v != 0.0).count(), 1);
        }
    }
}
