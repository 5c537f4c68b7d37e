//! The strong-motion window of a record: a short stretch of each record for
//! sweeps that cannot afford whole records. It starts where the record's
//! Arias intensity (∫a² dt) reaches 5 % of its total — where its significant
//! duration D5–95 begins — and lasts the given length; it is written next to
//! the sweep's results (values in m/s², one per line) and played instead of
//! the record.

use std::path::{Path, PathBuf};

use crate::loads::record::{AccelerationRecord, AccelerationUnit, RecordInput};

/// A record's window, as written.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    pub file: PathBuf,
    pub dt: f64,
    /// Where in the record it starts \[s\].
    pub start: f64,
}

/// Time \[s\] at which the Arias intensity of `r` reaches `fraction` of its total.
pub fn arias_time(r: &AccelerationRecord, fraction: f64) -> f64 {
    let total: f64 = r.values.iter().map(|a| a * a).sum();
    let mut sum = 0.0;
    for (k, a) in r.values.iter().enumerate() {
        sum += a * a;
        if sum >= fraction * total {
            return k as f64 * r.dt;
        }
    }
    0.0
}

/// The `length` seconds of `r` from its 5 % Arias instant (or less at its end).
pub fn strong_part(r: &AccelerationRecord, length: f64) -> (f64, Vec<f64>) {
    let start = arias_time(r, 0.05);
    let first = (start / r.dt).round() as usize;
    let n = (length / r.dt).round() as usize + 1;
    let end = (first + n).min(r.values.len());
    (start, r.values[first.min(end)..end].to_vec())
}

/// Reads the record and writes its window to `dir/<name>.csv` (through a
/// temporary file, so that concurrent sweeps writing the same window never
/// leave a partial one).
pub fn write(
    file: &Path,
    time: Option<&Path>,
    unit: Option<&str>,
    dt: Option<f64>,
    length: f64,
    dir: &Path,
    name: &str,
) -> Result<Window, String> {
    let input = RecordInput {
        unit: match unit {
            None => None,
            Some(u) => Some(AccelerationUnit::from_name(u).ok_or_else(|| {
                format!(
                    "`{u}` is not a unit of acceleration ({})",
                    AccelerationUnit::NAMES.join(", ")
                )
            })?),
        },
        dt,
        time_file: time.map(Path::to_path_buf),
    };
    let r = AccelerationRecord::read(file, &input).map_err(|e| e.to_string())?;
    let (start, values) = strong_part(&r, length);
    if values.len() < 2 {
        return Err(format!(
            "{} is too short for a window of {length} s",
            file.display()
        ));
    }
    let text: String = values.iter().map(|v| format!("{v:.9e}\n")).collect();
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let out = dir.join(format!("{name}.csv"));
    if std::fs::read_to_string(&out).ok().as_deref() != Some(text.as_str()) {
        let tmp = dir.join(format!(
            "{name}.csv.{}.{:?}.partial",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::write(&tmp, &text).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, &out).map_err(|e| format!("{}: {e}", out.display()))?;
    }
    Ok(Window {
        file: out,
        dt: r.dt,
        start,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_starts_at_five_percent_of_the_arias_intensity() {
        // Quiet for 1 s, then 20 samples of 1 m/s² at 0.1 s: 5 % of the
        // intensity (20) is reached at the first loud sample, t = 1.0 s.
        let mut values = vec![0.0; 10];
        values.extend([1.0; 20]);
        let r = AccelerationRecord {
            dt: 0.1,
            values,
            ..Default::default()
        };
        assert!((arias_time(&r, 0.05) - 1.0).abs() < 1e-12);
        assert!((arias_time(&r, 0.5) - 1.9).abs() < 1e-12);
        let (start, part) = strong_part(&r, 0.5);
        assert!((start - 1.0).abs() < 1e-12);
        assert_eq!(part, vec![1.0; 6]);
    }
}
