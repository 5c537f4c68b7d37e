//! Locating checks: the parsed document, key paths and the number checks
//! whose errors name file, line and field.

use toml_edit::Document;

use super::super::error::SceneError;
use super::super::locate::{Seg, line_col, offset_of, path_string};
use super::Origin;

/// The scene text, parsed for locations: every check names the file, line
/// and field at fault through it.
pub(super) struct Checker<'a> {
    pub(super) file: &'a str,
    pub(super) text: &'a str,
    pub(super) doc: Document<String>,
}

/// A key path from its parts (keys and indices).
pub(super) fn path(parts: &[&dyn ToSeg]) -> Vec<Seg> {
    parts.iter().map(|p| p.seg()).collect()
}

/// A part of a key path.
pub(super) trait ToSeg {
    fn seg(&self) -> Seg;
}

impl ToSeg for &str {
    fn seg(&self) -> Seg {
        Seg::Key(self.to_string())
    }
}

impl ToSeg for String {
    fn seg(&self) -> Seg {
        Seg::Key(self.clone())
    }
}

impl ToSeg for usize {
    fn seg(&self) -> Seg {
        Seg::Index(*self)
    }
}

/// The key path of its parts: `at!["sections", name, "bars"]`.
macro_rules! at {
    ($($p:expr),* $(,)?) => { path(&[$(&$p as &dyn ToSeg),*]) };
}

pub(super) type R<T> = Result<T, SceneError>;

impl Checker<'_> {
    pub(super) fn origin(&self, p: &[Seg]) -> Origin {
        let (line, column) = offset_of(&self.doc, p)
            .map(|o| line_col(self.text, o))
            .unwrap_or((1, 1));
        Origin {
            file: self.file.to_string(),
            line,
            column,
            field: path_string(p),
        }
    }

    pub(super) fn err(&self, p: &[Seg], reason: impl Into<String>) -> SceneError {
        self.origin(p).error(reason)
    }

    pub(super) fn positive(&self, v: f64, p: &[Seg]) -> R<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(p, format!("must be a positive number, got {v}")))
        }
    }

    pub(super) fn non_negative(&self, v: f64, p: &[Seg]) -> R<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(p, format!("must be zero or positive, got {v}")))
        }
    }

    /// A dimensionless ratio expected in `(lo, hi)`, to catch unit mistakes.
    pub(super) fn ratio(&self, v: f64, lo: f64, hi: f64, p: &[Seg], hint: &str) -> R<f64> {
        if v.is_finite() && v > lo && v < hi {
            Ok(v)
        } else {
            Err(self.err(p, format!("{v} is outside ({lo}, {hi}){hint}")))
        }
    }
}
