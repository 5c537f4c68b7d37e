//! Throughput measurement shared by `rubble bench` and the criterion bench:
//! spring updates per second and wall time per simulated second for frames of
//! growing size.

use std::time::Instant;

use crate::model::Model;
use crate::pipeline::Simulation;
use crate::record::StageTiming;

/// A regular RC office frame, `bays` x `bays` bays of 6 m, `storeys` storeys
/// (4.2 m ground storey, 3.6 m above), beam-column-joint division, under
/// gravity with breakable springs: the bond stage does its full work.
pub fn frame_scene(storeys: usize, bays: usize) -> String {
    let storey_list: Vec<String> = (0..storeys)
        .map(|k| {
            if k == 0 {
                "4.2".to_string()
            } else {
                "3.6".to_string()
            }
        })
        .collect();
    let bay_list = vec!["6.0"; bays].join(", ");
    format!(
        r#"[scene]
name = "benchmark frame, {storeys} storeys, {bays} x {bays} bays"
end_time_s = 1.0
output_interval_s = 0.05

[effects]
gravity = true
spring_failure = true
damping = {{ mass_proportional_per_s = 0.5 }}

[settling]
enabled = false

[frame]
division = "beam-column-joint"
bays_x_m = [{bay_list}]
bays_y_m = [{bay_list}]
storeys_m = [{storeys}]
blocks_per_column = 4
blocks_per_beam = 6
column_section = "column"
beam_section = "beam"
slab_thickness_mm = 120

{materials}
"#,
        storeys = storey_list.join(", "),
        materials = crate::study::MATERIALS
    )
}

/// Figures of one measurement.
#[derive(Clone, Debug)]
pub struct Throughput {
    pub storeys: usize,
    pub blocks: usize,
    pub springs: usize,
    pub steps: u64,
    pub time_step: f64,
    /// Wall time of the whole step loop \[s\].
    pub wall: f64,
    /// Wall time in the bond stage alone \[s\].
    pub bond_wall: f64,
    /// Wall time of every stage (and output) \[s\].
    pub stages: Vec<StageTiming>,
    /// Bytes the bond stage moves per spring and step, from the model's
    /// layout (see [`crate::pipeline::stages::bonds::bytes_per_spring`]).
    pub bond_bytes: f64,
}

impl Throughput {
    /// Spring updates per second counting the whole step.
    pub fn updates_per_second(&self) -> f64 {
        self.springs as f64 * self.steps as f64 / self.wall
    }

    /// Spring updates per second of the bond stage alone.
    pub fn bond_updates_per_second(&self) -> f64 {
        self.springs as f64 * self.steps as f64 / self.bond_wall
    }

    /// Wall seconds per simulated second.
    pub fn wall_per_simulated_second(&self) -> f64 {
        self.wall / (self.steps as f64 * self.time_step)
    }

    /// Bytes the bond stage moves per spring and step, from the layout.
    pub fn bond_bytes_per_spring(&self) -> f64 {
        self.bond_bytes
    }

    /// The bond stage's memory traffic at its measured rate \[bytes/s\].
    pub fn bond_bandwidth(&self) -> f64 {
        self.bond_updates_per_second() * self.bond_bytes
    }
}

/// Builds the benchmark frame and runs `steps` steps of it.
pub fn measure(storeys: usize, bays: usize, steps: u64) -> Throughput {
    let text = frame_scene(storeys, bays);
    let scene = crate::scene::parse(&text, "benchmark").expect("benchmark scene is valid");
    let model = Model::from_scene(&scene);
    let springs = model.spring_count();
    let blocks = model.blocks.len();
    let bond_bytes =
        crate::pipeline::stages::bonds::bytes_per_spring(&model.springs, &model.interfaces);
    let mut sim = Simulation::new(&scene, model).expect("benchmark simulation builds");
    let t0 = Instant::now();
    for _ in 0..steps {
        sim.step().expect("benchmark stays finite");
    }
    let wall = t0.elapsed().as_secs_f64();
    let stages = sim.timings();
    let bond_wall = stages
        .iter()
        .find(|t| t.name == "bonds")
        .map_or(wall, |t| t.seconds);
    Throughput {
        storeys,
        blocks,
        springs,
        steps,
        time_step: sim.time_step(),
        wall,
        bond_wall,
        stages,
        bond_bytes,
    }
}

pub mod debris;
