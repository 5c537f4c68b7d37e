//! Stability of undamped elastic frames through the whole run loop: output
//! instants that are and are not multiples of the step, with and without ground
//! motion, at the default and other safety factors. A run whose step length
//! changes from one step to the next is no longer the symplectic scheme the
//! stability estimate is for; these cases diverged when the loop shortened single
//! steps to land on output instants.

use crate::common;
use std::sync::atomic::AtomicBool;

use engine::pipeline::Simulation;
use engine::record::{ChannelSink, Frame, FrameSink, LiveMessage, RunStatus, RunSummary};

use crate::common::MATERIALS;

/// One case: a one-bay plane frame, elastic and undamped, no gravity.
#[derive(Clone, Debug)]
struct Case {
    storeys: usize,
    blocks: u32,
    /// Output interval as a multiple of the step.
    interval_steps: f64,
    safety: f64,
    ground: bool,
    steps: u64,
}

impl Case {
    fn label(&self) -> String {
        format!(
            "{} storey(s), {} blocks/member, interval {:.3} steps, sf {}, {}",
            self.storeys,
            self.blocks,
            self.interval_steps,
            self.safety,
            if self.ground {
                "ground motion"
            } else {
                "sway impulse"
            }
        )
    }
}

/// Scene text of `case` with output interval `interval`, end time `end` and
/// the `impulse` events `kick`.
fn scene_text(case: &Case, interval: f64, end: f64, kick: &str) -> String {
    let storeys = vec!["3.0"; case.storeys].join(", ");
    let excitation = if case.ground {
        format!(
            "[ground_motion]\nx = \"{dir}/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2\"\ntarget_pga_g = 0.1\n",
            dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets")
        )
    } else {
        kick.to_string()
    };
    format!(
        r#"
[scene]
name = "elastic frame"
end_time_s = {end:e}
output_interval_s = {interval:e}

[effects]
gravity = false
spring_failure = false
contacts = false

[time_step]
safety_factor = {safety}

[frame]
division = "beam-column-joint"
bays_x_m = [4.0]
storeys_m = [{storeys}]
blocks_per_column = {blocks}
blocks_per_beam = {blocks}
column_section = "column"
beam_section = "beam"

{excitation}
{MATERIALS}
"#,
        safety = case.safety,
        blocks = case.blocks,
    )
}

/// A sway in the shape of the first mode: every block kicked sideways in
/// proportion to its height (a kick of single blocks would put much of its
/// energy into the highest modes, whose energy Verlet lets oscillate by a
/// large share near the stability limit).
fn sway(probe: &Simulation) -> String {
    let b = &probe.world.bodies.blocks;
    let top = b.position.iter().map(|p| p.z).fold(0.0, f64::max);
    (0..b.len())
        .filter(|&i| !b.kinematic[i])
        .map(|i| {
            let v = 0.05 * b.position[i].z / top;
            format!(
                "[[events]]\nat_s = 0.0\naction = \"impulse\"\nvelocity_m_s = [{v:.6}, 0.0, 0.0]\nselect = {{ blocks = [{i}] }}\n"
            )
        })
        .collect()
}

/// Builds the case: the step is found first, then the output interval and end
/// time are set from it.
fn build(case: &Case) -> Simulation {
    let probe = common::build(&scene_text(case, 1.0, 1.0, ""));
    let dt = probe.time_step();
    let interval = case.interval_steps * dt;
    let end = case.steps as f64 * dt;
    common::build(&scene_text(case, interval, end, &sway(&probe)))
}

/// Runs `sim` to its end, collecting every frame.
fn run(mut sim: Simulation) -> (RunSummary, Vec<Frame>) {
    let (tx, rx) = crossbeam_channel::unbounded();
    let sink = ChannelSink::new(tx, sim.header()).unwrap();
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(sink)];
    let summary = sim.run(&mut sinks, &AtomicBool::new(false), &mut |_| {});
    let frames = rx
        .try_iter()
        .filter_map(|m| match m {
            LiveMessage::Frame(f) => Some(*f),
            _ => None,
        })
        .collect();
    (summary, frames)
}

/// Kinetic plus strain energy of the world now [J].
fn energy(sim: &Simulation) -> f64 {
    sim.world.kinetic_energy() + sim.world.ledger.energies.strain
}

/// Steps `sim` `steps` times, shortening a step to land on every multiple of
/// `interval` when `land` (what the run loop used to do); returns the peak
/// energy over the first and the second half, or `None` once it diverged.
fn step_through(sim: &mut Simulation, steps: u64, interval: f64, land: bool) -> Option<[f64; 2]> {
    let nominal = sim.time_step();
    let mut next = interval;
    let mut peak = [0.0f64; 2];
    for k in 0..steps {
        let gap = next - sim.world.clock.time;
        sim.world.params.dt = if land { nominal.min(gap) } else { nominal };
        sim.step().ok()?;
        if sim.world.clock.time >= next - 1e-9 * interval {
            next += interval;
        }
        let half = usize::from(k >= steps / 2);
        peak[half] = peak[half].max(energy(sim));
    }
    Some(peak)
}

/// The cause: the same frame, stepped by hand, stays bounded at a constant
/// step and gains energy when single steps are shortened to land on output
/// instants (a kick of one beam, so that the highest modes hold energy).
#[test]
fn shortened_steps_pump_energy_and_a_constant_step_does_not() {
    // (safety factor, output interval in steps) where landing diverged within
    // 20 000 steps on this frame (at other intervals it merely wanders).
    for (safety, ratio) in [(0.5, 5.5), (0.9, 2.37), (0.9, 3.3), (0.9, 5.5)] {
        {
            let case = Case {
                storeys: 1,
                blocks: 2,
                interval_steps: ratio,
                safety,
                ground: false,
                steps: 20_000,
            };
            let kick = "[[events]]\nat_s = 0.0\naction = \"impulse\"\nvelocity_m_s = [0.05, 0.0, 0.01]\nselect = { kind = \"beam\", storey = 1 }\n";
            let probe = common::build(&scene_text(&case, 1.0, 1.0, ""));
            let dt = probe.time_step();
            let text = scene_text(&case, ratio * dt, 1.0, kick);
            let mut constant = common::build(&text);
            constant.step().unwrap();
            let e0 = energy(&constant);
            let steady = step_through(&mut constant, case.steps, ratio * dt, false).unwrap();
            let mut landing = common::build(&text);
            landing.step().unwrap();
            let pumped = step_through(&mut landing, case.steps, ratio * dt, true);
            println!(
                "sf {safety}, interval {ratio} steps: e0 {e0:.4e} J, constant step peaks {steady:?}, landing {pumped:?}"
            );
            assert!(
                steady[1] <= steady[0] * 1.001 && steady[0] < 1.1 * e0,
                "{steady:?}"
            );
            assert!(pumped.is_none(), "landing did not diverge: {pumped:?}");
        }
    }
}

/// Drift figures of one run, from its frames.
#[derive(Clone, Copy, Debug)]
struct Drift {
    /// Largest |E − E₀ − W| over the run, relative to the energy scale.
    worst: f64,
    /// The same over the first and the second half of the frames.
    halves: [f64; 2],
    /// Peak mechanical energy in each half [J].
    peaks: [f64; 2],
    /// Largest |balance error| the engine stored in the frames.
    engine: f64,
}

/// Energy drift of a run with no gravity: kinetic + strain against the work
/// put in (the impulse, the ground), relative to the larger of the input and
/// the initial energy.
fn drift(frames: &[Frame]) -> Drift {
    let e0 = frames[0].energies.kinetic + frames[0].energies.strain;
    let scale = frames
        .iter()
        .map(|f| f.energies.input_work.abs())
        .fold(e0, f64::max);
    let mut d = Drift {
        worst: 0.0,
        halves: [0.0; 2],
        peaks: [0.0; 2],
        engine: 0.0,
    };
    for (k, f) in frames.iter().enumerate() {
        let e = f.energies.kinetic + f.energies.strain;
        let off = (e - e0 - f.energies.input_work).abs() / scale;
        assert!(
            off.is_finite() && e.is_finite(),
            "non-finite at t = {}",
            f.time
        );
        let half = usize::from(2 * k >= frames.len());
        d.halves[half] = d.halves[half].max(off);
        d.peaks[half] = d.peaks[half].max(e);
        d.worst = d.worst.max(off);
        d.engine = d.engine.max(f.balance_error.abs());
    }
    d
}

/// Runs `case` through the run loop and asserts what the suite promises:
/// completed with a finite state, frames at the steps nearest their instants,
/// drift under 0.5 % of the input or initial energy, no growth from the first
/// half to the second. Returns the figures for the table.
fn check(case: &Case) -> Drift {
    let sim = build(case);
    let dt = sim.time_step();
    let interval = case.interval_steps * dt;
    let (summary, frames) = run(sim);
    let label = case.label();
    assert_eq!(summary.status, RunStatus::Completed, "{label}");
    assert!(
        summary.steps >= case.steps - 1,
        "{label}: {} steps",
        summary.steps
    );
    assert!(summary.energy_error.is_finite(), "{label}");
    // Frames at their true step times, each within half a step of its instant.
    for (k, f) in frames.iter().enumerate() {
        let instant = k as f64 * interval;
        assert!(
            (f.time - instant).abs() <= 0.5 * dt * (1.0 + 1e-6),
            "{label}: frame {k} at {} for {instant}",
            f.time
        );
    }
    let d = drift(&frames);
    // Verlet's energy oscillates about the one it conserves by h²/8 · |F|²/m
    // per block, a share that grows as the square of the step, that is of the
    // safety factor: 0.5 % up to a safety factor of 0.5 (twice the worst case
    // measured there), then as its square, 2 % at 1. The engine's balance
    // (below) uses the conserved energy and is held to 0.5 % everywhere.
    let limit = 5e-3 * (case.safety / 0.5).powi(2).max(1.0);
    assert!(d.worst < limit, "{label}: drift {:.3e}", d.worst);
    assert!(
        d.halves[1] <= (2.0 * d.halves[0]).max(1e-4),
        "{label}: drift grows {:?}",
        d.halves
    );
    if !case.ground {
        // Free vibration: the energy is bounded and does not grow.
        assert!(d.peaks[1] <= d.peaks[0] * 1.001, "{label}: {:?}", d.peaks);
    }
    // The engine's own balance sees the same.
    assert!(
        d.engine < 5e-3 && summary.energy_error < 5e-3,
        "{label}: {d:?}"
    );
    d
}

fn row(case: &Case, d: &Drift) -> String {
    format!(
        "| {} | {} | {:.3} | {} | {} | {:.2e} | {:.2e} | {:.2e} / {:.2e} |",
        case.storeys,
        case.blocks,
        case.interval_steps,
        case.safety,
        if case.ground {
            "El Centro 0.1 g"
        } else {
            "sway impulse"
        },
        d.worst * 100.0,
        d.engine * 100.0,
        d.halves[0] * 100.0,
        d.halves[1] * 100.0,
    )
}

/// The suite's cases: 1–5 storeys, 2–16 blocks per member, intervals on and off
/// multiples of the step (just above one step, just below two), with and
/// without ground motion, 20 000 steps each. Small models, so that the whole
/// file runs in seconds.
fn cases() -> Vec<Case> {
    let c = |storeys, blocks, interval_steps, ground| Case {
        storeys,
        blocks,
        interval_steps,
        safety: 0.5,
        ground,
        steps: 20_000,
    };
    vec![
        c(1, 2, 1.0, false),
        c(1, 16, 2.37, false),
        c(2, 4, 1.001, false),
        c(3, 4, 50.37, false),
        c(2, 3, 1.999, false),
        c(3, 4, 10.0, true),
        c(4, 3, 1.999, true),
        c(5, 2, 7.5, true),
        c(2, 8, 20.0, true),
        c(1, 16, 3.7, true),
    ]
}

#[test]
fn elastic_frames_stay_stable_through_the_run_loop() {
    let mut table = vec![
        "| storeys | blocks/member | interval [steps] | safety factor | excitation | drift [%] | engine balance [%] | drift 1st / 2nd half [%] |".to_string(),
        "|---|---|---|---|---|---|---|---|".to_string(),
    ];
    for case in cases() {
        let t0 = std::time::Instant::now();
        let d = check(&case);
        println!(
            "{}: {:?} ({:.1} s)",
            case.label(),
            d,
            t0.elapsed().as_secs_f64()
        );
        table.push(row(&case, &d));
    }
    println!("\n{}", table.join("\n"));
}

/// An output interval shorter than the step is refused, naming the key; the
/// step is never shrunk for output.
#[test]
fn output_interval_shorter_than_the_step_is_refused() {
    let case = Case {
        storeys: 1,
        blocks: 2,
        interval_steps: 1.0,
        safety: 0.5,
        ground: false,
        steps: 100,
    };
    let dt = build(&case).time_step();
    let text = scene_text(&case, 0.999 * dt, 100.0 * dt, "");
    let scene = engine::scene::parse(&text, "short.toml").unwrap();
    let err = Simulation::new(&scene, engine::model::Model::from_scene(&scene))
        .err()
        .expect("refused")
        .to_string();
    assert!(err.contains("short.toml:5:"), "{err}");
    assert!(
        err.contains("scene.output_interval_s") && err.contains("shorter than the time step"),
        "{err}"
    );
}

mod random {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

        /// Random frames, output intervals and safety factors in the documented
        /// ranges, with and without ground motion.
        #[test]
        fn random_elastic_frames_stay_stable(
            storeys in 1usize..=3,
            blocks in 2u32..=4,
            interval_steps in 1.0f64..40.0,
            safety in 0.05f64..=1.0,
            ground in any::<bool>(),
        ) {
            let case = Case { storeys, blocks, interval_steps, safety, ground, steps: 20_000 };
            let d = check(&case);
            println!("{}", row(&case, &d));
        }
    }
}
