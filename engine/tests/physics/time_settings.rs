//! Every time setting checked against the run it implies, refused before the
//! run starts with the file, line and key: the cases that used to freeze time
//! or fill a disk (an output interval of 1e-308 s, a step of 1e-17 s, a safety
//! factor of 1e-308, a settling of 1e308 s) and the limits on steps and frames.

use engine::model::Model;
use engine::pipeline::Simulation;

use crate::common::MATERIALS;

/// A small elastic column with the given `[scene]`, `[time_step]` and
/// `[settling]` lines.
fn scene(meta: &str, time_step: &str, settling: &str) -> String {
    format!(
        r#"[scene]
name = "column"
{meta}

[time_step]
{time_step}

[settling]
{settling}

[frame]
division = "beam-column-joint"
storeys_m = [3.0]
blocks_per_column = 2
column_section = "column"

{MATERIALS}
"#
    )
}

/// The error of building the run of `text` (scene or model stage).
fn refusal(text: &str) -> String {
    let scene = match engine::scene::parse(text, "time.toml") {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    match Simulation::new(&scene, Model::from_scene(&scene)) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const META: &str = "end_time_s = 1.0\noutput_interval_s = 0.01";

#[test]
fn time_settings_that_imply_an_endless_or_huge_run_are_refused_with_their_place() {
    let cases = [
        // (scene lines, time step, settling, line, key, words)
        (
            "end_time_s = 1.0\noutput_interval_s = 1e-308",
            "safety_factor = 0.5",
            "",
            4,
            "scene.output_interval_s",
            "shorter than the time step",
        ),
        (
            "end_time_s = 1.0\noutput_interval_s = 1e-9",
            "safety_factor = 0.5",
            "",
            4,
            "scene.output_interval_s",
            "shorter than the time step",
        ),
        (
            META,
            "safety_factor = 1e-308",
            "",
            7,
            "time_step.safety_factor",
            "[0.001, 1]",
        ),
        (
            META,
            "step_s = 1e-17",
            "",
            7,
            "time_step.step_s",
            "would not advance",
        ),
        (
            META,
            "safety_factor = 0.5",
            "duration_s = 1e308",
            10,
            "settling.duration_s",
            "accepted",
        ),
        (
            "end_time_s = 1e12\noutput_interval_s = 1.0",
            "safety_factor = 0.5",
            "",
            3,
            "scene.end_time_s",
            "one day",
        ),
        (
            META,
            "safety_factor = 0.5\nmax_steps = 1000",
            "",
            3,
            "scene.end_time_s",
            "max_steps",
        ),
        (
            "end_time_s = 1000.0\noutput_interval_s = 2e-4",
            "safety_factor = 0.5",
            "",
            4,
            "scene.output_interval_s",
            "max_frames",
        ),
        (
            META,
            "safety_factor = 0.5\nmax_steps = 0.5",
            "",
            8,
            "time_step.max_steps",
            "whole number",
        ),
    ];
    for (meta, ts, settling, line, key, words) in cases {
        let err = refusal(&scene(meta, ts, settling));
        println!("{err}");
        assert!(err.contains(&format!("time.toml:{line}:")), "{err}");
        assert!(err.contains(key) && err.contains(words), "{err}");
    }
}

#[test]
fn the_limits_can_be_raised_and_a_plain_run_is_accepted() {
    let ok = |text: &str| {
        let scene = engine::scene::parse(text, "time.toml").unwrap_or_else(|e| panic!("{e}"));
        Simulation::new(&scene, Model::from_scene(&scene)).unwrap_or_else(|e| panic!("{e}"))
    };
    ok(&scene(META, "safety_factor = 0.5", ""));
    ok(&scene(
        "end_time_s = 1000.0\noutput_interval_s = 2e-4",
        "safety_factor = 0.5\nmax_frames = 6e6",
        "",
    ));
    // Just above the step is accepted: frames then come at every step.
    let probe = ok(&scene(META, "safety_factor = 0.5", ""));
    let dt = probe.time_step();
    ok(&scene(
        &format!("end_time_s = 0.01\noutput_interval_s = {:e}", dt * 1.001),
        "safety_factor = 0.5",
        "",
    ));
}
