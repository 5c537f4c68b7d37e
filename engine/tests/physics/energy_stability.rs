//! Energy balance of an undamped free vibration and stability at the estimated
//! critical step (docs/ARCHITECTURE.md, "The step"; docs/validation.md).

use crate::common;
use crate::common::MATERIALS;

/// A 4 m cantilever column set swinging by an initial velocity of its top
/// blocks; no gravity, no damping.
fn swinging(safety: f64, linear: bool) -> String {
    format!(
        r#"
[scene]
name = "free vibration"
end_time_s = 1.0
output_interval_s = 0.01

[effects]
gravity = false
spring_failure = {nonlinear}

[time_step]
safety_factor = {safety}

[frame]
division = "beam-column-joint"
storeys_m = [4.0]
blocks_per_column = 8
column_section = "column"

{impulses}
{MATERIALS}
"#,
        nonlinear = !linear,
        impulses = first_mode_impulses()
    )
}

/// Initial velocities in the shape of the first bending mode, in x and y.
fn first_mode_impulses() -> String {
    (0..8)
        .map(|k| {
            let z = 0.5 * (k as f64 + 0.5);
            let phi = 1.0 - (std::f64::consts::PI * z / 8.0).cos();
            format!(
                "[[events]]\nat_s = 0.0\naction = \"impulse\"\nvelocity_m_s = [{:.6}, {:.6}, 0]\nselect = {{ blocks = [{}] }}\n",
                0.05 * phi,
                0.02 * phi,
                k + 1
            )
        })
        .collect()
}

fn energy(sim: &engine::pipeline::Simulation) -> f64 {
    sim.world.kinetic_energy() + sim.world.ledger.energies.strain
}

#[test]
fn undamped_free_vibration_conserves_energy_within_1_percent_over_10000_steps() {
    let mut sim = common::build(&swinging(0.5, true));
    sim.step().unwrap(); // the impulses fire
    let e0 = energy(&sim);
    assert!(e0 > 0.0);
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        sim.step().unwrap();
        worst = worst.max((energy(&sim) - e0).abs() / e0);
    }
    println!("worst relative energy error over 10 000 steps: {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
    // The bond work booked at block level matches the stored strain energy.
    let e = &sim.world.ledger.energies;
    assert!((e.bond_work - e.strain).abs() < 0.01 * e0, "{e:?}");
}

#[test]
fn run_at_the_critical_step_stays_finite_and_bounded() {
    let mut sim = common::build(&swinging(1.0, true));
    sim.step().unwrap();
    let e0 = energy(&sim);
    // Verlet's energy oscillates near its limit; what must not happen is growth.
    let mut peak = [0.0f64; 2];
    for p in peak.iter_mut() {
        for _ in 0..50_000 {
            sim.step().unwrap();
            *p = p.max(energy(&sim));
        }
    }
    println!("peak energy over the first and second 50 000 steps: {peak:?}");
    assert!(peak.iter().all(|p| p.is_finite()));
    assert!(peak[1] <= peak[0] * 1.001, "energy grows: {peak:?}");
    assert!(peak[0] < 1.05 * e0, "{peak:?}");
}

#[test]
fn explicit_step_above_the_estimate_is_refused_with_its_place() {
    let sim = common::build(&swinging(0.5, false));
    let crit = sim.estimate().critical;
    let text =
        swinging(0.5, false).replace("safety_factor = 0.5", &format!("step_s = {:e}", crit * 1.5));
    let scene = engine::scene::parse(&text, "swing.toml").unwrap();
    let model = engine::model::Model::from_scene(&scene);
    let err = engine::pipeline::Simulation::new(&scene, model)
        .err()
        .expect("refused")
        .to_string();
    assert!(err.contains("swing.toml:12:"), "{err}");
    assert!(
        err.contains("time_step.step_s") && err.contains("above the stability limit"),
        "{err}"
    );
    // At the estimate itself it is accepted.
    let ok = swinging(0.5, false).replace("safety_factor = 0.5", &format!("step_s = {crit:e}"));
    let scene = engine::scene::parse(&ok, "swing.toml").unwrap();
    let model = engine::model::Model::from_scene(&scene);
    assert!(engine::pipeline::Simulation::new(&scene, model).is_ok());
}
