//! `rubble render` end to end: a recording in, PNG files out, clear errors.

use crate::common;

use std::path::Path;

use crate::common::succeed_both;

use engine::record::{FrameSink, Recorder, RunStatus, RunSummary};

fn write_recording(path: &Path) {
    let header = viewer::synthetic::building(1, 2, 1);
    let frames = viewer::synthetic::collapse(&header, 4, 0.6);
    let mut rec: Box<dyn FrameSink> = Box::new(Recorder::create(path, &header).unwrap());
    for f in frames {
        rec.frame(f).unwrap();
    }
    rec.finish(&RunSummary {
        status: RunStatus::Completed,
        steps: 1,
        wall_seconds: 0.0,
        time_step: 1e-4,
        end_time: 0.6,
        broken_springs: 0,
        separations: 0,
        energy_error: 0.0,
        stages: Vec::new(),
        metrics: Vec::new(),
        debris: None,
    })
    .unwrap();
}

fn rubble(args: &[&str]) -> std::process::Output {
    common::rubble().args(args).output().unwrap()
}

#[test]
fn render_writes_a_snapshot_and_a_series() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("run.h5");
    write_recording(&rec);
    let rec = rec.to_str().unwrap();
    let snap = dir.path().join("snap.png");
    succeed_both(common::rubble().args([
        "render",
        rec,
        "--time",
        "0.3",
        "--out",
        snap.to_str().unwrap(),
        "--width",
        "160",
        "--height",
        "90",
        "--camera",
        "front",
        "--colour",
        "kind",
    ]));
    assert!(std::fs::metadata(&snap).unwrap().len() > 0);

    let series = dir.path().join("series");
    succeed_both(common::rubble().args([
        "render",
        rec,
        "--every",
        "0.3",
        "--out-dir",
        series.to_str().unwrap(),
        "--gif",
        "--width",
        "64",
        "--height",
        "48",
    ]));
    for f in [
        "frame_00000.png",
        "frame_00001.png",
        "frame_00002.png",
        "series.gif",
    ] {
        assert!(series.join(f).exists(), "{f} missing");
    }
}

#[test]
fn render_reports_bad_input_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("run.h5");
    write_recording(&rec);
    let rec = rec.to_str().unwrap();

    let out = rubble(&["render", rec, "--time", "9", "--out", "/tmp/never.png"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("outside the recording"), "{err}");

    let out = rubble(&["render", rec, "--out", "/nonexistent-dir/x.png"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent-dir/x.png"));

    let text = dir.path().join("scene.h5");
    std::fs::write(&text, "[grid]\n").unwrap();
    let out = rubble(&["render", text.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not an HDF5 file"), "{err}");
    assert!(!err.contains("panicked"), "{err}");

    let out = rubble(&["render", rec, "--camera", "sideways"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("eye=x,y,z"));
}

#[test]
fn render_annotates_unless_clean_and_prints_round_times() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("run.h5");
    write_recording(&rec);
    let rec = rec.to_str().unwrap();
    let png = |name: &str, extra: &[&str]| {
        let path = dir.path().join(name);
        let mut args = vec!["render", rec, "--out", path.to_str().unwrap()];
        args.extend_from_slice(&["--width", "320", "--height", "180"]);
        args.extend_from_slice(extra);
        let (stdout, _) = succeed_both(common::rubble().args(&args));
        (viewer::offscreen::read_png(&path).unwrap(), stdout)
    };
    // The last frame is at 3 × (0.6 / 3) s, which is not exactly 0.6 in binary.
    let (annotated, stdout) = png("annotated.png", &[]);
    assert!(stdout.contains("(t = 0.6 s)"), "{stdout}");
    let (clean, _) = png("clean.png", &["--clean"]);
    let differing = annotated
        .pixels
        .chunks(4)
        .zip(clean.pixels.chunks(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differing > 500,
        "annotations changed only {differing} pixels"
    );
}

#[test]
fn mp4_without_ffmpeg_is_skipped_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("run.h5");
    write_recording(&rec);
    let series = dir.path().join("series");
    let (_, err) = succeed_both(
        common::rubble()
            .args(["render", rec.to_str().unwrap(), "--every", "0.3", "--mp4"])
            .args([
                "--out-dir",
                series.to_str().unwrap(),
                "--width",
                "64",
                "--height",
                "48",
            ])
            // An empty PATH: no ffmpeg, whatever the machine has installed.
            .env("PATH", dir.path()),
    );
    assert!(err.contains("ffmpeg is not installed"), "{err}");
    assert!(series.join("frame_00000.png").exists());
    assert!(!series.join("series.mp4").exists());
}

#[test]
fn render_hides_what_the_window_would_hide() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("run.h5");
    write_recording(&rec);
    let rec = rec.to_str().unwrap();
    let png = |name: &str, extra: &[&str]| {
        let path = dir.path().join(name);
        let mut args = vec![
            "render",
            rec,
            "--out",
            path.to_str().unwrap(),
            "--time",
            "0",
        ];
        args.extend_from_slice(&["--width", "320", "--height", "180", "--clean"]);
        args.extend_from_slice(&["--camera", "front", "--colour", "kind"]);
        args.extend_from_slice(extra);
        let (_, stderr) = succeed_both(common::rubble().args(&args));
        (viewer::offscreen::read_png(&path).unwrap(), stderr)
    };
    // Columns (blue) left and right of the middle, x = 0 and x = 5 m of a 5 m bay.
    let blue = |img: &viewer::offscreen::Image, right: bool| {
        (0..img.height)
            .flat_map(|y| (0..img.width).map(move |x| (x, y)))
            .filter(|&(x, _)| (x >= img.width / 2) == right)
            .filter(|&(x, y)| {
                let p = img.pixel(x, y);
                p[2] as i32 > p[0] as i32 + 60
            })
            .count()
    };
    let (full, _) = png("full.png", &[]);
    let (cut, _) = png("cut.png", &["--section", "x=2.5"]);
    assert!(blue(&full, false) > 100 && blue(&full, true) > 100);
    assert_eq!(blue(&cut, true), 0, "columns beyond x = 2.5 m are drawn");
    assert!(blue(&cut, false) > 100, "columns before the plane are gone");
    let (flipped, _) = png("flipped.png", &["--section", "-x=2.5"]);
    assert!(blue(&flipped, true) > 100 && blue(&flipped, false) == 0);
    let (no_columns, _) = png("slabs.png", &["--hide-kind", "column"]);
    assert_eq!(blue(&no_columns, false) + blue(&no_columns, true), 0);
    let (upper, _) = png("upper.png", &["--storeys", "2"]);
    assert!(blue(&upper, false) < blue(&full, false));
    let (_, warned) = png("none.png", &["--hide-kind", "column,slab"]);
    assert!(warned.contains("hide every block"), "{warned}");

    for (flag, value, says) in [
        ("--storeys", "3", "storey 3 is not in the model"),
        ("--storeys", "2-1", "backwards"),
        ("--section", "w=1", "axis \"w\""),
        ("--hide-kind", "wall", "member kind \"wall\""),
    ] {
        let out = rubble(&["render", rec, "--out", "/tmp/never.png", flag, value]);
        assert!(!out.status.success(), "{flag} {value} accepted");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{flag} {value}: {err}");
    }
}
