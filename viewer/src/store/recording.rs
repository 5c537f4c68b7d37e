//! A recording on disk as a frame source: frames are read one at a time on demand.

use std::path::Path;

use super::{FrameStore, StoreError};

/// Opens a recording (`follow`: one that a running `rubble run` is still writing).
pub fn open_recording(path: &Path, follow: bool) -> Result<FrameStore, StoreError> {
    let _ = follow;
    Err(StoreError::Source(format!(
        "{}: reading recordings is not available in this build",
        path.display()
    )))
}
