//! The store over a real HDF5 recording written by the engine's recorder.

use std::path::Path;

use engine::record::{
    FrameSink, Recorder, RecordingError, RecordingSource, ResponseSample, RunStatus, RunSummary,
};
use viewer::app::{base_shear_series, drift_series};
use viewer::store::FrameStore;

/// The store over the recording at `path`, as `rubble view` opens it.
fn open_recording(path: &Path, follow: bool) -> Result<FrameStore, RecordingError> {
    Ok(FrameStore::new(Box::new(RecordingSource::open(
        path, follow,
    )?)))
}

fn summary(end: f64) -> RunSummary {
    RunSummary {
        status: RunStatus::Completed,
        steps: 10,
        wall_seconds: 0.1,
        time_step: 1e-4,
        end_time: end,
        broken_springs: 0,
        separations: 0,
        energy_error: 0.0,
        stages: Vec::new(),
        metrics: Vec::new(),
        debris: None,
    }
}

/// Writes a made-up collapse of a small frame to `path`; returns its frames.
pub fn write_recording(path: &Path, frames: usize) -> Vec<engine::record::Frame> {
    let header = viewer::synthetic::building(1, 2, 1);
    let frames = viewer::synthetic::collapse(&header, frames, 0.8);
    let mut rec: Box<dyn FrameSink> = Box::new(Recorder::create(path, &header).unwrap());
    for f in &frames {
        rec.frame(f.clone()).unwrap();
    }
    rec.finish(&summary(frames.last().unwrap().time)).unwrap();
    frames
}

#[test]
fn recorded_frames_come_back_and_interpolate() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let frames = write_recording(&path, 5);
    let mut store = open_recording(&path, false).unwrap();
    assert_eq!(store.frame_count(), 5);
    assert_eq!(store.energies().len(), 5);
    assert!(store.summary().is_some());
    assert!(!store.is_growing());
    let (t0, t1) = (frames[1].time, frames[2].time);
    let snap = store.snapshot(0.5 * (t0 + t1)).unwrap();
    for i in 0..snap.positions.len() {
        let want = 0.5 * (frames[1].positions[i][2] + frames[2].positions[i][2]);
        assert!((snap.positions[i][2] - want).abs() < 1e-9);
    }
    assert_eq!(snap.frame.block_state, frames[1].block_state);
    // Seeking backwards and to the end works in any order.
    assert!(
        store
            .snapshot(t1 * 10.0)
            .unwrap_err()
            .to_string()
            .contains("outside")
    );
    assert_eq!(store.frame(4).unwrap().positions, frames[4].positions);
    assert_eq!(store.frame(0).unwrap().positions, frames[0].positions);
}

#[test]
fn a_finished_recording_can_be_followed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    write_recording(&path, 3);
    let mut store = open_recording(&path, true).unwrap();
    assert_eq!(store.frame_count(), 3);
    assert!(!store.refresh().unwrap());
    assert!(!store.is_growing());
}

#[test]
fn a_file_that_is_not_a_recording_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("notes.h5");
    std::fs::write(&path, "not hdf5 at all").unwrap();
    let err = open_recording(&path, false).err().unwrap();
    assert!(err.to_string().contains("notes.h5"), "{err}");
    let missing = open_recording(&dir.path().join("missing.h5"), false)
        .err()
        .unwrap();
    assert!(missing.to_string().contains("missing.h5"), "{missing}");
}

/// Drift ratio of `storey` in frame `k` written by [`write_with_response`]:
/// distinct per storey, frame and direction.
fn drift(storey: usize, k: usize) -> [f64; 2] {
    let a = 1e-3 * (storey + 1) as f64 * k as f64;
    [a, -2.0 * a]
}

/// Writes `frames` frames, each preceded by its response row, like a run does.
fn write_with_response(path: &Path, frames: usize) -> (Vec<engine::record::Frame>, usize) {
    let header = viewer::synthetic::building(1, 3, 1);
    let storeys = engine::metrics::Levels::of_model(&header.model)
        .storey_heights()
        .len();
    let frames = viewer::synthetic::collapse(&header, frames, 0.8);
    let mut rec: Box<dyn FrameSink> = Box::new(Recorder::create(path, &header).unwrap());
    for (k, f) in frames.iter().enumerate() {
        let sample = ResponseSample {
            time: f.time,
            floor_displacement: vec![[0.0; 2]; storeys],
            drift_ratio: (0..storeys).map(|s| drift(s, k)).collect(),
            base_shear: [1500.0 * k as f64, -250.0 * k as f64],
            vertical_reaction: 1e4,
            ..ResponseSample::default()
        };
        rec.response(&sample).unwrap();
        rec.frame(f.clone()).unwrap();
    }
    rec.finish(&summary(frames.last().unwrap().time)).unwrap();
    (frames, storeys)
}

#[test]
fn response_histories_reach_the_plots_through_the_store() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let (frames, storeys) = write_with_response(&path, 6);
    assert!(storeys >= 2, "the test building has {storeys} storeys");
    let store = open_recording(&path, false).unwrap();
    let history = store
        .response()
        .expect("the recording has response histories");
    assert_eq!(history.storey_height.len(), storeys);
    assert_eq!(history.samples.len(), frames.len());
    for axis in 0..2 {
        let drifts = drift_series(history, axis);
        assert_eq!(drifts.len(), storeys);
        for (s, series) in drifts.iter().enumerate() {
            assert_eq!(series.name, format!("storey {}", s + 1));
            assert_eq!(series.points.len(), frames.len());
            for (k, p) in series.points.iter().enumerate() {
                assert_eq!(p[0], frames[k].time);
                // Ratio to per cent.
                assert!((p[1] - 100.0 * drift(s, k)[axis]).abs() < 1e-12, "{p:?}");
            }
        }
    }
    let shear = base_shear_series(history);
    assert_eq!(shear.len(), 2);
    for (k, f) in frames.iter().enumerate() {
        // Newtons to kilonewtons.
        assert_eq!(shear[0].points[k], [f.time, 1.5 * k as f64]);
        assert_eq!(shear[1].points[k], [f.time, -0.25 * k as f64]);
    }
}

#[test]
fn a_recording_without_response_rows_plots_none() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    write_recording(&path, 3);
    let store = open_recording(&path, false).unwrap();
    if let Some(history) = store.response() {
        assert!(history.samples.is_empty());
        assert!(drift_series(history, 0).is_empty());
        assert!(base_shear_series(history).is_empty());
    }
}
