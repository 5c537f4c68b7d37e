//! The stability estimate against the real highest frequency: the largest
//! eigenvalue of the assembled mass-normalised stiffness (Lanczos iteration,
//! checked against a dense eigen-solver) gives Verlet's true critical step
//! `2 / ω_max`; the per-block bound must never be above it. Prints how
//! conservative the bound is (the table in docs/validation.md).

use crate::common;
use engine::dynamics::spectrum::Stiffness;
use engine::model::Model;
use engine::pipeline::Simulation;
use proptest::prelude::*;

use crate::common::MATERIALS;

/// The bundled scene `name`, with its model built.
fn bundled(name: &str) -> Simulation {
    let path = format!("{}/../models/{name}", env!("CARGO_MANIFEST_DIR"));
    let scene = engine::scene::load(std::path::Path::new(&path)).unwrap();
    Simulation::new(&scene, Model::from_scene(&scene)).unwrap()
}

/// The bundled scenes checked, as built at t = 0 (before any removal event).
/// `frame-10storey-elcentro.toml` (10 560 coordinates) is left out for the
/// suite's time.
const BUNDLED: [&str; 8] = [
    "column.toml",
    "portal-frame.toml",
    "frame-3storey-bcj.toml",
    "frame-3storey-slab.toml",
    "frame-3storey-column-removal.toml",
    "frame-3storey-elcentro.toml",
    "shaking-table-3storey.toml",
    "demolition-6storey.toml",
];

/// A plane frame with `storeys`, `bays` and `n` blocks per member.
fn frame(storeys: usize, bays: usize, n: u32, col: u32, beam_h: u32) -> Simulation {
    let materials = MATERIALS
        .replace(
            "b_mm = 500\nh_mm = 500",
            &format!("b_mm = {col}\nh_mm = {col}"),
        )
        .replace(
            "b_mm = 250\nh_mm = 600",
            &format!("b_mm = 250\nh_mm = {beam_h}"),
        );
    common::build(&format!(
        r#"
[scene]
name = "frame"
end_time_s = 1.0
output_interval_s = 0.01

[effects]
gravity = false

[frame]
division = "beam-column-joint"
bays_x_m = [{bays}]
storeys_m = [{storeys}]
blocks_per_column = {n}
blocks_per_beam = {n}
column_section = "column"
beam_section = "beam"

{materials}
"#,
        bays = vec!["5.0"; bays].join(", "),
        storeys = vec!["3.2"; storeys].join(", "),
    ))
}

/// (estimated, true) critical steps of `sim` [s], the true one by Lanczos
/// iteration, checked against the dense solver's when the model is small.
fn steps(sim: &Simulation) -> (f64, f64) {
    let estimate = sim.estimate().critical;
    let k = Stiffness::of(&sim.world);
    let lambda = k.largest_eigenvalue(1e-10, 2_000);
    if k.dimension() <= 800 {
        let exact = k.dense().symmetric_eigen().eigenvalues.max();
        assert!(
            (lambda - exact).abs() <= 1e-8 * exact,
            "Lanczos {lambda} against {exact}"
        );
    }
    (estimate, 2.0 / lambda.sqrt())
}

#[test]
fn the_per_block_bound_is_never_above_the_true_critical_step() {
    let mut table = vec![
        "| model | blocks | estimate [s] | true critical step [s] | estimate / true |".to_string(),
        "|---|---|---|---|---|".to_string(),
    ];
    let mut cases: Vec<(String, Simulation)> = BUNDLED
        .iter()
        .map(|name| (name.to_string(), bundled(name)))
        .collect();
    for (s, b, n) in [(1, 1, 2), (2, 1, 4), (3, 2, 4), (1, 1, 16)] {
        cases.push((
            format!("{s}-storey {b}-bay frame, {n} blocks/member"),
            frame(s, b, n, 500, 600),
        ));
    }
    // Highest modes close together: a power iteration stopped on the change
    // of its Rayleigh quotient ended 1.1e-4 short of the dense solver here.
    cases.push((
        "2-storey 1-bay frame, 2 blocks/member, 499 mm columns, 709 mm beams".into(),
        frame(2, 1, 2, 499, 709),
    ));
    for (name, sim) in &cases {
        let (estimate, truth) = steps(sim);
        let ratio = estimate / truth;
        table.push(format!(
            "| {name} | {} | {estimate:.3e} | {truth:.3e} | {ratio:.3} |",
            sim.world.bodies.blocks.len()
        ));
        assert!(ratio <= 1.0 + 1e-9, "{name}: {estimate} > {truth}");
        assert!(
            ratio > 0.2,
            "{name}: the bound is needlessly loose: {ratio}"
        );
    }
    println!("\n{}", table.join("\n"));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    /// Random plane frames: sections, storeys, bays and division.
    #[test]
    fn random_frames_keep_the_bound_below_the_true_step(
        storeys in 1usize..=3,
        bays in 1usize..=2,
        n in 1u32..=6,
        col in 250u32..=700,
        beam_h in 300u32..=800,
    ) {
        let sim = frame(storeys, bays, n, col, beam_h);
        let (estimate, truth) = steps(&sim);
        println!("{storeys} storeys, {bays} bays, {n} blocks, column {col}, beam {beam_h}: estimate / true = {:.3}", estimate / truth);
        prop_assert!(estimate <= truth * (1.0 + 1e-9), "{estimate} > {truth}");
    }
}

/// A column of equal blocks: every block's own step is within an octave of
/// the model's (the top block, with one interface, is about √2 above), so a
/// multi-rate step would save nothing; the frame cut at its joints has its
/// small joint blocks at the model's step and member blocks octaves above,
/// and every block and live spring is counted once, the limiting block at
/// level 0.
#[test]
fn step_levels_count_each_block_and_spring_once() {
    let column = bundled("column.toml");
    let levels = column.step_levels();
    let dynamic = |sim: &Simulation| {
        let b = &sim.world.bodies;
        (0..b.blocks.len())
            .filter(|&i| !b.blocks.kinematic[i] && !b.removed[i])
            .count()
    };
    let live = |sim: &Simulation| -> usize {
        let ifs = &sim.world.topology.interfaces;
        (0..ifs.len())
            .filter(|&i| ifs.active[i])
            .map(|i| ifs.alive[i] as usize)
            .sum()
    };
    assert_eq!(levels.blocks[0], dynamic(&column), "{levels:?}");
    assert_eq!(levels.springs[0], live(&column), "{levels:?}");
    assert_eq!(levels.bond_work_share(), 1.0);
    assert_eq!(levels.critical, column.estimate().critical);

    let frame = bundled("frame-3storey-bcj.toml");
    let levels = frame.step_levels();
    assert_eq!(levels.blocks.iter().sum::<usize>(), dynamic(&frame));
    assert_eq!(levels.springs.iter().sum::<usize>(), live(&frame));
    assert!(levels.blocks[0] >= 1);
    assert!(
        levels.blocks[1..].iter().sum::<usize>() > 0,
        "member blocks above the joints' step: {levels:?}"
    );
    let share = levels.bond_work_share();
    assert!(share > 0.0 && share < 1.0, "{share}: {levels:?}");
    println!("frame-3storey-bcj: {levels:?}, bond work share {share:.3}");
}
