//! Where frames go: the HDF5 recorder, a live channel to the viewer, or both.

use super::checkpoint::Checkpoint;
use super::response::ResponseSample;
use super::{Event, Frame, RecordingHeader, RunSummary};

/// Error of a frame sink (disk full, viewer gone, ...).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SinkError {
    #[error("recording {path}: {message}")]
    Recording { path: String, message: String },
    #[error("live viewer disconnected")]
    Disconnected,
}

/// Receives what a simulation produces, in order: frames and events as they
/// happen, then the summary once. Implementations must not block the simulation
/// for long (the HDF5 recorder hands frames to its own thread).
pub trait FrameSink: Send {
    fn frame(&mut self, frame: Frame) -> Result<(), SinkError>;
    fn events(&mut self, events: &[Event]) -> Result<(), SinkError>;
    /// The response histories' row of the frame that follows (sinks that keep
    /// no histories ignore it).
    fn response(&mut self, _sample: &ResponseSample) -> Result<(), SinkError> {
        Ok(())
    }
    /// A checkpoint of the state after the frames and events sent so far
    /// (sinks that keep none ignore it).
    fn checkpoint(&mut self, _checkpoint: &Checkpoint) -> Result<(), SinkError> {
        Ok(())
    }
    /// The load stages the run went through, once, as the run ends (sinks
    /// that keep none ignore them).
    fn load_stages(&mut self, _stages: &[super::LoadStageRecord]) -> Result<(), SinkError> {
        Ok(())
    }
    /// Flushes and closes; the summary is written last.
    fn finish(self: Box<Self>, summary: &RunSummary) -> Result<(), SinkError>;
}

pub use types::LiveMessage;

/// Streams frames in-process to a viewer through a channel.
pub struct ChannelSink {
    tx: crossbeam_channel::Sender<LiveMessage>,
}

impl ChannelSink {
    /// Sends the header at once so the viewer can build its scene before frame 0.
    pub fn new(
        tx: crossbeam_channel::Sender<LiveMessage>,
        header: &RecordingHeader,
    ) -> Result<Self, SinkError> {
        tx.send(LiveMessage::Header(Box::new(header.clone())))
            .map_err(|_| SinkError::Disconnected)?;
        Ok(ChannelSink { tx })
    }
}

impl FrameSink for ChannelSink {
    fn frame(&mut self, frame: Frame) -> Result<(), SinkError> {
        self.tx
            .send(LiveMessage::Frame(Box::new(frame)))
            .map_err(|_| SinkError::Disconnected)
    }

    fn events(&mut self, events: &[Event]) -> Result<(), SinkError> {
        if events.is_empty() {
            return Ok(());
        }
        self.tx
            .send(LiveMessage::Events(events.to_vec()))
            .map_err(|_| SinkError::Disconnected)
    }

    fn finish(self: Box<Self>, summary: &RunSummary) -> Result<(), SinkError> {
        self.tx
            .send(LiveMessage::Finished(Box::new(summary.clone())))
            .map_err(|_| SinkError::Disconnected)
    }
}
