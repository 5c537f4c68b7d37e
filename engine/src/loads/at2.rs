//! PEER `.AT2` records. Title lines, then a header with the number of samples
//! and the time step, then the samples, any number per line:
//!
//! ```text
//! PEER NGA STRONG MOTION DATABASE RECORD                 (NGA-West2)
//! Imperial Valley-02, 5/19/1940, El Centro Array #9, 180
//! ACCELERATION TIME SERIES IN UNITS OF G
//! NPTS=   5372, DT=   .0100 SEC,
//!
//! PEER STRONG MOTION DATABASE RECORD. PROCESSING BY PACIFIC ENGINEERING. (NGA-West1)
//! IMPERIAL VALLEY 10/15/79 2316, EL CENTRO ARRAY #6, 230
//! ACCELERATION TIME HISTORY IN UNITS OF G
//!   3930    0.01000    NPTS, DT
//! ```
//!
//! The title lines state the quantity and its units; both are read, so that a
//! velocity file or a record in cm/s² is never taken for accelerations in g.

use std::path::Path;

use super::record::{
    AccelerationRecord, AccelerationUnit, RecordFormat, check_count, check_dt, parse_number,
};
use super::record_error::GroundMotionError;

/// Lines searched for the header.
const HEADER_LINES: usize = 10;

/// True when one of the first lines holds an `NPTS` header.
pub fn looks_like_at2(text: &str) -> bool {
    text.lines()
        .take(HEADER_LINES)
        .any(|l| l.to_ascii_uppercase().contains("NPTS"))
}

/// The text after `key=` up to the next comma or space-separated word.
fn keyed_field<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    let upper = text.to_ascii_uppercase();
    let at = upper.find(key)? + key.len();
    let rest = text[at..].trim_start();
    let rest = rest.strip_prefix('=')?.trim_start();
    let end = rest
        .find(|c: char| c == ',' || c.is_whitespace())
        .unwrap_or(rest.len());
    Some(&rest[..end])
}

/// True for the NGA-West2 style `NPTS= n, DT= dt`.
fn is_keyed(upper: &str) -> bool {
    upper
        .find("NPTS")
        .is_some_and(|at| upper[at + 4..].trim_start().starts_with('='))
}

/// The units a title line states (`… IN UNITS OF G`), if it states any:
/// `Ok(None)` for no statement, `Err(text)` for units this reader does not know.
fn stated_unit(line: &str) -> Option<Result<AccelerationUnit, String>> {
    let upper = line.to_ascii_uppercase();
    let at = upper.find("UNITS OF")? + "UNITS OF".len();
    let word: String = upper[at..]
        .split_whitespace()
        .next()
        .unwrap_or("")
        .trim_end_matches(['.', ',', ';', ')'])
        .to_string();
    let unit = match word.as_str() {
        "G" => AccelerationUnit::G,
        "CM/S/S" | "CM/SEC/SEC" | "CM/S2" | "CM/SEC2" | "CM/S^2" | "CM/SEC^2" | "CM/S**2"
        | "GAL" => AccelerationUnit::CentimetresPerSecondSquared,
        "M/S/S" | "M/SEC/SEC" | "M/S2" | "M/SEC2" | "M/S^2" | "M/SEC^2" | "M/S**2" => {
            AccelerationUnit::MetresPerSecondSquared
        }
        _ => return Some(Err(word)),
    };
    Some(Ok(unit))
}

/// Parses the text of an `.AT2` file; `file` names it in errors. `given_unit`
/// and `given_dt` are what the scene says: used where the file says nothing,
/// refused where it says otherwise.
pub fn parse(
    text: &str,
    file: &Path,
    given_unit: Option<AccelerationUnit>,
    given_dt: Option<f64>,
) -> Result<AccelerationRecord, GroundMotionError> {
    let err_file = || file.to_path_buf();
    let lines: Vec<&str> = text.lines().collect();
    let mut header = None;
    let mut stated: Option<(AccelerationUnit, usize)> = None;
    for (k, l) in lines.iter().enumerate().take(HEADER_LINES) {
        let upper = l.to_ascii_uppercase();
        if upper.contains("NPTS") {
            header = Some(k);
            break;
        }
        let first = l.split_whitespace().next();
        if k >= 1 && first.is_some_and(|t| t.parse::<f64>().is_ok()) {
            return Err(GroundMotionError::MissingHeader {
                file: err_file(),
                line: k + 1,
            });
        }
        for quantity in ["VELOCITY", "DISPLACEMENT"] {
            if upper.contains(quantity) && !upper.contains("ACCELERATION") {
                return Err(GroundMotionError::Record {
                    file: err_file(),
                    message: format!(
                        "line {}: this is a {} record (`{}`), not an acceleration record",
                        k + 1,
                        quantity.to_ascii_lowercase(),
                        l.trim()
                    ),
                });
            }
        }
        match stated_unit(l) {
            Some(Ok(u)) => stated = Some((u, k + 1)),
            Some(Err(word)) => {
                return Err(GroundMotionError::Units {
                    file: err_file(),
                    line: k + 1,
                    message: format!(
                        "the header states units of `{word}`, which are not g, m/s2 or cm/s2"
                    ),
                });
            }
            None => {}
        }
    }
    let Some(h) = header else {
        return Err(GroundMotionError::MissingHeader {
            file: err_file(),
            line: lines.len().clamp(1, HEADER_LINES),
        });
    };
    let text_h = lines[h];
    let bad = |field| GroundMotionError::BadHeader {
        file: err_file(),
        line: h + 1,
        field,
        text: text_h.trim().to_string(),
    };
    let upper_h = text_h.to_ascii_uppercase();
    let (npts, dt, format) = if is_keyed(&upper_h) {
        let npts = keyed_field(text_h, "NPTS").ok_or_else(|| bad("NPTS"))?;
        let dt = keyed_field(text_h, "DT").ok_or_else(|| bad("DT"))?;
        (npts, dt, RecordFormat::At2West2)
    } else {
        // NGA-West1: the two numbers come first, the labels after them say which.
        let label_at = upper_h.find("NPTS").unwrap_or(0);
        let numbers: Vec<&str> = text_h[..label_at]
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        let labels = &upper_h[label_at..];
        let dt_first = labels
            .find("DT")
            .is_some_and(|d| d < labels.find("NPTS").unwrap_or(0));
        match (numbers.as_slice(), labels.contains("DT")) {
            ([a, b], true) if !dt_first => (*a, *b, RecordFormat::At2West1),
            ([a, b], true) => (*b, *a, RecordFormat::At2West1),
            _ => return Err(bad("NPTS and DT (`NPTS=…, DT=…` or `n dt NPTS, DT`)")),
        }
    };
    let npts: u64 = npts.parse().map_err(|_| bad("NPTS"))?;
    check_count(file, h + 1, npts)?;
    if npts < 2 {
        return Err(GroundMotionError::TooShort { file: err_file() });
    }
    let npts = npts as usize;
    let dt: f64 = dt.parse().map_err(|_| bad("DT"))?;
    let dt = check_dt(file, h + 1, dt)?;
    if let Some(g) = given_dt
        && (g - dt).abs() > 1e-9 * dt
    {
        return Err(GroundMotionError::Record {
            file: err_file(),
            message: format!(
                "line {}: the header says DT={dt} s but the scene gives dt_s = {g}",
                h + 1
            ),
        });
    }
    let unit = match (stated, given_unit) {
        (Some((s, line)), Some(g)) if s != g => {
            return Err(GroundMotionError::Units {
                file: err_file(),
                line,
                message: format!(
                    "the header states units of {} but the scene gives units = \"{}\"",
                    s.name(),
                    g.name()
                ),
            });
        }
        (Some((s, _)), _) => s,
        (None, Some(g)) => g,
        (None, None) => {
            return Err(GroundMotionError::Units {
                file: err_file(),
                line: h.max(1),
                message: "the title lines state no units (`… IN UNITS OF G`): give the \
                          scene's `units`"
                    .into(),
            });
        }
    };
    let factor = unit.factor();
    let mut values = Vec::with_capacity(npts.min(text.len() / 2 + 1));
    let mut last_line = h + 1;
    for (k, l) in lines.iter().enumerate().skip(h + 1) {
        for token in l
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
        {
            values.push(parse_number(file, k + 1, token)? * factor);
            if values.len() > npts {
                return Err(GroundMotionError::CountMismatch {
                    file: err_file(),
                    line: k + 1,
                    expected: npts,
                    found: values.len(),
                });
            }
        }
        if !l.trim().is_empty() {
            last_line = k + 1;
        }
    }
    if values.len() != npts {
        return Err(GroundMotionError::CountMismatch {
            file: err_file(),
            line: last_line,
            expected: npts,
            found: values.len(),
        });
    }
    Ok(AccelerationRecord {
        source: err_file(),
        dt,
        values,
        unit,
        format,
    })
}
