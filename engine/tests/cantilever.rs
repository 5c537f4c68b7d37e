//! Elastic cantilever column against beam theory including shear (docs/validation.md).

mod common;

use common::{MATERIALS, build, run};
use engine::record::MemberKind;

const L: f64 = 4.0;
const N: usize = 8;
const P: f64 = 20e3;

fn scene(placement: &str, refinement: u32, extra: &str) -> String {
    let load = format!(
        "[[loads]]\nselect = {{ kind = \"column\", end = \"top\" }}\nforce_kn = [{}, 0, 0]\n",
        P / 1e3
    );
    scene_with(placement, refinement, &format!("{load}{extra}"))
}

fn scene_with(placement: &str, refinement: u32, extra: &str) -> String {
    format!(
        r#"
[scene]
name = "cantilever"
end_time_s = 0.02
output_interval_s = 0.01

[effects]
gravity = false
spring_failure = false
damping = {{ mass_proportional_per_s = 60.0 }}

[settling]
duration_s = 1.0
ramp_s = 0.3
damping_per_s = 60.0

[frame]
division = "beam-column-joint"
storeys_m = [{L}]
blocks_per_column = {N}
column_section = "column"

[model]
spring_placement = "{placement}"
lattice_refinement = {refinement}

{extra}
{MATERIALS}
"#
    )
}

/// Section properties as modelled: gross concrete plus bars.
struct Props {
    ei: f64,
    ga: f64,
    m_per_m: f64,
}

fn props() -> Props {
    let (b, h) = (0.5f64, 0.5f64);
    let (ec, es) = (30e9, 200e9);
    let (gc, gs) = (ec / 2.4, es / 2.6);
    let a_bar = std::f64::consts::PI * 0.011f64.powi(2);
    // 8 bars on the perimeter at 30 + 8 + 11 mm from the faces: 3 per face.
    let e = 0.25 - 0.049;
    let i_s = a_bar * (6.0 * e * e);
    Props {
        ei: ec * b * h.powi(3) / 12.0 + es * i_s,
        ga: 5.0 / 6.0 * gc * b * h + gs * 8.0 * a_bar,
        m_per_m: 2500.0 * b * h,
    }
}

/// Tip deflection of a cantilever of length `l` under tip load `P`.
fn beam_deflection(l: f64) -> f64 {
    let p = props();
    P * l.powi(3) / (3.0 * p.ei) + P * l / p.ga
}

fn tip_deflection(placement: &str, refinement: u32) -> f64 {
    let sim = run(build(&scene(placement, refinement, "")));
    let b = &sim.world.blocks;
    let top = (0..b.len())
        .filter(|&i| b.info[i].kind == MemberKind::Column)
        .max()
        .unwrap();
    b.position[top].x - sim.header().model.initial_positions[top][0]
}

/// The load acts at the centre of the top block; the springs cover the column up
/// to the last interface, half a block below: the beam-theory length is L - l/2.
fn reference() -> f64 {
    beam_deflection(L - L / N as f64 / 2.0)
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
    let mut extra = String::new();
    let l = L / N as f64;
    for k in 0..N {
        let z = l * (k as f64 + 0.5);
        let phi = 1.0 - (std::f64::consts::PI * z / (2.0 * L)).cos();
        extra.push_str(&format!(
            "[[events]]\nat_s = 0.0\naction = \"impulse\"\nvelocity_m_s = [{:.6}, 0, 0]\nselect = {{ kind = \"column\", blocks = [{}] }}\n",
            0.05 * phi,
            k + 1
        ));
    }
    let text = scene_with("moment-preserving", 1, &extra)
        .replace("damping = { mass_proportional_per_s = 60.0 }", "");
    let mut sim = build(&text);
    let top = N; // block 0 is the foundation
    let x0 = sim.header().model.initial_positions[top][0];
    let dt = sim.time_step();
    let mut last = 0.0;
    let mut crossings = Vec::new();
    for _ in 0..((0.4 / dt) as usize) {
        sim.step().unwrap();
        let x = sim.world.blocks.position[top].x - x0;
        if last > 0.0 && x <= 0.0 {
            crossings.push(sim.world.time - dt * x / (x - last));
        }
        last = x;
    }
    assert!(crossings.len() >= 3, "{crossings:?}");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let p = props();
    let beta = 1.875_104_07_f64;
    let w_bend = beta * beta * (p.ei / (p.m_per_m * L.powi(4))).sqrt();
    let w_shear = std::f64::consts::PI / (2.0 * L) * (p.ga / p.m_per_m).sqrt();
    // Dunkerley: bending and shear flexibilities in series.
    let w = (1.0 / (1.0 / (w_bend * w_bend) + 1.0 / (w_shear * w_shear))).sqrt();
    let reference = 2.0 * std::f64::consts::PI / w;
    let err = period / reference - 1.0;
    println!(
        "period {period:.5} s, reference {reference:.5} s, error {:+.2} %",
        err * 100.0
    );
    assert!(err.abs() < 0.05, "period error {err}");
}
