//! The data behind the timeline plots: named series of (time, value) points,
//! built from the store's energies and response histories, kept apart from the
//! drawing so that what the plots show can be checked without a window.

use egui::Color32;
use types::{Energies, ResponseHistory};

/// One line of a plot: its legend name, colour and (time \[s\], value) points.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedSeries {
    pub name: String,
    pub colour: Color32,
    pub points: Vec<[f64; 2]>,
}

/// At most this many points per series: more than a plot's width of pixels.
pub const MAX_POINTS: usize = 4000;

/// Every `stride`-th index of `n` so that at most [`MAX_POINTS`] remain.
fn indices(n: usize) -> impl Iterator<Item = usize> {
    (0..n).step_by((n / MAX_POINTS).max(1))
}

/// Points of `value(i)` against `times[i]` for the first `n` rows, non-finite
/// values left out.
fn points(times: &[f64], n: usize, value: impl Fn(usize) -> f64) -> Vec<[f64; 2]> {
    indices(n.min(times.len()))
        .map(|i| [times[i], value(i)])
        .filter(|p| p[1].is_finite())
        .collect()
}

type EnergyTerm = (&'static str, Color32, fn(&Energies) -> f64);

const ENERGY_TERMS: [EnergyTerm; 6] = [
    ("kinetic", Color32::from_rgb(90, 170, 255), |e| e.kinetic),
    ("potential", Color32::from_rgb(120, 220, 120), |e| {
        e.potential
    }),
    ("strain", Color32::from_rgb(240, 200, 60), |e| e.strain),
    ("damage", Color32::from_rgb(240, 90, 60), |e| e.damage()),
    ("impact", Color32::from_rgb(200, 120, 230), |e| e.impact),
    ("input", Color32::from_rgb(200, 200, 200), |e| e.input_work),
];

/// The energy terms \[J\] against the frame times.
pub fn energy_series(times: &[f64], energies: &[Energies]) -> Vec<NamedSeries> {
    ENERGY_TERMS
        .iter()
        .map(|(name, colour, f)| NamedSeries {
            name: (*name).into(),
            colour: *colour,
            points: points(times, energies.len(), |i| f(&energies[i])),
        })
        .collect()
}

/// Colour of storey `s` (0 = ground storey): a hue wheel, so neighbouring
/// storeys stay apart.
fn storey_colour(s: usize) -> Color32 {
    let hue = (s as f32 * 0.618_034).fract();
    let [r, g, b] = egui::ecolor::Hsva::new(hue, 0.7, 0.95, 1.0).to_srgb();
    Color32::from_rgb(r, g, b)
}

/// Interstorey drift ratio in direction `axis` (0 = x, 1 = y) in per cent, one
/// series per storey named "storey 1" (ground storey) upwards; empty when the
/// history holds no samples.
pub fn drift_series(history: &ResponseHistory, axis: usize) -> Vec<NamedSeries> {
    let times: Vec<f64> = history.samples.iter().map(|s| s.time).collect();
    let n = times.len();
    if n == 0 {
        return Vec::new();
    }
    (0..history.storey_height.len())
        .map(|storey| NamedSeries {
            name: format!("storey {}", storey + 1),
            colour: storey_colour(storey),
            points: points(&times, n, |i| {
                history.samples[i]
                    .drift_ratio
                    .get(storey)
                    .map_or(f64::NAN, |d| 100.0 * d[axis])
            }),
        })
        .collect()
}

/// Base shear in x and y \[kN\]; empty when the history holds no samples.
pub fn base_shear_series(history: &ResponseHistory) -> Vec<NamedSeries> {
    let times: Vec<f64> = history.samples.iter().map(|s| s.time).collect();
    if times.is_empty() {
        return Vec::new();
    }
    [
        ("x", Color32::from_rgb(90, 170, 255)),
        ("y", Color32::from_rgb(240, 200, 60)),
    ]
    .into_iter()
    .enumerate()
    .map(|(axis, (name, colour))| NamedSeries {
        name: name.into(),
        colour,
        points: points(&times, times.len(), |i| {
            1e-3 * history.samples[i].base_shear[axis]
        }),
    })
    .collect()
}
