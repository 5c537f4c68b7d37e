//! The model-size estimate against the generated models, and the refusal of a
//! model too large for memory before any of it is allocated.

use std::path::Path;

use engine::model::Model;
use engine::model::size::{self, MAX_MODEL_BYTES};

fn scene(name: &str) -> engine::scene::Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../models")
        .join(name);
    engine::scene::load(&path).unwrap()
}

#[test]
fn the_estimate_counts_what_the_generator_builds() {
    for name in [
        "column.toml",
        "portal-frame.toml",
        "frame-3storey-bcj.toml",
        "frame-3storey-slab.toml",
        "demolition-6storey.toml",
        "frame-10storey-elcentro.toml",
    ] {
        let scene = scene(name);
        let est = size::estimate(&scene);
        let model = Model::from_scene(&scene);
        assert_eq!(est.blocks, model.blocks.len() as u64, "{name}: blocks");
        assert_eq!(est.interfaces, model.interfaces.len() as u64, "{name}");
        assert_eq!(est.springs, model.spring_count() as u64, "{name}: springs");
        assert_eq!(est.slots, model.springs.slots() as u64, "{name}: slots");
        assert!(size::check(&scene, MAX_MODEL_BYTES).is_ok(), "{name}");
    }
}

/// A 200-storey frame of 20 x 20 bays: about two million blocks.
#[test]
fn a_model_too_large_for_memory_is_refused_with_its_estimate() {
    let scene = scene("frame-10storey-elcentro.toml");
    let mut big = scene.clone();
    big.frame.storeys = vec![3.0; 200];
    big.frame.bays_x = vec![5.0; 20];
    big.frame.bays_y = vec![5.0; 20];
    let last = |v: &Vec<usize>| *v.last().unwrap();
    big.frame.column_section = vec![last(&scene.frame.column_section); 200];
    big.frame.beam_x_section = vec![last(&scene.frame.beam_x_section); 200];
    big.frame.beam_y_section = vec![last(&scene.frame.beam_y_section); 200];
    let est = size::estimate(&big);
    assert!(est.blocks > 1_000_000, "{est:?}");
    let err = size::check(&big, MAX_MODEL_BYTES).unwrap_err().to_string();
    assert!(
        err.contains("GB of memory") && err.contains(&format!("{} blocks", est.blocks)),
        "{err}"
    );
    assert!(err.contains("frame"), "names the [frame] table: {err}");
    // The same model under a higher maximum is accepted (not generated here).
    assert!(size::check(&big, est.bytes).is_ok());
}
