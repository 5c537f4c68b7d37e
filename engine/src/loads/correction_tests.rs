//! The corrections under the scene's control: a pulse that leaves the ground
//! moving is applied as given with `baseline = "none"` and brought to rest
//! with the default; `record_from_s` plays the record from there; bad keys
//! are located; the applied motion goes into the recording and back.

use std::path::Path;

use crate::record::{FrameSink, Recorder, Recording, RunStatus, RunSummary};
use crate::scene::parse;

use super::applied::build;

const BASE: &str = include_str!("../../../models/portal-frame.toml");

/// Step of the pulse record \[s\], its acceleration [m/s²] and length \[s\].
const DT: f64 = 0.01;
const A: f64 = 1.0;
const PULSE: f64 = 0.1;
/// Length of the record \[s\]: the pulse, then stillness.
const LENGTH: f64 = 0.5;

/// A one-sided acceleration pulse (1 m/s² for 0.1 s, then nothing): it leaves
/// the ground moving at 0.1 m/s. Values only, one per line.
fn pulse_file(dir: &Path) -> String {
    let n = (LENGTH / DT).round() as usize;
    let values: Vec<String> = (0..=n)
        .map(|k| {
            if (k as f64) * DT <= PULSE + 1e-9 {
                A
            } else {
                0.0
            }
        })
        .map(|a| a.to_string())
        .collect();
    let path = dir.join("pulse.txt");
    std::fs::write(&path, values.join("\n")).unwrap();
    path.display().to_string()
}

fn scene(keys: &str) -> Result<crate::scene::Scene, crate::scene::SceneError> {
    parse(&format!("{BASE}\n[ground_motion]\n{keys}\n"), "gm.toml")
}

fn motion(keys: &str) -> super::applied::Built {
    let s = scene(keys).unwrap_or_else(|e| panic!("{e}"));
    build(s.ground_motion.as_ref().unwrap()).unwrap_or_else(|e| panic!("{e}"))
}

/// Velocity the piecewise-linear pulse integrates to: the area under it.
fn pulse_velocity() -> f64 {
    // Full samples at 0..=PULSE, then a linear fall over one step.
    A * (PULSE + 0.5 * DT)
}

#[test]
fn without_correction_a_pulse_is_applied_as_given() {
    let dir = tempfile::tempdir().unwrap();
    let file = pulse_file(dir.path());
    let built = motion(&format!(
        "x = \"{file}\"\nunits = \"m/s2\"\ndt_s = {DT}\nbaseline = \"none\""
    ));
    let m = &built.motion;
    let end = m.duration();
    let v = m.velocity(end).x;
    println!(
        "uncorrected: velocity {v:.6} m/s at the end, expected {:.6}",
        pulse_velocity()
    );
    assert!((v - pulse_velocity()).abs() < 1e-12, "velocity {v}");
    // The ground keeps moving: its displacement grows after the record.
    let d = m.displacement(end).x;
    assert!(m.displacement(end + 1.0).x > d + 0.9 * v);
    // The acceleration applied is the record's, sample for sample.
    // (At t = 0 the ground is still at rest: the record starts after it.)
    for k in 1..=(LENGTH / DT) as usize {
        let t = k as f64 * DT;
        let expected = if t <= PULSE + 1e-9 { A } else { 0.0 };
        if t < end {
            assert!((m.acceleration(t).x - expected).abs() < 1e-9, "t = {t}");
        }
    }
    assert_eq!(built.applied.baseline, "none");
}

#[test]
fn with_correction_the_ground_ends_at_rest_where_it_started() {
    let dir = tempfile::tempdir().unwrap();
    let file = pulse_file(dir.path());
    for keys in [
        format!("x = \"{file}\"\nunits = \"m/s2\"\ndt_s = {DT}"),
        format!("x = \"{file}\"\nunits = \"m/s2\"\ndt_s = {DT}\nbaseline = \"end-at-rest\""),
    ] {
        let built = motion(&keys);
        let m = &built.motion;
        let end = m.duration();
        let (v, d) = (m.velocity(end).x, m.displacement(end).x);
        println!("corrected: velocity {v:.3e} m/s, displacement {d:.3e} m at the end");
        assert!(v.abs() < 1e-12 && d.abs() < 1e-12, "v {v}, d {d}");
        assert_eq!(built.applied.baseline, "end-at-rest");
        let samples = built.applied.samples.as_ref().unwrap();
        let last = samples.velocity.last().unwrap();
        assert!(last[0].abs() < 1e-12, "recorded final velocity {last:?}");
    }
}

#[test]
fn record_from_plays_the_record_from_there() {
    let dir = tempfile::tempdir().unwrap();
    let file = pulse_file(dir.path());
    // From 0.2 s the pulse is over: nothing moves.
    let built = motion(&format!(
        "x = \"{file}\"\nunits = \"m/s2\"\ndt_s = {DT}\nbaseline = \"none\"\nrecord_from_s = 0.2"
    ));
    let m = &built.motion;
    assert!(
        (m.duration() - (LENGTH - 0.2)).abs() < 1e-9,
        "{}",
        m.duration()
    );
    assert_eq!(m.velocity(m.duration()).x, 0.0);
    assert_eq!(built.applied.record_from, 0.2);
    // From 0.05 s, the rest of the pulse: 0.05 s of it plus the fall.
    let built = motion(&format!(
        "x = \"{file}\"\nunits = \"m/s2\"\ndt_s = {DT}\nbaseline = \"none\"\nrecord_from_s = 0.05"
    ));
    let v = built.motion.velocity(built.motion.duration()).x;
    assert!((v - A * (PULSE - 0.05 + 0.5 * DT)).abs() < 1e-12, "{v}");
}

#[test]
fn bad_correction_keys_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let file = pulse_file(dir.path());
    let head = format!("x = \"{file}\"\nunits = \"m/s2\"\ndt_s = {DT}");
    let cases = [
        (
            "baseline = \"linear\"",
            "ground_motion.baseline",
            "unknown baseline",
        ),
        (
            "record_from_s = -1.0",
            "ground_motion.record_from_s",
            "zero or positive",
        ),
        (
            "record_from_s = 1e9",
            "ground_motion.record_from_s",
            "beyond any record",
        ),
        (
            "record_from_s = 0.5",
            "ground_motion.record_from_s",
            "fewer than two samples",
        ),
    ];
    for (key, field, reason) in cases {
        let text = format!("{BASE}\n[ground_motion]\n{head}\n{key}\n");
        let err = match parse(&text, "gm.toml") {
            Err(e) => e,
            Ok(s) => match build(s.ground_motion.as_ref().unwrap()) {
                Err(e) => e,
                Ok(_) => panic!("accepted {key}"),
            },
        };
        let l = err.located().unwrap_or_else(|| panic!("{err}"));
        let line = text.lines().position(|l| l == key).unwrap() + 1;
        assert_eq!(l.field, field, "{err}");
        assert_eq!(l.line, line, "{err}");
        assert_eq!(l.file, "gm.toml");
        assert!(l.reason.contains(reason), "{err}");
    }
}

#[test]
fn the_applied_motion_is_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let file = pulse_file(dir.path());
    let s = scene(&format!(
        "x = \"{file}\"\nunits = \"m/s2\"\ndt_s = {DT}\nbaseline = \"none\""
    ))
    .unwrap();
    let model = crate::model::Model::from_scene(&s);
    let sim = crate::pipeline::Simulation::new(&s, model).unwrap();
    let header = sim.header().clone();
    let applied = header.ground_motion.clone().unwrap();
    let samples = applied.samples.as_ref().unwrap();
    assert!((samples.dt - DT).abs() < 1e-12);
    assert_eq!(
        samples.acceleration.len(),
        (LENGTH / DT).round() as usize + 1
    );
    let path = dir.path().join("run.h5");
    let recorder = Recorder::create(&path, &header).unwrap();
    let summary = RunSummary {
        status: RunStatus::Completed,
        steps: 0,
        wall_seconds: 0.0,
        time_step: sim.time_step(),
        end_time: 0.0,
        broken_springs: 0,
        separations: 0,
        energy_error: 0.0,
        stages: Vec::new(),
        metrics: Vec::new(),
        debris: None,
    };
    Box::new(recorder).finish(&summary).unwrap();
    let rec = Recording::open(&path).unwrap();
    let back = rec.header().ground_motion.clone().unwrap();
    assert_eq!(back, applied);
    let v_end = back.samples.unwrap().velocity.last().unwrap()[0];
    assert!((v_end - pulse_velocity()).abs() < 1e-12, "{v_end}");
}
