//! What can be wrong with an acceleration record: every variant names the file,
//! and the line where one applies, so that a bad record is fixed where it is.

use std::path::PathBuf;

/// A bad or unreadable record.
#[derive(Debug, thiserror::Error)]
pub enum GroundMotionError {
    #[error("{file}: cannot read the record: {source}")]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: the file is larger than {limit} bytes, more than any record holds")]
    FileTooLarge { file: PathBuf, limit: u64 },
    #[error("{file}:{line}: no `NPTS=…, DT=…` header before the data (PEER .AT2 format)")]
    MissingHeader { file: PathBuf, line: usize },
    #[error("{file}:{line}: cannot read {field} from the header `{text}`")]
    BadHeader {
        file: PathBuf,
        line: usize,
        field: &'static str,
        text: String,
    },
    #[error("{file}:{line}: time step must be positive and finite, found {dt}")]
    NonPositiveDt { file: PathBuf, line: usize, dt: f64 },
    #[error(
        "{file}:{line}: time step {dt} s is outside the plausible range [{min}, {max}] s of a record"
    )]
    ImplausibleDt {
        file: PathBuf,
        line: usize,
        dt: f64,
        min: f64,
        max: f64,
    },
    #[error("{file}:{line}: `{token}` is not a finite number")]
    NotANumber {
        file: PathBuf,
        line: usize,
        token: String,
    },
    #[error("{file}:{line}: the header says NPTS={expected} but the data has {found} values")]
    CountMismatch {
        file: PathBuf,
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("{file}:{line}: {count} samples is more than the maximum of {max} a record may hold")]
    TooManySamples {
        file: PathBuf,
        line: usize,
        count: u64,
        max: usize,
    },
    #[error("{file}:{line}: {message}")]
    Columns {
        file: PathBuf,
        line: usize,
        message: String,
    },
    #[error(
        "{file}:{line}: times must increase in equal steps (step {step} s, expected {expected} s)"
    )]
    UnevenTime {
        file: PathBuf,
        line: usize,
        step: f64,
        expected: f64,
    },
    #[error("{file}: the record holds fewer than two samples")]
    TooShort { file: PathBuf },
    #[error("{file}:{line}: {message}")]
    Units {
        file: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{file}: {message}")]
    Record { file: PathBuf, message: String },
    #[error("ground motion: {0}")]
    Invalid(String),
}

impl GroundMotionError {
    /// True when the record and the scene's `units` disagree, so the scene's
    /// `units` key is the place to point at.
    pub fn is_units(&self) -> bool {
        matches!(self, GroundMotionError::Units { .. })
    }

    /// The record file and line at fault, when the error is about a file.
    pub fn place(&self) -> Option<crate::scene::RecordPlace> {
        use GroundMotionError as E;
        let (file, line) = match self {
            E::Io { file, .. }
            | E::FileTooLarge { file, .. }
            | E::TooShort { file }
            | E::Record { file, .. } => (file, None),
            E::MissingHeader { file, line }
            | E::BadHeader { file, line, .. }
            | E::NonPositiveDt { file, line, .. }
            | E::ImplausibleDt { file, line, .. }
            | E::NotANumber { file, line, .. }
            | E::CountMismatch { file, line, .. }
            | E::TooManySamples { file, line, .. }
            | E::Columns { file, line, .. }
            | E::UnevenTime { file, line, .. }
            | E::Units { file, line, .. } => (file, Some(*line)),
            E::Invalid(_) => return None,
        };
        Some(crate::scene::RecordPlace {
            file: file.clone(),
            line,
        })
    }
}
