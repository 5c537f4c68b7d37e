//! Where a viewer gets frames from, whoever produces them.

use std::sync::Arc;

use crate::{Energies, Event, Frame, RecordingHeader, ResponseHistory, RunSummary};

/// Why a source could not hand over a frame.
#[derive(Debug, thiserror::Error)]
pub enum SourceError {
    #[error("frame {index} does not exist (the source holds {count})")]
    FrameIndex { index: usize, count: usize },
    /// The source's own failure (e.g. reading a recording file).
    #[error(transparent)]
    Read(Box<dyn std::error::Error + Send + Sync>),
}

/// Where frames come from. Implemented by the recording reader (in the engine),
/// and in the viewer by the live channel and an in-memory list (tests, small
/// scenes): the viewer sees only this, so it reads recordings without linking
/// their file format.
pub trait FrameSource: Send {
    fn header(&self) -> &RecordingHeader;
    /// Times of the frames held so far, increasing.
    fn times(&self) -> &[f64];
    fn frame_count(&self) -> usize {
        self.times().len()
    }
    fn frame(&mut self, index: usize) -> Result<Arc<Frame>, SourceError>;
    /// Energies of every frame held so far, in frame order (the energy plot).
    fn energies(&self) -> &[Energies];
    fn events(&self) -> &[Event] {
        &[]
    }
    fn summary(&self) -> Option<&RunSummary> {
        None
    }
    /// Response histories (drifts, base shear) of the frames held so far;
    /// `None` where the source keeps none (a live run, an older recording).
    fn response(&self) -> Option<&ResponseHistory> {
        None
    }
    /// Picks up frames that arrived since the last call; `Ok(true)` if any did.
    fn refresh(&mut self) -> Result<bool, SourceError> {
        Ok(false)
    }
    /// Whether more frames may still arrive (live run, followed file).
    fn is_growing(&self) -> bool {
        false
    }
}
