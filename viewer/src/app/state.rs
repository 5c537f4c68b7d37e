//! Everything the window shows, without the window: the store, the time cursor,
//! the camera, colouring, selection and the live-run controls.

use std::collections::{BTreeSet, HashSet};

use crossbeam_channel::Sender;
use engine::record::LiveCommand;

use crate::camera::{Camera, NamedView};
use crate::colour::ColourMode;
use crate::scene;
use crate::store::{FrameStore, Snapshot};
use crate::time_control::TimeControl;

pub struct ViewerState {
    pub store: FrameStore,
    pub time: TimeControl,
    pub camera: Camera,
    pub colour: ColourMode,
    pub edges: bool,
    /// Block under the last click.
    pub picked: Option<usize>,
    /// Blocks marked for removal (live mode).
    pub selected: BTreeSet<usize>,
    /// Channel back to a live engine; `None` when replaying.
    pub control: Option<Sender<LiveCommand>>,
    pub simulation_paused: bool,
    /// Last error, shown in the status line instead of panicking.
    pub message: Option<String>,
    /// The current state, refreshed by [`ViewerState::update`].
    pub snapshot: Option<Snapshot>,
    /// Width / height of the 3-D viewport, for the named views.
    pub viewport_aspect: f32,
    /// Size of the 3-D viewport in physical pixels (the screenshot's size).
    pub viewport_pixels: (f32, f32),
    /// The keyboard-and-mouse help overlay is open.
    pub show_help: bool,
    camera_fitted: bool,
}

impl ViewerState {
    pub fn new(store: FrameStore, control: Option<Sender<LiveCommand>>, follow: bool) -> Self {
        let start = store.time_range().map_or(0.0, |r| r.0);
        let mut time = TimeControl::new(start);
        time.set_follow(follow || control.is_some());
        ViewerState {
            store,
            time,
            camera: Camera::default(),
            colour: ColourMode::Damage,
            edges: true,
            picked: None,
            selected: BTreeSet::new(),
            control,
            simulation_paused: false,
            message: None,
            snapshot: None,
            viewport_aspect: 16.0 / 9.0,
            viewport_pixels: (1280.0, 720.0),
            show_help: false,
            camera_fitted: false,
        }
    }

    pub fn is_live(&self) -> bool {
        self.control.is_some()
    }

    /// Takes in new frames, advances the cursor by `wall_dt` seconds and reads the
    /// state there. Errors go to [`ViewerState::message`].
    pub fn update(&mut self, wall_dt: f64, aspect: f32) {
        if let Err(e) = self.store.refresh() {
            self.message = Some(e.to_string());
        }
        let range = self.store.time_range();
        let t = self.time.update(wall_dt, range, self.store.is_growing());
        if range.is_none() {
            self.snapshot = None;
            return;
        }
        match self.store.snapshot(t) {
            Ok(s) => self.snapshot = Some(s),
            Err(e) => self.message = Some(e.to_string()),
        }
        if !self.camera_fitted && self.snapshot.is_some() {
            self.set_view(NamedView::Iso, aspect);
            self.camera_fitted = true;
        }
    }

    /// A named view framing the model as it is now.
    pub fn set_view(&mut self, view: NamedView, aspect: f32) {
        if let Some(s) = &self.snapshot {
            let b = scene::bounds(&self.store.header().model, &s.positions);
            let orthographic = self.camera.orthographic;
            self.camera = Camera::named(view, &b, aspect);
            self.camera.orthographic = orthographic;
        }
    }

    pub fn instances(&self) -> Vec<crate::render::BlockInstance> {
        let Some(s) = &self.snapshot else {
            return Vec::new();
        };
        let selected: HashSet<usize> = self.selected.iter().copied().chain(self.picked).collect();
        scene::block_instances(&self.store.header().model, s, self.colour, &selected)
    }

    /// Picks the block under pixel (x, y) of a `width`×`height` viewport.
    pub fn pick(&mut self, x: f32, y: f32, width: f32, height: f32) -> Option<usize> {
        let s = self.snapshot.as_ref()?;
        let (origin, dir) = self.camera.ray(x, y, width, height);
        self.picked = crate::picking::pick(
            origin,
            dir,
            scene::pick_boxes(&self.store.header().model, s),
        );
        self.picked
    }

    /// Writes the view as it is now, annotated like `rubble render` writes it, to
    /// `path` at `width`×`height` pixels.
    pub fn screenshot(
        &mut self,
        path: &std::path::Path,
        width: u32,
        height: u32,
    ) -> Result<(), crate::offscreen::OffscreenError> {
        let options = crate::offscreen::RenderOptions {
            width,
            height,
            colour: self.colour,
            edges: self.edges,
            annotate: true,
            ..Default::default()
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| {
                crate::offscreen::OffscreenError::Io {
                    path: dir.to_owned(),
                    source,
                }
            })?;
        }
        let mut renderer = crate::offscreen::OffscreenRenderer::new(width, height)?;
        let image =
            renderer.render_time(&mut self.store, self.time.time(), &self.camera, &options)?;
        crate::offscreen::write_png(path, &image)
    }

    /// Where the screenshot button writes: `out/<scene>-t<time>.png`.
    pub fn screenshot_path(&self) -> std::path::PathBuf {
        let name: String = self
            .store
            .header()
            .scene_name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let decimals = crate::annotate::time_decimals(self.store.header().output_interval);
        let t = self.time.time();
        std::path::Path::new("out").join(format!("{name}-t{t:.decimals$}.png"))
    }

    fn send(&mut self, command: LiveCommand) {
        if let Some(tx) = &self.control
            && tx.send(command).is_err()
        {
            self.message = Some("the simulation has stopped".into());
        }
    }

    pub fn pause_simulation(&mut self) {
        self.send(LiveCommand::Pause);
        self.simulation_paused = true;
    }

    pub fn resume_simulation(&mut self) {
        self.send(LiveCommand::Resume);
        self.simulation_paused = false;
    }

    pub fn stop_simulation(&mut self) {
        self.send(LiveCommand::Stop);
    }

    /// Sends the selection to the engine for removal and clears it.
    pub fn remove_selected(&mut self) {
        if self.selected.is_empty() {
            return;
        }
        let blocks = self.selected.iter().map(|&i| i as u32).collect();
        self.send(LiveCommand::RemoveBlocks(blocks));
        self.selected.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::MemorySource;
    use crate::store::tests::{frame, header};

    fn state(control: Option<Sender<LiveCommand>>) -> ViewerState {
        let frames = vec![
            frame(0.0, vec![[0.0, 0.0, 0.5], [3.0, 0.0, 0.5]]),
            frame(1.0, vec![[0.0, 0.0, 0.5], [3.0, 0.0, 0.5]]),
        ];
        let store = FrameStore::new(Box::new(MemorySource::new(header(2), frames)));
        ViewerState::new(store, control, false)
    }

    #[test]
    fn clicking_the_projected_centre_picks_that_block() {
        let mut s = state(None);
        s.update(0.0, 1.5);
        let (x, y) = s
            .camera
            .project(glam::Vec3::new(3.0, 0.0, 0.5), 300.0, 200.0)
            .unwrap();
        assert_eq!(s.pick(x, y, 300.0, 200.0), Some(1));
        assert_eq!(s.pick(1.0, 1.0, 300.0, 200.0), None);
    }

    #[test]
    fn removal_goes_to_the_engine_as_a_command() {
        let (tx, rx) = crossbeam_channel::unbounded();
        let mut s = state(Some(tx));
        assert!(s.time.is_following());
        s.selected.extend([1, 0]);
        s.remove_selected();
        assert_eq!(
            rx.try_recv().unwrap(),
            LiveCommand::RemoveBlocks(vec![0, 1])
        );
        assert!(s.selected.is_empty());
        s.pause_simulation();
        s.resume_simulation();
        assert_eq!(rx.try_recv().unwrap(), LiveCommand::Pause);
        assert_eq!(rx.try_recv().unwrap(), LiveCommand::Resume);
        drop(rx);
        s.stop_simulation();
        assert!(s.message.is_some());
    }

    #[test]
    fn scrubbing_moves_the_snapshot() {
        let mut s = state(None);
        s.update(0.0, 1.0);
        s.time.scrub(0.5, s.store.time_range());
        s.update(0.0, 1.0);
        assert_eq!(s.snapshot.as_ref().unwrap().time, 0.5);
    }
}
