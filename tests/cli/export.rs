//! `rubble export FILE.h5 --csv DIR` end to end: a short portal-frame run, its
//! recording exported, the files checked against the recording.

use std::path::Path;

use crate::common::{rubble, run_to, succeed};
use engine::record::Recording;

#[test]
fn export_writes_histories_events_and_summary_with_units() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("portal.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/portal-frame.toml"),
    )
    .unwrap()
    .replace("end_time_s = 1.0", "end_time_s = 0.1");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("portal.h5");
    let report = succeed(&mut run_to(&scene, &out));
    assert!(report.contains("no collapse"), "{report}");
    assert!(report.contains("storey 1: peak"), "{report}");
    let csv = dir.path().join("csv");
    succeed(rubble().arg("export").arg(&out).arg("--csv").arg(&csv));

    let rec = Recording::open(&out).unwrap();
    let response = rec.response().unwrap().expect("response histories");
    let histories = std::fs::read_to_string(csv.join("histories.csv")).unwrap();
    let mut lines = histories.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    for want in [
        "time [s]",
        "kinetic energy [J]",
        "floor_1_displacement_x [m]",
        "storey_1_drift_ratio_x [1]",
        "base_shear_x [N]",
        "vertical_reaction [N]",
        "roof_acceleration_x [m/s^2]",
        "ground_displacement_x [m]",
    ] {
        assert!(head.contains(&want), "no {want:?} in {head:?}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), rec.frame_count());
    assert!(rows.iter().all(|r| r.len() == head.len()));
    // The vertical reaction of the last frame, as recorded.
    let col = head
        .iter()
        .position(|h| *h == "vertical_reaction [N]")
        .unwrap();
    let last = response.samples.last().unwrap();
    assert_eq!(rows.last().unwrap()[col], last.vertical_reaction);
    assert!(last.vertical_reaction > 0.0);

    let summary = std::fs::read_to_string(csv.join("summary.csv")).unwrap();
    assert!(summary.starts_with("name,value,unit\n"), "{summary}");
    assert!(summary.contains("\ncollapse,0.0,1\n"), "{summary}");
    assert!(
        summary
            .lines()
            .any(|l| l.starts_with("peak_vertical_reaction_n,") && l.ends_with(",N")),
        "{summary}"
    );
    let events = std::fs::read_to_string(csv.join("events.csv")).unwrap();
    assert_eq!(
        events.lines().count(),
        1 + rec.events().unwrap().len(),
        "{events}"
    );
    assert!(events.starts_with("time [s],cause,interface,spring,member_a,member_b\n"));
    let storeys = std::fs::read_to_string(csv.join("storeys.csv")).unwrap();
    assert_eq!(storeys.lines().count(), 2, "{storeys}");

    let inspected = succeed(rubble().arg("inspect").arg(&out));
    assert!(inspected.contains("response"), "{inspected}");
    assert!(inspected.contains("vertical reaction"), "{inspected}");
}
