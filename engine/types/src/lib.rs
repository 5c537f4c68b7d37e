//! The vocabulary rubble's crates share: the model, frames, events, energies,
//! response histories and summary a run emits, the live stream's messages and
//! commands, and the [`FrameSource`] a viewer reads them through.
//!
//! It sits at the bottom of the workspace and holds plain data only: the
//! engine (physics, the HDF5 recording) and the viewer (rendering) both depend
//! on it, and the viewer on nothing else of the engine's, so it neither
//! compiles the physics nor links the HDF5 library.

pub mod control;
pub mod frame;
pub mod ground_motion;
pub mod levels;
pub mod live;
pub mod progress;
pub mod response;
pub mod source;

pub use control::LiveCommand;
pub use frame::*;
pub use ground_motion::{AppliedComponent, AppliedGroundMotion, AppliedSamples};
pub use levels::Levels;
pub use live::LiveMessage;
pub use progress::Progress;
pub use response::{ResponseHistory, ResponseSample};
pub use source::{FrameSource, SourceError};
