//! Annotations drawn over a rendered picture: the title (scene name), the time,
//! the legend of the colour mode (a colour bar for the continuous modes, swatches
//! for the others), a scale bar and an axis triad.
//!
//! They are composited on the CPU into the image read back from the GPU, with
//! text rasterised by `ab_glyph` from the Hack font that egui embeds. That keeps
//! them identical on every adapter (llvmpipe included), needs no font file on the
//! machine and no second GPU pipeline, and lets the window's screenshot button
//! write exactly what `rubble render` writes.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use glam::Vec3;

use crate::camera::Camera;
use crate::colour::{ColourMode, legend, ramp};
use crate::offscreen::Image;

/// What the annotations say about the picture.
#[derive(Clone, Debug)]
pub struct Caption<'a> {
    pub title: &'a str,
    pub time: f64,
    /// Decimals the time is printed with ([`time_decimals`]).
    pub time_decimals: usize,
    pub colour: ColourMode,
    /// Highest storey in the model (the storey legend).
    pub max_storey: u32,
    pub camera: &'a Camera,
    /// A line under the time saying what is hidden (section plane, member kinds,
    /// storeys), so a filtered picture is not mistaken for the whole model.
    pub note: Option<String>,
}

/// Decimals that print times on a grid of `interval` seconds exactly: 0.1 → 1,
/// 0.02 → 2, 0.025 → 3; at most 6.
pub fn time_decimals(interval: f64) -> usize {
    if !(interval.is_finite() && interval > 0.0) {
        return 3;
    }
    (0..=6)
        .find(|&d| {
            let x = interval * 10f64.powi(d as i32);
            (x - x.round()).abs() < 1e-6 * x.max(1.0)
        })
        .unwrap_or(6)
}

/// `t = 4.90 s` with `decimals` decimals (never `-0.00`).
pub fn format_time(time: f64, decimals: usize) -> String {
    let s = format!("{time:.decimals$}");
    let s = if s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    };
    format!("t = {s} s")
}

/// Colours of the annotations (sRGB bytes).
const INK: [u8; 3] = [25, 28, 34];
const PANEL: [u8; 3] = [255, 255, 255];
const PANEL_ALPHA: f32 = 0.78;
/// Axis colours of the triad: x red, y green, z blue, as in most CAD tools.
pub const AXIS_SRGB: [[u8; 3]; 3] = [[210, 40, 40], [30, 150, 50], [40, 80, 220]];

/// Draws every annotation onto `image`.
pub fn annotate(image: &mut Image, caption: &Caption) {
    let font = FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR)
        .expect("the embedded font parses");
    let mut c = Canvas { image, font };
    // Sizes follow the picture's height, 720 px being the reference.
    let unit = (c.image.height as f32 / 720.0).clamp(0.4, 4.0);
    let margin = (12.0 * unit).round();
    c.title_block(caption, margin, unit);
    c.legend_block(caption, margin, unit);
    c.triad(caption.camera, margin, unit);
    c.scale_bar(caption.camera, margin, unit);
}

struct Canvas<'a, 'f> {
    image: &'a mut Image,
    font: FontRef<'f>,
}

impl Canvas<'_, '_> {
    /// Blends `colour` with opacity `alpha` into pixel (x, y), if inside.
    fn blend(&mut self, x: i32, y: i32, colour: [u8; 3], alpha: f32) {
        let (w, h) = (self.image.width as i32, self.image.height as i32);
        if x < 0 || y < 0 || x >= w || y >= h || alpha <= 0.0 {
            return;
        }
        let a = alpha.min(1.0);
        let i = ((y * w + x) * 4) as usize;
        for (px, &c) in self.image.pixels[i..i + 3].iter_mut().zip(&colour) {
            let old = *px as f32;
            *px = (old + (c as f32 - old) * a).round() as u8;
        }
        self.image.pixels[i + 3] = 255;
    }

    fn fill(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, colour: [u8; 3], alpha: f32) {
        for y in y0.round() as i32..y1.round() as i32 {
            for x in x0.round() as i32..x1.round() as i32 {
                self.blend(x, y, colour, alpha);
            }
        }
    }

    /// A line of width `w` by distance to the segment, antialiased over a pixel.
    fn line(&mut self, a: (f32, f32), b: (f32, f32), w: f32, colour: [u8; 3]) {
        let (x0, x1) = (a.0.min(b.0) - w, a.0.max(b.0) + w);
        let (y0, y1) = (a.1.min(b.1) - w, a.1.max(b.1) + w);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = (dx * dx + dy * dy).max(1e-6);
        for y in y0.floor() as i32..=y1.ceil() as i32 {
            for x in x0.floor() as i32..=x1.ceil() as i32 {
                let (px, py) = (x as f32 + 0.5 - a.0, y as f32 + 0.5 - a.1);
                let t = ((px * dx + py * dy) / len2).clamp(0.0, 1.0);
                let d = ((px - t * dx).powi(2) + (py - t * dy).powi(2)).sqrt();
                self.blend(x, y, colour, (w * 0.5 + 0.5 - d).clamp(0.0, 1.0));
            }
        }
    }

    /// Width of `text` at `size` px.
    fn text_width(&self, text: &str, size: f32) -> f32 {
        let f = self.font.as_scaled(PxScale::from(size));
        let mut w = 0.0;
        let mut last = None;
        for ch in text.chars() {
            let id = f.glyph_id(ch);
            if let Some(p) = last {
                w += f.kern(p, id);
            }
            w += f.h_advance(id);
            last = Some(id);
        }
        w
    }

    /// Draws `text` with its top-left corner at (x, y); returns its width.
    fn text(&mut self, text: &str, x: f32, y: f32, size: f32, colour: [u8; 3]) -> f32 {
        let scale = PxScale::from(size);
        let font = self.font.clone();
        let f = font.as_scaled(scale);
        let baseline = y + f.ascent();
        let mut caret = x;
        let mut last = None;
        for ch in text.chars() {
            let id = f.glyph_id(ch);
            if let Some(p) = last {
                caret += f.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scale, point(caret, baseline));
            caret += f.h_advance(id);
            last = Some(id);
            if let Some(outline) = font.outline_glyph(glyph) {
                let r = outline.px_bounds();
                outline.draw(|gx, gy, cov| {
                    self.blend(
                        r.min.x as i32 + gx as i32,
                        r.min.y as i32 + gy as i32,
                        colour,
                        cov,
                    );
                });
            }
        }
        caret - x
    }

    fn line_height(&self, size: f32) -> f32 {
        self.font.as_scaled(PxScale::from(size)).height()
    }

    /// Title, time and the note on what is hidden in a panel at the top left.
    fn title_block(&mut self, caption: &Caption, margin: f32, unit: f32) {
        let (big, small) = (22.0 * unit, 17.0 * unit);
        let time = format_time(caption.time, caption.time_decimals);
        let note_size = 14.0 * unit;
        let pad = 6.0 * unit;
        let mut w = self
            .text_width(caption.title, big)
            .max(self.text_width(&time, small));
        let mut h = self.line_height(big) + self.line_height(small);
        if let Some(note) = &caption.note {
            w = w.max(self.text_width(note, note_size));
            h += self.line_height(note_size);
        }
        self.fill(
            margin,
            margin,
            margin + w + 2.0 * pad,
            margin + h + 2.0 * pad,
            PANEL,
            PANEL_ALPHA,
        );
        self.text(caption.title, margin + pad, margin + pad, big, INK);
        let y = margin + pad + self.line_height(big);
        self.text(&time, margin + pad, y, small, INK);
        if let Some(note) = &caption.note {
            let y = y + self.line_height(small);
            self.text(note, margin + pad, y, note_size, INK);
        }
    }

    /// The legend of the colour mode in a panel at the top right.
    fn legend_block(&mut self, caption: &Caption, margin: f32, unit: f32) {
        let size = 15.0 * unit;
        let lh = self.line_height(size);
        let pad = 6.0 * unit;
        let right = self.image.width as f32 - margin;
        if let Some(r) = ramp(caption.colour) {
            // A vertical bar, high values on top, ticks to its right.
            let bar_h = (self.image.height as f32 * 0.4).max(4.0 * lh);
            let bar_w = 16.0 * unit;
            let label_w = r
                .ticks
                .iter()
                .map(|(_, l)| self.text_width(l, size))
                .fold(0.0, f32::max);
            let title_w = self.text_width(r.title, size);
            let body_w = bar_w + 6.0 * unit + label_w;
            let w = body_w.max(title_w) + 2.0 * pad;
            let (x0, y0) = (right - w, margin);
            let h = lh + 0.5 * lh + bar_h + 0.5 * lh + 2.0 * pad;
            self.fill(x0, y0, right, y0 + h, PANEL, PANEL_ALPHA);
            self.text(r.title, x0 + pad, y0 + pad, size, INK);
            let (bx, by) = (x0 + pad, y0 + pad + 1.5 * lh);
            let n = r.colours.len();
            for row in 0..bar_h.round() as i32 {
                let f = 1.0 - row as f32 / (bar_h - 1.0).max(1.0);
                let c = r.colours[((f * (n - 1) as f32).round() as usize).min(n - 1)];
                self.fill(
                    bx,
                    by + row as f32,
                    bx + bar_w,
                    by + row as f32 + 1.0,
                    c,
                    1.0,
                );
            }
            for (f, label) in &r.ticks {
                let y = by + (1.0 - f) * (bar_h - 1.0);
                self.line(
                    (bx + bar_w, y),
                    (bx + bar_w + 4.0 * unit, y),
                    unit.max(1.0),
                    INK,
                );
                self.text(label, bx + bar_w + 6.0 * unit, y - 0.5 * lh, size, INK);
            }
        } else {
            let entries = legend(caption.colour, caption.max_storey);
            let title = format!("colour: {}", caption.colour.name());
            let sw = 0.8 * lh;
            let label_w = entries
                .iter()
                .map(|e| self.text_width(&e.label, size))
                .fold(self.text_width(&title, size) - sw - 6.0 * unit, f32::max);
            let w = sw + 6.0 * unit + label_w + 2.0 * pad;
            let h = lh * (entries.len() + 1) as f32 + 2.0 * pad;
            let (x0, y0) = (right - w, margin);
            self.fill(x0, y0, right, y0 + h, PANEL, PANEL_ALPHA);
            self.text(&title, x0 + pad, y0 + pad, size, INK);
            for (k, e) in entries.iter().enumerate() {
                let y = y0 + pad + lh * (k + 1) as f32;
                let s0 = y + 0.1 * lh;
                self.fill(x0 + pad, s0, x0 + pad + sw, s0 + sw, e.srgb, 1.0);
                self.text(&e.label, x0 + pad + sw + 6.0 * unit, y, size, INK);
            }
        }
    }

    /// World axes as seen from the camera, at the bottom left.
    fn triad(&mut self, camera: &Camera, margin: f32, unit: f32) {
        let len = 36.0 * unit;
        let size = 14.0 * unit;
        let centre = (
            margin + len + 10.0 * unit,
            self.image.height as f32 - margin - len - 10.0 * unit,
        );
        let view = camera.view();
        let mut axes: Vec<(usize, Vec3)> = [Vec3::X, Vec3::Y, Vec3::Z]
            .into_iter()
            .map(|a| view.transform_vector3(a))
            .enumerate()
            .collect();
        // Farthest first, so the axis nearest the eye is drawn on top.
        axes.sort_by(|a, b| a.1.z.total_cmp(&b.1.z));
        for (k, d) in axes {
            let tip = (centre.0 + d.x * len, centre.1 - d.y * len);
            let colour = AXIS_SRGB[k];
            // At least 2 px, so every axis has pixels of its full colour.
            self.line(centre, tip, (2.5 * unit).max(2.0), colour);
            let name = ["x", "y", "z"][k];
            let lw = self.text_width(name, size);
            let lh = self.line_height(size);
            let (lx, ly) = (
                centre.0 + d.x * (len + 9.0 * unit),
                centre.1 - d.y * (len + 9.0 * unit),
            );
            self.text(name, lx - 0.5 * lw, ly - 0.5 * lh, size, colour);
        }
    }

    /// A bar of a round length (1, 2 or 5 × 10ⁿ m) as long as it appears at the
    /// view's target, at the bottom, right of the triad.
    fn scale_bar(&mut self, camera: &Camera, margin: f32, unit: f32) {
        let (w, h) = (self.image.width as f32, self.image.height as f32);
        let view = camera.view();
        let right = Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
        let (Some(a), Some(b)) = (
            camera.project(camera.target, w, h),
            camera.project(camera.target + right, w, h),
        ) else {
            return;
        };
        let px_per_m = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        if !(px_per_m.is_finite() && px_per_m > 0.0) {
            return;
        }
        let Some(metres) = nice_length(0.18 * w / px_per_m) else {
            return;
        };
        let len = metres * px_per_m;
        let size = 14.0 * unit;
        let label = format!("{} m", trim_number(metres));
        let x0 = margin + 110.0 * unit;
        let y = h - margin - 8.0 * unit;
        let pad = 5.0 * unit;
        let lw = self.text_width(&label, size);
        let lh = self.line_height(size);
        self.fill(
            x0 - pad,
            y - lh - 8.0 * unit - pad,
            x0 + len.max(lw) + pad,
            y + 4.0 * unit + pad,
            PANEL,
            PANEL_ALPHA,
        );
        let t = 2.0 * unit.max(0.6);
        self.line((x0, y), (x0 + len, y), t, INK);
        for x in [x0, x0 + len] {
            self.line((x, y - 5.0 * unit), (x, y + 3.0 * unit), t, INK);
        }
        self.text(
            &label,
            x0 + 0.5 * (len - lw),
            y - lh - 6.0 * unit,
            size,
            INK,
        );
    }
}

/// The largest of 1, 2, 5 × 10ⁿ not above `target`.
pub fn nice_length(target: f32) -> Option<f32> {
    if !(target.is_finite() && target > 0.0) {
        return None;
    }
    // In f64, so that 5 × 0.01 rounds to the f32 nearest 0.05.
    let p = 10f64.powi((target as f64).log10().floor() as i32);
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| (m * p) as f32)
        .find(|&l| l <= target * 1.0001)
}

fn trim_number(v: f32) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_print_to_the_interval_precision() {
        assert_eq!(time_decimals(0.1), 1);
        assert_eq!(time_decimals(0.02), 2);
        assert_eq!(time_decimals(0.025), 3);
        assert_eq!(time_decimals(1.0), 0);
        assert_eq!(
            format_time(4.999999999999981, time_decimals(0.1)),
            "t = 5.0 s"
        );
        assert_eq!(format_time(-0.0001, 2), "t = 0.00 s");
        assert_eq!(format_time(-0.5, 1), "t = -0.5 s");
    }

    #[test]
    fn scale_bar_lengths_are_round() {
        assert_eq!(nice_length(3.7), Some(2.0));
        assert_eq!(nice_length(5.0), Some(5.0));
        assert_eq!(nice_length(0.09), Some(0.05));
        assert_eq!(nice_length(12.0), Some(10.0));
        assert_eq!(nice_length(0.0), None);
        assert_eq!(trim_number(0.5), "0.5");
        assert_eq!(trim_number(20.0), "20");
    }
}
