//! Displacement-controlled pushover of an RC cantilever column against the
//! closed form of an elastic–perfectly-plastic column: the lateral capacity is
//! the section's plastic moment over the lever arm, `M_p / a`. The push is
//! quasi-static (kinetic energy a small share of the work put in), its base
//! shear (the foundation's reaction) equals the load applied, it reaches the
//! target drift, and the curve's table, CSV and PNG are written.

use std::sync::{Arc, Mutex};

use crate::common::build;
use engine::pipeline::{Stage, StageError, StepContext};
use engine::record::{EndReason, RunStatus};
use engine::scene;
use engine::study::C30;

/// Column height \[m\], blocks, and the section (500 × 500, 8 bars of 22 mm,
/// steel without hardening: elastic–perfectly plastic).
const L: f64 = 3.0;
const N: usize = 4;
const B: f64 = 0.5;
const H: f64 = 0.5;
const FC: f64 = 20.1e6;
const FY: f64 = 335e6;
const TARGET: f64 = 0.03;

fn scene_text(extra: &str) -> String {
    format!(
        r#"
[scene]
name = "pushover column"
end_time_s = 1.0
output_interval_s = 0.1

[effects]
gravity = false
spring_failure = true
damping = {{ mass_proportional_per_s = 5.0 }}

[frame]
division = "beam-column-joint"
storeys_m = [{L}]
blocks_per_column = {N}
column_section = "column"

{C30}
[materials.steel.EPP]
fy_mpa = 335
es_mpa = 200000
hardening = 0.0

[sections.column]
b_mm = 500
h_mm = 500
cover_mm = 30
concrete = "C30"
steel = "EPP"
bars = {{ layout = "perimeter", count = 8, diameter_mm = 22 }}
stirrups = {{ diameter_mm = 8, legs = 2, spacing_mm = 100 }}

{extra}
"#
    )
}

const PUSH: &str = "[pushover]\ndirection = \"x\"\ncontrol = \"roof\"\ntarget_drift = 0.03\n";

/// Full plastic moment of a rectangular section under the axial compression
/// `n` \[N\]: concrete at `f_c` over the compression depth `c`, every bar at
/// `±f_y`, `c` from equilibrium (a bar at the neutral axis carries what
/// balances) \[N m\]. `bars`: (depth from the compressed face \[m\], area
/// \[m²\]).
fn plastic_moment(bars: &[(f64, f64)], n: f64) -> f64 {
    let axial = |c: f64| -> f64 {
        FC * B * c
            + bars
                .iter()
                .map(|&(d, a)| {
                    if d < c {
                        a * FY
                    } else if d > c {
                        -a * FY
                    } else {
                        0.0
                    }
                })
                .sum::<f64>()
    };
    let (mut lo, mut hi) = (0.0, H);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if axial(m) < n { lo = m } else { hi = m }
    }
    let c = hi;
    // Bars at the neutral axis carry the balance, shared by area.
    let at_axis: f64 = bars
        .iter()
        .filter(|b| (b.0 - c).abs() < 1e-6)
        .map(|b| b.1)
        .sum();
    let rest = FC * B * c
        + bars
            .iter()
            .filter(|b| (b.0 - c).abs() >= 1e-6)
            .map(|&(d, a)| if d < c { a * FY } else { -a * FY })
            .sum::<f64>();
    let stress_at_axis = if at_axis > 0.0 {
        (n - rest) / at_axis
    } else {
        0.0
    };
    let mid = H / 2.0;
    FC * B * c * (mid - c / 2.0)
        + bars
            .iter()
            .map(|&(d, a)| {
                let s = if (d - c).abs() < 1e-6 {
                    stress_at_axis
                } else if d < c {
                    FY
                } else {
                    -FY
                };
                s * a * (mid - d)
            })
            .sum::<f64>()
}

#[test]
fn pushover_capacity_matches_the_plastic_moment_over_the_lever_arm() {
    // 8 perimeter bars: 3 on each face, 2 at mid-depth; 30 mm cover, 8 mm stirrups.
    let a_bar = std::f64::consts::PI * 0.011f64.powi(2);
    let d1 = 0.030 + 0.008 + 0.011;
    let bars = [
        (d1, 3.0 * a_bar),
        (H / 2.0, 2.0 * a_bar),
        (H - d1, 3.0 * a_bar),
    ];
    let mp = plastic_moment(&bars, 0.0);
    // The load acts at the top block's centre; the base interface is at z = 0.
    let arm = L - L / N as f64 / 2.0;
    let closed = mp / arm;

    let mut sim = build(&scene_text(PUSH));
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    assert_eq!(summary.status, RunStatus::Completed, "{summary:?}");
    let curve = sim.capacity().expect("a pushover fills a capacity curve");
    let k = curve.key_points().expect("a peak");
    println!("{}", curve.table(12));
    println!(
        "M_p {:.1} kN m, M_p / a {:.1} kN, peak base shear {:.1} kN ({:+.1} %), energy error {:.2e}",
        mp / 1e3,
        closed / 1e3,
        k.peak_shear / 1e3,
        100.0 * (k.peak_shear / closed - 1.0),
        summary.energy_error
    );
    assert!(
        (k.peak_shear / closed - 1.0).abs() < 0.10,
        "peak {} against M_p / a = {closed}",
        k.peak_shear
    );
    // Quasi-static: little kinetic energy, and the foundations' reaction on
    // average the load (it spikes where springs crack).
    assert!(k.kinetic_ratio < 0.05, "kinetic / work {}", k.kinetic_ratio);
    let late: Vec<_> = curve
        .points
        .iter()
        .filter(|p| p.drift > 0.1 * TARGET)
        .collect();
    let mean = |f: &dyn Fn(&engine::pushover::CapacityPoint) -> f64| {
        late.iter().map(|p| f(p)).sum::<f64>() / late.len() as f64
    };
    let (shear, reaction) = (mean(&|p| p.base_shear), mean(&|p| p.reaction));
    println!(
        "mean base shear {:.1} kN, mean reaction {:.1} kN",
        shear / 1e3,
        reaction / 1e3
    );
    assert!(
        (reaction / shear - 1.0).abs() < 0.05,
        "{reaction} against {shear}"
    );
    // Past yield, and to the target.
    assert!(k.yield_displacement < k.peak_displacement, "{k:?}");
    let last = curve.points.last().unwrap();
    assert!((last.drift / TARGET - 1.0).abs() < 0.01, "{last:?}");
    assert!(
        summary.energy_error.abs() < 0.05,
        "{}",
        summary.energy_error
    );
    // The figures go into the run's summary.
    let metric = |name: &str| {
        summary
            .metrics
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
            .unwrap_or_else(|| panic!("no {name} in {:?}", summary.metrics))
    };
    assert_eq!(metric("pushover_peak_base_shear_n"), k.peak_shear);

    // CSV and PNG.
    let dir = tempfile::tempdir().unwrap();
    let csv = curve.csv();
    assert_eq!(csv.lines().count(), curve.points.len() + 1);
    let png = dir.path().join("capacity.png");
    engine::pushover::draw(&curve, &png, "pushover").unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 5000);
}

/// The foundations' upward reaction at the first step of the push.
struct ReactionAtPush(Arc<Mutex<Option<f64>>>);

impl Stage for ReactionAtPush {
    fn name(&self) -> &'static str {
        "reaction probe"
    }

    fn run(&mut self, w: &mut StepContext<'_>) -> Result<(), StageError> {
        let mut seen = self.0.lock().unwrap();
        if w.staging.current == 1 && seen.is_none() {
            let b = &w.bodies.blocks;
            let down: f64 = (0..b.len())
                .filter(|&i| b.kinematic[i])
                .map(|i| b.force[i].z)
                .sum();
            *seen = Some(-down);
        }
        Ok(())
    }
}

#[test]
fn a_push_staged_after_gravity_starts_from_the_loaded_column() {
    const AXIAL: f64 = 400e3;
    let stages = format!(
        r#"{PUSH}
[[loads]]
name = "axial"
select = {{ kind = "column", end = "top" }}
force_kn = [0, 0, {axial}]

[[stages]]
name = "gravity"
gravity = 1.0
loads = ["axial"]
ramp_s = 0.2
damping_per_s = 40.0
duration_s = 1.0
end = {{ kinetic_fraction = 1e-5 }}

[[stages]]
name = "push"
pushover = true
duration_s = 1.0
"#,
        axial = -AXIAL / 1e3
    );
    let text = scene_text(&stages)
        .replace("gravity = false", "gravity = true")
        .replace("end_time_s = 1.0", "end_time_s = 3.0");
    let mut sim = build(&text);
    let weight: f64 = {
        let b = &sim.world.bodies.blocks;
        (0..b.len())
            .filter(|&i| !b.kinematic[i])
            .map(|i| b.mass[i] * scene::G)
            .sum()
    };
    let reaction = Arc::new(Mutex::new(None));
    sim.insert_stage(Box::new(ReactionAtPush(reaction.clone())), true);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    assert_eq!(summary.status, RunStatus::Completed, "{summary:?}");
    let stages = sim.load_stages().to_vec();
    println!("{stages:?}");
    assert_eq!(stages.len(), 2);
    assert_eq!(stages[0].reason, EndReason::Kinetic, "{stages:?}");
    assert_eq!(stages[1].reason, EndReason::Duration, "{stages:?}");
    assert!((stages[1].end - stages[1].start - 1.0).abs() < 1e-3);

    // The push starts from the settled column: the foundations carry the
    // weight and the axial load, and there is no lateral load yet.
    let reaction = reaction.lock().unwrap().expect("the push stage ran");
    println!(
        "vertical reaction at the push {:.2} kN, weight + axial load {:.2} kN",
        reaction / 1e3,
        (weight + AXIAL) / 1e3
    );
    assert!((reaction / (weight + AXIAL) - 1.0).abs() < 0.01);
    let curve = sim.capacity().expect("a capacity curve");
    let k = curve.key_points().expect("a peak");
    let first = curve.points[0];
    println!("first point {first:?}");
    assert!(first.base_shear.abs() < 0.01 * k.peak_shear, "{first:?}");
    assert!(first.displacement.abs() < 1e-6, "{first:?}");
    let last = curve.points.last().unwrap();
    assert!((last.drift / TARGET - 1.0).abs() < 0.01, "{last:?}");

    // The capacity is that of the section under its axial load, less the
    // load's moment on the displaced top (P-delta).
    let a_bar = std::f64::consts::PI * 0.011f64.powi(2);
    let d1 = 0.030 + 0.008 + 0.011;
    let bars = [
        (d1, 3.0 * a_bar),
        (H / 2.0, 2.0 * a_bar),
        (H - d1, 3.0 * a_bar),
    ];
    let arm = L - L / N as f64 / 2.0;
    let mp = plastic_moment(&bars, AXIAL + weight);
    let closed = (mp - (AXIAL + weight / 2.0) * k.peak_displacement) / arm;
    let bare = plastic_moment(&bars, 0.0) / arm;
    println!(
        "M_p(N) {:.1} kN m, closed form {:.1} kN (without the axial load {:.1} kN), peak {:.1} kN \
         ({:+.1} %)",
        mp / 1e3,
        closed / 1e3,
        bare / 1e3,
        k.peak_shear / 1e3,
        100.0 * (k.peak_shear / closed - 1.0)
    );
    assert!(
        (k.peak_shear / closed - 1.0).abs() < 0.05,
        "peak {} against {closed}",
        k.peak_shear
    );
}

#[test]
fn bad_pushover_keys_are_located() {
    let cases = [
        (
            "direction = \"z\"",
            "pushover.direction",
            "unknown direction",
        ),
        ("control = \"top\"", "pushover.control", "unknown control"),
        (
            "control_block = 1\ncontrol = \"roof\"",
            "pushover.control_block",
            "not both",
        ),
        (
            "pattern = \"parabolic\"",
            "pushover.pattern",
            "unknown pattern",
        ),
        (
            "pattern_per_storey = [1, 2]",
            "pushover.pattern_per_storey",
            "one per storey",
        ),
        (
            "pattern_per_storey = [-1]",
            "pushover.pattern_per_storey[0]",
            "zero or positive",
        ),
        (
            "pattern_per_storey = [0]",
            "pushover.pattern_per_storey",
            "every weight is zero",
        ),
        ("control_block = 0", "pushover", "not a block that moves"),
    ];
    for (keys, field, reason) in cases {
        let extra = format!("[pushover]\ntarget_drift = 0.03\n{keys}\n");
        let text = scene_text(&extra);
        let err = match scene::parse(&text, "po.toml") {
            Err(e) => e,
            Ok(s) => {
                match engine::pipeline::Simulation::new(&s, engine::model::Model::from_scene(&s)) {
                    Err(e) => e,
                    Ok(_) => panic!("accepted {keys}"),
                }
            }
        };
        let l = err.located().unwrap_or_else(|| panic!("{err}"));
        let key = field.rsplit('.').next().unwrap().split('[').next().unwrap();
        let line = if field == "pushover" {
            text.lines().position(|l| l == "[pushover]").unwrap() + 1
        } else {
            text.lines().position(|l| l.starts_with(key)).unwrap() + 1
        };
        assert_eq!(l.file, "po.toml");
        assert_eq!(l.field, field, "{err}");
        assert_eq!(l.line, line, "{err}");
        assert!(l.reason.contains(reason), "{err}");
    }
    for (keys, reason) in [
        ("target_drift = 0.9", "at most"),
        ("target_drift = -0.1", "positive"),
    ] {
        let text = scene_text(&format!("[pushover]\n{keys}\n"));
        let err = scene::parse(&text, "po.toml").unwrap_err();
        let l = err.located().unwrap();
        assert_eq!(l.field, "pushover.target_drift");
        assert!(l.reason.contains(reason), "{err}");
    }
}
