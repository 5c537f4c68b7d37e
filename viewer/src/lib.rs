//! Viewer crate: filled in by the viewer work.
