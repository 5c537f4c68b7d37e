//! `rubble run` end to end: scene -> recording, failures and interruptions.

use std::path::{Path, PathBuf};

use crate::common::{rubble, run_to, send_signal, spawn_run, succeed, wait_for_frame_after};
use engine::record::{Recording, RunStatus};

fn model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(name)
}

#[test]
fn run_writes_a_recording_with_settling_frames_and_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("portal.h5");
    let stdout = succeed(&mut run_to(model("portal-frame.toml"), &out));
    for want in [
        "stages     integrate -> gravity -> bonds -> damping -> integrate",
        // 16 dynamic blocks and 394 springs; (284 + 110 / 4) / 394 = 79.1 %.
        "own steps  1–2×: 10 blocks, 284 springs; 4–8×: 6 blocks, 110 springs \
         (multi-rate bonds would do 79.1 % of the spring updates)",
        "status     completed",
        "balance    error",
        "stage timings:",
        "bonds",
    ] {
        assert!(stdout.contains(want), "missing {want:?} in\n{stdout}");
    }
    let rec = Recording::open(&out).unwrap();
    let times = rec.times();
    assert!(
        times[0] < 0.0,
        "the settling phase is recorded at negative times"
    );
    let summary = rec.summary().expect("finished run has a summary");
    // Frames carry the true time of the step nearest their instant: the step
    // is never shortened to land on one.
    assert!((times[times.len() - 1] - 1.0).abs() <= 0.5 * summary.time_step);
    assert!(
        times.contains(&0.0),
        "the settled state at t = 0 is a frame"
    );
    assert_eq!(summary.status, RunStatus::Completed);
    assert!(
        summary
            .stages
            .iter()
            .any(|s| s.name == "bonds" && s.calls > 0)
    );
    assert_eq!(rec.header().model.blocks.len(), 18);
}

#[test]
fn bad_scene_reports_file_line_and_field_and_fails() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(model("portal-frame.toml"))
        .unwrap()
        .replace("h_mm = 600", "h_mm = 0");
    let scene = dir.path().join("bad.toml");
    std::fs::write(&scene, &text).unwrap();
    let res = rubble()
        .arg("run")
        .arg(&scene)
        .arg("-o")
        .arg(dir.path().join("x.h5"))
        .output()
        .unwrap();
    assert!(!res.status.success());
    let err = String::from_utf8_lossy(&res.stderr);
    let line = text.lines().position(|l| l.contains("h_mm = 0")).unwrap() + 1;
    assert!(
        err.contains(&format!("bad.toml:{line}:")) && err.contains("sections.beam.h_mm"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn non_finite_state_stops_naming_block_time_and_stage_and_keeps_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(model("portal-frame.toml")).unwrap()
        + "\n[[events]]\nat_s = 0.1\naction = \"impulse\"\nvelocity_m_s = [5e4, 0, 0]\nselect = { kind = \"beam\", blocks = [14] }\n";
    let scene = dir.path().join("blowup.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("blowup.h5");
    let res = run_to(&scene, &out).output().unwrap();
    assert_eq!(res.status.code(), Some(2));
    let stdout = String::from_utf8_lossy(&res.stdout);
    assert!(
        stdout.contains("non-finite")
            && stdout.contains("block 14")
            && (stdout.contains("stage `") || stdout.contains("end of the step")),
        "{stdout}"
    );
    let rec = Recording::open(&out).unwrap();
    assert!(rec.frame_count() > 10, "frames up to the failure are kept");
    match rec.summary().unwrap().status {
        RunStatus::NonFinite { message } => assert!(message.contains("t = 0.1"), "{message}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn ctrl_c_stops_the_run_and_leaves_a_readable_recording() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(model("portal-frame.toml"))
        .unwrap()
        .replace("end_time_s = 1.0", "end_time_s = 600.0");
    let scene = dir.path().join("long.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("long.h5");
    let child = spawn_run(&scene, &out);
    // Wait until frames of the main phase are on disk, then interrupt.
    wait_for_frame_after(&out, 0.1);
    send_signal(&child, "INT");
    let res = child.wait_with_output().unwrap();
    assert_eq!(
        res.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&res.stdout)
    );
    let rec = Recording::open(&out).unwrap();
    assert!(matches!(
        rec.summary().unwrap().status,
        RunStatus::Interrupted { .. }
    ));
    assert!(rec.frame_count() > 50);
}

/// The contact stage's row of the timing table is followed by its phases,
/// in step order; they are timed inside the stage, so together they take no
/// longer than it.
#[test]
fn run_prints_the_contact_stage_phases_under_its_row() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("pile.toml");
    std::fs::write(
        &scene,
        r#"[scene]
name = "a dropped pile"
end_time_s = 1.0
output_interval_s = 0.5

[effects]
gravity = true
contacts = true

[settling]
enabled = false

[time_step]
step_s = 0.001

[[cuboids.pile]]
count = 200
size_m = [0.3, 0.3, 1.0]
spacing_m = 1.2
layers = 2
bottom_m = 0.8
layer_height_m = 1.2
seed = 3
density_kg_m3 = 2500.0
"#,
    )
    .unwrap();
    let stdout = succeed(&mut run_to(scene, dir.path().join("pile.h5")));
    let lines: Vec<&str> = stdout.lines().collect();
    let row = lines
        .iter()
        .position(|l| l.trim_start().starts_with("contacts "))
        .unwrap_or_else(|| panic!("no contacts row in\n{stdout}"));
    let seconds = |l: &str, name: &str| -> f64 {
        let rest = l.trim_start().strip_prefix(name).unwrap_or_else(|| {
            panic!("expected {name:?}, found {l:?} in\n{stdout}");
        });
        rest.split_whitespace().next().unwrap().parse().unwrap()
    };
    let stage = seconds(lines[row], "contacts");
    let names = [
        "broad phase",
        "narrow phase",
        "islands",
        "constraints",
        "solve",
        "write-back",
    ];
    let mut sum = 0.0;
    for (k, name) in names.iter().enumerate() {
        let line = lines[row + 1 + k];
        assert!(line.ends_with("% of its phases"), "{line:?}");
        let s = seconds(line, name);
        assert!(s >= 0.0, "{line:?}");
        sum += s;
    }
    assert!(sum > 0.0, "the phases were timed:\n{stdout}");
    // Printed to the millisecond: seven roundings of at most half of one.
    assert!(
        sum <= stage + 0.004,
        "phases {sum} s in a stage of {stage} s"
    );
}
