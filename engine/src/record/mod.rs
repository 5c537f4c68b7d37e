//! What a run produces, independent of where it goes: frames, events, the static
//! model description, and the summary. The HDF5 recorder and reader live here too.

pub mod checkpoint;
mod checks;
pub use types::{control, frame};
pub mod ground_motion;
pub mod layout;
pub mod load_stages;
pub mod probe;
pub mod reader;
pub mod response;
pub mod resume;
pub mod sink;
pub mod source;
pub mod target;
mod write_error;
pub mod writer;

#[cfg(test)]
mod tests;

pub use checkpoint::{Checkpoint, SavedCheckpoint};
pub use control::LiveCommand;
pub use frame::*;
pub use ground_motion::{AppliedComponent, AppliedGroundMotion, AppliedSamples};
pub use load_stages::{EndReason, LoadStageRecord};
pub use reader::{Recording, RecordingError};
pub use response::{ResponseHistory, ResponseSample};
pub use resume::ResumeError;
pub use sink::{ChannelSink, FrameSink, LiveMessage, SinkError};
pub use source::RecordingSource;
pub use target::Overwrite;
pub use writer::Recorder;
