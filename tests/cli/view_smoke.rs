//! The window starts, draws frames and exits: over the demo, and over a scene
//! simulated live (which must leave a readable recording). Needs a display:
//! `scripts/test.sh` runs it under `xvfb-run`; without DISPLAY it does nothing.

use std::process::Command;

fn has_display() -> bool {
    let found =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if !found {
        eprintln!("no display: window smoke test skipped (run it under xvfb-run)");
    }
    found
}

fn view(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_rubble"))
        .arg("view")
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "rubble view failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn window_draws_frames_and_exits() {
    if has_display() {
        view(&["--demo", "--smoke-test", "5"]);
    }
}

#[test]
fn live_scene_is_shown_and_recorded() {
    if !has_display() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("live.h5");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/models/column.toml");
    let shown = view(&[
        scene,
        "--smoke-test",
        "20",
        "--output",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&shown.stdout);
    assert!(stdout.contains("status"), "{stdout}");
    let rec = engine::record::Recording::open(&out).unwrap();
    assert!(rec.frame_count() > 0);
    assert!(
        rec.summary().is_some(),
        "the live run's summary was not written"
    );
}

#[test]
fn window_starts_with_filters_and_rejects_bad_ones() {
    // The filters are checked before the window opens: no display needed.
    let out = Command::new(env!("CARGO_BIN_EXE_rubble"))
        .args(["view", "--demo", "--storeys", "9", "--smoke-test", "1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("storey 9 is not in the model"), "{err}");
    if has_display() {
        view(&[
            "--demo",
            "--smoke-test",
            "5",
            "--hide-kind",
            "slab",
            "--storeys",
            "1-2",
            "--section",
            "-x=4",
        ]);
    }
}
