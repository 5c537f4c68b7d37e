//! Each class of absurd number gets an error naming its file, line and field.

use super::super::{SceneError, parse};

const GOOD: &str = include_str!("../../../models/portal-frame.toml");

fn err(text: &str) -> super::super::error::Located {
    match parse(text, "bad.toml") {
        Err(SceneError::Invalid(l)) => *l,
        Err(e) => panic!("unexpected error kind: {e}"),
        Ok(_) => panic!("accepted a bad scene"),
    }
}

/// `text` with `from` replaced (which must occur), and the line of `to` in it.
fn edit(from: &str, to: &str) -> (String, usize) {
    assert!(GOOD.contains(from), "{from}");
    let text = GOOD.replacen(from, to, 1);
    let last = to.lines().last().unwrap();
    let line = text.lines().position(|l| l.contains(last)).unwrap() + 1;
    (text, line)
}

/// The edited scene is refused at the edited line, naming `field`, with a
/// reason containing `reason`.
fn refused(from: &str, to: &str, field: &str, reason: &str) {
    let (text, line) = edit(from, to);
    let e = err(&text);
    assert_eq!(e.field, field, "{}", e.reason);
    assert_eq!(e.line, line, "{field}: {}", e.reason);
    assert!(e.reason.contains(reason), "{field}: {}", e.reason);
    let shown = parse(&text, "bad.toml").unwrap_err().to_string();
    assert!(
        shown.starts_with(&format!("bad.toml:{line}:")) && shown.contains(field),
        "{shown}"
    );
}

fn appended(extra: &str) -> (String, usize) {
    let text = format!("{GOOD}\n{extra}");
    let first = extra.lines().next().unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let line = lines.iter().rposition(|l| *l == first).unwrap() + 1;
    (text, line)
}

#[test]
fn huge_cohesion_and_friction_are_refused() {
    refused(
        "density_kg_m3 = 2500",
        "density_kg_m3 = 2500\ncohesion_mpa = 1e308",
        "materials.concrete.C30.cohesion_mpa",
        "outside the plausible range",
    );
    refused(
        "density_kg_m3 = 2500",
        "density_kg_m3 = 2500\nfriction = 1e308",
        "materials.concrete.C30.friction",
        "[0, 2]",
    );
    refused(
        "density_kg_m3 = 2500",
        "density_kg_m3 = 2500\ncohesion_mpa = nan",
        "materials.concrete.C30.cohesion_mpa",
        "finite",
    );
    let (text, line) = appended("[contact]\nfriction = 1e308\n");
    let e = err(&text);
    assert_eq!((e.field.as_str(), e.line), ("contact.friction", line + 1));
}

#[test]
fn moduli_far_above_any_material_are_refused() {
    refused(
        "ec_mpa = 30000",
        "ec_mpa = 3e10",
        "materials.concrete.C30.ec_mpa",
        "above the plausible maximum of 200000 MPa",
    );
    refused(
        "es_mpa = 200000",
        "es_mpa = 2e11",
        "materials.steel.HRB335.es_mpa",
        "MPa",
    );
}

#[test]
fn bar_counts_that_would_overflow_are_refused() {
    refused(
        "count = 8, diameter_mm = 20",
        "count = 4294967294, diameter_mm = 20",
        "sections.column.bars.count",
        "at most 1000",
    );
    refused(
        "top = 3, bottom = 3",
        "top = 4294967295, bottom = 3",
        "sections.beam.bars.top",
        "at most 1000",
    );
    refused(
        "legs = 2, spacing_mm = 100",
        "legs = 4294967295, spacing_mm = 100",
        "sections.column.stirrups.legs",
        "at most 32",
    );
}

#[test]
fn nan_or_misshapen_bar_positions_are_refused() {
    let bars = "bars = { layout = \"perimeter\", count = 8, diameter_mm = 20 }";
    refused(
        bars,
        "bars = { layout = \"explicit\", diameter_mm = 20, positions_mm = [[100, 100], [nan, 0]] }",
        "sections.column.bars.positions_mm[1]",
        "finite",
    );
    refused(
        bars,
        "bars = { layout = \"explicit\", diameter_mm = 20, positions_mm = [[100, 100, 5]] }",
        "sections.column.bars.positions_mm[0]",
        "2 components",
    );
    refused(
        "diameter_mm = 8, legs = 2, spacing_mm = 100",
        "diameter_mm = 800, legs = 2, spacing_mm = 100",
        "sections.column.stirrups.diameter_mm",
        "mm",
    );
}

#[test]
fn impulse_velocities_must_be_finite_three_vectors() {
    let event = |v: &str| {
        format!(
            "[[events]]\nat_s = 0.1\naction = \"impulse\"\nvelocity_m_s = {v}\nselect = {{ kind = \"beam\" }}\n"
        )
    };
    for (v, reason) in [
        ("[nan, 0, 0]", "finite"),
        ("[0, inf, 0]", "finite"),
        ("[1e308, 0, 0]", "plausible range"),
        ("[1, 2, 3, 4]", "3 components, got 4"),
    ] {
        let (text, line) = appended(&event(v));
        let e = err(&text);
        assert_eq!(e.field, "events[0].velocity_m_s", "{v}");
        assert_eq!(e.line, line + 3, "{v}");
        assert!(e.reason.contains(reason), "{v}: {}", e.reason);
    }
}

#[test]
fn forces_must_be_bounded_three_vectors() {
    let load = |f: &str| format!("[[loads]]\nselect = {{ kind = \"joint\" }}\nforce_kn = {f}\n");
    for (f, reason) in [
        ("[1e300, 0, 0]", "plausible range"),
        ("[0, 0, -10, 5]", "3 components, got 4"),
    ] {
        let (text, line) = appended(&load(f));
        let e = err(&text);
        assert_eq!((e.field.as_str(), e.line), ("loads[0].force_kn", line + 2));
        assert!(e.reason.contains(reason), "{f}: {}", e.reason);
    }
    let (text, _) = appended("[[loads]]\nselect = { grid = [0, 0, 1] }\nforce_kn = [0, 0, -1]\n");
    assert_eq!(err(&text).field, "loads[0].select.grid");
}

#[test]
fn damping_and_floor_numbers_are_bounded() {
    refused(
        "mass_proportional_per_s = 0.5",
        "mass_proportional_per_s = 1e9",
        "effects.damping.mass_proportional_per_s",
        "1/s",
    );
    refused(
        "damping_per_s = 20.0",
        "damping_per_s = 1e12",
        "settling.damping_per_s",
        "1/s",
    );
    refused(
        "slab_thickness_mm = 120",
        "slab_thickness_mm = 1e30",
        "frame.slab_thickness_mm",
        "mm",
    );
    refused(
        "floor_extra_mass_kg_m2 = 200",
        "floor_extra_mass_kg_m2 = 2e9",
        "frame.floor_extra_mass_kg_m2",
        "kg/m²",
    );
}

#[test]
fn contact_law_numbers_are_bounded() {
    for (k, v) in [
        ("v_ref_m_s", "1e9"),
        ("exponent", "1e9"),
        ("max_iterations", "4294967295"),
        ("sleep_speed_m_s", "5.0"),
        ("sleep_time_s", "1e6"),
    ] {
        let (text, line) = appended(&format!("[contact]\n{k} = {v}\n"));
        let e = err(&text);
        assert_eq!(e.field, format!("contact.{k}"));
        assert_eq!(e.line, line + 1);
    }
}

/// The ranges are wide enough for every bundled scene.
#[test]
fn bundled_scenes_are_within_range() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    for f in std::fs::read_dir(dir).unwrap() {
        let path = f.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            super::super::load(&path).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

/// The sleep rule's speed must be positive and its time not negative; valid
/// values reach the contact stage's parameters.
#[test]
fn sleep_settings_are_checked_and_taken() {
    for (k, v) in [
        ("sleep_speed_m_s", "0.0"),
        ("sleep_speed_m_s", "-0.1"),
        ("sleep_time_s", "-1.0"),
    ] {
        let (text, line) = appended(&format!("[contact]\n{k} = {v}\n"));
        let e = err(&text);
        assert_eq!(
            (e.field.clone(), e.line),
            (format!("contact.{k}"), line + 1)
        );
    }
    let (text, _) =
        appended("[contact]\nsleep = false\nsleep_speed_m_s = 0.05\nsleep_time_s = 0.5\n");
    let scene = parse(&text, "good.toml").unwrap();
    let p = crate::pipeline::stages::contacts::params(&scene.contact);
    assert_eq!((p.sleep, p.sleep_speed, p.sleep_time), (false, 0.05, 0.5));
    let p = crate::pipeline::stages::contacts::params(&parse(GOOD, "good.toml").unwrap().contact);
    let d = crate::contact::ContactParams::default();
    assert_eq!(
        (p.sleep, p.sleep_speed, p.sleep_time),
        (d.sleep, d.sleep_speed, d.sleep_time)
    );
}
