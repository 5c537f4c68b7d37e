//! Results a run reports, against known answers: the vertical reaction under
//! gravity is the weight, the base shear under a static lateral load is the
//! load, a frame riding the ground is measured relative to it, a standing
//! frame reports no collapse and no debris, a frame that loses its support
//! does (docs/results.md).

use crate::common;
use std::sync::{Arc, Mutex};

use engine::pipeline::Simulation;
use engine::record::{Event, Frame, FrameSink, ResponseSample, RunSummary, SinkError};

/// Keeps the response samples and frame times a run sends.
#[derive(Clone, Default)]
struct Samples(Arc<Mutex<(Vec<ResponseSample>, Vec<Frame>)>>);

impl FrameSink for Samples {
    fn frame(&mut self, frame: Frame) -> Result<(), SinkError> {
        self.0.lock().unwrap().1.push(frame);
        Ok(())
    }
    fn events(&mut self, _: &[Event]) -> Result<(), SinkError> {
        Ok(())
    }
    fn response(&mut self, s: &ResponseSample) -> Result<(), SinkError> {
        self.0.lock().unwrap().0.push(s.clone());
        Ok(())
    }
    fn finish(self: Box<Self>, _: &RunSummary) -> Result<(), SinkError> {
        Ok(())
    }
}

fn run(text: &str) -> (Simulation, Vec<ResponseSample>, Vec<Frame>) {
    let mut sim = common::build(text);
    let samples = Samples::default();
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(samples.clone())];
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut sinks, &stop, &mut |_| {});
    assert_eq!(summary.status, engine::record::RunStatus::Completed);
    let (r, f) = std::mem::take(&mut *samples.0.lock().unwrap());
    (sim, r, f)
}

fn model(name: &str) -> String {
    std::fs::read_to_string(format!("{}/../models/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Ground motion paths in the scene are relative to models/.
fn in_models(text: &str) -> engine::pipeline::Simulation {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/test.toml");
    let scene = engine::scene::parse(text, file).unwrap_or_else(|e| panic!("{e}"));
    let model = engine::model::Model::from_scene(&scene);
    Simulation::new(&scene, model).unwrap_or_else(|e| panic!("{e}"))
}

fn run_in_models(text: &str) -> (Simulation, Vec<ResponseSample>) {
    let mut sim = in_models(text);
    let samples = Samples::default();
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(samples.clone())];
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = sim.run(&mut sinks, &stop, &mut |_| {});
    assert_eq!(summary.status, engine::record::RunStatus::Completed);
    let (r, _) = std::mem::take(&mut *samples.0.lock().unwrap());
    (sim, r)
}

#[test]
fn under_gravity_the_vertical_reaction_is_the_weight() {
    let text = common::portal().replace("end_time_s = 1.0", "end_time_s = 0.1");
    let (sim, samples, frames) = run(&text);
    assert_eq!(samples.len(), frames.len(), "one response row per frame");
    let b = &sim.world.bodies.blocks;
    let weight: f64 = (0..b.len())
        .filter(|&i| !b.kinematic[i])
        .map(|i| b.mass[i] * engine::scene::G)
        .sum();
    let last = samples.last().unwrap();
    println!(
        "vertical reaction {:.1} N, weight {weight:.1} N",
        last.vertical_reaction
    );
    let err = (last.vertical_reaction - weight).abs() / weight;
    assert!(
        err < 0.01,
        "vertical reaction {:.1} N, weight {weight:.1} N",
        last.vertical_reaction
    );
    assert!(last.base_shear[0].abs() < 1e-3 * weight, "{last:?}");
    let c = sim.collapse().unwrap();
    assert!(!c.collapsed);
    assert!(sim.debris().is_none());
}

#[test]
fn under_a_static_lateral_load_the_base_shear_is_the_load() {
    // The cantilever column: 20 kN at the tip along x, ramped in and settled.
    let text = model("column.toml").replace("end_time_s = 0.5", "end_time_s = 0.1");
    let (_, samples, _) = run(&text);
    let last = samples.last().unwrap();
    println!("base shear {:?} N under 20 kN", last.base_shear);
    let err = (last.base_shear[0] - 20e3).abs() / 20e3;
    assert!(
        err < 0.01,
        "base shear {:?} N for a 20 kN load",
        last.base_shear
    );
    assert!(last.base_shear[1].abs() < 20.0, "{last:?}");
    // One storey: the tip over the height is the drift ratio (both measured
    // from t = 0, when the settled load was already on).
    assert_eq!(last.drift_ratio.len(), 1);
    let d = last.floor_displacement[0][0] / 4.0;
    assert!((last.drift_ratio[0][0] - d).abs() < 1e-12);
}

#[test]
fn a_frame_riding_the_ground_drifts_only_elastically_and_leaves_no_debris() {
    // The elastic portal on the first second of El Centro played four times
    // slower: the ground travels far, the frame rides it almost rigidly.
    let text = format!(
        "{}\n[ground_motion]\nx = \"../assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2\"\n\
         target_pga_g = 0.2\nduration_s = 1.0\ntime_scale = 4.0\n",
        common::portal()
            .replace("end_time_s = 1.0", "end_time_s = 4.0")
            .replace(
                "spring_failure = true",
                "spring_failure = false\ncontacts = true"
            )
            .replace("duration_s = 1.0", "duration_s = 0.3")
            .replace("ramp_s = 0.4", "ramp_s = 0.1")
    );
    let (sim, samples) = run_in_models(&text);
    let main: Vec<&ResponseSample> = samples.iter().filter(|s| s.time >= 0.0).collect();
    let peak =
        |f: &dyn Fn(&ResponseSample) -> f64| main.iter().map(|s| f(s).abs()).fold(0.0, f64::max);
    let ground = peak(&|s| s.ground_displacement[0]);
    let roof = peak(&|s| s.floor_displacement[0][0]);
    println!("riding the ground: ground {ground:.4} m, roof relative {roof:.5} m");
    assert!(ground > 0.05, "the ground moved {ground} m");
    assert!(
        roof < 0.05 * ground,
        "roof {roof} m relative to the ground, which moved {ground} m"
    );
    let c = sim.collapse().unwrap();
    assert!(!c.collapsed, "{c:?}");
    assert!(sim.debris().is_none());
    assert!((c.peaks.roof_displacement - roof).abs() < 1e-12);
    assert!(c.peaks.ground[2] >= ground);
    assert!(
        c.peaks.drift[0] < 0.05 * ground / 3.6,
        "{:?}",
        c.peaks.drift
    );
}

#[test]
fn the_three_storey_frame_under_el_centro_stands() {
    // The bundled scene through the first 2.5 s of the record, where its
    // first springs break.
    let text = model("frame-3storey-elcentro.toml")
        .replace("end_time_s = 8.0", "end_time_s = 2.5")
        .replace("target_pga_g = 0.8", "target_pga_g = 0.8\nduration_s = 2.5");
    let (sim, samples) = run_in_models(&text);
    let c = sim.collapse().unwrap();
    println!(
        "El Centro 2.5 s: collapsed {}, peak drift {:?}, roof drop {:.4} m, {:?}",
        c.collapsed, c.peaks.drift, c.roof_drop, c.damage
    );
    assert!(!c.collapsed, "{c:?}");
    assert!(c.mode.is_none() && c.duration.is_none());
    assert!(sim.debris().is_none());
    assert_eq!(c.peaks.drift.len(), 3);
    assert!(
        c.peaks.drift.iter().all(|&d| d > 0.0 && d < 0.05),
        "{:?}",
        c.peaks.drift
    );
    assert!(samples.iter().all(|s| s.drift_ratio.len() == 3));
    let m: Vec<String> = sim_metrics(&sim);
    assert!(m.contains(&"peak_drift_ratio_storey_3".to_string()));
    assert!(
        !m.iter()
            .any(|n| n.starts_with("debris_") || n == "collapse_duration_s")
    );
}

fn sim_metrics(sim: &Simulation) -> Vec<String> {
    sim.collapse()
        .unwrap()
        .metrics()
        .into_iter()
        .map(|(n, _)| n)
        .collect()
}

#[test]
fn the_frame_without_its_front_columns_collapses() {
    let text =
        model("frame-3storey-column-removal.toml").replace("end_time_s = 5.0", "end_time_s = 1.5");
    let (sim, _) = run_in_models(&text);
    let c = sim.collapse().unwrap();
    println!(
        "column removal 1.5 s: collapse at {:?}, storeys {:?}, mode {:?}",
        c.collapse_time, c.storey_failures, c.mode
    );
    assert!(c.collapsed, "{c:?}");
    assert_eq!(c.storey_failures.first().map(|f| f.0), Some(1), "{c:?}");
    assert!(c.mode.is_some());
    let d = sim.debris().expect("a collapse leaves debris");
    assert!(d.max_height > 0.0);
    let m = sim_metrics(&sim);
    assert!(m.contains(&"collapse_time_s".to_string()));
}
