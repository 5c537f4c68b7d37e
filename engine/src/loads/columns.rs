//! Records as columns of numbers, the way OpenSees `Path` time series and most
//! spreadsheets have them: one value per line (time step from the scene's
//! `dt_s`, or times from a separate file of one time per line), or a time and a
//! value per line. Commas, semicolons or white space separate columns; blank
//! lines and `#` comments are skipped, and so is a first line of column names.
//! Such files do not state their units, so the scene must.

use std::path::Path;

use super::record::{
    AccelerationRecord, RecordFormat, RecordInput, check_count, check_dt, parse_number,
};
use super::record_error::GroundMotionError;

/// The rows of numbers of a column file: (1-based line, fields), all rows with
/// the same number of fields as the first.
fn rows(text: &str, file: &Path) -> Result<Vec<(usize, Vec<f64>)>, GroundMotionError> {
    let mut out: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut seen_row = false;
    let mut width = (0, 0); // (fields, line of the first row)
    for (k, l) in text.lines().enumerate() {
        let line = k + 1;
        let l = l.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = l
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        if !seen_row && fields.first().is_some_and(|t| t.parse::<f64>().is_err()) {
            seen_row = true; // a line of column names
            continue;
        }
        seen_row = true;
        if out.is_empty() {
            if !(1..=2).contains(&fields.len()) {
                return Err(GroundMotionError::Columns {
                    file: file.to_path_buf(),
                    line,
                    message: format!(
                        "expected one value, or a time and a value, per line; found {} columns",
                        fields.len()
                    ),
                });
            }
            width = (fields.len(), line);
        } else if fields.len() != width.0 {
            return Err(GroundMotionError::Columns {
                file: file.to_path_buf(),
                line,
                message: format!(
                    "{} columns, but the first line of data (line {}) has {}",
                    fields.len(),
                    width.1,
                    width.0
                ),
            });
        }
        check_count(file, line, out.len() as u64 + 1)?;
        let numbers = fields
            .iter()
            .map(|t| parse_number(file, line, t))
            .collect::<Result<Vec<f64>, _>>()?;
        out.push((line, numbers));
    }
    if out.len() < 2 {
        return Err(GroundMotionError::TooShort {
            file: file.to_path_buf(),
        });
    }
    Ok(out)
}

/// The constant step of sampled times `(time, line)`: every step within 1 % of
/// the first, and every time within 1 % of a step from where equal steps put it.
fn even_step(times: &[(f64, usize)], file: &Path) -> Result<f64, GroundMotionError> {
    let (t0, _) = times[0];
    let first = times[1].0 - t0;
    if !(first.is_finite() && first > 0.0) {
        return Err(GroundMotionError::NonPositiveDt {
            file: file.to_path_buf(),
            line: times[1].1,
            dt: first,
        });
    }
    let uneven = |k: usize, expected: f64| GroundMotionError::UnevenTime {
        file: file.to_path_buf(),
        line: times[k].1,
        step: times[k].0 - times[k - 1].0,
        expected,
    };
    for k in 1..times.len() {
        let step = times[k].0 - times[k - 1].0;
        if step.is_nan() || step <= 0.0 || (step - first).abs() > 0.01 * first {
            return Err(uneven(k, first));
        }
    }
    let n = times.len();
    let dt = (times[n - 1].0 - t0) / (n - 1) as f64;
    for (k, &(t, _)) in times.iter().enumerate().skip(1) {
        if (t - (t0 + k as f64 * dt)).abs() > 0.01 * dt {
            return Err(uneven(k, dt));
        }
    }
    check_dt(file, times[1].1, dt)
}

/// Parses a column record; `times` is the separate file of times, if the scene
/// names one.
pub fn parse(
    text: &str,
    file: &Path,
    input: &RecordInput,
    times: Option<(&Path, &str)>,
) -> Result<AccelerationRecord, GroundMotionError> {
    let Some(unit) = input.unit else {
        return Err(GroundMotionError::Units {
            file: file.to_path_buf(),
            line: 1,
            message: "a file of columns does not state its units: give the scene's \
                      `units` (\"g\", \"m/s2\" or \"cm/s2\")"
                .into(),
        });
    };
    let data = rows(text, file)?;
    let record_error = |message: String| GroundMotionError::Record {
        file: file.to_path_buf(),
        message,
    };
    let (dt, values, format) = if data[0].1.len() == 2 {
        if let Some((t, _)) = times {
            return Err(record_error(format!(
                "the file has a time column; remove the time file {}",
                t.display()
            )));
        }
        let t: Vec<(f64, usize)> = data.iter().map(|(l, f)| (f[0], *l)).collect();
        let dt = even_step(&t, file)?;
        if let Some(g) = input.dt
            && (g - dt).abs() > 1e-6 * dt
        {
            return Err(record_error(format!(
                "the time column steps by {dt} s but the scene gives dt_s = {g}"
            )));
        }
        let values = data.iter().map(|(_, f)| f[1]).collect();
        (dt, values, RecordFormat::TimeValue)
    } else {
        let values: Vec<f64> = data.iter().map(|(_, f)| f[0]).collect();
        match (times, input.dt) {
            (Some(_), Some(_)) => {
                return Err(record_error(
                    "both dt_s and a time file give the time step: keep one".into(),
                ));
            }
            (Some((tfile, ttext)), None) => {
                let t = rows(ttext, tfile)?;
                if t[0].1.len() != 1 {
                    return Err(GroundMotionError::Columns {
                        file: tfile.to_path_buf(),
                        line: t[0].0,
                        message: "a time file holds one time per line".into(),
                    });
                }
                if t.len() != values.len() {
                    return Err(record_error(format!(
                        "{} values but {} times in {}",
                        values.len(),
                        t.len(),
                        tfile.display()
                    )));
                }
                let t: Vec<(f64, usize)> = t.iter().map(|(l, f)| (f[0], *l)).collect();
                (
                    even_step(&t, tfile)?,
                    values,
                    RecordFormat::ValuesWithTimeFile,
                )
            }
            (None, Some(dt)) => (check_dt(file, 0, dt)?, values, RecordFormat::Values),
            (None, None) => {
                return Err(GroundMotionError::Columns {
                    file: file.to_path_buf(),
                    line: data[0].0,
                    message: "one value per line and no time step: give the scene's `dt_s` \
                              or a time file (`x_time`, `y_time`, `z_time`)"
                        .into(),
                });
            }
        }
    };
    let factor = unit.factor();
    Ok(AccelerationRecord {
        source: file.to_path_buf(),
        dt,
        values: values.into_iter().map(|v| v * factor).collect(),
        unit,
        format,
    })
}
