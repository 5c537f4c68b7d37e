//! Sweeps: one base scene run many times, varied along axes — ground-motion
//! records, intensity levels (fixed stripes or an incremental dynamic analysis
//! that hunts for collapse and then bisects), and any scene key by its dotted
//! path (blast delays, removal patterns, refinement) — and the collapse
//! fragility fitted to the outcomes (docs/sweeps.md).
//!
//! The sweep file is TOML, validated like a scene ([`spec`]); [`plan`] expands
//! it into tasks (a run, or the chain of runs of one record's IDA) whose scene
//! texts are the base scene edited key by key ([`edit`]); [`execute`] runs one
//! and writes its [`result`], which is what makes a sweep resumable.

pub mod edit;
pub mod execute;
mod file;
pub mod fragility;
pub mod ida;
pub mod plan;
pub mod result;
pub mod spec;
pub mod window;

pub use plan::{Plan, RunSpec, Task};
pub use result::RunResult;
pub use spec::{Intensity, Keep, Sweep, load, parse};
