//! Shared pieces of the engine's reference tests: scene text builders.

#![allow(dead_code)]

use engine::model::Model;
use engine::pipeline::Simulation;
use engine::scene;

/// Materials and a 500 x 500 column section with 8 bars of 22 mm (DESIGN §8).
pub const MATERIALS: &str = r#"
[materials.concrete.C30]
fc_mpa = 20.1
ft_mpa = 2.01
ec_mpa = 30000
eps_co = 0.002
eps_cu = 0.0033
density_kg_m3 = 2500

[materials.steel.HRB335]
fy_mpa = 335
es_mpa = 200000

[sections.column]
b_mm = 500
h_mm = 500
cover_mm = 30
concrete = "C30"
steel = "HRB335"
bars = { layout = "perimeter", count = 8, diameter_mm = 22 }
stirrups = { diameter_mm = 8, legs = 2, spacing_mm = 100 }

[sections.beam]
b_mm = 250
h_mm = 600
cover_mm = 30
concrete = "C30"
steel = "HRB335"
bars = { layout = "top-bottom", top = 3, bottom = 3, diameter_mm = 20 }
stirrups = { diameter_mm = 8, legs = 2, spacing_mm = 150 }
"#;

pub fn build(text: &str) -> Simulation {
    let scene = scene::parse(text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    let model = Model::from_scene(&scene);
    Simulation::new(&scene, model).unwrap_or_else(|e| panic!("{e}"))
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
