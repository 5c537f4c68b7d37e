//! Frames held in memory: synthetic scenes in tests and the frames a live run has sent.

use std::sync::Arc;

use types::{Energies, Event, Frame, RecordingHeader, RunSummary};

use super::{FrameSource, SourceError};

/// A complete list of frames in memory.
pub struct MemorySource {
    header: RecordingHeader,
    frames: Vec<Arc<Frame>>,
    times: Vec<f64>,
    energies: Vec<Energies>,
    events: Vec<Event>,
    summary: Option<RunSummary>,
}

impl MemorySource {
    pub fn new(header: RecordingHeader, frames: Vec<Frame>) -> Self {
        let mut source = MemorySource {
            header,
            frames: Vec::new(),
            times: Vec::new(),
            energies: Vec::new(),
            events: Vec::new(),
            summary: None,
        };
        for f in frames {
            source.push(f);
        }
        source
    }

    /// Appends a frame; frames out of time order are dropped (a stream that restarts).
    pub fn push(&mut self, frame: Frame) -> bool {
        if self.times.last().is_some_and(|&t| frame.time < t) {
            return false;
        }
        self.times.push(frame.time);
        self.energies.push(frame.energies);
        self.frames.push(Arc::new(frame));
        true
    }

    pub fn push_events(&mut self, events: &[Event]) {
        self.events.extend_from_slice(events);
    }

    pub fn set_summary(&mut self, summary: RunSummary) {
        self.summary = Some(summary);
    }

    pub fn with_events(mut self, events: Vec<Event>) -> Self {
        self.events = events;
        self
    }
}

impl FrameSource for MemorySource {
    fn header(&self) -> &RecordingHeader {
        &self.header
    }

    fn times(&self) -> &[f64] {
        &self.times
    }

    fn frame(&mut self, index: usize) -> Result<Arc<Frame>, SourceError> {
        self.frames
            .get(index)
            .cloned()
            .ok_or(SourceError::FrameIndex {
                index,
                count: self.frames.len(),
            })
    }

    fn energies(&self) -> &[Energies] {
        &self.energies
    }

    fn events(&self) -> &[Event] {
        &self.events
    }

    fn summary(&self) -> Option<&RunSummary> {
        self.summary.as_ref()
    }
}
