//! Everything the window shows, without the window: the store, the time cursor,
//! the camera, colouring, selection and the live-run controls.

use std::collections::{BTreeSet, HashSet};

use crossbeam_channel::{Receiver, Sender};
use types::LiveCommand;
use types::Progress;

use crate::camera::{Camera, NamedView};
use crate::colour::ColourMode;
use crate::filter::{BlockFilter, visible_blocks};
use crate::scene;
use crate::store::{FrameStore, Snapshot};
use crate::time_control::TimeControl;

use super::measure::{Distance, Measure};
use super::progress::RunProgress;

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
    /// Member kinds, storeys and section plane hidden from drawing and picking.
    pub filter: BlockFilter,
    /// The camera target tracks the debris ([`crate::follow`]).
    pub follow_debris: bool,
    /// Two blocks shift+clicked for the distance measure.
    pub measure: Measure,
    /// Progress reports of a live run, and what they add up to.
    progress_reports: Option<Receiver<Progress>>,
    pub progress: RunProgress,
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
            filter: BlockFilter::default(),
            follow_debris: false,
            measure: Measure::default(),
            progress_reports: None,
            progress: RunProgress::default(),
            camera_fitted: false,
        }
    }

    /// Reads the engine's progress reports (a live run) for the progress bar.
    pub fn with_progress(mut self, reports: Receiver<Progress>) -> Self {
        self.progress_reports = Some(reports);
        self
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
        if let Some(rx) = &self.progress_reports {
            for p in rx.try_iter() {
                self.progress.push(p);
            }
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
        if self.follow_debris {
            self.follow(wall_dt);
        }
    }

    /// Where the visible debris is now, `None` while nothing has come free or moves.
    pub fn debris_centre(&self) -> Option<glam::Vec3> {
        let s = self.snapshot.as_ref()?;
        let model = &self.store.header().model;
        crate::follow::debris_centre(model, s, visible_blocks(model, s, &self.filter))
    }

    /// Moves the camera target `wall_dt` seconds further toward the debris.
    fn follow(&mut self, wall_dt: f64) {
        if let Some(goal) = self.debris_centre() {
            self.camera.target = crate::follow::approach(self.camera.target, goal, wall_dt);
        }
    }

    /// Turns following the debris on or off.
    pub fn toggle_follow(&mut self) {
        self.follow_debris = !self.follow_debris;
        if self.follow_debris && self.debris_centre().is_none() {
            self.message =
                Some("nothing has come free or moves yet: the view waits for debris".into());
        }
    }

    /// The distance between the two measured blocks at the time shown.
    pub fn distance(&self) -> Option<Distance> {
        self.measure.distance(self.snapshot.as_ref()?)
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

    /// Bounds of the model as built and as it is now (debris included): the range
    /// of the section plane's slider and the extent of its outline.
    pub fn model_bounds(&self) -> crate::camera::Bounds {
        let model = &self.store.header().model;
        let built = scene::bounds(model, &model.initial_positions);
        match &self.snapshot {
            Some(s) if !model.initial_positions.is_empty() => {
                scene::union(built, scene::bounds(model, &s.positions))
            }
            Some(s) => scene::bounds(model, &s.positions),
            None => built,
        }
    }

    pub fn instances(&self) -> Vec<crate::render::BlockInstance> {
        let Some(s) = &self.snapshot else {
            return Vec::new();
        };
        let selected: HashSet<usize> = self.selected.iter().copied().chain(self.picked).collect();
        scene::block_instances(
            &self.store.header().model,
            s,
            self.colour,
            &selected,
            &self.filter,
        )
    }

    /// Picks the block under pixel (x, y) of a `width`×`height` viewport.
    pub fn pick(&mut self, x: f32, y: f32, width: f32, height: f32) -> Option<usize> {
        self.picked = self.block_at(x, y, width, height);
        self.picked
    }

    /// A shift+click at pixel (x, y): the block there becomes an end of the
    /// distance measure (and the picked block).
    pub fn pick_for_measure(&mut self, x: f32, y: f32, width: f32, height: f32) -> Option<usize> {
        let block = self.pick(x, y, width, height)?;
        self.measure.click(block);
        Some(block)
    }

    /// The block drawn under pixel (x, y): hidden blocks are seen through.
    fn block_at(&self, x: f32, y: f32, width: f32, height: f32) -> Option<usize> {
        let s = self.snapshot.as_ref()?;
        let (origin, dir) = self.camera.ray(x, y, width, height);
        crate::picking::pick(
            origin,
            dir,
            scene::pick_boxes(&self.store.header().model, s, &self.filter),
        )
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
            filter: self.filter.clone(),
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
    fn hidden_blocks_are_neither_drawn_nor_picked() {
        let mut s = state(None);
        s.update(0.0, 1.5);
        let (x, y) = s
            .camera
            .project(glam::Vec3::new(3.0, 0.0, 0.5), 300.0, 200.0)
            .unwrap();
        assert_eq!(s.instances().len(), 2);
        s.filter.section = Some("x=1".parse().unwrap());
        assert_eq!(s.instances().len(), 1);
        assert_eq!(s.pick(x, y, 300.0, 200.0), None);
        s.filter.section = Some("-x=1".parse().unwrap());
        assert_eq!(s.pick(x, y, 300.0, 200.0), Some(1));
        s.filter.section = None;
        s.filter.set_kind_shown(types::MemberKind::Column, false);
        assert!(s.instances().is_empty());
        assert_eq!(s.pick(x, y, 300.0, 200.0), None);
    }

    #[test]
    fn shift_clicks_measure_between_picked_blocks() {
        let mut s = state(None);
        s.update(0.0, 1.5);
        let at = |s: &ViewerState, x: f32| {
            s.camera
                .project(glam::Vec3::new(x, 0.0, 0.5), 300.0, 200.0)
                .unwrap()
        };
        let (a, b) = (at(&s, 0.0), at(&s, 3.0));
        assert_eq!(s.pick_for_measure(a.0, a.1, 300.0, 200.0), Some(0));
        assert!(s.distance().is_none());
        // A click on nothing leaves the measure as it was.
        assert_eq!(s.pick_for_measure(1.0, 1.0, 300.0, 200.0), None);
        s.pick_for_measure(b.0, b.1, 300.0, 200.0);
        let d = s.distance().unwrap();
        assert_eq!((d.from, d.to), (0, 1));
        assert!((d.length() - 3.0).abs() < 1e-12);
    }

    #[test]
    fn following_the_debris_glides_the_target_onto_the_falling_block() {
        let mut fall = frame(1.0, vec![[0.0, 0.0, 0.5], [3.0, 0.0, 4.0]]);
        fall.velocities[1] = [0.0, 0.0, -3.0];
        let frames = vec![frame(0.0, vec![[0.0, 0.0, 0.5], [3.0, 0.0, 0.5]]), fall];
        let store = FrameStore::new(Box::new(MemorySource::new(header(2), frames)));
        let mut s = ViewerState::new(store, None, false);
        s.update(0.0, 1.5);
        s.toggle_follow();
        assert!(s.follow_debris);
        // Nothing moves at t = 0: the target stays where the view put it.
        assert!(s.message.is_some());
        let start = s.camera.target;
        s.update(0.1, 1.5);
        assert_eq!(s.camera.target, start);
        s.time.scrub(1.0, s.store.time_range());
        let goal = glam::Vec3::new(3.0, 0.0, 4.0);
        let mut last = start.distance(goal);
        let distance = s.camera.distance;
        for _ in 0..60 {
            s.update(0.05, 1.5);
            let now = s.camera.target.distance(goal);
            assert!(now < last, "the target does not approach");
            last = now;
        }
        // 3 s are five time constants: e⁻⁵ of the offset is left.
        let want = start.distance(goal) * (-3.0 / crate::follow::TIME_CONSTANT as f32).exp();
        assert!(
            (last - want).abs() < 1e-3 * want.max(1.0),
            "{last} m off after 3 s, want {want}"
        );
        // Only the target moves: the distance (the zoom) is the user's.
        assert_eq!(s.camera.distance, distance);
        s.toggle_follow();
        assert!(!s.follow_debris);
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
