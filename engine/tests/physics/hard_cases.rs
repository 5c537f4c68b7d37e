//! Hard cases that must stay numerically stable (docs/validation.md, "Hard-case stability suite"):
//! each asserts that the state stays finite, that the energy never rises above
//! what was put in, and the physical outcome.

use crate::common;
use crate::loose;
use std::sync::atomic::AtomicBool;

use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;

use crate::common::MATERIALS;
use crate::loose::{Loose, block};
use engine::model::Model;
use engine::pipeline::{MIN_CRITICAL_STEP, Simulation};
use engine::record::{Energies, Event, Frame, FrameSink, RunStatus, RunSummary, SinkError};
use engine::scene::{self, G};

// ---------------------------------------------------------------- loose blocks
//
// Scenes of loose cuboids run by the production step (`loose`). Against the
// loop of the pipeline's stages these cases once had to themselves, the scene
// gives the contact stage its default sweep budget (`max_iterations = 50`,
// was 32) and orientations pass through degrees: results move at rounding
// level, the assertions are unchanged.

/// A 0.5 m cube at 50 m/s onto the ground: no tunnelling, it leaves at e(50)·50.
#[test]
fn impact_at_50_m_per_s_rebounds_at_e_and_does_not_tunnel() {
    let cube = block([0.0, 0.0, 0.3], [0.25, 0.25, 0.25]).moving(Vector3::new(0.0, 0.0, -50.0));
    let mut s = Loose::new(&[cube], true, 1e-3);
    let params = s.params();
    let e0 = s.energy();
    let mut after = None;
    for _ in 0..200 {
        s.step();
        assert!(s.lowest(0) > -0.25 * 0.25, "tunnelled: {}", s.lowest(0));
        assert!(s.energy() <= s.ceiling(e0), "energy rose");
        let vz = s.w().bodies.blocks.velocity[0].z;
        if after.is_none() && vz > 0.0 {
            after = Some(vz);
        }
    }
    let up = after.expect("it bounced");
    let e = params.restitution.coefficient(50.0);
    println!(
        "50 m/s impact: leaves at {up:.3} m/s, e(50)·50 = {:.3}",
        e * 50.0
    );
    assert!((up - e * 50.0).abs() < 0.05 * e * 50.0, "{up}");
    assert!(
        s.w().bodies.blocks.angular_velocity[0].norm() < 1e-6,
        "flat: no spin"
    );
}

/// A 3.3 × 3.3 × 0.2 m slab dropped flat on four fixed posts lands on its four
/// corners at once: it must not spin up, and it comes to rest on them.
#[test]
fn slab_landing_flat_on_four_corners_does_not_spin() {
    let mut blocks: Vec<_> = [(-1.5, -1.5), (1.5, -1.5), (1.5, 1.5), (-1.5, 1.5)]
        .into_iter()
        .map(|(x, y)| block([x, y, 0.5], [0.15, 0.15, 0.5]).fixed())
        .collect();
    let slab = blocks.len();
    blocks.push(block([0.0, 0.0, 1.0 + 0.1 + 0.5], [1.65, 1.65, 0.1]));
    let mut s = Loose::new(&blocks, true, 1e-3);
    let e0 = s.energy();
    let mut max_spin: f64 = 0.0;
    for _ in 0..2000 {
        s.step();
        max_spin = max_spin.max(s.w().bodies.blocks.angular_velocity[slab].norm());
        assert!(s.energy() <= s.ceiling(e0));
    }
    let b = &s.w().bodies.blocks;
    println!("slab on four posts: largest spin {max_spin:.2e} rad/s");
    // Corner speed from spin below 1e-4 of the 3.1 m/s impact speed.
    assert!(max_spin < 1e-4 * 3.1 / 2.3, "spin {max_spin}");
    assert!(b.position[slab].xy().norm() < 1e-5);
    assert!((s.lowest(slab) - 1.0).abs() < 1e-3, "rests on the posts");
    assert!(s.w().kinetic_energy() < 1e-3 * (e0 - s.energy()));
}

/// Twenty blocks stacked on the ground, alternately offset by 2 cm, rest for
/// 5 s with less than 1 mm drift.
#[test]
fn stack_of_20_rests_without_drift() {
    let h = [0.4, 0.3, 0.25];
    let stack: Vec<_> = (0..20)
        .map(|k| {
            let dx = if k % 2 == 0 { 0.02 } else { -0.02 };
            block([dx, 0.0, h[2] * (2 * k + 1) as f64], h)
        })
        .collect();
    let mut s = Loose::new(&stack, true, 1e-3);
    let start = s.w().bodies.blocks.position.clone();
    let e0 = s.energy();
    for _ in 0..5000 {
        s.step();
        assert!(s.energy() <= s.ceiling(e0));
    }
    let drift = s
        .w()
        .bodies
        .blocks
        .position
        .iter()
        .zip(&start)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    println!("stack of 20: largest drift {drift:.2e} m");
    assert!(drift < 1e-3, "drift {drift}");
    for i in 0..20 {
        assert!(s.w().bodies.blocks.angular_velocity[i].norm() < 1e-4);
    }
}

/// A block spinning at 100 rad/s in free flight, about an axis near its
/// intermediate principal axis (the unstable one, which tumbles) and near its
/// major axis (stable): the world angular momentum is conserved, the
/// rotational energy stays bounded, and the stable spin stays near its axis.
#[test]
fn block_spinning_at_100_rad_per_s_keeps_momentum_and_energy() {
    for (label, axis) in [
        ("intermediate", Vector3::new(0.02, 1.0, 0.01)),
        ("major", Vector3::new(0.02, 0.01, 1.0)),
    ] {
        let omega = axis.normalize() * 100.0;
        let spinner = block([0.0, 0.0, 10.0], [0.6, 0.35, 0.15]).spinning(omega);
        let mut s = Loose::new(&[spinner], false, 1e-3);
        let b = &s.w().bodies.blocks;
        let l0 = b.angular_momentum[0];
        assert!(
            (l0 - Vector3::from_fn(|r, _| b.inertia[0][r] * omega[r])).norm() < 1e-12 * l0.norm()
        );
        let e0 = s.w().kinetic_energy();
        let (mut lo, mut hi) = (e0, e0);
        for _ in 0..20_000 {
            s.step();
            let e = s.w().kinetic_energy();
            lo = lo.min(e);
            hi = hi.max(e);
        }
        let b = &s.w().bodies.blocks;
        let dl = (b.angular_momentum[0] - l0).norm() / l0.norm();
        println!(
            "spin about the {label} axis: energy within [{:+.2e}, {:+.2e}] of the start, |ΔL|/L = {dl:.1e}",
            lo / e0 - 1.0,
            hi / e0 - 1.0
        );
        assert!(dl < 1e-12, "angular momentum changed by {dl}");
        assert!(
            hi < 1.01 * e0 && lo > 0.99 * e0,
            "energy [{lo}, {hi}] vs {e0}"
        );
        if label == "major" {
            let body_axis = b.rotation[0].column(2).into_owned();
            let cos = body_axis.dot(&l0.normalize()).abs();
            assert!(cos > 0.99, "stable spin left its axis: cos {cos}");
        }
    }
}

/// A beam standing on one edge (rotated 45° about its axis) is dropped onto a
/// fixed one turned the same way, its axis 0.001 rad off parallel: a
/// near-parallel edge–edge contact. It must neither pass through nor gain
/// energy, and it comes off the edge and to rest on the ground.
#[test]
fn near_parallel_edge_edge_contact_stays_stable() {
    let h = [1.5, 0.15, 0.15];
    let r = 0.15 * 2f64.sqrt();
    let quarter = std::f64::consts::FRAC_PI_4;
    let low = block([0.0, 0.0, r], h)
        .fixed()
        .turned(UnitQuaternion::from_euler_angles(quarter, 0.0, 0.0));
    let upper = block([0.0, 0.003, 3.0 * r + 0.05], h)
        .turned(UnitQuaternion::from_euler_angles(quarter, 0.0, 1e-3));
    let up = 1;
    let mut s = Loose::new(&[low, upper], true, 1e-3);
    let e0 = s.energy();
    for _ in 0..4000 {
        s.step();
        assert!(
            s.energy() <= s.ceiling(e0),
            "energy rose at {}",
            s.w().clock.time
        );
        assert!(s.lowest(up) > -2e-3, "through the ground");
    }
    let pen = s.w().contact.totals.max_penetration;
    println!(
        "edge on edge: deepest penetration {pen:.2e} m, at rest {:.2e} J, beam at z {:.3}",
        s.w().kinetic_energy(),
        s.w().bodies.blocks.position[up].z
    );
    assert!(pen < 0.01, "penetration {pen}");
    // At rest but for velocity Verlet's ½gΔt offset.
    assert!(s.w().kinetic_energy() < s.ceiling(0.0), "at rest");
    // Off the fixed beam's edge, lying on the ground beside it.
    assert!(s.lowest(up) < 0.01, "still on the edge");
}

/// A thousand blocks dropped in a loose heap settle to rest: the kinetic
/// energy dies away, nothing sinks into the ground, no energy is created.
#[test]
fn debris_pile_of_1000_blocks_settles_to_rest() {
    // Two layers of 23 × 22 blocks, tilted up to 0.25 rad (14.3°) and turned
    // at random, 0.6 m apart in plan and 0.45 m in height, from the scene's
    // seeded pile generator: none overlap at the start.
    let pile = "[[cuboids.pile]]\ncount = 1000\nsize_m = [0.4, 0.3, 0.2]\nspacing_m = 0.6\n\
                layers = 2\nbottom_m = 0.25\nlayer_height_m = 0.45\ntilt_deg = 14.3\n\
                yaw_deg = 180.0\njitter_m = 0.02\nseed = 11\n";
    let mut s = Loose::from_text(&loose::scene_text(pile, true, 1e-3, ""));
    assert_eq!(s.w().bodies.blocks.len(), 1000);
    let e0 = s.energy();
    let mut peak_ke: f64 = 0.0;
    let mut steps = 0;
    while steps < 3000 {
        s.step();
        steps += 1;
        let ke = s.w().kinetic_energy();
        peak_ke = peak_ke.max(ke);
        assert!(
            s.energy() <= s.ceiling(e0),
            "energy rose at {}",
            s.w().clock.time
        );
        if steps > 100 && ke < 1e-3 * peak_ke {
            break;
        }
    }
    let ke = s.w().kinetic_energy();
    let sunk = (0..s.w().bodies.blocks.len())
        .map(|i| s.lowest(i))
        .fold(f64::INFINITY, f64::min);
    println!(
        "1000-block pile: rest after {:.2} s, kinetic {ke:.2e} J of peak {peak_ke:.2e} J, lowest point {sunk:.2e} m",
        s.w().clock.time
    );
    assert!(ke <= 1e-3 * peak_ke, "still moving: {ke} of {peak_ke}");
    assert!(sunk > -5e-3, "sank into the ground: {sunk}");
}

// ------------------------------------------------------------- bonded frames

fn cantilever(extra: &str, gravity: bool, safety: f64) -> String {
    format!(
        r#"
[scene]
name = "hard case"
end_time_s = 0.5
output_interval_s = 0.05

[effects]
gravity = {gravity}
spring_failure = false

[time_step]
safety_factor = {safety}

[settling]
duration_s = 1.0
ramp_s = 0.4
damping_per_s = 40.0

[frame]
division = "beam-column-joint"
storeys_m = [4.0]
blocks_per_column = 4
column_section = "column"

{extra}
{MATERIALS}
"#
    )
}

/// A bonded body that never separates still meets the ground: the cantilever,
/// foundation freed and all lifted 2 m, falls as one piece with every spring
/// intact and must land and stay on the ground, not sink through it.
#[test]
fn bonded_body_falling_whole_lands_on_the_ground() {
    let text = cantilever("", true, 0.5)
        .replace(
            "spring_failure = false",
            "spring_failure = false\ncontacts = true",
        )
        .replace(
            "[settling]\nduration_s = 1.0\nramp_s = 0.4\ndamping_per_s = 40.0\n",
            "",
        )
        .replace("end_time_s = 0.5", "end_time_s = 1.5");
    let scene = scene::parse(&text, "falling.toml").unwrap();
    let mut model = Model::from_scene(&scene);
    let b = &mut model.blocks;
    for i in 0..b.len() {
        b.position[i].z += 2.0;
        if b.kinematic[i] {
            b.kinematic[i] = false;
            b.inv_mass[i] = 1.0 / b.mass[i];
            b.inv_inertia[i] = b.inertia[i].map(|v| 1.0 / v);
        }
    }
    let mut sim = Simulation::new(&scene, model).unwrap();
    let summary = sim.run(&mut Vec::new(), &AtomicBool::new(false), &mut |_| {});
    assert_eq!(summary.status, RunStatus::Completed);
    assert_eq!(summary.separations, 0);
    let w = &sim.world;
    let sunk = (0..w.bodies.blocks.len())
        .map(|i| loose::lowest(w, i))
        .fold(f64::MAX, f64::min);
    println!(
        "bonded body dropped 2 m: lowest point {sunk:.4} m, KE {:.2e} J, balance error {:.2e}",
        w.kinetic_energy(),
        summary.energy_error
    );
    assert!(sunk > -0.02, "sank into the ground: {sunk} m");
    assert!(summary.energy_error < 0.05, "{}", summary.energy_error);
}

/// A run that blows up is stopped while its numbers are still finite: a block
/// kicked to 20 km/s stops the run at that instant with a message naming it.
#[test]
fn a_block_at_an_unphysical_speed_stops_the_run_naming_it() {
    let kick = "[[events]]\nat_s = 0.1\naction = \"impulse\"\nvelocity_m_s = [20000.0, 0.0, 0.0]\nselect = { kind = \"column\" }\n";
    let scene = scene::parse(&cantilever(kick, false, 0.5), "kick.toml").unwrap();
    let mut sim = Simulation::new(&scene, Model::from_scene(&scene)).unwrap();
    let summary = sim.run(&mut Vec::new(), &AtomicBool::new(false), &mut |_| {});
    let RunStatus::NonFinite { message } = &summary.status else {
        panic!("{:?}", summary.status);
    };
    assert!(
        message.contains("diverged") && message.contains("t = 0.1") && message.contains("column"),
        "{message}"
    );
    assert!(
        sim.world.clock.time < 0.11,
        "stopped at once, not at {}",
        sim.world.clock.time
    );
}

/// The model of `text` with the top column block made `ratio` times heavier
/// (a heavy mass on a light column: neighbours with a mass ratio of `ratio`).
fn heavy_top(text: &str, ratio: f64) -> Simulation {
    let scene = scene::parse(text, "heavy.toml").unwrap();
    let mut model = Model::from_scene(&scene);
    let b = &mut model.blocks;
    let top = 4;
    b.mass[top] *= ratio;
    b.inv_mass[top] /= ratio;
    b.inertia[top] *= ratio;
    b.inv_inertia[top] /= ratio;
    Simulation::new(&scene, model).unwrap()
}

/// Bonded neighbours with a 1000:1 mass ratio: under gravity the column carries
/// the heavy block at rest with the whole weight at the foundation; set swinging
/// undamped it keeps its energy.
#[test]
fn mass_ratio_1000_between_bonded_neighbours() {
    let mut sim = heavy_top(&cantilever("", true, 0.5), 1000.0);
    let weight = {
        let b = &sim.world.bodies.blocks;
        (0..b.len())
            .filter(|&i| !b.kinematic[i])
            .map(|i| b.mass[i])
            .sum::<f64>()
            * G
    };
    let summary = sim.run(&mut Vec::new(), &AtomicBool::new(false), &mut |_| {});
    assert_eq!(summary.status, RunStatus::Completed);
    let b = &sim.world.bodies.blocks;
    let reaction: f64 = (0..b.len())
        .filter(|&i| b.kinematic[i])
        .map(|i| b.force[i].z)
        .sum();
    println!(
        "1000:1 mass ratio: reaction {reaction:.1} N vs weight {weight:.1} N, KE {:.2e} J, balance error {:.2e}",
        sim.world.kinetic_energy(),
        summary.energy_error
    );
    assert!((reaction + weight).abs() < 1e-3 * weight);
    assert!(sim.world.kinetic_energy() < 1e-6 * weight);
    assert!(summary.energy_error < 0.01);

    let swing = "[[events]]\nat_s = 0.0\naction = \"impulse\"\nvelocity_m_s = [0.05, 0.02, 0]\nselect = { blocks = [4] }\n";
    let mut sim = heavy_top(&cantilever(swing, false, 0.5), 1000.0);
    sim.step().unwrap();
    let e0 = sim.world.kinetic_energy() + sim.world.ledger.energies.strain;
    let mut worst: f64 = 0.0;
    for _ in 0..20_000 {
        sim.step().unwrap();
        let e = sim.world.kinetic_energy() + sim.world.ledger.energies.strain;
        worst = worst.max((e - e0).abs() / e0);
    }
    println!("1000:1 mass ratio, free vibration: worst energy error {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
}

/// A portal frame under suddenly applied gravity, undamped, at exactly the
/// estimated stable step (`safety_factor = 1.0`) for 10⁵ steps: it stays finite
/// and its energy (kinetic + strain + potential) neither grows nor drifts.
#[test]
fn run_at_exactly_the_stable_step_for_100000_steps() {
    let text = format!(
        r#"
[scene]
name = "portal at the stable step"
end_time_s = 10.0
output_interval_s = 0.1

[effects]
gravity = true
spring_failure = false

[time_step]
safety_factor = 1.0

[settling]
enabled = false

[frame]
division = "beam-column-joint"
bays_x_m = [6.0]
storeys_m = [3.6]
blocks_per_column = 2
blocks_per_beam = 3
column_section = "column"
beam_section = "beam"
{MATERIALS}
"#
    );
    let mut sim = common::build(&text);
    assert_eq!(sim.time_step(), sim.estimate().critical);
    let p0 = sim.world.potential_energy();
    let energy = |s: &Simulation| {
        s.world.kinetic_energy() + s.world.ledger.energies.strain + s.world.potential_energy() - p0
    };
    let mut scale: f64 = 0.0;
    let mut worst = [0.0f64; 2];
    for half in &mut worst {
        for _ in 0..50_000 {
            sim.step().unwrap();
            scale = scale.max(sim.world.kinetic_energy());
            *half = half.max(energy(&sim).abs());
        }
    }
    println!(
        "10⁵ steps at the stable step: energy error {:.2e} / {:.2e} of the peak kinetic energy (first / second half)",
        worst[0] / scale,
        worst[1] / scale
    );
    assert!(
        worst[0] < 0.02 * scale && worst[1] < 0.02 * scale,
        "{worst:?} vs {scale}"
    );
    assert!(
        worst[1] <= worst[0] * 1.5 + 1e-9 * scale,
        "grows: {worst:?}"
    );
}

/// Blocks so short next to their springs that the stable step would be under
/// `MIN_CRITICAL_STEP` are refused at input, with the block named.
#[test]
fn very_thin_and_very_small_blocks_are_refused_naming_the_block() {
    for (what, storey, blocks, section) in [
        ("thin", "0.004", 64, ""),
        ("small", "0.0016", 8, "b_mm = 2\nh_mm = 2\ncover_mm = 0.2\n"),
    ] {
        let mut text = cantilever("", false, 0.5)
            .replace("storeys_m = [4.0]", &format!("storeys_m = [{storey}]"))
            .replace(
                "blocks_per_column = 4",
                &format!("blocks_per_column = {blocks}"),
            );
        if !section.is_empty() {
            text = text
                .replace("[sections.column]\nb_mm = 500\nh_mm = 500\ncover_mm = 30\n", &format!("[sections.column]\n{section}"))
                .replace("bars = { layout = \"perimeter\", count = 8, diameter_mm = 22 }\nstirrups = { diameter_mm = 8, legs = 2, spacing_mm = 100 }\n", "");
        }
        let scene = match scene::parse(&text, "tiny.toml") {
            Ok(s) => s,
            Err(e) => panic!("{what}: the scene itself was refused: {e}"),
        };
        let model = Model::from_scene(&scene);
        let err = Simulation::new(&scene, model)
            .err()
            .unwrap_or_else(|| panic!("{what}: accepted"))
            .to_string();
        println!("{what}: {err}");
        assert!(err.contains("tiny.toml:"), "{err}");
        assert!(
            err.contains("block ") && err.contains("column C(0,0) storey 1"),
            "{err}"
        );
        assert!(err.contains(&format!("{MIN_CRITICAL_STEP:.0e}")), "{err}");
    }
}

// ------------------------------------------------------------ property tests

/// Collects the energies of every frame.
struct Energy(std::sync::Arc<std::sync::Mutex<Vec<(f64, Energies)>>>);

impl FrameSink for Energy {
    fn frame(&mut self, frame: Frame) -> Result<(), SinkError> {
        self.0.lock().unwrap().push((frame.time, frame.energies));
        Ok(())
    }
    fn events(&mut self, _: &[Event]) -> Result<(), SinkError> {
        Ok(())
    }
    fn finish(self: Box<Self>, _: &RunSummary) -> Result<(), SinkError> {
        Ok(())
    }
}

/// A random small frame with a random set of ground-storey columns blown out at
/// t = 0, nonlinear springs, contacts on.
fn random_frame(
    storeys: &[f64],
    bays: &[f64],
    col: (u32, u32),
    beam: (u32, u32),
    blast: &[(u32, u32)],
) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut events = String::new();
    for &(i, j) in blast {
        events.push_str(&format!(
            "[[events]]\nat_s = 0.0\naction = \"remove\"\nselect = {{ kind = \"column\", storey = 1, grid = [{i}, {j}] }}\n"
        ));
    }
    let materials = MATERIALS
        .replace(
            "b_mm = 500\nh_mm = 500",
            &format!("b_mm = {}\nh_mm = {}", col.0, col.1),
        )
        .replace(
            "b_mm = 250\nh_mm = 600",
            &format!("b_mm = {}\nh_mm = {}", beam.0, beam.1),
        );
    format!(
        r#"
[scene]
name = "random frame"
end_time_s = 0.25
output_interval_s = 0.01

[effects]
gravity = true
spring_failure = true
contacts = true

[settling]
duration_s = 0.2
ramp_s = 0.1
damping_per_s = 40.0

[frame]
division = "beam-column-joint"
bays_x_m = [{bays}]
storeys_m = [{storeys}]
blocks_per_column = 2
blocks_per_beam = 2
column_section = "column"
beam_section = "beam"
slab_thickness_mm = 150
tributary_width_m = 4.0

{events}
{materials}
"#,
        bays = list(bays),
        storeys = list(storeys),
    )
}

proptest! {
    // A fixed seed: the same six frames on every machine, so a failure reproduces.
    #![proptest_config(ProptestConfig {
        cases: 6,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_213),
        ..ProptestConfig::default()
    })]

    /// Over random small frames and blasts: nothing goes non-finite, the energy
    /// balance closes, and the kinetic energy never exceeds the work put in plus
    /// the potential energy released.
    #[test]
    fn random_frames_and_blasts_create_no_energy(
        storeys in prop::collection::vec(2.8f64..4.5, 1..=3),
        bays in prop::collection::vec(3.0f64..7.0, 1..=2),
        col in (300u32..=600, 300u32..=600),
        beam in (200u32..=350, 400u32..=700),
        picks in prop::collection::vec(any::<bool>(), 3),
    ) {
        let blast: Vec<(u32, u32)> = picks
            .iter()
            .enumerate()
            .filter(|&(i, &p)| p && i <= bays.len())
            .map(|(i, _)| (i as u32, 0))
            .collect();
        let text = random_frame(&storeys, &bays, col, beam, &blast);
        let mut sim = common::build(&text);
        let frames = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(Energy(frames.clone()))];
        let summary = sim.run(&mut sinks, &AtomicBool::new(false), &mut |_| {});
        prop_assert_eq!(&summary.status, &RunStatus::Completed, "{:?}", summary);
        let frames = frames.lock().unwrap();
        let main: Vec<&(f64, Energies)> = frames.iter().filter(|(t, _)| *t >= 0.0).collect();
        prop_assert!(!main.is_empty());
        let e0 = main[0].1;
        let mut scale: f64 = 1.0;
        for (t, e) in main {
            prop_assert!(e.to_array().iter().all(|x| x.is_finite()), "t {}: {:?}", t, e);
            scale = scale.max(e.kinetic).max(-e.potential).max(e.input_work.abs());
            // All the motion can draw on: work put in, potential released, and
            // what was moving or stored in the springs at t = 0.
            let available = e.input_work - e.potential + e0.strain + e0.kinetic;
            prop_assert!(e.kinetic <= available + 1e-3 * scale, "t {}: {:?} from {:?}", t, e, e0);
        }
        // Collapsing frames with contacts and breaking springs close their balance
        // within 1 % (up to 19 % before contacts stopped shifting spring-held
        // blocks by position correction: the shift became unbooked strain energy).
        prop_assert!(summary.energy_error < 0.01, "balance error {}", summary.energy_error);
    }
}
