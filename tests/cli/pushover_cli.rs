//! `rubble run` of a pushover scene: the capacity curve is printed as a table
//! and written beside the recording as CSV and PNG, and those outputs are
//! refused like every other one when they exist already.

use crate::common::{run_to, succeed};

/// The bundled pushover example, shortened: a shorter gravity stage, and the
/// roof pushed to 1 % drift over 1 s instead of 4 % over 40 s.
fn short_example(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string("models/pushover-3storey.toml").unwrap();
    let short = text
        .replace("end_time_s = 42.0", "end_time_s = 2.0")
        .replace("duration_s = 1.5", "duration_s = 0.3")
        .replace("duration_s = 40.0", "duration_s = 1.0")
        .replace("ramp_s = 0.4", "ramp_s = 0.1")
        .replace("target_drift = 0.04", "target_drift = 0.01");
    assert_ne!(text, short, "the example's keys changed: update this test");
    let path = dir.join("pushover.toml");
    std::fs::write(&path, short).unwrap();
    path
}

#[test]
fn a_pushover_run_prints_and_writes_its_capacity_curve() {
    let dir = tempfile::tempdir().unwrap();
    let scene = short_example(dir.path());
    let out = dir.path().join("push.h5");
    let stdout = succeed(&mut run_to(&scene, &out));
    assert!(stdout.contains("capacity curve"), "{stdout}");
    // Gravity first, then the push: each stage in the summary.
    assert!(
        stdout.contains("load stage gravity: t = 0.0000 .. "),
        "{stdout}"
    );
    assert!(
        stdout.contains("load stage push: ") && stdout.contains("(1.0000 s), ended: its duration"),
        "{stdout}"
    );

    let csv = std::fs::read_to_string(dir.path().join("push.capacity.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "roof_drift,displacement_m,base_shear_kn,reaction_kn,kinetic_kj,work_kj"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 100, "{} points", rows.len());
    let last = rows.last().unwrap();
    // The push reaches its target drift, against a positive base shear.
    assert!((last[0] - 0.01).abs() < 1e-3, "final drift {}", last[0]);
    let peak = rows.iter().map(|r| r[2]).fold(f64::MIN, f64::max);
    assert!(peak > 0.0, "peak base shear {peak} kN");

    let png = std::fs::read(dir.path().join("push.capacity.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");

    // With the recording gone, the curve files left behind are still not
    // overwritten without --force.
    std::fs::remove_file(&out).unwrap();
    let again = run_to(&scene, &out).output().unwrap();
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert!(!again.status.success());
    assert!(stderr.contains("push.capacity"), "{stderr}");
}
