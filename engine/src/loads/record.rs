//! One acceleration record as read from a file, the units it is in, and the
//! limits every record is held to before anything is allocated from it.
//!
//! A record comes as a PEER `.AT2` file (NGA-West1 or NGA-West2 header, units
//! stated in the header), as a file of values one per line with the time step
//! given by the scene (`dt_s`) or by a matching file of times, or as a file of
//! time/value pairs; columns are separated by commas, semicolons or white space.
//! Which layout a file has is read from its content, not its name.

use std::io::Read;
use std::path::{Path, PathBuf};

use super::record_error::GroundMotionError;
use super::{at2, columns};

/// Standard gravity [m/s²], the unit "g" of the records.
pub const STANDARD_GRAVITY: f64 = crate::scene::G;

/// Most samples one record (or one component of a shaking-table protocol) may
/// hold: 1 000 000, e.g. 200 s at 5 kHz, far beyond any strong-motion record.
/// Checked before anything is allocated from a header's NPTS.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Largest record file read \[bytes\]: 256 MiB, ten times what the most samples
/// take as text.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// Plausible time step of a record \[s\]: 1 µs to 1 s.
pub const MIN_DT: f64 = 1e-6;
pub const MAX_DT: f64 = 1.0;

/// Peak ground acceleration above which a record or a scaled motion needs
/// `allow_implausible_pga = true` \[g\]: the strongest accelerations ever recorded
/// are under 5 g, and a record above it is nearly always one in m/s² or cm/s²
/// read as g.
pub const MAX_PLAUSIBLE_PGA_G: f64 = 5.0;

/// Unit of the values of a record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AccelerationUnit {
    /// Multiples of standard gravity, as PEER records are.
    #[default]
    G,
    /// Metres per second squared.
    MetresPerSecondSquared,
    /// Centimetres per second squared (gal).
    CentimetresPerSecondSquared,
}

impl AccelerationUnit {
    /// The names a scene writes: `"g"`, `"m/s2"`, `"cm/s2"`.
    pub const NAMES: [&'static str; 3] = ["g", "m/s2", "cm/s2"];

    /// [m/s²] per unit.
    pub fn factor(self) -> f64 {
        match self {
            AccelerationUnit::G => STANDARD_GRAVITY,
            AccelerationUnit::MetresPerSecondSquared => 1.0,
            AccelerationUnit::CentimetresPerSecondSquared => 0.01,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            AccelerationUnit::G => "g",
            AccelerationUnit::MetresPerSecondSquared => "m/s2",
            AccelerationUnit::CentimetresPerSecondSquared => "cm/s2",
        }
    }

    /// The unit a scene names, if it is one of [`Self::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "g" => Some(AccelerationUnit::G),
            "m/s2" => Some(AccelerationUnit::MetresPerSecondSquared),
            "cm/s2" => Some(AccelerationUnit::CentimetresPerSecondSquared),
            _ => None,
        }
    }
}

/// The layout a record file was read in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RecordFormat {
    /// PEER NGA-West2 (and older PEER) header: `NPTS=  5372, DT=   .0100 SEC,`.
    #[default]
    At2West2,
    /// PEER NGA-West1 header: `  3930    0.01000    NPTS, DT`.
    At2West1,
    /// One value per line, time step from the scene's `dt_s`.
    Values,
    /// One value per line, times from a separate file of one time per line.
    ValuesWithTimeFile,
    /// Two columns: time, value.
    TimeValue,
}

impl RecordFormat {
    pub fn name(self) -> &'static str {
        match self {
            RecordFormat::At2West2 => "PEER AT2 (NGA-West2 header)",
            RecordFormat::At2West1 => "PEER AT2 (NGA-West1 header)",
            RecordFormat::Values => "values, one per line, dt_s",
            RecordFormat::ValuesWithTimeFile => "values, one per line, with a time file",
            RecordFormat::TimeValue => "time/value columns",
        }
    }
}

/// One component of a recorded base acceleration, in equal time steps from t = 0.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AccelerationRecord {
    /// Where it came from, for messages.
    pub source: PathBuf,
    /// Time step \[s\].
    pub dt: f64,
    /// Accelerations [m/s²].
    pub values: Vec<f64>,
    /// The unit the file's values are in.
    pub unit: AccelerationUnit,
    pub format: RecordFormat,
}

/// What the scene says about a record file beyond its path.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordInput {
    /// Unit of the values; required unless the file states it (an `.AT2`
    /// header), and then it must agree.
    pub unit: Option<AccelerationUnit>,
    /// Time step \[s\] of a file of values; a check where the file has its own.
    pub dt: Option<f64>,
    /// A file of the times of the values, one per line.
    pub time_file: Option<PathBuf>,
}

impl AccelerationRecord {
    /// Reads a record file in any of the supported layouts.
    pub fn read(path: &Path, input: &RecordInput) -> Result<Self, GroundMotionError> {
        let text = read_text(path)?;
        if at2::looks_like_at2(&text) {
            if let Some(t) = &input.time_file {
                return Err(GroundMotionError::Record {
                    file: path.to_path_buf(),
                    message: format!(
                        "an .AT2 file carries its own time step; remove the time file {}",
                        t.display()
                    ),
                });
            }
            return at2::parse(&text, path, input.unit, input.dt);
        }
        let times = match &input.time_file {
            Some(t) => Some((t.as_path(), read_text(t)?)),
            None => None,
        };
        columns::parse(
            &text,
            path,
            input,
            times.as_ref().map(|(p, s)| (*p, s.as_str())),
        )
    }

    /// Reads a PEER NGA `.AT2` file (NGA-West1 or NGA-West2 header), in the
    /// units its header states.
    pub fn from_at2(path: impl AsRef<Path>) -> Result<Self, GroundMotionError> {
        let path = path.as_ref();
        at2::parse(&read_text(path)?, path, None, None)
    }

    /// Parses the text of an `.AT2` file; `file` names it in errors.
    pub fn parse_at2(text: &str, file: &Path) -> Result<Self, GroundMotionError> {
        at2::parse(text, file, None, None)
    }

    /// Parses the text of a column record (time/value pairs) in `unit`.
    pub fn parse_csv(
        text: &str,
        file: &Path,
        unit: AccelerationUnit,
    ) -> Result<Self, GroundMotionError> {
        let input = RecordInput {
            unit: Some(unit),
            ..Default::default()
        };
        columns::parse(text, file, &input, None)
    }

    /// The first `duration` seconds of the record (all of it if shorter); the
    /// sample count is worked out in floating point, so no duration overflows.
    pub fn truncated(&self, duration: f64) -> AccelerationRecord {
        let steps = (duration / self.dt).round();
        let n = if steps.is_finite() && steps >= 0.0 && steps < self.values.len() as f64 {
            steps as usize + 1
        } else {
            self.values.len()
        };
        AccelerationRecord {
            values: self.values[..n].to_vec(),
            ..self.clone()
        }
    }

    /// Largest absolute acceleration [m/s²].
    pub fn peak(&self) -> f64 {
        self.values.iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// Duration of the record \[s\].
    pub fn duration(&self) -> f64 {
        self.dt * self.values.len().saturating_sub(1) as f64
    }
}

/// Reads a record file as text, refusing anything larger than
/// [`MAX_FILE_BYTES`] before it is in memory (also for devices and pipes, whose
/// size the file system does not know).
pub fn read_text(path: &Path) -> Result<String, GroundMotionError> {
    let io = |source| GroundMotionError::Io {
        file: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut text = String::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(GroundMotionError::FileTooLarge {
            file: path.to_path_buf(),
            limit: MAX_FILE_BYTES,
        });
    }
    Ok(text)
}

/// A finite number, or the located error.
pub(super) fn parse_number(
    file: &Path,
    line: usize,
    token: &str,
) -> Result<f64, GroundMotionError> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(GroundMotionError::NotANumber {
            file: file.to_path_buf(),
            line,
            token: token.to_string(),
        }),
    }
}

/// A time step that is finite, positive and plausible, or the located error.
pub(super) fn check_dt(file: &Path, line: usize, dt: f64) -> Result<f64, GroundMotionError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(GroundMotionError::NonPositiveDt {
            file: file.to_path_buf(),
            line,
            dt,
        });
    }
    if !(MIN_DT..=MAX_DT).contains(&dt) {
        return Err(GroundMotionError::ImplausibleDt {
            file: file.to_path_buf(),
            line,
            dt,
            min: MIN_DT,
            max: MAX_DT,
        });
    }
    Ok(dt)
}

/// A sample count within [`MAX_SAMPLES`], or the located error.
pub(super) fn check_count(file: &Path, line: usize, count: u64) -> Result<(), GroundMotionError> {
    if count > MAX_SAMPLES as u64 {
        return Err(GroundMotionError::TooManySamples {
            file: file.to_path_buf(),
            line,
            count,
            max: MAX_SAMPLES,
        });
    }
    Ok(())
}
