//! Every scene under models/ loads, builds, takes a few finite steps, and builds
//! exactly the stages its effects call for.

use engine::model::Model;
use engine::pipeline::Simulation;

#[test]
fn every_bundled_scene_builds_the_stages_it_calls_for() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../models");
    let mut scenes: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 8, "{scenes:?}");
    for path in scenes {
        let scene = engine::scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let model = Model::from_scene(&scene);
        let mut sim = Simulation::new(&scene, model).unwrap_or_else(|e| panic!("{e}"));
        let names = sim.stage_names();
        let has = |s: &str| names.contains(&s);
        let who = path.display();
        assert_eq!(has("contacts"), scene.effects.contacts, "{who}: {names:?}");
        assert_eq!(
            has("ground motion"),
            scene.ground_motion.is_some(),
            "{who}: {names:?}"
        );
        assert_eq!(has("events"), !scene.events.is_empty(), "{who}: {names:?}");
        assert_eq!(has("gravity"), scene.effects.gravity, "{who}: {names:?}");
        assert_eq!(
            has("pushover"),
            scene.pushover.is_some(),
            "{who}: {names:?}"
        );
        for _ in 0..20 {
            sim.step().unwrap_or_else(|e| panic!("{who}: {e}"));
        }
    }
}
