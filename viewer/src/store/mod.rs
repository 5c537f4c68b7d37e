//! The frame store: what the renderer and UI ask for the state at the time cursor.
//!
//! A [`FrameSource`] is either a live engine feeding a channel ([`LiveSource`]) or a
//! recording on disk read lazily (the engine's `RecordingSource`); the [`FrameStore`] over it adds a small cache and
//! interpolation between recorded frames, so the UI never knows which it has.

mod cache;
mod interpolate;
mod live;
mod memory;

use std::sync::Arc;

use types::{Energies, Event, Frame, RecordingHeader, ResponseHistory, RunSummary};

pub use cache::FrameCache;
pub use interpolate::{Bracket, bracket, interpolate_poses};
pub use live::LiveSource;
pub use memory::MemorySource;
pub use types::{FrameSource, SourceError};

/// Why the store could not produce a state.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("the recording holds no frames yet")]
    NoFrames,
    #[error("time {time} s is outside the recording ({start} s to {end} s)")]
    TimeOutOfRange { time: f64, start: f64, end: f64 },
    #[error("frame {index} does not exist (the recording holds {count})")]
    FrameIndex { index: usize, count: usize },
    #[error("frame {index} has {found} blocks but the model has {expected}")]
    BlockCount {
        index: usize,
        found: usize,
        expected: usize,
    },
    #[error("the live engine stopped before sending its model")]
    NoHeader,
    #[error(transparent)]
    Read(#[from] SourceError),
    #[error("{0}")]
    Source(String),
}

/// The interpolated state of the model at one instant.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub time: f64,
    /// The frame at or before `time`: damage states, energies and counters come from it.
    pub frame_index: usize,
    pub frame: Arc<Frame>,
    pub positions: Vec<[f64; 3]>,
    /// Unit quaternions `(x, y, z, w)`.
    pub orientations: Vec<[f64; 4]>,
    pub velocities: Vec<[f64; 3]>,
}

impl Snapshot {
    pub fn block_count(&self) -> usize {
        self.positions.len()
    }
}

/// A frame source plus a cache and interpolation.
pub struct FrameStore {
    source: Box<dyn FrameSource>,
    cache: FrameCache,
}

/// Frames kept decoded: the two around the cursor plus a few for stepping back.
const CACHE_FRAMES: usize = 8;

impl FrameStore {
    pub fn new(source: Box<dyn FrameSource>) -> Self {
        FrameStore {
            source,
            cache: FrameCache::new(CACHE_FRAMES),
        }
    }

    pub fn header(&self) -> &RecordingHeader {
        self.source.header()
    }

    pub fn times(&self) -> &[f64] {
        self.source.times()
    }

    pub fn frame_count(&self) -> usize {
        self.source.frame_count()
    }

    pub fn energies(&self) -> &[Energies] {
        self.source.energies()
    }

    pub fn events(&self) -> &[Event] {
        self.source.events()
    }

    pub fn summary(&self) -> Option<&RunSummary> {
        self.source.summary()
    }

    /// Response histories for the plots, `None` where the source has none.
    pub fn response(&self) -> Option<&ResponseHistory> {
        self.source.response()
    }

    pub fn is_growing(&self) -> bool {
        self.source.is_growing()
    }

    pub fn refresh(&mut self) -> Result<bool, StoreError> {
        Ok(self.source.refresh()?)
    }

    /// Time span held, `None` while empty.
    pub fn time_range(&self) -> Option<(f64, f64)> {
        let t = self.source.times();
        Some((*t.first()?, *t.last()?))
    }

    /// One stored frame, through the cache.
    pub fn frame(&mut self, index: usize) -> Result<Arc<Frame>, StoreError> {
        if let Some(frame) = self.cache.get(index) {
            return Ok(frame);
        }
        let count = self.source.frame_count();
        if index >= count {
            return Err(StoreError::FrameIndex { index, count });
        }
        let frame = self.source.frame(index)?;
        let expected = self.source.header().model.blocks.len();
        if frame.positions.len() != expected || frame.orientations.len() != expected {
            return Err(StoreError::BlockCount {
                index,
                found: frame.positions.len().min(frame.orientations.len()),
                expected,
            });
        }
        self.cache.insert(index, frame.clone());
        Ok(frame)
    }

    /// The state at `time`: poses interpolated between the frames around it
    /// (positions linearly, orientations by slerp), discrete states from the earlier.
    pub fn snapshot(&mut self, time: f64) -> Result<Snapshot, StoreError> {
        let (start, end) = self.time_range().ok_or(StoreError::NoFrames)?;
        // Frames are taken at the step nearest each output instant, so the
        // first and last may sit a fraction of a step inside the instants a
        // user asks for (7.99997 s for an 8 s run): those instants are in range.
        let interval = self.header().output_interval;
        let instant = |t: f64| {
            if interval > 0.0 && interval.is_finite() {
                (t / interval).round() * interval
            } else {
                t
            }
        };
        let slack = 1e-9 * end.abs().max(start.abs()).max(1.0);
        let (lo, hi) = (start.min(instant(start)), end.max(instant(end)));
        if !time.is_finite() || time < lo - slack || time > hi + slack {
            return Err(StoreError::TimeOutOfRange { time, start, end });
        }
        let time = time.clamp(start, end);
        let b = bracket(self.source.times(), time).ok_or(StoreError::NoFrames)?;
        let earlier = self.frame(b.earlier)?;
        if b.alpha <= 0.0 || b.later == b.earlier {
            return Ok(Snapshot {
                time,
                frame_index: b.earlier,
                positions: earlier.positions.clone(),
                orientations: earlier.orientations.clone(),
                velocities: earlier.velocities.clone(),
                frame: earlier,
            });
        }
        let later = self.frame(b.later)?;
        let (positions, orientations, velocities) = interpolate_poses(&earlier, &later, b.alpha);
        Ok(Snapshot {
            time,
            frame_index: b.earlier,
            frame: earlier,
            positions,
            orientations,
            velocities,
        })
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use types::{BlockRecord, MemberKind, ModelRecord};

    /// A model of `n` unit blocks in a row along x.
    pub fn header(n: usize) -> RecordingHeader {
        RecordingHeader {
            scene_name: "test".into(),
            scene_text: String::new(),
            model: ModelRecord {
                blocks: (0..n)
                    .map(|i| BlockRecord {
                        half_extents: [0.5, 0.5, 0.5],
                        mass: 1.0,
                        kind: MemberKind::Column,
                        member: i as u32,
                        storey: 1,
                        grid: [i as u32, 0],
                        kinematic: false,
                    })
                    .collect(),
                ..ModelRecord::default()
            },
            output_interval: 0.1,
            ground_motion: None,
        }
    }

    pub fn frame(time: f64, positions: Vec<[f64; 3]>) -> Frame {
        let n = positions.len();
        Frame {
            time,
            orientations: vec![[0.0, 0.0, 0.0, 1.0]; n],
            velocities: vec![[0.0; 3]; n],
            block_damage: vec![0.0; n],
            block_state: vec![0; n],
            positions,
            ..Frame::default()
        }
    }

    fn store() -> FrameStore {
        let frames = vec![
            frame(0.0, vec![[0.0, 0.0, 1.0]]),
            frame(1.0, vec![[2.0, 0.0, 1.0]]),
        ];
        FrameStore::new(Box::new(MemorySource::new(header(1), frames)))
    }

    #[test]
    fn positions_interpolate_between_frames() {
        let mut s = store();
        let snap = s.snapshot(0.25).unwrap();
        assert!((snap.positions[0][0] - 0.5).abs() < 1e-12);
        assert_eq!(snap.frame_index, 0);
        let end = s.snapshot(1.0).unwrap();
        assert_eq!(end.positions[0][0], 2.0);
        assert_eq!(end.frame_index, 1);
    }

    #[test]
    fn the_output_instant_nearest_the_last_frame_is_in_range() {
        // Every 0.1 s at a step that does not divide it: the last frame of a
        // 0.3 s run sits a fraction of a step before 0.3 s.
        let frames = vec![
            frame(0.0, vec![[0.0, 0.0, 1.0]]),
            frame(0.09997, vec![[1.0, 0.0, 1.0]]),
            frame(0.20001, vec![[2.0, 0.0, 1.0]]),
            frame(0.29998, vec![[3.0, 0.0, 1.0]]),
        ];
        let mut s = FrameStore::new(Box::new(MemorySource::new(header(1), frames)));
        let snap = s.snapshot(0.3).unwrap();
        assert_eq!(snap.time, 0.29998);
        assert_eq!(snap.positions[0][0], 3.0);
        assert!(s.snapshot(0.31).is_err());
    }

    #[test]
    fn time_outside_the_recording_is_an_error() {
        let mut s = store();
        assert!(matches!(
            s.snapshot(1.5),
            Err(StoreError::TimeOutOfRange { .. })
        ));
        assert!(matches!(
            s.snapshot(-0.1),
            Err(StoreError::TimeOutOfRange { .. })
        ));
        assert!(s.snapshot(f64::NAN).is_err());
    }

    #[test]
    fn a_source_without_histories_has_no_response() {
        assert!(store().response().is_none());
    }

    #[test]
    fn empty_source_reports_no_frames() {
        let mut s = FrameStore::new(Box::new(MemorySource::new(header(1), vec![])));
        assert!(matches!(s.snapshot(0.0), Err(StoreError::NoFrames)));
        assert_eq!(s.time_range(), None);
    }

    #[test]
    fn one_frame_recording_has_one_instant() {
        let mut s = FrameStore::new(Box::new(MemorySource::new(
            header(1),
            vec![frame(0.5, vec![[1.0, 2.0, 3.0]])],
        )));
        assert_eq!(s.snapshot(0.5).unwrap().positions[0], [1.0, 2.0, 3.0]);
        assert!(s.snapshot(0.6).is_err());
    }

    #[test]
    fn frame_with_wrong_block_count_is_rejected() {
        let mut s = FrameStore::new(Box::new(MemorySource::new(
            header(2),
            vec![frame(0.0, vec![[0.0; 3]])],
        )));
        assert!(matches!(
            s.snapshot(0.0),
            Err(StoreError::BlockCount { .. })
        ));
    }
}
