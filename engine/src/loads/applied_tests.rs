//! The `[ground_motion]` keys: a bad key gets the scene's file, line and field,
//! a bad record also its own file and line; what is applied is what the scene
//! asked for.

use crate::scene::{SceneError, parse};

use super::applied::build;

const BASE: &str = include_str!("../../../models/portal-frame.toml");
const ELC: &str = "../assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2";
const CLOUD: &str = "../assets/ground-motions/oq-vmtk-cloud";

fn scene(keys: &str) -> (String, Result<crate::scene::Scene, SceneError>) {
    let text = format!("{BASE}\n[ground_motion]\n{keys}\n");
    let s = parse(&text, "gm.toml");
    (text, s)
}

/// The located error of a scene refused at load or when its motion is built.
/// A scene's error: its field, line and reason.
struct Refusal {
    field: String,
    line: usize,
    reason: String,
}

fn refused(keys: &str) -> (String, Refusal) {
    let (text, s) = scene(keys);
    let e = match s {
        Err(e) => e,
        Ok(s) => match build(s.ground_motion.as_ref().unwrap()) {
            Err(e) => e,
            Ok(_) => panic!("accepted: {keys}"),
        },
    };
    match e.located() {
        Some(l) => (
            text,
            Refusal {
                field: l.field.clone(),
                line: l.line,
                reason: l.reason.clone(),
            },
        ),
        None => panic!("unexpected error {e}"),
    }
}

/// Line of `needle` in the `[ground_motion]` table (other tables have keys of
/// the same names).
fn line_of(text: &str, needle: &str) -> usize {
    let table = text.lines().position(|l| l == "[ground_motion]").unwrap();
    text.lines()
        .enumerate()
        .skip(table)
        .find(|(_, l)| l.starts_with(needle))
        .expect(needle)
        .0
        + 1
}

#[test]
fn bad_ground_motion_keys_are_located() {
    let cases = [
        (
            format!("x = \"{ELC}\"\nscale = 2.0\ntarget_pga_g = 0.3"),
            "scale",
            "keep one",
        ),
        (
            format!("x = \"{ELC}\"\ntarget_pga_g = 40"),
            "target_pga_g",
            "plausible 5 g",
        ),
        (
            format!("x = \"{ELC}\"\nduration_s = 5\nlevels_g = [0.5, 6.0]"),
            "levels_g[1]",
            "plausible",
        ),
        (
            format!("x = \"{ELC}\"\nunits = \"ft/s2\""),
            "units",
            "unknown unit",
        ),
        (format!("x = \"{ELC}\"\ndt_s = inf"), "dt_s", "between"),
        (format!("x = \"{ELC}\"\ndt_s = 0.0"), "dt_s", "between"),
        (
            format!("x = \"{CLOUD}/acc_1.csv\"\ndt_s = 0.005\nx_time = \"{CLOUD}/time_1.csv\""),
            "x_time",
            "keep one",
        ),
        (
            format!("x = \"{CLOUD}/acc_1.csv\"\ny_time = \"{CLOUD}/time_1.csv\""),
            "y_time",
            "no record `y`",
        ),
        (
            format!("x = \"{ELC}\"\nduration_s = 1e300"),
            "duration_s",
            "longer",
        ),
        (format!("x = \"{ELC}\"\nrest_s = 1e308"), "rest_s", "longer"),
        // Found while building the motion: the scene key and the record line.
        (
            format!("x = \"{ELC}\"\nscale = 100.0"),
            "scale",
            "peaks at 28.08",
        ),
        (
            format!("x = \"{ELC}\"\nunits = \"cm/s2\""),
            "units",
            "RSN6_IMPVALL.I_I-ELC180.AT2:3: the header states units of g",
        ),
        (
            format!("x = \"{CLOUD}/acc_1.csv\"\ndt_s = 0.005"),
            "x",
            "acc_1.csv:1:",
        ),
        (
            format!("x = \"{CLOUD}/acc_1.csv\"\nunits = \"g\""),
            "x",
            "dt_s",
        ),
        (
            format!(
                "x = \"{CLOUD}/acc_3.csv\"\nunits = \"cm/s2\"\ndt_s = 0.005\nduration_s = 0.001"
            ),
            "duration_s",
            "fewer than two",
        ),
        (
            format!("x = \"{ELC}\"\nduration_s = 10\nlevels_g = [0.5, 1.0]\nrest_s = 99000"),
            "rest_s",
            "samples",
        ),
    ];
    for (keys, field, says) in cases {
        let (text, e) = refused(&keys);
        let key = field.split('[').next().unwrap();
        assert_eq!(
            e.field,
            format!("ground_motion.{field}"),
            "{keys}: {}",
            e.reason
        );
        assert_eq!(e.line, line_of(&text, &format!("{key} =")), "{keys}");
        assert!(e.reason.contains(says), "{keys}\n  gave: {}", e.reason);
    }
}

#[test]
fn a_record_in_gal_read_as_g_is_caught() {
    // Record 3 of the cloud set peaks at 1.165 g; in cm/s2 it would read as 1142 g.
    let dir = tempfile::tempdir().unwrap();
    let src = std::path::Path::new(CLOUD).join("acc_3.csv");
    let gal: String = std::fs::read_to_string(src)
        .unwrap()
        .lines()
        .map(|l| format!("{:e}\n", l.parse::<f64>().unwrap() * 980.665))
        .collect();
    let path = dir.path().join("gal.txt");
    std::fs::write(&path, gal).unwrap();
    let keys = format!("x = \"{}\"\nunits = \"g\"\ndt_s = 0.005", path.display());
    let (_, e) = refused(&keys);
    assert_eq!(e.field, "ground_motion.x");
    assert!(
        e.reason.contains("1142.") && e.reason.contains("units"),
        "{}",
        e.reason
    );
    // Said in its units, it reads as the record it is.
    let keys = format!(
        "x = \"{}\"\nunits = \"cm/s2\"\ndt_s = 0.005",
        path.display()
    );
    let built = build(scene(&keys).1.unwrap().ground_motion.as_ref().unwrap()).unwrap();
    // The applied peak is the baseline-corrected one: within a fraction of a percent.
    assert!((built.applied.pga_g[0] / 1.16498 - 1.0).abs() < 2e-3);
    // A truly strong motion runs when the scene says so.
    let keys = format!("x = \"{ELC}\"\ntarget_pga_g = 6\nallow_implausible_pga = true");
    let built = build(scene(&keys).1.unwrap().ground_motion.as_ref().unwrap()).unwrap();
    assert!((built.applied.pga_g[0] / 6.0 - 1.0).abs() < 5e-3);
}

#[test]
fn the_applied_motion_is_what_the_scene_asked_for() {
    let keys = format!(
        "x = \"{CLOUD}/acc_8.csv\"\nx_time = \"{CLOUD}/time_8.csv\"\nunits = \"g\"\nscale = 0.5"
    );
    let built = build(scene(&keys).1.unwrap().ground_motion.as_ref().unwrap()).unwrap();
    let a = &built.applied;
    let x = a.components[0].as_ref().unwrap();
    assert_eq!(x.unit, "g");
    assert_eq!(x.format, "values, one per line, with a time file");
    assert!((x.dt - 0.005).abs() < 1e-12);
    assert!((x.record_pga_g - 0.71755).abs() < 1e-6);
    assert_eq!(a.scales, vec![0.5]);
    assert!((a.pga_g[0] / (0.5 * 0.71755) - 1.0).abs() < 2e-3);
    assert!(a.components[1].is_none() && a.pga_g[1] == 0.0);
    // A target PGA: the scale is what reaches it.
    let keys = format!("x = \"{ELC}\"\ntarget_pga_g = 0.4");
    let built = build(scene(&keys).1.unwrap().ground_motion.as_ref().unwrap()).unwrap();
    assert!((built.applied.scales[0] - 0.4 / 0.2807955).abs() < 1e-6);
    assert!((built.applied.pga_g[0] - 0.4).abs() < 2e-3);
    assert_eq!(
        built.applied.components[0].as_ref().unwrap().format,
        "PEER AT2 (NGA-West2 header)"
    );
    // A protocol: one scale per level.
    let keys = format!("x = \"{ELC}\"\nduration_s = 10\nlevels_g = [0.1, 0.2]");
    let built = build(scene(&keys).1.unwrap().ground_motion.as_ref().unwrap()).unwrap();
    let s = &built.applied.scales;
    assert_eq!(s.len(), 2);
    assert!((s[1] / s[0] - 2.0).abs() < 1e-12);
}
