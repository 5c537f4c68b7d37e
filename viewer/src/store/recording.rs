//! A recording on disk as a frame source: frames are read one at a time on demand
//! (one chunk per dataset), so seeking never reads the others.

use std::path::Path;
use std::sync::Arc;

use engine::record::{
    Energies, Event, Frame, Recording, RecordingHeader, ResponseHistory, RunSummary,
};

use super::{FrameSource, FrameStore, StoreError};

pub struct RecordingSource {
    recording: Recording,
    energies: Vec<Energies>,
    events: Vec<Event>,
    summary: Option<RunSummary>,
    /// `None` for a recording written before response histories existed.
    response: Option<ResponseHistory>,
    follow: bool,
}

impl RecordingSource {
    pub fn open(path: &Path, follow: bool) -> Result<Self, StoreError> {
        let recording = if follow {
            Recording::open_follow(path)?
        } else {
            Recording::open(path)?
        };
        let mut source = RecordingSource {
            energies: Vec::new(),
            events: Vec::new(),
            summary: None,
            response: None,
            recording,
            follow,
        };
        source.reload()?;
        Ok(source)
    }

    fn reload(&mut self) -> Result<(), StoreError> {
        self.energies = self.recording.energies_all()?;
        self.events = self.recording.events()?;
        self.summary = self.recording.summary();
        self.response = self.recording.response()?;
        Ok(())
    }
}

/// Opens a recording (`follow`: one that a running `rubble run` is still writing).
pub fn open_recording(path: &Path, follow: bool) -> Result<FrameStore, StoreError> {
    Ok(FrameStore::new(Box::new(RecordingSource::open(
        path, follow,
    )?)))
}

impl FrameSource for RecordingSource {
    fn header(&self) -> &RecordingHeader {
        self.recording.header()
    }

    fn times(&self) -> &[f64] {
        self.recording.times()
    }

    fn frame(&mut self, index: usize) -> Result<Arc<Frame>, StoreError> {
        Ok(Arc::new(self.recording.frame(index)?))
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

    fn response(&self) -> Option<&ResponseHistory> {
        self.response.as_ref()
    }

    fn refresh(&mut self) -> Result<bool, StoreError> {
        if !self.follow || self.summary.is_some() {
            return Ok(false);
        }
        let new = self.recording.refresh()?;
        if new > 0 || self.recording.summary().is_some() {
            self.reload()?;
        }
        Ok(new > 0)
    }

    fn is_growing(&self) -> bool {
        self.follow && self.summary.is_none()
    }
}
