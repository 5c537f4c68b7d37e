//! `rubble inspect` on recordings written through the engine's recorder.

use std::path::Path;
use std::process::{Command, Output};

use engine::record::{
    BlockRecord, Counters, Energies, Event, EventCause, Frame, FrameSink, InterfaceRecord,
    MemberKind, MemberRecord, ModelRecord, Recorder, RecordingHeader, RunStatus, RunSummary,
    SpringKind, SpringRecord, StageTiming,
};

/// Two columns on kinematic foundations: 4 blocks, 2 interfaces of 3 springs.
fn header() -> RecordingHeader {
    let block = |kind, kinematic: bool| BlockRecord {
        half_extents: [0.25, 0.25, 0.5],
        mass: 1000.0,
        kind,
        member: 0,
        storey: u32::from(!kinematic),
        grid: [0, 0],
        kinematic,
    };
    let blocks = vec![
        block(MemberKind::Foundation, true),
        block(MemberKind::Column, false),
        block(MemberKind::Foundation, true),
        block(MemberKind::Column, false),
    ];
    let interfaces = vec![
        InterfaceRecord {
            block_a: 0,
            block_b: 1,
            spring_start: 0,
            spring_count: 3,
        },
        InterfaceRecord {
            block_a: 2,
            block_b: 3,
            spring_start: 3,
            spring_count: 3,
        },
    ];
    let springs = (0..6)
        .map(|s| SpringRecord {
            interface: s / 3,
            kind: [
                SpringKind::ConcreteShell,
                SpringKind::ConcreteCore,
                SpringKind::Steel,
            ][s as usize % 3],
            local: [0.1, 0.1],
            area: 0.01,
        })
        .collect();
    RecordingHeader {
        scene_name: "two columns".into(),
        scene_text: "# two columns\n".into(),
        model: ModelRecord {
            blocks,
            interfaces,
            springs,
            members: vec![MemberRecord {
                kind: MemberKind::Column,
                label: "column C(0,0) storey 1".into(),
            }],
            initial_positions: vec![
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                [5.0, 0.0, 0.0],
                [5.0, 0.0, 1.0],
            ],
        },
        output_interval: 0.02,
        ground_motion: None,
    }
}

fn frame(k: usize) -> Frame {
    Frame {
        time: 0.02 * k as f64,
        positions: vec![[0.0, 0.0, 1.0]; 4],
        orientations: vec![[0.0, 0.0, 0.0, 1.0]; 4],
        velocities: vec![[0.0; 3]; 4],
        block_damage: vec![0.0; 4],
        block_state: vec![0; 4],
        spring_states: vec![0; 6],
        energies: Energies::default(),
        counters: Counters::default(),
        balance_error: 0.0,
    }
}

/// Writes a recording to `path`; without a summary the run "crashed" and its
/// frames stay in the temporary file, whose path is returned.
fn write(path: &Path, frames: usize, summary: Option<&RunSummary>) -> std::path::PathBuf {
    let mut recorder = Recorder::create(path, &header()).unwrap();
    let partial = recorder.partial_path().to_path_buf();
    for k in 0..frames {
        recorder.frame(frame(k)).unwrap();
    }
    let event = |cause| Event {
        time: 0.01,
        cause,
        interface: 1,
        spring: 4,
    };
    recorder
        .events(&[
            event(EventCause::Fractured),
            event(EventCause::Fractured),
            event(EventCause::Separated),
        ])
        .unwrap();
    match summary {
        Some(summary) => {
            Box::new(recorder).finish(summary).unwrap();
            path.to_path_buf()
        }
        None => {
            drop(recorder);
            partial
        }
    }
}

fn inspect(path: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rubble"))
        .arg("inspect")
        .arg(path)
        .output()
        .unwrap()
}

#[test]
fn inspect_prints_model_frames_events_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let summary = RunSummary {
        status: RunStatus::Completed,
        steps: 5000,
        wall_seconds: 1.5,
        time_step: 2.0e-5,
        end_time: 0.1,
        broken_springs: 2,
        separations: 1,
        energy_error: 0.0025,
        stages: vec![
            StageTiming {
                name: "bond forces".into(),
                seconds: 0.75,
                calls: 5000,
            },
            StageTiming {
                name: "integration".into(),
                seconds: 0.25,
                calls: 5000,
            },
        ],
        metrics: vec![("collapse_duration_s".into(), 0.08)],
        debris: None,
    };
    write(&path, 6, Some(&summary));

    let output = inspect(&path);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    for needle in [
        "version 1",
        "two columns",
        "blocks           4 (2 kinematic)",
        "column 2, foundation 2",
        "interfaces       2",
        "springs          6",
        "concrete shell 2, concrete core 2, steel 2",
        "frames           6, t = 0.000000 .. 0.100000 s",
        "output interval  0.02 s",
        "events           3",
        "fractured 2, separated 1",
        "status         completed",
        "steps          5000",
        "broken springs 2",
        "energy error   2.500e-3",
        "bond forces",
        "75.0%",
        "collapse_duration_s",
    ] {
        assert!(text.contains(needle), "`{needle}` missing from:\n{text}");
    }
}

#[test]
fn inspect_reports_an_unfinished_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("crashed.h5");
    let left = write(&path, 2, None);
    let output = inspect(&left);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success());
    assert!(text.contains("frames           2"), "{text}");
    assert!(text.contains("the run did not finish"), "{text}");
}

#[test]
fn inspect_refuses_a_file_that_is_no_recording() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("notes.txt");
    std::fs::write(&path, "hello").unwrap();
    let output = inspect(&path);
    assert!(!output.status.success());
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        err.contains("notes.txt") && err.contains("not an HDF5 file"),
        "{err}"
    );
}
