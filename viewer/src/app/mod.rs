//! The window app (winit + egui): replay a recording, follow one being written, or
//! watch a live run and steer it (pause, resume, remove blocks).

mod controls;
mod measure;
mod overlay;
mod plots;
mod progress;
mod selection;
mod series;
mod show_panel;
mod state;
mod ui;
mod window;

use std::time::Duration;

use crossbeam_channel::{Receiver, Sender};
use types::Progress;
use types::{LiveCommand, LiveMessage};

pub use controls::{Action, SHORTCUTS, actions, apply};
pub use measure::{Distance, Measure, format_length};
pub use progress::RunProgress;
pub use selection::{BlockInfo, block_info, column_blocks, member_blocks, storey_columns};
pub use series::{MAX_POINTS, NamedSeries, base_shear_series, drift_series, energy_series};
pub use state::ViewerState;

use crate::render::RenderError;
use crate::store::{FrameStore, LiveSource, StoreError};

#[derive(Debug, thiserror::Error)]
pub enum AppError {
    #[error("cannot open a window: {0} (is DISPLAY or WAYLAND_DISPLAY set?)")]
    Window(String),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// How the window starts.
#[derive(Clone, Debug, Default)]
pub struct WindowOptions {
    pub title: String,
    /// Start at the newest frame and stay there (a file being written).
    pub follow: bool,
    /// Draw this many frames and exit (the smoke test).
    pub frames: Option<u32>,
    /// What is hidden at the start (`rubble view --hide-kind …`).
    pub filter: crate::filter::BlockFilter,
}

/// Shows `store` (a recording, followed or not) until the window closes.
pub fn run_replay(store: FrameStore, options: WindowOptions) -> Result<(), AppError> {
    let mut state = ViewerState::new(store, None, options.follow);
    state.filter = options.filter.clone();
    window::run(state, options.title, options.frames)
}

/// Shows a run as the engine produces it. `frames` is the engine's `ChannelSink`
/// stream; `commands` carries pause/resume/remove/stop back to its loop;
/// `progress` brings the engine's progress reports for the progress bar.
/// Closing the window sends [`LiveCommand::Stop`].
pub fn run_live(
    frames: Receiver<LiveMessage>,
    commands: Sender<LiveCommand>,
    progress: Receiver<Progress>,
    options: WindowOptions,
) -> Result<(), AppError> {
    let source = LiveSource::connect(frames, Duration::from_secs(60))?;
    let store = FrameStore::new(Box::new(source));
    let mut state = ViewerState::new(store, Some(commands.clone()), true).with_progress(progress);
    state.filter = options.filter.clone();
    let result = window::run(state, options.title, options.frames);
    let _ = commands.send(LiveCommand::Stop);
    result
}
