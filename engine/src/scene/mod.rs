//! Scene input: the TOML file an engineer writes, validated into SI data.
//!
//! `file` holds the raw serde structures with engineers' units in the key names;
//! `validate` turns them into a [`Scene`] and reports every problem with the
//! file, line and field ([`SceneError`]).

mod cuboids;
mod error;
mod file;
pub mod initial;
mod kind;
pub mod load_stages;
pub(crate) mod locate;
mod material;
pub mod pushover;
mod ranges;
mod section;
mod step_rules;
mod time_checks;
mod validate;

pub use cuboids::{Cuboid, DEFAULT_DENSITY_KG_M3, MAX_CUBOIDS};
pub use error::{RecordPlace, SceneError};
pub use material::{ConcreteMaterial, SteelMaterial};
pub use section::{Bar, Section, Stirrups};
pub use time_checks::{
    DEFAULT_MAX_FRAMES, DEFAULT_MAX_STEPS, MAX_END_TIME, MAX_SETTLING, MIN_SAFETY_FACTOR, RunLimits,
};
pub use validate::*;

use std::path::Path;

/// Blocks per column per storey and per beam span when a scene does not say:
/// the knee of the accuracy study (docs/accuracy-cost), where the cantilever's
/// deflection and period errors fall under 1 %.
pub const DEFAULT_BLOCKS_PER_MEMBER: u32 = 8;

/// Reads and validates a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let io = |message: String| SceneError::Io {
        file: path.display().to_string(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| io(e.to_string()))?;
    let text = kind::scene_text(bytes).map_err(io)?;
    parse(&text, &path.display().to_string())
}

/// Validates scene text; `file` names it in error messages.
pub fn parse(text: &str, file: &str) -> Result<Scene, SceneError> {
    validate::validate(text, file)
}

#[cfg(test)]
mod tests;
