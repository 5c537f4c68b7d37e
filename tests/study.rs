//! `rubble study accuracy --quick` end to end: the report and the plot.

use std::process::Command;

fn rubble() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rubble"))
}

#[test]
fn quick_accuracy_study_writes_tables_and_a_plot() {
    let dir = tempfile::tempdir().unwrap();
    let res = rubble()
        .args(["study", "accuracy", "--quick", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&res.stdout);
    assert!(
        res.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&res.stderr)
    );
    let md = std::fs::read_to_string(dir.path().join("README.md")).unwrap();
    for want in [
        "cargo run --release --bin rubble -- study accuracy --quick",
        "## Safety factor",
        "## Blocks per member",
        "## Lattice",
        "## Impact law",
        "| cantilever tip deflection | centroid, refinement 1 |",
        "| drop-test rebound | concrete e(v)",
        "Knee for the",
        "error-vs-time.png",
    ] {
        assert!(md.contains(want), "missing {want:?} in\n{md}");
    }
    // The paper's centroid lattice is measurably softer than the moment-preserving one.
    let row = |prefix: &str| {
        md.lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no row {prefix}"))
            .to_string()
    };
    let error_of = |line: &str| -> f64 {
        let cell = line.split('|').nth(5).unwrap().trim();
        cell.trim_end_matches(" %").parse().unwrap()
    };
    let centroid = error_of(&row(
        "| cantilever tip deflection | centroid, refinement 1 |",
    ));
    let mp = error_of(&row(
        "| cantilever tip deflection | moment-preserving, refinement 1 |",
    ));
    assert!(centroid > mp + 5.0 && mp.abs() < 5.0, "{centroid} {mp}");
    let png = std::fs::read(dir.path().join("error-vs-time.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 10_000, "a real picture, not an empty canvas");
}

#[test]
fn missing_font_is_a_clear_error_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let res = rubble()
        .args(["study", "accuracy", "--quick", "--out"])
        .arg(dir.path())
        .env("RUBBLE_FONT", "/nonexistent/font.ttf")
        .output()
        .unwrap();
    assert!(!res.status.success());
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(
        err.contains("/nonexistent/font.ttf")
            && err.contains("fonts-dejavu-core")
            && err.contains("RUBBLE_FONT"),
        "{err}"
    );
    assert!(
        String::from_utf8_lossy(&res.stdout).is_empty(),
        "no run started"
    );
}
