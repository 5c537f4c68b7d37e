//! Shared pieces of the engine's reference tests: scene text builders.

#![allow(dead_code)]

pub mod recording_bits;

use engine::model::Model;
use engine::pipeline::Simulation;
use engine::scene;

/// Materials and the 500 x 500 column and 250 x 600 beam sections (docs/ARCHITECTURE.md, "The reference problems").
#[allow(unused_imports)] // used by some test targets only
pub use engine::study::MATERIALS;

pub fn build(text: &str) -> Simulation {
    let scene = scene::parse(text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    let model = Model::from_scene(&scene);
    Simulation::new(&scene, model).unwrap_or_else(|e| panic!("{e}"))
}

/// The bundled one-bay portal frame scene.
pub fn portal() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/portal-frame.toml"
    ))
    .unwrap()
}

/// Runs to the end with no sinks and returns the simulation.
pub fn run(mut sim: Simulation) -> Simulation {
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut Vec::new(), &stop, &mut |_| {});
    assert_eq!(
        summary.status,
        engine::record::RunStatus::Completed,
        "{summary:?}"
    );
    sim
}
