//! What every plot rubble draws shares: the font its text is drawn in and the
//! legend box. The debris map, the capacity curve, the accuracy study and the
//! sweep's fragility and IDA plots all look alike because they go through here.

use plotters::coord::CoordTranslate;
use plotters::prelude::*;

/// Font for plot text; `RUBBLE_FONT` overrides it. `scripts/setup.sh` installs
/// it (Debian `fonts-dejavu-core`).
pub const DEFAULT_FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Reads and registers the font plots draw their text with (once per process),
/// or says how to get one.
pub fn register_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let path = std::env::var("RUBBLE_FONT").unwrap_or_else(|_| DEFAULT_FONT.to_string());
        let bytes = std::fs::read(&path).map_err(|e| {
            format!(
                "plots need a TrueType font and {path} cannot be read ({e}); install \
                 fonts-dejavu-core (scripts/setup.sh does) or point RUBBLE_FONT at a .ttf file"
            )
        })?;
        // Registered fonts live for the whole process.
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes)
            .map_err(|_| {
                format!("{path} is not a font that can be read (expected TrueType/OpenType)")
            })
    })
    .clone()
}

/// Draws the legend of `chart`'s labelled series in a framed, nearly opaque
/// box at `position`, its text `font_px` pixels high.
pub fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font_px: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font(("sans-serif", font_px))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
}
