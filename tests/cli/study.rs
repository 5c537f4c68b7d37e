//! `rubble study accuracy` (reference problems and the examples) and `rubble
//! study intensity` end to end: the reports and the plots.

use crate::common::{rubble, succeed, succeed_both};

#[test]
fn quick_accuracy_study_writes_tables_and_a_plot() {
    let dir = tempfile::tempdir().unwrap();
    let (_, progress) = succeed_both(
        rubble()
            .args(["study", "accuracy", "--quick", "--out"])
            .arg(dir.path()),
    );
    // Stderr is a pipe here: progress comes as plain lines, the last at 100 %.
    assert!(progress.contains("study      0 %  case 1/"), "{progress}");
    assert!(progress.contains("study    100 %  "), "{progress}");
    assert!(progress.contains("study    done in "), "{progress}");
    let md = std::fs::read_to_string(dir.path().join("README.md")).unwrap();
    for want in [
        "cargo run --release --bin rubble -- study accuracy --quick",
        "## Safety factor",
        "## Blocks per member",
        "## Lattice",
        "## Impact law",
        "## Mass scaling",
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
    // Mass scaling within a 5 % share: fewer steps, and a period longer by
    // at most the square root of the added mass (Rayleigh's quotient).
    let cell = |line: &str, k: usize| -> f64 {
        let cell = line.split('|').nth(k).unwrap().trim();
        cell.split(' ').next().unwrap().parse().unwrap()
    };
    let plain = row("| cantilever first period | no mass scaling |");
    let scaled = row("| cantilever first period | mass_scaling, max_added_share = 0.05 |");
    assert!(cell(&scaled, 7) < cell(&plain, 7), "{plain}\n{scaled}");
    let ratio = cell(&scaled, 4) / cell(&plain, 4);
    assert!(
        ratio > 0.999 && ratio < 1.05f64.sqrt() * 1.001,
        "{ratio}: {plain}\n{scaled}"
    );
    let png = std::fs::read(dir.path().join("error-vs-time.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 10_000, "a real picture, not an empty canvas");
}

/// The examples' sweep, cut short: every run is compared with the finest of its
/// group, which therefore shows no error, and the coarse model does differ.
#[test]
fn quick_example_study_compares_each_run_with_the_finest() {
    let dir = tempfile::tempdir().unwrap();
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/models");
    succeed(
        rubble()
            .args([
                "study",
                "accuracy",
                "--examples",
                "--quick",
                "--models",
                models,
            ])
            .arg("--out")
            .arg(dir.path()),
    );
    let md = std::fs::read_to_string(dir.path().join("examples.md")).unwrap();
    for want in [
        "study accuracy --examples --quick",
        "| problem | setting | finest run | measured |",
        "## Blocks per member",
        "## Safety factor",
        "## Impact law",
        "## Mass scaling",
        "| demolition debris reach | constant e=0.5",
        "cut short at 1 s",
        "examples.png",
    ] {
        assert!(md.contains(want), "missing {want:?} in\n{md}");
    }
    let cells = |prefix: &str| -> Vec<String> {
        let line = md
            .lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no row {prefix} in\n{md}"));
        line.split('|').map(|c| c.trim().to_string()).collect()
    };
    for problem in ["demolition debris reach", "shaking-table peak drift"] {
        let finest = cells(&format!("| {problem} | 2 blocks per member |"));
        let coarse = cells(&format!("| {problem} | 1 blocks per member |"));
        assert_eq!(finest[5], "+0.000 %", "{finest:?}");
        assert_eq!(
            coarse[3], finest[4],
            "the reference is the finest run's value"
        );
        let error: f64 = coarse[5].trim_end_matches(" %").parse().unwrap();
        assert!(error.is_finite() && error != 0.0, "{coarse:?}");
    }
    let png = std::fs::read(dir.path().join("examples.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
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

#[test]
fn intensity_study_reports_each_level_of_a_protocol() {
    let dir = tempfile::tempdir().unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let scene = std::fs::read_to_string(format!("{root}/models/portal-frame.toml"))
        .unwrap()
        .replace("end_time_s = 1.0", "end_time_s = 3.0")
        .replace("duration_s = 1.0", "duration_s = 0.3")
        .replace("ramp_s = 0.4", "ramp_s = 0.1")
        + &format!(
            "\n[ground_motion]\nx = \"{root}/assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2\"\n\
             time_scale = 0.5\nlevels_g = [0.05, 0.8]\nduration_s = 2.0\nrest_s = 0.5\n"
        );
    let path = dir.path().join("table.toml");
    std::fs::write(&path, scene).unwrap();
    let table = dir.path().join("levels.md");
    let (_, progress) = succeed_both(
        rubble()
            .args(["study", "intensity"])
            .arg(&path)
            .arg("-o")
            .arg(dir.path())
            .arg("--table")
            .arg(&table),
    );
    // One run (the protocol), reported in plain lines up to its end.
    assert!(
        progress.contains("protocol 100 %  t = 3.00 s"),
        "{progress}"
    );
    let md = std::fs::read_to_string(&table).unwrap();
    assert!(md.contains("| 0.05 | 0.0–1.5 |"), "{md}");
    assert!(md.contains("| 0.80 | 1.5–end |"), "{md}");
    assert!(md.contains("* first yield at PGA"), "{md}");
    assert!(dir.path().join("table-protocol.h5").is_file());
}
