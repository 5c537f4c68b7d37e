//! End-to-end tests of the `rubble` command: each module drives the built
//! binary as a user would (scenes in, recordings, pictures, tables and exit
//! codes out). One test binary rather than one per file: each would link the
//! whole engine, viewer and graphics stack again.

mod common;
/// Recordings compared bit for bit, shared with the engine's tests.
#[path = "../../engine/tests/physics/common/recording_bits.rs"]
mod recording_bits;

mod corpus;
mod damaged_recordings;
mod determinism;
mod export;
mod first_hour;
mod inspect;
mod paraview;
mod pushover_cli;
mod render_cli;
mod resume;
mod run;
mod safe_outputs;
mod study;
mod sweep;
mod sweep_slurm;
mod tutorial;
mod view_smoke;
