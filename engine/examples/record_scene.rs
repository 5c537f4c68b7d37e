//! Runs a scene to an HDF5 recording with the engine alone (no viewer, no CLI):
//! the light build used by measurements such as docs/opensees, where
//! only the simulation is wanted.
//!
//! `cargo run --release -p engine --example record_scene -- SCENE.toml OUT.h5`

use std::sync::atomic::AtomicBool;

use engine::pipeline::Simulation;
use engine::record::{FrameSink, Recorder};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, scene, out] = args.as_slice() else {
        return Err("usage: record_scene SCENE.toml OUT.h5".into());
    };
    let scene = engine::scene::load(std::path::Path::new(scene))?;
    let model = engine::model::Model::from_scene(&scene);
    let mut sim = Simulation::new(&scene, model)?;
    if let Some(a) = &sim.header().ground_motion {
        println!(
            "ground motion scale {:?}, applied PGA {:?} g",
            a.scales, a.pga_g
        );
    }
    let recorder = Recorder::create(std::path::Path::new(out), sim.header())?;
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(recorder)];
    let stop = AtomicBool::new(false);
    let summary = sim.run(&mut sinks, &stop, &mut |_| {});
    for s in sinks {
        s.finish(&summary)?;
    }
    println!(
        "{:?} after {} steps of {:.3e} s, {:.1} s wall",
        summary.status, summary.steps, summary.time_step, summary.wall_seconds
    );
    Ok(())
}
