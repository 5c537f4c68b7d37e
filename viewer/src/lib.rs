//! `viewer`: draws rubble runs, live or recorded, in a window or off-screen to PNG.
//!
//! Immediate mode (docs/ARCHITECTURE.md, "The viewer"): every displayed frame asks the [`store::FrameStore`]
//! for the state at the time cursor and draws it. The store is filled by a live engine
//! thread through a channel or by a recording read lazily from disk; the renderer and
//! the UI do not know which.

pub mod annotate;
pub mod app;
pub mod camera;
pub mod colour;
pub mod damage;
pub mod filter;
pub mod follow;
pub mod movie;
pub mod offscreen;
pub mod picking;
pub mod render;
pub mod scene;
pub mod store;
pub mod synthetic;
pub mod time_control;

pub use camera::{Camera, NamedView};
pub use colour::ColourMode;
pub use offscreen::{OffscreenError, RenderOptions};
pub use store::{FrameSource, FrameStore, Snapshot, StoreError};
