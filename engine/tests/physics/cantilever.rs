//! Elastic cantilever column against beam theory including shear (docs/validation.md).

use crate::common::{build, run};
use engine::record::MemberKind;
use engine::study::cantilever;

const L: f64 = cantilever::LENGTH;
const N: usize = 8;

fn scene(placement: &str, refinement: u32, extra: &str) -> String {
    let load = format!(
        "[[loads]]\nselect = {{ kind = \"column\", end = \"top\" }}\nforce_kn = [{}, 0, 0]\n",
        cantilever::LOAD / 1e3
    );
    scene_with(placement, refinement, &format!("{load}{extra}"))
}

fn scene_with(placement: &str, refinement: u32, extra: &str) -> String {
    let model = format!(
        "[model]\nspring_placement = \"{placement}\"\nlattice_refinement = {refinement}\n\n{extra}"
    );
    cantilever::scene_text(N as u32, 0.02, DAMPED, true, &model)
}

const DAMPED: &str = "damping = { mass_proportional_per_s = 60.0 }";

fn tip_deflection(placement: &str, refinement: u32) -> f64 {
    let sim = run(build(&scene(placement, refinement, "")));
    let b = &sim.world.bodies.blocks;
    let top = (0..b.len())
        .filter(|&i| b.info[i].kind == MemberKind::Column)
        .max()
        .unwrap();
    b.position[top].x - sim.header().model.initial_positions[top][0]
}

/// The load acts at the centre of the top block; the springs cover the column up
/// to the last interface, half a block below: the beam-theory length is L - l/2.
fn reference() -> f64 {
    cantilever::deflection_at(L - L / N as f64 / 2.0)
}

#[test]
fn moment_preserving_lattice_matches_beam_theory_within_5_percent() {
    let err = tip_deflection("moment-preserving", 1) / reference() - 1.0;
    println!(
        "moment-preserving 8+8: deflection error {:+.2} %",
        err * 100.0
    );
    assert!(err.abs() < 0.05, "error {err}");
}

#[test]
fn centroid_lattice_is_too_soft_and_converges_with_refinement() {
    let errs: Vec<f64> = [1, 2, 4]
        .iter()
        .map(|&r| tip_deflection("centroid", r) / reference() - 1.0)
        .collect();
    println!("centroid lattice deflection errors r=1,2,4: {errs:?}");
    assert!(
        errs[0] > 0.05,
        "the paper's 8+8 centroids lose bending stiffness: {errs:?}"
    );
    assert!(
        errs[0] > errs[1] && errs[1] > errs[2],
        "converges: {errs:?}"
    );
    assert!(errs[2].abs() < 0.05, "{errs:?}");
}

#[test]
fn first_period_matches_timoshenko_estimate() {
    // Free vibration from an initial velocity in the first mode's shape.
    let text = scene_with(
        "moment-preserving",
        1,
        &cantilever::first_mode_kick(N as u32),
    )
    .replace(DAMPED, "");
    let mut sim = build(&text);
    let top = N; // block 0 is the foundation
    let x0 = sim.header().model.initial_positions[top][0];
    let dt = sim.time_step();
    let mut last = 0.0;
    let mut crossings = Vec::new();
    for _ in 0..((0.4 / dt) as usize) {
        sim.step().unwrap();
        let x = sim.world.bodies.blocks.position[top].x - x0;
        if last > 0.0 && x <= 0.0 {
            crossings.push(sim.world.clock.time - dt * x / (x - last));
        }
        last = x;
    }
    assert!(crossings.len() >= 3, "{crossings:?}");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let reference = cantilever::expected_period();
    let err = period / reference - 1.0;
    println!(
        "period {period:.5} s, reference {reference:.5} s, error {:+.2} %",
        err * 100.0
    );
    assert!(err.abs() < 0.05, "period error {err}");
}
