//! Initial conditions and point masses against closed forms: free vibration of
//! the elastic cantilever from an initial displacement in its deflected shape
//! (the Timoshenko first period, the amplitude kept undamped and decaying as
//! `exp(−α t / 2)` under mass-proportional damping α), a tip mass changing the
//! period as `√(M + m_eff)` predicts, a free block keeping its initial velocity
//! and spin, and the energy put in booked so that the balance closes.

use std::f64::consts::PI;

use crate::common::build;
use engine::pipeline::Simulation;
use engine::record::RunStatus;
use engine::scene;
use engine::study::cantilever;

const L: f64 = cantilever::LENGTH;
const N: usize = 8;
/// Initial tip displacement \[m\].
const D: f64 = 0.005;

/// The elastic 500 × 500 cantilever of `cantilever.rs`, `extra` added.
fn cantilever(extra: &str, damping: f64, end: f64) -> String {
    let damping = format!("damping = {{ mass_proportional_per_s = {damping} }}");
    cantilever::scene_text(N as u32, end, &damping, false, extra)
}

const DISPLACED: &str = r#"
[[initial_conditions]]
select = { kind = "column" }
displacement_m = [0.005, 0, 0]
shape = "cantilever"
"#;

/// The tip's x offset from its place in the model, stepped for `seconds`:
/// (time, offset) per step.
fn tip_history(sim: &mut Simulation, seconds: f64) -> Vec<(f64, f64)> {
    let top = N; // block 0 is the foundation
    let x0 = sim.header().model.initial_positions[top][0];
    let dt = sim.time_step();
    (0..(seconds / dt) as usize)
        .map(|_| {
            sim.step().unwrap();
            (
                sim.world.clock.time,
                sim.world.bodies.blocks.position[top].x - x0,
            )
        })
        .collect()
}

/// Downward zero crossings (interpolated) and the positive peaks between them.
fn crossings_and_peaks(h: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
    let (mut crossings, mut peaks) = (Vec::new(), Vec::new());
    let mut peak = f64::MIN;
    for w in h.windows(2) {
        let ((t0, x0), (t1, x1)) = (w[0], w[1]);
        peak = peak.max(x1);
        if x0 > 0.0 && x1 <= 0.0 {
            crossings.push(t0 + (t1 - t0) * x0 / (x0 - x1));
            peaks.push(peak);
            peak = f64::MIN;
        }
    }
    (crossings, peaks)
}

fn mean_period(c: &[f64]) -> f64 {
    (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
}

#[test]
fn free_vibration_from_an_initial_displacement_rings_at_the_first_period() {
    let mut sim = build(&cantilever(DISPLACED, 0.0, 0.5));
    let h = tip_history(&mut sim, 0.4);
    // The tip starts where it was put.
    assert!((h[0].1 - D).abs() < 1e-4 * D * 100.0, "start {}", h[0].1);
    let (c, peaks) = crossings_and_peaks(&h);
    assert!(c.len() >= 4, "{c:?}");
    let period = mean_period(&c);
    let reference = cantilever::expected_period();
    let err = period / reference - 1.0;
    println!(
        "period {period:.5} s, Timoshenko {reference:.5} s, error {:+.2} %; peaks {peaks:?}",
        err * 100.0
    );
    assert!(err.abs() < 0.05, "period error {err}");
    // Undamped: every swing comes back to the initial amplitude (within the
    // few per cent of higher modes the tip-load shape holds).
    for p in &peaks {
        assert!((p / D - 1.0).abs() < 0.05, "peak {p} against {D}");
    }
}

/// The tip's peaks, one per period (the highest in each half period window),
/// with their times.
fn peaks(h: &[(f64, f64)], period: f64) -> Vec<(f64, f64)> {
    let mut kept: Vec<(f64, f64)> = Vec::new();
    for w in h.windows(3) {
        let p = w[1];
        if !(p.1 > w[0].1 && p.1 >= w[2].1 && p.1 > 0.0) {
            continue;
        }
        match kept.last_mut() {
            Some(last) if p.0 - last.0 < 0.5 * period => {
                if p.1 > last.1 {
                    *last = p;
                }
            }
            _ => kept.push(p),
        }
    }
    kept
}

#[test]
fn mass_damping_decays_the_amplitude_as_exp_minus_alpha_t_over_2() {
    // Against the undamped swing of the same start, so that the higher modes
    // riding on the first (damped at the same rate by mass-proportional
    // damping) cancel out of the ratio.
    let alpha = 3.0;
    let period = cantilever::expected_period();
    let free = peaks(
        &tip_history(&mut build(&cantilever(DISPLACED, 0.0, 0.5)), 0.4),
        period,
    );
    let damped = peaks(
        &tip_history(&mut build(&cantilever(DISPLACED, alpha, 0.5)), 0.4),
        period,
    );
    assert!(free.len() >= 5 && damped.len() >= 5, "{free:?} {damped:?}");
    for (&(t, a), &(_, a0)) in damped.iter().zip(&free).skip(1) {
        let expected = (-alpha * t / 2.0).exp();
        let got = a / a0;
        println!("t {t:.4} s: amplitude ratio {got:.4}, exp(-α t/2) {expected:.4}");
        assert!(
            (got / expected - 1.0).abs() < 0.01,
            "{got} against {expected}"
        );
    }
}

/// Tip-mass periods: the mass lumped on the top block.
fn period_with_tip_mass(mass_kg: f64) -> f64 {
    let extra = format!(
        "{DISPLACED}\n[[point_masses]]\nselect = {{ kind = \"column\", end = \"top\" }}\nmass_kg = {mass_kg}\n"
    );
    let mut sim = build(&cantilever(&extra, 0.0, 2.0));
    let h = tip_history(&mut sim, 1.2);
    let (c, _) = crossings_and_peaks(&h);
    assert!(c.len() >= 3, "{c:?}");
    mean_period(&c)
}

#[test]
fn a_point_mass_changes_the_period_as_the_square_root_of_the_mass() {
    let column = cantilever::section().mass_per_length * L;
    let m1 = 5.0 * column;
    let (t1, t4) = (period_with_tip_mass(m1), period_with_tip_mass(4.0 * m1));
    // Rayleigh: the column adds 33/140 of its mass at the tip. The mass sits at
    // the top block's centre, where the springs end half a block lower.
    let m_eff = 33.0 / 140.0 * column;
    let ratio = ((4.0 * m1 + m_eff) / (m1 + m_eff)).sqrt();
    let p = cantilever::section();
    let a = L - L / N as f64 / 2.0;
    let k = 1.0 / (a.powi(3) / (3.0 * p.ei) + a / p.ga);
    let expected = 2.0 * PI * ((m1 + m_eff) / k).sqrt();
    println!(
        "tip mass {m1:.0} kg: period {t1:.5} s (closed form {expected:.5}); ×4: {t4:.5} s, \
         ratio {:.4} (closed form {ratio:.4})",
        t4 / t1
    );
    assert!((t4 / t1 / ratio - 1.0).abs() < 0.01, "ratio {}", t4 / t1);
    assert!(
        (t1 / expected - 1.0).abs() < 0.03,
        "period {t1} against {expected}"
    );
}

#[test]
fn a_free_block_keeps_its_initial_velocity_and_spin() {
    let extra = r#"
[[events]]
at_s = 0.0
action = "cut"
select = { kind = "column" }

[[initial_conditions]]
select = { kind = "column" }
velocity_m_s = [1.0, -0.5, 2.0]
angular_velocity_rad_s = [0.3, 0.0, 2.0]
"#;
    let text = cantilever(extra, 0.0, 0.5)
        .replace(&format!("blocks_per_column = {N}"), "blocks_per_column = 1");
    let mut sim = build(&text);
    let blk = 1;
    let b = &sim.world.bodies.blocks;
    let (x0, r0) = (b.position[blk], b.rotation[blk]);
    let inertia = r0 * nalgebra::Matrix3::from_diagonal(&b.inertia[blk]) * r0.transpose();
    let omega = nalgebra::Vector3::new(0.3, 0.0, 2.0);
    let v = nalgebra::Vector3::new(1.0, -0.5, 2.0);
    let l0 = inertia * omega;
    let kinetic = 0.5 * b.mass[blk] * v.norm_squared() + 0.5 * omega.dot(&l0);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    assert_eq!(summary.status, RunStatus::Completed, "{summary:?}");
    let b = &sim.world.bodies.blocks;
    let t = sim.world.clock.time;
    println!(
        "after {t:.3} s: velocity {:?}, angular momentum {:?} (initial {l0:?}), energy error {:.2e}",
        b.velocity[blk], b.angular_momentum[blk], summary.energy_error
    );
    assert!((b.velocity[blk] - v).norm() < 1e-12);
    assert!((b.angular_momentum[blk] - l0).norm() < 1e-9 * l0.norm());
    assert!((b.position[blk] - (x0 + v * t)).norm() < 1e-9);
    assert!((sim.world.bodies.block_kinetic(blk) / kinetic - 1.0).abs() < 1e-6);
    // The spin's energy is put in, not created: the balance closes.
    assert!(
        summary.energy_error.abs() < 1e-6,
        "{}",
        summary.energy_error
    );
}

#[test]
fn the_energy_of_an_initial_displacement_is_booked_as_work_put_in() {
    let mut sim = build(&cantilever(DISPLACED, 0.0, 0.3));
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    assert_eq!(summary.status, RunStatus::Completed, "{summary:?}");
    let e = sim.world.ledger.energies;
    // Strain energy of the tip deflection: ½ k D² (k of the tip load).
    let p = cantilever::section();
    let a = L - L / N as f64 / 2.0;
    let k = 1.0 / (a.powi(3) / (3.0 * p.ei) + a / p.ga);
    println!(
        "work put in {:.3} J (½ k D² = {:.3} J), balance error {:.2e}",
        e.input_work,
        0.5 * k * D * D,
        summary.energy_error
    );
    assert!((e.input_work / (0.5 * k * D * D) - 1.0).abs() < 0.1);
    assert!(
        summary.energy_error.abs() < 0.01,
        "{}",
        summary.energy_error
    );
}

/// The located error of a scene with `extra` added.
fn refusal(extra: &str) -> (String, engine::scene::SceneError) {
    let text = cantilever(extra, 0.0, 0.5);
    let err = match scene::parse(&text, "ic.toml") {
        Err(e) => e,
        Ok(s) => match Simulation::new(&s, engine::model::Model::from_scene(&s)) {
            Err(e) => e,
            Ok(_) => panic!("accepted {extra}"),
        },
    };
    (text, err)
}

#[test]
fn bad_initial_conditions_and_point_masses_are_located() {
    let cases = [
        (
            "[[initial_conditions]]\nselect = { kind = \"column\" }\nshape = \"parabola\"\ndisplacement_m = [0.01, 0, 0]\n",
            "initial_conditions[0].shape",
            "shape = ",
            "unknown shape",
        ),
        (
            "[[initial_conditions]]\nselect = { kind = \"column\" }\n",
            "initial_conditions[0]",
            "[[initial_conditions]]",
            "at least one",
        ),
        (
            "[[initial_conditions]]\nselect = { kind = \"column\" }\nvelocity_m_s = [1e9, 0, 0]\n",
            "initial_conditions[0].velocity_m_s[0]",
            "velocity_m_s",
            "at most",
        ),
        (
            "[[initial_conditions]]\nselect = { kind = \"column\" }\npivot_m = [0, 0, 0]\nvelocity_m_s = [1, 0, 0]\n",
            "initial_conditions[0].pivot_m",
            "pivot_m",
            "rotation_rad",
        ),
        (
            "[[initial_conditions]]\nselect = { kind = \"foundation\" }\nvelocity_m_s = [1, 0, 0]\n",
            "initial_conditions[0].select",
            "select",
            "only foundations",
        ),
        (
            "[[point_masses]]\nselect = { kind = \"column\" }\nmass_kg = -5\n",
            "point_masses[0].mass_kg",
            "mass_kg",
            "positive",
        ),
        (
            "[[point_masses]]\nselect = { kind = \"beam\" }\nmass_kg = 5\n",
            "point_masses[0].select",
            "select",
            "matches no block",
        ),
        (
            "[[point_masses]]\nselect = { kind = \"column\" }\nmass_kg = 5\nmass = 3\n",
            "",
            "mass = 3",
            "unknown field",
        ),
    ];
    for (extra, field, line_start, reason) in cases {
        let (text, err) = refusal(extra);
        let l = err.located().unwrap_or_else(|| panic!("{err}"));
        let table = text
            .lines()
            .position(|l| l == extra.lines().next().unwrap())
            .unwrap();
        let line = text
            .lines()
            .enumerate()
            .skip(table)
            .find(|(_, l)| l.starts_with(line_start))
            .unwrap()
            .0
            + 1;
        println!("{err}");
        assert_eq!(l.file, "ic.toml");
        assert_eq!(l.field, field, "{err}");
        assert_eq!(l.line, line, "{err}");
        assert!(l.reason.contains(reason), "{err}");
    }
}
