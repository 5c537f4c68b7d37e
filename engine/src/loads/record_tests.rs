//! Every supported record layout read to the same values, the twelve bundled
//! cloud-analysis records read against their published table, and every bad
//! record refused with its file and line.

use std::path::{Path, PathBuf};

use super::ground_motion::{Axis, GroundMotion, GroundMotionOptions, protocol};
use super::record::{
    AccelerationRecord, AccelerationUnit, MAX_SAMPLES, RecordFormat, RecordInput, STANDARD_GRAVITY,
};

const G_VALUES: [f64; 5] = [0.001, -0.25, 0.5, 0.125, -0.0625];
const DT: f64 = 0.01;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn input(unit: Option<AccelerationUnit>, dt: Option<f64>, time: Option<PathBuf>) -> RecordInput {
    RecordInput {
        unit,
        dt,
        time_file: time,
    }
}

fn join(values: impl Iterator<Item = f64>, sep: &str) -> String {
    values
        .map(|v| format!("{v:e}"))
        .collect::<Vec<_>>()
        .join(sep)
}

#[test]
fn every_layout_reads_to_the_same_values() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let g = || G_VALUES.iter().copied();
    let times = |k: usize| k as f64 * DT;
    let at2_title = "PEER NGA STRONG MOTION DATABASE RECORD\nTest, 1/1/2000, Station, 180\n";
    let west2 = format!(
        "{at2_title}ACCELERATION TIME SERIES IN UNITS OF G\nNPTS=      5, DT=   .0100 SEC,\n{}\n",
        join(g(), "  ")
    );
    let west1 = format!(
        "PEER STRONG MOTION DATABASE RECORD. PROCESSING BY PACIFIC ENGINEERING.\n\
         TEST 01/01/00, STATION, 180\nACCELERATION TIME HISTORY IN UNITS OF G\n\
         \x20   5    0.01000    NPTS, DT\n{}\n{}\n",
        join(g().take(3), " "),
        join(g().skip(3), " ")
    );
    let at2_gal = format!(
        "{at2_title}ACCELERATION TIME SERIES IN UNITS OF CM/S/S\nNPTS= 5, DT= 0.01 SEC\n{}\n",
        join(g().map(|v| v * 980.665), " ")
    );
    let column = join(g(), "\n");
    let time_file = join((0..5).map(times), "\n");
    let pairs_comma = format!(
        "time_s,acc_g\n{}\n",
        (0..5)
            .map(|k| format!("{}, {:e}", times(k), G_VALUES[k]))
            .collect::<Vec<_>>()
            .join("\n")
    );
    let pairs_space = format!(
        "# a comment\n\n{}\n",
        (0..5)
            .map(|k| format!("  {:.3}\t {:e}", times(k), G_VALUES[k] * STANDARD_GRAVITY))
            .collect::<Vec<_>>()
            .join("\n")
    );
    let pairs_semicolon = (0..5)
        .map(|k| format!("{};{:e}", times(k), G_VALUES[k] * 980.665))
        .collect::<Vec<_>>()
        .join("\n");
    use AccelerationUnit::*;
    let t = write(d, "time.txt", &time_file);
    let cases: Vec<(&str, String, RecordInput, RecordFormat)> = vec![
        (
            "a.AT2",
            west2,
            input(None, None, None),
            RecordFormat::At2West2,
        ),
        (
            "b.AT2",
            west1,
            input(Some(G), None, None),
            RecordFormat::At2West1,
        ),
        (
            "c.at2",
            at2_gal,
            input(None, Some(DT), None),
            RecordFormat::At2West2,
        ),
        (
            "d.txt",
            column.clone(),
            input(Some(G), Some(DT), None),
            RecordFormat::Values,
        ),
        (
            "e.dat",
            column,
            input(Some(G), None, Some(t)),
            RecordFormat::ValuesWithTimeFile,
        ),
        (
            "f.csv",
            pairs_comma,
            input(Some(G), None, None),
            RecordFormat::TimeValue,
        ),
        (
            "g.txt",
            pairs_space,
            input(Some(MetresPerSecondSquared), Some(DT), None),
            RecordFormat::TimeValue,
        ),
        (
            "h.csv",
            pairs_semicolon,
            input(Some(CentimetresPerSecondSquared), None, None),
            RecordFormat::TimeValue,
        ),
    ];
    for (name, text, inp, format) in cases {
        let path = write(d, name, &text);
        let r = AccelerationRecord::read(&path, &inp).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(r.format, format, "{name}");
        assert!((r.dt - DT).abs() < 1e-12, "{name}: dt {}", r.dt);
        assert_eq!(r.values.len(), 5, "{name}");
        for (a, b) in r.values.iter().zip(g()) {
            let b = b * STANDARD_GRAVITY;
            assert!(
                (a - b).abs() < 1e-12 * b.abs().max(1.0),
                "{name}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn the_twelve_cloud_records_match_their_table() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/ground-motions/oq-vmtk-cloud");
    // (samples, dt, PGA [g]) as the folder's README gives them.
    let table = [
        (7000, 0.005, 0.868),
        (4352, 0.005, 0.840),
        (12000, 0.005, 1.165),
        (5590, 0.01, 0.822),
        (10001, 0.005, 1.170),
        (11971, 0.005, 0.694),
        (6000, 0.005, 1.074),
        (3253, 0.005, 0.718),
        (8000, 0.005, 1.063),
        (7364, 0.005, 0.926),
        (6000, 0.005, 0.537),
        (6001, 0.01, 1.090),
    ];
    for (k, &(n, dt, pga)) in table.iter().enumerate() {
        let acc = dir.join(format!("acc_{}.csv", k + 1));
        let time = dir.join(format!("time_{}.csv", k + 1));
        let r = AccelerationRecord::read(&acc, &input(Some(AccelerationUnit::G), None, Some(time)))
            .unwrap_or_else(|e| panic!("record {}: {e}", k + 1));
        assert_eq!(r.values.len(), n, "record {}", k + 1);
        assert!((r.dt - dt).abs() < 1e-9, "record {}: dt {}", k + 1, r.dt);
        assert!(
            (r.peak() / STANDARD_GRAVITY - pga).abs() < 6e-4,
            "record {}: PGA {}",
            k + 1,
            r.peak() / STANDARD_GRAVITY
        );
        // The same values with the step given instead of the time file.
        let same =
            AccelerationRecord::read(&acc, &input(Some(AccelerationUnit::G), Some(dt), None))
                .unwrap();
        assert_eq!(same.values, r.values);
    }
}

/// The error reading `text` as a record named `bad.<ext>` with `inp`.
fn err(ext: &str, text: &str, inp: RecordInput) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), &format!("bad.{ext}"), text);
    let e = AccelerationRecord::read(&path, &inp)
        .expect_err("a bad record was accepted")
        .to_string();
    // Report relative to the file name, the folder is a temporary one.
    e.replace(&format!("{}/", dir.path().display()), "")
}

const TITLE: &str =
    "PEER NGA STRONG MOTION DATABASE RECORD\nT\nACCELERATION TIME SERIES IN UNITS OF G\n";

fn at2(header: &str, data: &str) -> String {
    format!("{TITLE}{header}\n{data}\n")
}

#[test]
fn bad_at2_headers_and_values_name_file_and_line() {
    let none = || input(None, None, None);
    let cases: Vec<(String, RecordInput, &str, &str)> = vec![
        // NPTS beyond the maximum: refused before anything is allocated from it.
        (
            at2("NPTS= 4000000000, DT= 0.01 SEC", "0.1 0.2"),
            none(),
            "bad.AT2:4:",
            "maximum",
        ),
        (
            at2("NPTS= 99999999999999999999999, DT= 0.01", "0.1"),
            none(),
            "bad.AT2:4:",
            "NPTS",
        ),
        (
            at2("  4000000000   0.01  NPTS, DT", "0.1"),
            none(),
            "bad.AT2:4:",
            "maximum",
        ),
        (
            at2("NPTS= 2, DT= inf SEC", "0.1 0.2"),
            none(),
            "bad.AT2:4:",
            "finite",
        ),
        (
            at2("NPTS= 2, DT= NaN SEC", "0.1 0.2"),
            none(),
            "bad.AT2:4:",
            "finite",
        ),
        (
            at2("NPTS= 2, DT= 0 SEC", "0.1 0.2"),
            none(),
            "bad.AT2:4:",
            "positive",
        ),
        (
            at2("NPTS= 2, DT= 5.0 SEC", "0.1 0.2"),
            none(),
            "bad.AT2:4:",
            "plausible",
        ),
        (
            at2("NPTS= 1, DT= 0.01 SEC", "0.1"),
            none(),
            "bad.AT2:",
            "fewer than two",
        ),
        (
            at2("NPTS= 3, DT= 0.01 SEC", "0.1 0.2\ninf"),
            none(),
            "bad.AT2:6:",
            "`inf`",
        ),
        (
            at2("NPTS= 3, DT= 0.01 SEC", "0.1 NaN 0.2"),
            none(),
            "bad.AT2:5:",
            "`NaN`",
        ),
        (
            at2("NPTS= 3, DT= 0.01 SEC", "0.1 1e999 0.2"),
            none(),
            "bad.AT2:5:",
            "finite",
        ),
        (
            at2("NPTS= 4, DT= 0.01 SEC", "0.1 0.2\n0.3"),
            none(),
            "bad.AT2:6:",
            "3 values",
        ),
        (
            at2("NPTS= 2, DT= 0.01 SEC", "0.1 0.2\n0.3"),
            none(),
            "bad.AT2:6:",
            "NPTS=2",
        ),
        (
            at2("   5    NPTS, DT", "0.1"),
            none(),
            "bad.AT2:4:",
            "NPTS and DT",
        ),
        (
            "PEER\nT\nVELOCITY TIME SERIES IN UNITS OF CM/SEC\nNPTS= 2, DT= 0.01\n1 2\n".into(),
            none(),
            "bad.AT2:",
            "velocity record",
        ),
        (
            "PEER\nT\nACCELERATION IN UNITS OF IN/S/S\nNPTS= 2, DT= 0.01\n1 2\n".into(),
            none(),
            "bad.AT2:3:",
            "IN/S/S",
        ),
        (
            "PEER\nT\nACCELERATION\nNPTS= 2, DT= 0.01\n1 2\n".into(),
            none(),
            "bad.AT2:",
            "state no units",
        ),
        // The header and the scene disagree.
        (
            at2("NPTS= 2, DT= 0.01 SEC", "0.1 0.2"),
            input(
                Some(AccelerationUnit::CentimetresPerSecondSquared),
                None,
                None,
            ),
            "bad.AT2:3:",
            "states units of g but the scene gives units = \"cm/s2\"",
        ),
        (
            at2("NPTS= 2, DT= 0.01 SEC", "0.1 0.2"),
            input(None, Some(0.005), None),
            "bad.AT2:",
            "dt_s = 0.005",
        ),
    ];
    for (text, inp, at, says) in cases {
        let e = err("AT2", &text, inp);
        assert!(
            e.starts_with(at) && e.contains(says),
            "{text:?}\n  gave: {e}"
        );
    }
}

#[test]
fn bad_column_files_name_file_and_line() {
    let g = || Some(AccelerationUnit::G);
    let cases: Vec<(&str, RecordInput, &str, &str)> = vec![
        (
            "0.1\n0.2\n",
            input(None, Some(0.01), None),
            "bad.csv:1:",
            "units",
        ),
        ("0.1\n0.2\n", input(g(), None, None), "bad.csv:1:", "dt_s"),
        (
            "0 0.1\n0.01 0.2 0.3\n",
            input(g(), None, None),
            "bad.csv:2:",
            "3 columns",
        ),
        (
            "0 0.1 7\n0.01 0.2 0.3\n",
            input(g(), None, None),
            "bad.csv:1:",
            "found 3",
        ),
        (
            "0 0.1\n0.01 x\n",
            input(g(), None, None),
            "bad.csv:2:",
            "`x`",
        ),
        (
            "0.1\ninf\n",
            input(g(), Some(0.01), None),
            "bad.csv:2:",
            "`inf`",
        ),
        (
            "0 0.1\n0.01 0.2\n0.03 0.1\n",
            input(g(), None, None),
            "bad.csv:3:",
            "equal steps",
        ),
        (
            "0 0.1\n0 0.2\n",
            input(g(), None, None),
            "bad.csv:2:",
            "positive",
        ),
        (
            "0 0.1\ninf 0.2\n",
            input(g(), None, None),
            "bad.csv:2:",
            "`inf`",
        ),
        (
            "0 0.1\n0.01 0.2\n",
            input(g(), Some(0.02), None),
            "bad.csv:",
            "dt_s = 0.02",
        ),
        (
            "0 0.1\n10 0.2\n",
            input(g(), None, None),
            "bad.csv:2:",
            "plausible",
        ),
        (
            "0.1\n",
            input(g(), Some(0.01), None),
            "bad.csv:",
            "fewer than two",
        ),
    ];
    for (text, inp, at, says) in cases {
        let e = err("csv", text, inp);
        assert!(
            e.starts_with(at) && e.contains(says),
            "{text:?}\n  gave: {e}"
        );
    }
    // A time file that does not match the values names itself.
    let dir = tempfile::tempdir().unwrap();
    let t = write(dir.path(), "t.csv", "0\n0.01\n0.02\n");
    let v = write(dir.path(), "v.csv", "0.1\n0.2\n");
    let e = AccelerationRecord::read(&v, &input(g(), None, Some(t.clone())))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("2 values but 3 times") && e.contains("t.csv"),
        "{e}"
    );
    let uneven = write(dir.path(), "u.csv", "0\n0.01\n0.05\n");
    let v3 = write(dir.path(), "v3.csv", "0.1\n0.2\n0.3\n");
    let e = AccelerationRecord::read(&v3, &input(g(), None, Some(uneven)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("u.csv:3:") && e.contains("equal steps"), "{e}");
    // A two-column file does not take a time file too.
    let pairs = write(dir.path(), "p.csv", "0 0.1\n0.01 0.2\n");
    let e = AccelerationRecord::read(&pairs, &input(g(), None, Some(t)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("time column"), "{e}");
}

#[test]
fn a_column_file_longer_than_the_maximum_is_refused_at_its_line() {
    let text = "0\n".repeat(MAX_SAMPLES + 1);
    let e = err(
        "csv",
        &text,
        input(Some(AccelerationUnit::G), Some(0.01), None),
    );
    assert!(
        e.starts_with(&format!("bad.csv:{}:", MAX_SAMPLES + 1)) && e.contains("maximum"),
        "{e}"
    );
}

#[test]
fn durations_and_rests_that_overflow_are_refused_or_bounded() {
    let r = AccelerationRecord {
        source: "r.AT2".into(),
        dt: 0.01,
        values: vec![0.0, 1.0, -1.0, 0.5],
        ..Default::default()
    };
    // Any duration keeps at most the whole record, never overflowing.
    for d in [1e308, f64::INFINITY, f64::MAX] {
        assert_eq!(r.truncated(d).values.len(), 4);
    }
    assert_eq!(r.truncated(0.015).values.len(), 3);
    // A rest of 1e308 s between levels is refused, not allocated.
    for rest in [1e308, f64::INFINITY, 1e4] {
        let e = protocol(&[(Axis::X, r.clone())], &[1.0, 2.0], rest).unwrap_err();
        assert!(e.to_string().contains("rest_s"), "{e}");
    }
    assert_eq!(
        protocol(&[(Axis::X, r.clone())], &[1.0, 2.0], 0.02).unwrap()[0]
            .1
            .values
            .len(),
        12
    );
    // `scale` with a target PGA is an error, not a silent choice.
    let options = GroundMotionOptions {
        target_pga_g: Some(0.3),
        scale: 2.0,
        ..Default::default()
    };
    let e = GroundMotion::new(&[(Axis::X, r.clone())], options).unwrap_err();
    assert!(e.to_string().contains("keep one"), "{e}");
    // A time scale that makes the step non-finite.
    let options = GroundMotionOptions {
        time_scale: 1e308 * 1e10,
        ..Default::default()
    };
    assert!(GroundMotion::new(&[(Axis::X, r)], options).is_err());
}
