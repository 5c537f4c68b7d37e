//! The live stream from an engine thread to a viewer in the same process.

use crate::{Event, Frame, RecordingHeader, RunSummary};

/// Message of the live stream from an engine thread to the viewer.
#[derive(Clone, Debug)]
pub enum LiveMessage {
    Header(Box<RecordingHeader>),
    Frame(Box<Frame>),
    Events(Vec<Event>),
    Finished(Box<RunSummary>),
}
