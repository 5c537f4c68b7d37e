//! The error a bad scene gets: file, line, field and reason.

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    Io {
        file: String,
        message: String,
    },
    Invalid(Box<Located>),
    /// A ground-motion record the scene names is bad: the scene key that
    /// names it, and the record file and line at fault.
    GroundMotion {
        at: Box<Located>,
        record: RecordPlace,
    },
}

/// Where in a ground-motion record a problem is.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordPlace {
    pub file: std::path::PathBuf,
    /// 1-based line, when the problem is on one.
    pub line: Option<usize>,
}

/// A problem at a place in the scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    pub file: String,
    /// 1-based line and column; 0 when the place is the file as a whole.
    pub line: usize,
    pub column: usize,
    /// Dotted key path, e.g. `sections.column.cover_mm`.
    pub field: String,
    pub reason: String,
}

impl SceneError {
    pub fn located(&self) -> Option<&Located> {
        match self {
            SceneError::Invalid(l) | SceneError::GroundMotion { at: l, .. } => Some(l),
            SceneError::Io { .. } => None,
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Io { file, message } => write!(f, "{file}: cannot read: {message}"),
            SceneError::Invalid(l) | SceneError::GroundMotion { at: l, .. } => {
                write!(f, "{}:{}:{}: ", l.file, l.line, l.column)?;
                if !l.field.is_empty() {
                    write!(f, "field `{}`: ", l.field)?;
                }
                write!(f, "{}", l.reason)
            }
        }
    }
}

impl std::error::Error for SceneError {}
