//! Load stages (`[[stages]]`) against known answers: an elastic cantilever
//! column with gravity and an axial load in a first stage, which ends when
//! its kinetic energy has died away (axial shortening `N L / (E A)`, the
//! same settled state as `[settling]` gives), and a lateral tip load added in
//! a second stage with the axial load kept (tip deflection `P L³ / (3 E I) +
//! P L / (G A)`); a pushover after a gravity stage starts from the loaded
//! column with no lateral load; the stages are recorded, a run resumed
//! across a stage boundary is the uninterrupted one bit for bit, and the
//! scene's mistakes name file, line and field.

use crate::common::recording_bits as bits;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

use crate::common::{MATERIALS, build};
use engine::pipeline::{Simulation, Stage, StageError, StepContext};
use engine::record::{EndReason, FrameSink, LoadStageRecord, Recorder, RunStatus, RunSummary};

/// Column height \[m\] and blocks; the loads act at the top block's centre,
/// half a block below the top, so the beam length is `L − l/2`.
const L: f64 = 4.0;
const N: usize = 8;
/// Axial load \[N\] (compression) and lateral tip load \[N\].
const AXIAL: f64 = 200e3;
const P: f64 = 20e3;

fn column(stages: &str, settling: &str) -> String {
    format!(
        r#"
[scene]
name = "staged cantilever"
end_time_s = 5.0
output_interval_s = 0.02

[effects]
gravity = true
spring_failure = false

{settling}

[frame]
division = "beam-column-joint"
storeys_m = [{L}]
blocks_per_column = {N}
column_section = "column"

[[loads]]
name = "axial"
select = {{ kind = "column", end = "top" }}
force_kn = [0, 0, {axial}]

[[loads]]
name = "lateral"
select = {{ kind = "column", end = "top" }}
force_kn = [{p}, 0, 0]

{stages}
{MATERIALS}
"#,
        axial = -AXIAL / 1e3,
        p = P / 1e3,
    )
}

const TWO_STAGES: &str = r#"
[[stages]]
name = "gravity"
gravity = 1.0
loads = ["axial"]
ramp_s = 0.3
damping_per_s = 60.0
duration_s = 2.0
end = { kinetic_fraction = 1e-6 }

[[stages]]
name = "lateral"
loads = ["lateral"]
ramp_s = 0.3
damping_per_s = 60.0
duration_s = 2.0
end = { kinetic_fraction = 1e-6 }
"#;

/// Section figures as modelled: gross concrete plus the 8 bars of 22 mm.
struct Props {
    ea: f64,
    ei: f64,
    ga: f64,
    weight_per_m: f64,
}

fn props() -> Props {
    let (b, h) = (0.5f64, 0.5f64);
    let (ec, es) = (30e9, 200e9);
    let (gc, gs) = (ec / 2.4, es / 2.6);
    let a_bar = std::f64::consts::PI * 0.011f64.powi(2);
    let e = 0.25 - 0.049;
    Props {
        ea: ec * b * h + es * 8.0 * a_bar,
        ei: ec * b * h.powi(3) / 12.0 + es * a_bar * (6.0 * e * e),
        ga: 5.0 / 6.0 * gc * b * h + gs * 8.0 * a_bar,
        weight_per_m: 2500.0 * b * h * engine::scene::G,
    }
}

fn top(sim: &Simulation) -> usize {
    let b = &sim.world.bodies.blocks;
    (0..b.len())
        .filter(|&i| b.info[i].kind == engine::record::MemberKind::Column)
        .max()
        .unwrap()
}

/// Displacement of the top block from its place at rest \[m\].
fn top_displacement(sim: &Simulation) -> [f64; 3] {
    let i = top(sim);
    let (p, p0) = (
        sim.world.bodies.blocks.position[i],
        sim.header().model.initial_positions[i],
    );
    [p.x - p0[0], p.y - p0[1], p.z - p0[2]]
}

/// Records the top block's displacement at the first step of each stage
/// after the first (the state the stage before left).
struct AtBoundaries {
    top: usize,
    rest: nalgebra::Vector3<f64>,
    seen: usize,
    out: Arc<Mutex<Vec<[f64; 3]>>>,
}

impl Stage for AtBoundaries {
    fn name(&self) -> &'static str {
        "boundary probe"
    }

    fn run(&mut self, w: &mut StepContext<'_>) -> Result<(), StageError> {
        if w.staging.current > self.seen {
            self.seen = w.staging.current;
            let d = w.bodies.blocks.position[self.top] - self.rest;
            self.out.lock().unwrap().push([d.x, d.y, d.z]);
        }
        Ok(())
    }
}

fn run_with(sim: &mut Simulation, sinks: &mut Vec<Box<dyn FrameSink>>) -> RunSummary {
    sim.run(sinks, &AtomicBool::new(false), &mut |_| {})
}

/// Runs `text` and returns the simulation, the displacement of the top at
/// each stage boundary, and the stages recorded.
fn staged(text: &str) -> (Simulation, Vec<[f64; 3]>, Vec<LoadStageRecord>) {
    let mut sim = build(text);
    let out = Arc::new(Mutex::new(Vec::new()));
    let i = top(&sim);
    let rest = nalgebra::Vector3::from(sim.header().model.initial_positions[i]);
    sim.insert_stage(
        Box::new(AtBoundaries {
            top: i,
            rest,
            seen: 0,
            out: out.clone(),
        }),
        true,
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("staged.h5");
    let recorder = Recorder::create(&path, sim.header()).unwrap();
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(recorder)];
    let summary = run_with(&mut sim, &mut sinks);
    for s in sinks {
        s.finish(&summary).unwrap();
    }
    assert_eq!(summary.status, RunStatus::Completed, "{summary:?}");
    // Gravity held at a factor below 1 books the difference from the full
    // weight as input, so the balance closes through the ramps.
    println!("energy balance error {:.3e}", summary.energy_error);
    assert!(summary.energy_error < 0.01, "{}", summary.energy_error);
    let rec = engine::record::Recording::open(&path).unwrap();
    let recorded = rec.load_stages().unwrap();
    assert_eq!(
        recorded,
        sim.load_stages(),
        "the recording holds the stages"
    );
    let at = out.lock().unwrap().clone();
    (sim, at, recorded)
}

#[test]
fn gravity_then_a_lateral_load_matches_beam_theory_and_ends_at_rest() {
    let (sim, at, stages) = staged(&column(TWO_STAGES, ""));
    let p = props();
    let l = L - L / N as f64 / 2.0;
    // Stage 1: the axial load and the weight above each section (the top
    // block's weight and the column's between the section and the top).
    let expected_shortening =
        AXIAL * l / p.ea + p.weight_per_m * L * l / p.ea - p.weight_per_m * l * l / (2.0 * p.ea);
    let shortening = -at[0][2];
    let err = shortening / expected_shortening - 1.0;
    println!(
        "stage 1: shortening {shortening:.4e} m, N L/(E A) {expected_shortening:.4e} m, error {:+.2} %",
        err * 100.0
    );
    assert!(err.abs() < 0.01, "axial shortening error {err}");
    assert!(at[0][0].abs() < 1e-3 * shortening, "no sway under gravity");

    // Stage 2: the lateral load on the column that still carries its axial
    // load (P-delta amplifies by 1 / (1 − N / N_cr)).
    let n_cr = std::f64::consts::PI.powi(2) * p.ei / (4.0 * L * L);
    let amplification = 1.0 / (1.0 - (AXIAL + p.weight_per_m * L / 2.0) / n_cr);
    let expected = (P * l.powi(3) / (3.0 * p.ei) + P * l / p.ga) * amplification;
    let d = top_displacement(&sim);
    let err = d[0] / expected - 1.0;
    println!(
        "stage 2: tip {:.4e} m, beam theory {expected:.4e} m, error {:+.2} %",
        d[0],
        err * 100.0
    );
    assert!(err.abs() < 0.01, "tip deflection error {err}");
    let kept = -d[2] / shortening - 1.0;
    assert!(kept.abs() < 0.05, "the axial load stays applied: {kept}");

    // Both stages ended on their kinetic energy, well before their 2 s; the
    // second starts where the first ended, and the run ends with the last.
    assert_eq!(stages.len(), 2, "{stages:?}");
    assert_eq!(stages[0].name, "gravity");
    assert_eq!(stages[1].name, "lateral");
    for s in &stages {
        assert_eq!(s.reason, EndReason::Kinetic, "{s:?}");
        let lasted = s.end - s.start;
        assert!(lasted > 0.3 && lasted < 1.9, "{s:?}");
    }
    assert_eq!(stages[0].start, 0.0);
    assert_eq!(stages[1].start, stages[0].end);
    assert!((sim.world.clock.time - stages[1].end).abs() < 1e-12);
    println!("stages: {stages:?}");
}

#[test]
fn the_gravity_stage_settles_as_the_settling_phase_does() {
    let (_, at, _) = staged(&column(TWO_STAGES, ""));
    // The same column settled before t = 0 under both loads' ramp, then held.
    let settled = column(
        "",
        "[settling]\nduration_s = 1.5\nramp_s = 0.3\ndamping_per_s = 60.0",
    )
    .replace("force_kn = [20", "force_kn = [0");
    let mut sim = build(&settled);
    let stop = AtomicBool::new(false);
    sim.stop_at(0.0);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    assert!(matches!(summary.status, RunStatus::Interrupted { .. }));
    let d = top_displacement(&sim);
    let diff = (at[0][2] / d[2] - 1.0).abs();
    println!(
        "settled {:.5e} m, staged {:.5e} m ({:.3} %)",
        d[2],
        at[0][2],
        diff * 100.0
    );
    assert!(diff < 0.005, "{diff}");
}

#[test]
fn a_stage_without_an_end_condition_lasts_its_duration_and_the_end_time_cuts_the_last() {
    let stages = r#"
[[stages]]
name = "gravity"
gravity = 1.0
loads = ["axial"]
ramp_s = 0.3
damping_per_s = 60.0
duration_s = 0.5

[[stages]]
name = "lateral"
loads = ["lateral"]
ramp_s = 0.3
end = { kinetic_below_j = 1e-9 }
"#;
    let text = column(stages, "").replace("end_time_s = 5.0", "end_time_s = 0.7");
    let (sim, _, stages) = staged(&text);
    assert_eq!(stages.len(), 2, "{stages:?}");
    assert_eq!(stages[0].reason, EndReason::Duration);
    let dt = sim.time_step();
    assert!((stages[0].end - 0.5).abs() <= dt, "{stages:?}");
    assert_eq!(stages[1].reason, EndReason::EndTime);
    assert!((stages[1].end - 0.7).abs() <= dt, "{stages:?}");
}

/// The line of the `nth` (from 0) line of `text` that starts with `start`.
fn line_of(text: &str, start: &str, nth: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with(start))
        .nth(nth)
        .unwrap_or_else(|| panic!("no {start} in the scene"))
        .0
        + 1
}

#[test]
fn stage_mistakes_name_file_line_and_field() {
    let ok = column(TWO_STAGES, "");
    assert!(engine::scene::parse(&ok, "test.toml").is_ok());
    // (the scene, the field, the start of its line and which one, the reason)
    let cases: Vec<(String, &str, &str, usize, &str)> = vec![
        (
            ok.replace("name = \"lateral\"\nloads", "name = \"gravity\"\nloads"),
            "stages[1].name",
            "name = \"gravity\"",
            1,
            "already the name of stage 1",
        ),
        (
            ok.replace("loads = [\"lateral\"]", "loads = [\"wind\"]"),
            "stages[1].loads[0]",
            "loads = [\"wind\"]",
            0,
            "unknown load `wind`: the named ones are axial, lateral",
        ),
        (
            ok.replacen(
                "duration_s = 2.0\nend = { kinetic_fraction = 1e-6 }",
                "duration_s = 0.0",
                1,
            ),
            "stages[0].duration_s",
            "duration_s = 0.0",
            0,
            "must be a positive number, got 0",
        ),
        (
            ok.replacen("duration_s = 2.0\nend = { kinetic_fraction = 1e-6 }", "", 1),
            "stages[0]",
            "[[stages]]",
            0,
            "stage `gravity` never ends",
        ),
        (
            ok.replace("loads = [\"lateral\"]", "loads = [\"axial\"]"),
            "stages[1].loads[0]",
            "loads = [\"axial\"]",
            1,
            "applied in stage `gravity` already",
        ),
        (
            ok.replace("loads = [\"lateral\"]", "remove_loads = [\"lateral\"]"),
            "stages[1].remove_loads[0]",
            "remove_loads",
            0,
            "not applied before this stage",
        ),
        (
            ok.replace("loads = [\"lateral\"]\n", ""),
            "loads[1]",
            "[[loads]]",
            1,
            "load `lateral` is in no stage",
        ),
        (
            ok.replace("gravity = 1.0", "gravity = 100.0"),
            "stages[0].gravity",
            "gravity = 100.0",
            0,
            "100 is over the 10 accepted",
        ),
        (
            ok.replace("damping_per_s = 60.0", "damping_per_s = 6e4"),
            "stages[0].damping_per_s",
            "damping_per_s = 6e4",
            0,
            "above the 10000 1/s accepted",
        ),
        (
            ok.replace("gravity = 1.0\n", ""),
            "stages[0]",
            "[[stages]]",
            0,
            "no stage applies gravity",
        ),
        (
            column(TWO_STAGES, "[settling]\nduration_s = 1.0"),
            "settling",
            "[settling]",
            0,
            "remove [settling]",
        ),
        (
            ok.replace(
                "ramp_s = 0.3\ndamping_per_s = 60.0\nduration_s = 2.0\nend",
                "pushover = true\nramp_s = 0.3\ndamping_per_s = 60.0\nduration_s = 2.0\nend",
            ),
            "stages[0].pushover",
            "pushover = true",
            0,
            "no [pushover] to run",
        ),
        (
            ok.replace(
                "end = { kinetic_fraction = 1e-6 }",
                "end = { kinetic_fraction = 2.0 }",
            ),
            "stages[0].end.kinetic_fraction",
            "end = {",
            0,
            "fraction of the stage's peak kinetic energy",
        ),
        (
            ok.replace("name = \"lateral\"\nselect", "name = \"axial\"\nselect"),
            "loads[1].name",
            "name = \"axial\"",
            1,
            "names another [[loads]] entry",
        ),
    ];
    for (text, field, line_start, nth, reason) in cases {
        let e = engine::scene::parse(&text, "test.toml").expect_err(field);
        let l = e.located().expect("located");
        let message = e.to_string();
        println!("{message}");
        assert_eq!(l.file, "test.toml", "{message}");
        assert_eq!(l.field, field, "{message}");
        assert_eq!(l.line, line_of(&text, line_start, nth), "{message}");
        assert!(l.reason.contains(reason), "{message}");
    }
}

/// The datasets that hold wall-clock times, which no two runs share.
const WALL_CLOCK: [&str; 5] = [
    "summary/wall_seconds",
    "summary/stages/seconds",
    "checkpoint/wall_seconds_periodic_0",
    "checkpoint/wall_seconds_periodic_1",
    "checkpoint/wall_seconds_last",
];

fn checkpointed(text: &str) -> Simulation {
    let mut sim = build(text);
    sim.enable_checkpoints(4);
    sim
}

fn finish(mut sim: Simulation, recorder: Recorder, stop_at: Option<f64>) -> RunSummary {
    if let Some(t) = stop_at {
        sim.stop_at(t);
    }
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(recorder)];
    let summary = run_with(&mut sim, &mut sinks);
    for s in sinks {
        s.finish(&summary).unwrap();
    }
    summary
}

#[test]
fn a_run_stopped_in_each_stage_resumes_bit_for_bit() {
    let text = column(TWO_STAGES, "");
    let dir = tempfile::tempdir().unwrap();
    let (whole, split) = (dir.path().join("whole.h5"), dir.path().join("split.h5"));
    let sim = checkpointed(&text);
    let recorder = Recorder::create(&whole, sim.header()).unwrap();
    assert_eq!(finish(sim, recorder, None).status, RunStatus::Completed);

    // Stopped in the gravity stage (it ends at about 0.42 s), resumed and
    // stopped again in the lateral stage, then resumed to the end.
    let sim = checkpointed(&text);
    let recorder = Recorder::create(&split, sim.header()).unwrap();
    let first = finish(sim, recorder, Some(0.3));
    assert!(matches!(first.status, RunStatus::Interrupted { .. }));
    let stages_at = |path: &std::path::Path| {
        engine::record::Recording::open(path)
            .unwrap()
            .load_stages()
            .unwrap()
    };
    let so_far = stages_at(&split);
    assert_eq!(so_far.len(), 1, "{so_far:?}");
    assert_eq!(so_far[0].reason, EndReason::Stopped);
    let resume = |stop_at: Option<f64>| {
        let mut sim = checkpointed(&text);
        let (saved, notes) =
            engine::record::resume::latest_checkpoint(&split, &sim.scene_sha256()).unwrap();
        assert!(notes.is_empty(), "{notes:?}");
        sim.restore(&saved.state, &saved.wall).unwrap();
        let recorder = Recorder::resume(&split, sim.header(), &saved, Default::default()).unwrap();
        finish(sim, recorder, stop_at)
    };
    let second = resume(Some(0.6));
    assert!(matches!(second.status, RunStatus::Interrupted { .. }));
    let so_far = stages_at(&split);
    assert_eq!(so_far.len(), 2, "{so_far:?}");
    assert_eq!(so_far[0].reason, EndReason::Kinetic);
    assert_eq!(so_far[1].reason, EndReason::Stopped);
    assert_eq!(resume(None).status, RunStatus::Completed);

    let compared = bits::assert_identical(&whole, &split, &WALL_CLOCK);
    assert!(compared > 30, "{compared} datasets compared");
    let rec = engine::record::Recording::open(&whole).unwrap();
    let stages = rec.load_stages().unwrap();
    assert_eq!(stages.len(), 2);
    assert!(stages.iter().all(|s| s.reason == EndReason::Kinetic));
}

#[test]
fn a_lateral_load_ramped_until_a_drift_stops_at_that_drift() {
    // The lateral load rises over 1 s to 20 kN, a static tip deflection of
    // about 2.06 mm; the stage ends at half of it, about half-way up the ramp.
    let stages = TWO_STAGES.replacen(
        "ramp_s = 0.3\ndamping_per_s = 60.0\nduration_s = 2.0\nend = { kinetic_fraction = 1e-6 }",
        "ramp_s = 1.0\ndamping_per_s = 60.0\nduration_s = 2.0\nend = { drift = 2.74e-4 }",
        2,
    );
    let stages = stages.replacen(
        "ramp_s = 1.0\ndamping_per_s = 60.0\nduration_s = 2.0\nend = { drift = 2.74e-4 }",
        "ramp_s = 0.3\ndamping_per_s = 60.0\nduration_s = 2.0\nend = { kinetic_fraction = 1e-6 }",
        1,
    );
    let (sim, _, stages) = staged(&column(&stages, ""));
    assert_eq!(stages.len(), 2, "{stages:?}");
    assert_eq!(stages[1].reason, EndReason::Drift, "{stages:?}");
    let i = top(&sim);
    let height = sim.header().model.initial_positions[i][2];
    let drift = top_displacement(&sim)[0] / height;
    println!(
        "drift {drift:.4e} at {:.4} s into the stage (target 2.74e-4)",
        stages[1].end - stages[1].start
    );
    assert!((2.74e-4..2.74e-4 * 1.001).contains(&drift), "{drift}");
    let half_way = stages[1].end - stages[1].start;
    assert!((half_way - 0.5).abs() < 0.05, "{half_way}");
}

#[test]
fn a_blast_stage_ends_when_the_column_has_fallen() {
    // After the two stages, the third takes both loads off and its event
    // removes the bottom block at its start: the rest of the column falls
    // freely under gravity, and the stage ends when the top is 20 % of the
    // storey height down, after sqrt(2 · 0.8 / g).
    let stages = format!(
        "{}\n[[stages]]\nname = \"blast\"\nevents = [\"blast\"]\n\
         remove_loads = [\"axial\", \"lateral\"]\nduration_s = 2.0\n\
         end = {{ collapse = true }}\n\n[[events]]\nname = \"blast\"\nat_s = 0.0\n\
         action = \"remove\"\nselect = {{ kind = \"column\", blocks = [1] }}\n",
        TWO_STAGES
    );
    let (sim, _, stages) = staged(&column(&stages, ""));
    let d = top_displacement(&sim);
    println!("top at the end {d:?}, {stages:?}");
    assert!(d[0].abs() < 0.01, "no lateral load left: {d:?}");
    assert_eq!(stages.len(), 3, "{stages:?}");
    assert_eq!(stages[2].reason, EndReason::Collapse, "{stages:?}");
    let fall = (2.0 * 0.2 * L / engine::scene::G).sqrt();
    let took = stages[2].end - stages[2].start;
    println!("fell in {took:.4} s, free fall {fall:.4} s");
    // Collapse is judged at output instants (every 0.02 s).
    assert!(took >= fall && took < fall + 0.025, "{took} against {fall}");
}

#[test]
fn a_ground_motion_stage_starts_the_record_at_its_start() {
    let record = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2"
    );
    let stages = format!(
        r#"
[[stages]]
name = "gravity"
gravity = 1.0
loads = ["axial", "lateral"]
ramp_s = 0.2
damping_per_s = 60.0
duration_s = 0.3

[[stages]]
name = "shake"
ground_motion = true
duration_s = 0.4

[ground_motion]
x = "{record}"
target_pga_g = 0.3
start_s = 0.05
"#
    );
    let text = column(&stages, "");
    let scene = engine::scene::parse(&text, "test.toml").unwrap();
    let motion = engine::loads::applied::build(scene.ground_motion.as_ref().unwrap())
        .unwrap()
        .motion;
    // At rest through the gravity stage.
    let mut sim = build(&text);
    sim.stop_at(0.25);
    run_with(&mut sim, &mut Vec::new());
    assert_eq!(sim.world.ground.displacement, nalgebra::Vector3::zeros());
    assert_eq!(sim.world.ground.velocity, nalgebra::Vector3::zeros());
    // Then the record plays from the shaking stage's start (and its own
    // `start_s` after that).
    let (sim, _, stages) = staged(&text);
    assert_eq!(stages[1].name, "shake");
    let t = sim.world.clock.time - stages[1].start - 0.05;
    let expected = motion.displacement(t);
    println!(
        "ground at {t:.4} s into the record: {:?}, the record {expected:?}",
        sim.world.ground.displacement
    );
    assert!(
        expected.x.abs() > 1e-4,
        "the record moved the ground: {expected:?}"
    );
    assert_eq!(sim.world.ground.displacement, expected);
}
