//! Mass-proportional damping acts on deformation, not on rigid-body motion: a
//! bonded piece in free fall falls at g, and a standing frame's vibration
//! decays at the rate the damping ratio `ζ = α / (2 ω)` gives.

use crate::common;
use engine::scene::G;

/// A one-bay, two-storey planar frame, elastic, with the given damping; the
/// ground-storey columns are removed at t = 0 and the rest falls freely.
fn storey_removed(alpha: f64) -> String {
    format!(
        r#"
[scene]
name = "storey-removed frame in free fall"
end_time_s = 0.4
output_interval_s = 0.05

[effects]
gravity = true
spring_failure = false
damping = {{ mass_proportional_per_s = {alpha} }}

[settling]
duration_s = 0.3
ramp_s = 0.1
damping_per_s = 20.0

[frame]
division = "beam-column-joint"
bays_x_m = [5.0]
storeys_m = [3.5, 3.2]
blocks_per_column = 2
blocks_per_beam = 3
column_section = "column"
beam_section = "beam"

[[events]]
at_s = 0.0
action = "remove"
select = {{ kind = "column", storey = 1 }}
{}"#,
        common::MATERIALS
    )
}

/// Mean downward acceleration of the falling piece over the run: `2 Δz / T²`
/// of its centre of mass, from rest at t = 0.
fn mean_fall_acceleration(alpha: f64) -> f64 {
    let sim = common::run(common::build(&storey_removed(alpha)));
    let w = &sim.world;
    let (mut m, mut dz) = (0.0, 0.0);
    for i in 0..w.bodies.blocks.len() {
        if w.bodies.blocks.kinematic[i] || w.bodies.removed[i] {
            continue;
        }
        m += w.bodies.blocks.mass[i];
        dz += w.bodies.blocks.mass[i]
            * (w.bodies.reference_position[i].z - w.bodies.blocks.position[i].z);
    }
    // The run ends at the step nearest its end time (the step is never cut).
    let t = w.clock.time;
    assert!(
        (t - 0.4).abs() <= 0.5 * sim.time_step() + 1e-12,
        "ran to {t}"
    );
    2.0 * (dz / m) / (t * t)
}

#[test]
fn damped_storey_removed_frame_falls_at_g() {
    // α = 0.2 /s as in the bundled collapse scenes; 2 /s to make any drag plain.
    for alpha in [0.2, 2.0] {
        let a = mean_fall_acceleration(alpha);
        println!("α = {alpha} /s: mean fall acceleration {a:.4} m/s² (g = {G})");
        assert!(
            (a - G).abs() < 0.01 * G,
            "α = {alpha} /s: mean acceleration {a:.4} m/s² against g = {G}"
        );
    }
}

/// An elastic cantilever column set vibrating in its first mode: successive
/// peaks of the tip displacement fall by the logarithmic decrement
/// `δ = 2π ζ / √(1 − ζ²)` with `ζ = α / (2 ω)`.
#[test]
fn standing_cantilever_vibration_decays_at_the_mass_damping_rate() {
    let alpha = 3.0;
    let text = format!(
        r#"
[scene]
name = "cantilever free vibration"
end_time_s = 1.0
output_interval_s = 0.01

[effects]
gravity = false
spring_failure = false
damping = {{ mass_proportional_per_s = {alpha} }}

[frame]
division = "beam-column-joint"
storeys_m = [4.0]
blocks_per_column = 8
column_section = "column"
{}"#,
        common::MATERIALS
    );
    let mut sim = common::build(&text);
    // Initial velocity in the static deflected shape of a tip load, close to
    // the first mode: v(z) ∝ z² (3L − z).
    let l = 4.0;
    let top = (0..sim.world.bodies.blocks.len())
        .max_by(|&a, &b| {
            sim.world.bodies.blocks.position[a]
                .z
                .total_cmp(&sim.world.bodies.blocks.position[b].z)
        })
        .unwrap();
    for i in 0..sim.world.bodies.blocks.len() {
        if !sim.world.bodies.blocks.kinematic[i] {
            let z = sim.world.bodies.blocks.position[i].z;
            sim.world.bodies.blocks.velocity[i].x =
                0.05 * z * z * (3.0 * l - z) / (2.0 * l * l * l);
        }
    }
    let x0 = sim.world.bodies.blocks.position[top].x;
    let (mut prev, mut rising) = (0.0, true);
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    while sim.world.clock.time < 1.0 {
        sim.step().unwrap();
        let x = sim.world.bodies.blocks.position[top].x - x0;
        if rising && x < prev && prev > 0.0 {
            peaks.push((sim.world.clock.time, prev));
        }
        rising = x >= prev;
        prev = x;
    }
    assert!(peaks.len() >= 4, "{peaks:?}");
    let n = peaks.len() - 1;
    let period = (peaks[n].0 - peaks[0].0) / n as f64;
    let measured = (peaks[0].1 / peaks[n].1).ln() / n as f64;
    // Viscous decay at rate ζ ω = α / 2 with ω_d² = ω² − (α / 2)².
    let omega_d = 2.0 * std::f64::consts::PI / period;
    let omega = (omega_d * omega_d + 0.25 * alpha * alpha).sqrt();
    let zeta = alpha / (2.0 * omega);
    let expected = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
    println!(
        "α = {alpha} /s: log decrement {measured:.5}, closed form {expected:.5} \
         (T = {period:.4} s, ζ = {zeta:.4})"
    );
    assert!(
        (measured - expected).abs() < 0.03 * expected,
        "log decrement {measured:.4} against {expected:.4} (T = {period:.4} s, ζ = {zeta:.4})"
    );
}
