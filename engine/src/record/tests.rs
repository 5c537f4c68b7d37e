//! Recording round trips: the writer and the reader against each other, against
//! h5dump and h5py, and across processes (SWMR following, a killed writer).

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use super::*;

/// A small model: a column of `n` blocks, interfaces between neighbours with
/// `per_interface` springs each (shell, core, steel in turn).
pub(crate) fn sample_header(n: usize, per_interface: usize) -> RecordingHeader {
    let blocks = (0..n)
        .map(|i| BlockRecord {
            half_extents: [0.25, 0.25 + i as f64 * 1e-3, 0.5],
            mass: 1200.0 + i as f64,
            kind: MemberKind::ALL[i % MemberKind::ALL.len()],
            member: (i / 2) as u32,
            storey: i as u32,
            grid: [i as u32 % 3, 7],
            kinematic: i == 0,
        })
        .collect();
    let interfaces = (1..n)
        .map(|i| InterfaceRecord {
            block_a: (i - 1) as u32,
            block_b: i as u32,
            spring_start: ((i - 1) * per_interface) as u32,
            spring_count: per_interface as u32,
        })
        .collect::<Vec<_>>();
    let springs = (0..interfaces.len() * per_interface)
        .map(|s| SpringRecord {
            interface: (s / per_interface) as u32,
            kind: SpringKind::ALL[s % 3],
            local: [s as f64 * 0.01, -0.2],
            area: 1e-3 * (1 + s % 5) as f64,
        })
        .collect();
    let members = (0..n.div_ceil(2))
        .map(|m| MemberRecord {
            kind: MemberKind::Column,
            label: format!("column C({m},0) storey {m} — Ü"),
        })
        .collect();
    RecordingHeader {
        scene_name: "test frame «α»".into(),
        scene_text: "[grid]\nbays_x = [6.0]\n# ünïcode\n".into(),
        model: ModelRecord {
            blocks,
            interfaces,
            springs,
            members,
            initial_positions: (0..n).map(|i| [0.0, 0.0, i as f64]).collect(),
        },
        output_interval: 0.01,
        ground_motion: None,
    }
}

/// Frame `k` of a made-up motion of the sample model.
pub(crate) fn sample_frame(header: &RecordingHeader, k: usize) -> Frame {
    let n = header.model.blocks.len();
    let s = header.model.springs.len();
    let t = k as f64 * header.output_interval - 0.05;
    Frame {
        time: t,
        positions: (0..n).map(|i| [t, i as f64 * 0.1, -(k as f64)]).collect(),
        orientations: (0..n)
            .map(|i| {
                let a = 0.01 * (i + k) as f64;
                [a.sin(), 0.0, 0.0, a.cos()]
            })
            .collect(),
        velocities: (0..n).map(|i| [1.0, -2.0, i as f64 + t]).collect(),
        block_damage: (0..n).map(|i| ((i + k) % 7) as f32 / 7.0).collect(),
        block_state: (0..n).map(|i| ((i + k) % 5) as u8).collect(),
        spring_states: (0..s).map(|j| ((j * k) % 5) as u8).collect(),
        energies: Energies::from_array(std::array::from_fn(|c| (c * 10 + k) as f64 + 0.5)),
        counters: Counters {
            broken_springs: k as u32,
            separations: (k / 2) as u32,
            contacts: 3 * k as u32,
        },
        balance_error: 1e-4 * k as f64 - 3e-4,
    }
}

fn sample_events(k: usize) -> Vec<Event> {
    (0..k)
        .map(|i| Event {
            time: 0.001 * i as f64,
            cause: EventCause::ALL[i % EventCause::ALL.len()],
            interface: i as u32,
            spring: if i % 2 == 0 { i as u32 * 3 } else { u32::MAX },
        })
        .collect()
}

fn sample_summary() -> RunSummary {
    RunSummary {
        status: RunStatus::NonFinite {
            message: "block 3 went non-finite at t = 0.0120 s in stage `bond forces`".into(),
        },
        steps: 123_456_789_012,
        wall_seconds: 12.5,
        time_step: 2.5e-6,
        end_time: 3.0,
        broken_springs: 17,
        separations: 4,
        energy_error: 3.2e-4,
        stages: vec![
            StageTiming {
                name: "bond forces".into(),
                seconds: 7.25,
                calls: 1000,
            },
            StageTiming {
                name: "integration".into(),
                seconds: 1.5,
                calls: 1000,
            },
        ],
        metrics: vec![
            ("collapse_duration_s".into(), 2.75),
            ("debris_extent_x_m".into(), -1.0),
        ],
        debris: Some(DebrisGrid {
            origin: [-2.0, -3.0],
            cell: 1.0,
            nx: 3,
            ny: 2,
            heights: vec![0.0, 1.5, 0.2, 0.0, 3.25, 0.0],
            mass_by_distance: vec![5000.0, 120.0, 0.0, 7.5],
        }),
    }
}

fn write_recording(path: &Path, header: &RecordingHeader, frames: usize) -> Recorder {
    let mut recorder = Recorder::create(path, header).expect("create recording");
    for k in 0..frames {
        recorder.frame(sample_frame(header, k)).expect("frame");
        if k == 1 {
            recorder.events(&sample_events(3)).expect("events");
        }
    }
    recorder
}

fn finished_recording(dir: &Path, header: &RecordingHeader, frames: usize) -> PathBuf {
    let path = dir.join("run.h5");
    let recorder = write_recording(&path, header, frames);
    Box::new(recorder)
        .finish(&sample_summary())
        .expect("finish");
    path
}

#[test]
fn round_trip_keeps_every_field() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(6, 4);
    let path = dir.path().join("run.h5");
    let mut recorder = write_recording(&path, &header, 5);
    recorder.events(&sample_events(5)[3..]).unwrap();
    Box::new(recorder).finish(&sample_summary()).unwrap();

    let rec = Recording::open(&path).unwrap();
    assert_eq!(rec.format_version(), layout::FORMAT_VERSION);
    assert_eq!(
        rec.created_by(),
        concat!("rubble ", env!("CARGO_PKG_VERSION"))
    );
    assert_eq!(rec.header(), &header);
    assert_eq!(rec.frame_count(), 5);
    let expected: Vec<Frame> = (0..5).map(|k| sample_frame(&header, k)).collect();
    let times: Vec<f64> = expected.iter().map(|f| f.time).collect();
    assert_eq!(rec.times(), times.as_slice());
    // Out of order, as a viewer seeks.
    for k in [3, 0, 4, 1, 2] {
        assert_eq!(rec.frame(k).unwrap(), expected[k], "frame {k}");
    }
    let energies: Vec<Energies> = expected.iter().map(|f| f.energies).collect();
    assert_eq!(rec.energies_all().unwrap(), energies);
    let balance: Vec<f64> = expected.iter().map(|f| f.balance_error).collect();
    assert_eq!(rec.balance_errors_all().unwrap(), balance);
    let counters: Vec<Counters> = expected.iter().map(|f| f.counters).collect();
    assert_eq!(rec.counters_all().unwrap(), counters);
    assert_eq!(rec.events().unwrap(), sample_events(5));
    assert_eq!(rec.summary(), Some(sample_summary()));
    assert!(matches!(
        rec.frame(5),
        Err(RecordingError::FrameOutOfRange {
            index: 5,
            count: 5,
            ..
        })
    ));
}

#[test]
fn frame_datasets_hold_one_compressed_frame_per_chunk() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(6, 4);
    let path = finished_recording(dir.path(), &header, 3);
    let file = hdf5::File::open(&path).unwrap();
    let per_frame = [
        (layout::FRAME_POSITIONS, vec![1, 6, 3]),
        (layout::FRAME_ORIENTATIONS, vec![1, 6, 4]),
        (layout::FRAME_VELOCITIES, vec![1, 6, 3]),
        (layout::FRAME_BLOCK_DAMAGE, vec![1, 6]),
        (layout::FRAME_BLOCK_STATE, vec![1, 6]),
        (layout::FRAME_SPRING_STATES, vec![1, 20]),
    ];
    for (name, chunk) in per_frame {
        let ds = file.dataset(name).unwrap();
        assert_eq!(ds.chunk(), Some(chunk), "{name}");
        assert!(ds.is_resizable(), "{name}");
        let filters = ds.filters();
        assert!(
            filters
                .iter()
                .any(|f| matches!(f, hdf5::filters::Filter::Deflate(_))),
            "{name}: {filters:?}"
        );
    }
}

#[test]
fn interrupted_and_completed_status_round_trip() {
    let header = sample_header(2, 0);
    for status in [RunStatus::Interrupted { time: 1.25 }, RunStatus::Completed] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.h5");
        let recorder = write_recording(&path, &header, 1);
        let summary = RunSummary {
            status: status.clone(),
            stages: vec![],
            metrics: vec![],
            debris: None,
            ..sample_summary()
        };
        Box::new(recorder).finish(&summary).unwrap();
        let rec = Recording::open(&path).unwrap();
        assert_eq!(rec.summary(), Some(summary));
        // A model without springs still stores and reads its (empty) spring states.
        assert_eq!(rec.frame(0).unwrap(), sample_frame(&header, 0));
    }
}

#[test]
fn recorder_dropped_without_finish_leaves_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(5, 3);
    let path = dir.path().join("run.h5");
    drop(write_recording(&path, &header, 7));

    // Unfinished: it stays under its temporary name, the path asked for is free.
    assert!(!path.exists());
    let rec = Recording::open(&super::target::partial_path(&path)).unwrap();
    assert_eq!(rec.frame_count(), 7);
    assert_eq!(rec.frame(6).unwrap(), sample_frame(&header, 6));
    assert_eq!(rec.events().unwrap(), sample_events(3));
    assert_eq!(rec.summary(), None);
}

#[test]
fn a_frame_of_the_wrong_size_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(4, 2);
    let mut recorder = Recorder::create(&dir.path().join("run.h5"), &header).unwrap();
    let mut frame = sample_frame(&header, 0);
    frame.spring_states.pop();
    let err = recorder.frame(frame).unwrap_err().to_string();
    assert!(err.contains("spring states"), "{err}");
}

#[test]
fn bad_files_give_typed_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.h5");
    assert!(matches!(
        Recording::open(&missing),
        Err(RecordingError::NotFound { .. })
    ));

    let text = dir.path().join("notes.h5");
    std::fs::write(&text, "this is not HDF5\n".repeat(100)).unwrap();
    let err = Recording::open(&text).err().unwrap();
    assert!(matches!(err, RecordingError::NotHdf5 { .. }), "{err}");
    assert!(err.to_string().contains("notes.h5"), "{err}");

    let foreign = dir.path().join("foreign.h5");
    {
        let f = hdf5::File::create(&foreign).unwrap();
        f.new_dataset::<f64>().shape(3).create("x").unwrap();
    }
    let err = Recording::open(&foreign).err().unwrap();
    assert!(matches!(err, RecordingError::NotRubble { .. }), "{err}");
    {
        let f = hdf5::File::open_rw(&foreign).unwrap();
        layout::write_string_attr(&f, layout::ATTR_FORMAT, "someone-else").unwrap();
    }
    let err = Recording::open(&foreign).err().unwrap();
    assert!(err.to_string().contains("someone-else"), "{err}");

    let header = sample_header(3, 1);
    let future = finished_recording(dir.path(), &header, 2);
    {
        let f = hdf5::File::open_rw(&future).unwrap();
        f.attr(layout::ATTR_FORMAT_VERSION)
            .unwrap()
            .write_scalar(&99u32)
            .unwrap();
    }
    let err = Recording::open(&future).err().unwrap();
    assert!(
        matches!(
            err,
            RecordingError::Version {
                found: 99,
                supported: 1,
                ..
            }
        ),
        "{err}"
    );
    let message = err.to_string();
    assert!(
        message.contains("run.h5") && message.contains("99"),
        "{message}"
    );
}

#[test]
fn h5dump_reads_the_layout_and_string_attributes() {
    let dir = tempfile::tempdir().unwrap();
    // h5dump 1.10 prints bytes beyond ASCII as octal escapes; keep this one ASCII.
    let header = RecordingHeader {
        scene_name: "portal frame".into(),
        ..sample_header(4, 2)
    };
    let path = finished_recording(dir.path(), &header, 3);
    let output = Command::new("h5dump")
        .arg("-H")
        .arg("-A")
        .arg(&path)
        .output()
        .expect("h5dump not found: run scripts/setup.sh (package hdf5-tools)");
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "h5dump failed: {}\n{text}",
        String::from_utf8_lossy(&output.stderr)
    );
    for needle in [
        "GROUP \"frames\"",
        "DATASET \"positions\"",
        "DATASET \"spring_states\"",
        "GROUP \"summary\"",
        "\"rubble-recording\"",
        "\"kinetic\", \"potential\"",
        "\"portal frame\"",
    ] {
        assert!(
            text.contains(needle),
            "h5dump output lacks {needle}:\n{text}"
        );
    }
}

#[test]
fn h5py_reads_positions_and_scene_name() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(4, 2);
    let path = finished_recording(dir.path(), &header, 3);
    let script = "import sys, h5py\n\
        f = h5py.File(sys.argv[1], 'r')\n\
        print(f.attrs['scene_name'])\n\
        p = f['frames/positions']\n\
        print(p.shape)\n\
        print(' '.join(repr(float(v)) for v in p[2, 3]))\n\
        print(f['summary/status'][0].decode())\n";
    let output = Command::new("/usr/bin/python3")
        .arg("-c")
        .arg(script)
        .arg(&path)
        .output()
        .expect("/usr/bin/python3 not found: run scripts/setup.sh");
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "h5py failed (scripts/setup.sh installs python3-h5py): {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], header.scene_name);
    assert_eq!(lines[1], "(3, 4, 3)");
    let values: Vec<f64> = lines[2].split(' ').map(|v| v.parse().unwrap()).collect();
    assert_eq!(values, sample_frame(&header, 2).positions[3]);
    assert_eq!(lines[3], "non-finite");
}

// --- Across processes -------------------------------------------------------
//
// HDF5 refuses to open one file twice in a process with different SWMR flags, so
// the writer runs in a child: this test binary again, running `child_writer`.

const CHILD_ENV: &str = "RUBBLE_RECORDING_CHILD";
const CHILD_MARK: &str = "child-writer:";

/// Writer side: obeys lines on stdin (`frames K`, `finish`, `wait`), answers each
/// with a marked line on stdout once it is committed. Does nothing in a normal run.
#[test]
fn child_writer() {
    let Ok(path) = std::env::var(CHILD_ENV) else {
        return;
    };
    let header = sample_header(5, 3);
    let mut recorder = Recorder::create(Path::new(&path), &header).unwrap();
    let mut written = 0;
    for line in std::io::stdin().lock().lines() {
        let line = line.unwrap();
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["frames", k] => {
                for _ in 0..k.parse::<usize>().unwrap() {
                    recorder.frame(sample_frame(&header, written)).unwrap();
                    written += 1;
                }
                recorder.events(&sample_events(2)).unwrap();
                recorder.sync().unwrap();
                println!("{CHILD_MARK} {written}");
            }
            ["finish"] => {
                Box::new(recorder).finish(&sample_summary()).unwrap();
                println!("{CHILD_MARK} finished");
                return;
            }
            _ => panic!("unknown command {line}"),
        }
    }
}

struct ChildWriter {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl ChildWriter {
    fn spawn(path: &Path) -> ChildWriter {
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "record::tests::child_writer", "--nocapture"])
            .args(["--test-threads", "1"])
            .env(CHILD_ENV, path)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let stdin = child.stdin.take().unwrap();
        let stdout = BufReader::new(child.stdout.take().unwrap());
        ChildWriter {
            child,
            stdin,
            stdout,
        }
    }

    /// Sends a command and returns the child's marked answer.
    fn ask(&mut self, command: &str) -> String {
        writeln!(self.stdin, "{command}").unwrap();
        self.stdin.flush().unwrap();
        let mut line = String::new();
        loop {
            line.clear();
            let n = self.stdout.read_line(&mut line).unwrap();
            assert!(n > 0, "child writer exited before answering {command}");
            if let Some(at) = line.find(CHILD_MARK) {
                return line[at + CHILD_MARK.len()..].trim().to_owned();
            }
        }
    }
}

#[test]
fn follower_sees_frames_as_they_are_committed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("live.h5");
    let header = sample_header(5, 3);
    let mut child = ChildWriter::spawn(&path);
    assert_eq!(child.ask("frames 2"), "2");

    let mut rec = Recording::open_follow(&path).unwrap();
    assert_eq!(rec.header(), &header);
    assert_eq!(rec.frame_count(), 2);
    assert_eq!(rec.summary(), None);

    assert_eq!(child.ask("frames 3"), "5");
    assert_eq!(rec.refresh().unwrap(), 3);
    assert_eq!(rec.frame_count(), 5);
    assert_eq!(rec.frame(4).unwrap(), sample_frame(&header, 4));
    assert_eq!(rec.events().unwrap().len(), 4);
    assert_eq!(rec.summary(), None);

    assert_eq!(child.ask("finish"), "finished");
    assert!(child.child.wait().unwrap().success());
    assert_eq!(rec.refresh().unwrap(), 0);
    assert_eq!(rec.summary(), Some(sample_summary()));
}

#[test]
fn a_killed_writer_leaves_every_committed_frame() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("killed.h5");
    let header = sample_header(5, 3);
    let mut child = ChildWriter::spawn(&path);
    assert_eq!(child.ask("frames 4"), "4");
    child.child.kill().unwrap();
    child.child.wait().unwrap();

    // The file still carries the "open for writing" flag; it opens all the same,
    // under its temporary name.
    assert!(!path.exists());
    let rec = Recording::open(&super::target::partial_path(&path)).unwrap();
    assert_eq!(rec.frame_count(), 4);
    for k in 0..4 {
        assert_eq!(rec.frame(k).unwrap(), sample_frame(&header, k));
    }
    assert_eq!(rec.events().unwrap(), sample_events(2));
    assert_eq!(rec.summary(), None);
}

// Safe outputs: temporary name, no silent overwrite, nothing deleted that the
// recorder did not create.

#[test]
fn an_existing_recording_is_kept_until_the_new_one_is_complete() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(4, 2);
    let path = finished_recording(dir.path(), &header, 5);
    let before = std::fs::read(&path).unwrap();

    let err = Recorder::create(&path, &header).err().expect("refused");
    assert!(err.to_string().contains("already exists"), "{err}");
    assert_eq!(std::fs::read(&path).unwrap(), before, "refusal touched it");

    // Replacing: the old file stays whole while the new one is written and if
    // the new one never finishes (a killed run).
    let mut recorder = Recorder::create_with(&path, &header, Overwrite::Replace).unwrap();
    for k in 0..2 {
        recorder.frame(sample_frame(&header, k)).unwrap();
    }
    recorder.sync().unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), before);
    drop(recorder);
    assert_eq!(std::fs::read(&path).unwrap(), before);
    let partial = super::target::partial_path(&path);
    assert_eq!(Recording::open(&partial).unwrap().frame_count(), 2);

    // A finished replacement takes the name; the leftover partial file goes.
    let recorder = write_recording_with(&path, &header, 3, Overwrite::Replace);
    Box::new(recorder).finish(&sample_summary()).unwrap();
    let rec = Recording::open(&path).unwrap();
    assert_eq!(rec.frame_count(), 3);
    assert!(rec.summary().is_some());
    assert!(!partial.exists());
}

#[test]
fn two_recorders_on_one_path_cannot_both_succeed() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(3, 1);
    let path = dir.path().join("run.h5");
    let first = write_recording(&path, &header, 2);
    let err = Recorder::create(&path, &header)
        .err()
        .expect("second refused");
    assert!(err.to_string().contains("run.partial.h5"), "{err}");
    Box::new(first).finish(&sample_summary()).unwrap();
    assert!(Recorder::create(&path, &header).is_err());

    // Two replacing runs: the one whose file was taken away says so.
    let a = write_recording_with(&path, &header, 1, Overwrite::Replace);
    let b = write_recording_with(&path, &header, 2, Overwrite::Replace);
    let a_done = Box::new(a).finish(&sample_summary());
    let b_done = Box::new(b).finish(&sample_summary());
    assert!(
        a_done.is_err(),
        "the first run's file was discarded by the second"
    );
    b_done.unwrap();
    assert_eq!(Recording::open(&path).unwrap().frame_count(), 2);
}

#[test]
fn a_failed_create_deletes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let header = sample_header(2, 0);
    // A device, even when replacing is allowed.
    let err = Recorder::create_with(Path::new("/dev/null"), &header, Overwrite::Replace)
        .err()
        .expect("a device is no recording");
    assert!(err.to_string().contains("not a regular file"), "{err}");
    assert!(Path::new("/dev/null").exists());
    // Something else in the way of the temporary file.
    let path = dir.path().join("x.h5");
    let blocker = super::target::partial_path(&path);
    std::fs::create_dir(&blocker).unwrap();
    std::fs::write(blocker.join("keep"), "mine").unwrap();
    for overwrite in [Overwrite::Refuse, Overwrite::Replace] {
        assert!(Recorder::create_with(&path, &header, overwrite).is_err());
        assert_eq!(
            std::fs::read_to_string(blocker.join("keep")).unwrap(),
            "mine"
        );
    }
    // A folder that does not exist: nothing is made or removed.
    let nowhere = dir.path().join("no").join("x.h5");
    let err = Recorder::create(&nowhere, &header).err().unwrap();
    assert!(err.to_string().contains("x.partial.h5"), "{err}");
}

fn write_recording_with(
    path: &Path,
    header: &RecordingHeader,
    frames: usize,
    overwrite: Overwrite,
) -> Recorder {
    let mut recorder = Recorder::create_with(path, header, overwrite).unwrap();
    for k in 0..frames {
        recorder.frame(sample_frame(header, k)).unwrap();
    }
    recorder
}

/// A finished recording with one dataset overwritten by `break_it`.
fn broken_recording(dir: &Path, break_it: impl FnOnce(&hdf5::File)) -> PathBuf {
    let header = sample_header(4, 2);
    let path = finished_recording(dir, &header, 3);
    let file = hdf5::File::open_rw(&path).unwrap();
    break_it(&file);
    file.close().unwrap();
    // The write handle's file lock has once (in many runs, with other tests
    // using libhdf5 in parallel threads) outlived its close for a moment:
    // wait for it, so that the reader under test sees the closed file.
    for _ in 0..100 {
        match hdf5::File::open(&path) {
            Ok(f) => {
                f.close().unwrap();
                break;
            }
            Err(e) if e.to_string().contains("unable to lock file") => {
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            Err(e) => panic!("{}: {e}", path.display()),
        }
    }
    path
}

#[test]
fn broken_recordings_are_refused_naming_the_dataset() {
    type Breaker = Box<dyn FnOnce(&hdf5::File)>;
    let cases: Vec<(&str, Breaker)> = vec![
        (
            layout::BLOCK_HALF_EXTENTS,
            Box::new(|f| {
                let ds = f.dataset(layout::BLOCK_HALF_EXTENTS).unwrap();
                let mut v: ndarray::Array2<f64> = ds.read_2d().unwrap();
                v[[1, 0]] = -0.5;
                ds.write(&v).unwrap();
            }),
        ),
        (
            layout::BLOCK_HALF_EXTENTS,
            Box::new(|f| {
                let ds = f.dataset(layout::BLOCK_HALF_EXTENTS).unwrap();
                let mut v: ndarray::Array2<f64> = ds.read_2d().unwrap();
                v[[2, 2]] = f64::NAN;
                ds.write(&v).unwrap();
            }),
        ),
        (
            layout::INTERFACE_BLOCK_A,
            Box::new(|f| {
                let ds = f.dataset(layout::INTERFACE_BLOCK_A).unwrap();
                let mut v: ndarray::Array1<u32> = ds.read_1d().unwrap();
                v[0] = 999;
                ds.write(&v).unwrap();
            }),
        ),
    ];
    for (name, break_it) in cases {
        let dir = tempfile::tempdir().unwrap();
        let path = broken_recording(dir.path(), break_it);
        let err = Recording::open(&path).err().expect("refused").to_string();
        assert!(err.contains(name), "{name}: {err}");
    }
    // Non-finite frame data: the recording opens, the frame read is refused.
    let dir = tempfile::tempdir().unwrap();
    let path = broken_recording(dir.path(), |f| {
        let ds = f.dataset(layout::FRAME_POSITIONS).unwrap();
        let mut v = ds.read::<f64, ndarray::Ix3>().unwrap();
        v[[1, 2, 0]] = f64::NAN;
        ds.write(&v).unwrap();
    });
    let rec = Recording::open(&path).unwrap();
    assert!(rec.frame(0).is_ok());
    let err = rec.frame(1).unwrap_err().to_string();
    assert!(
        err.contains(layout::FRAME_POSITIONS) && err.contains("frame 1") && err.contains("block 2"),
        "{err}"
    );
}
