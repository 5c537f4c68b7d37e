//! "Simulate only the effects a scene calls for": the stage list follows the
//! scene, and stages that are built do no work until their effect appears.

use crate::common;
use crate::common::portal;

#[test]
fn scene_without_ground_motion_or_contacts_builds_neither_stage() {
    let sim = common::build(&portal());
    let names = sim.stage_names();
    assert_eq!(
        names,
        ["integrate", "gravity", "bonds", "damping", "integrate"]
    );
    assert!(
        !names.contains(&"ground motion")
            && !names.contains(&"contacts")
            && !names.contains(&"events")
    );
}

#[test]
fn ground_motion_and_contacts_are_built_when_asked_for() {
    let text = portal().replace(
        "spring_failure = true",
        "spring_failure = true\ncontacts = true",
    ) + "\n[ground_motion]\nx = \"../assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2\"\ntarget_pga_g = 0.1\n";
    let scene = engine::scene::parse(
        &text,
        concat!(env!("CARGO_MANIFEST_DIR"), "/../models/x.toml"),
    )
    .unwrap();
    let model = engine::model::Model::from_scene(&scene);
    let sim = engine::pipeline::Simulation::new(&scene, model).unwrap();
    let names = sim.stage_names();
    assert!(
        names.contains(&"ground motion") && names.contains(&"contacts"),
        "{names:?}"
    );
}

#[test]
fn bonds_that_never_break_never_run_the_broad_phase() {
    // Contacts asked for, but elastic springs never separate: nothing is free.
    let text = portal()
        .replace(
            "spring_failure = true",
            "spring_failure = false\ncontacts = true",
        )
        .replace("end_time_s = 1.0", "end_time_s = 0.3");
    let sim = common::run(common::build(&text));
    assert!(sim.stage_names().contains(&"contacts"));
    assert_eq!(sim.world.contact.totals.broad_phase_runs, 0);
    // Cut one interface: from then on the broad phase works every step.
    let text = text.replace("end_time_s = 0.3", "end_time_s = 0.1")
        + "\n[[events]]\nat_s = 0.05\naction = \"cut\"\nselect = { kind = \"beam\", blocks = [14] }\n";
    let sim = common::run(common::build(&text));
    assert!(sim.world.contact.totals.broad_phase_runs > 0);
}
