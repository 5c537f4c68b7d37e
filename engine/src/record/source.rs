//! A recording on disk as a frame source for the viewer: frames are read one at
//! a time on demand (one chunk per dataset), so seeking never reads the others.

use std::path::Path;
use std::sync::Arc;

use types::{FrameSource, SourceError};

use super::{
    Energies, Event, Frame, Recording, RecordingError, RecordingHeader, ResponseHistory, RunSummary,
};

fn read_error(e: RecordingError) -> SourceError {
    SourceError::Read(Box::new(e))
}

/// A recording read through [`Recording`], with its energies, events, summary
/// and response histories kept in memory (small beside the frames).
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
    /// Opens the recording at `path` (`follow`: one that a running `rubble run`
    /// is still writing).
    pub fn open(path: &Path, follow: bool) -> Result<Self, RecordingError> {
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

    fn reload(&mut self) -> Result<(), RecordingError> {
        self.energies = self.recording.energies_all()?;
        self.events = self.recording.events()?;
        self.summary = self.recording.summary();
        self.response = self.recording.response()?;
        Ok(())
    }
}

impl FrameSource for RecordingSource {
    fn header(&self) -> &RecordingHeader {
        self.recording.header()
    }

    fn times(&self) -> &[f64] {
        self.recording.times()
    }

    fn frame(&mut self, index: usize) -> Result<Arc<Frame>, SourceError> {
        Ok(Arc::new(self.recording.frame(index).map_err(read_error)?))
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

    fn refresh(&mut self) -> Result<bool, SourceError> {
        if !self.follow || self.summary.is_some() {
            return Ok(false);
        }
        let new = self.recording.refresh().map_err(read_error)?;
        if new > 0 || self.recording.summary().is_some() {
            self.reload().map_err(read_error)?;
        }
        Ok(new > 0)
    }

    fn is_growing(&self) -> bool {
        self.follow && self.summary.is_none()
    }
}
