//! The debris benchmark: a seeded pile of loose cuboids (a scene's
//! `[[cuboids.pile]]`) dropped onto the ground and each other, run by the
//! production step (`Simulation`), with the stability figures that let it be
//! compared with another engine on the same blocks: the deepest overlap at the
//! end, the drift of the pile while it should rest, the kinetic energy left,
//! the bodies asleep and the sweep-cap hits once at rest.

use std::time::Instant;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::contact::broad_phase::{Aabb, BroadPhase};
use crate::contact::narrow_phase::{BoxPose, MAX_POINTS, RawContact, cuboid_cuboid};
use crate::model::Model;
use crate::pipeline::Simulation;
use crate::scene::{self, Cuboid, Scene};

/// Step of the benchmark \[s\].
pub const DT: f64 = 1e-3;
/// Edges of each cuboid \[m\] (a broken column piece).
pub const SIZE: [f64; 3] = [0.3, 0.3, 1.0];
/// Density \[kg/m³\].
pub const DENSITY: f64 = 2500.0;
/// Friction coefficient of every contact, block–block and block–ground.
pub const FRICTION: f64 = 0.6;
/// Time over which the drift of the pile is measured, at the end \[s\].
pub const REST_WINDOW: f64 = 0.5;

/// The benchmark scene: `n` cuboids on a 1.2 m grid in two layers (centres at
/// 1.5 m and 3 m), in random orientations with random horizontal velocities
/// up to ±0.5 m/s, `seconds` long at [`DT`]; at most `sweeps` contact sweeps
/// per island and step.
pub fn scene_text(n: usize, seconds: f64, sweeps: u32) -> String {
    format!(
        r#"[scene]
name = "debris benchmark, {n} cuboids"
end_time_s = {seconds:?}
output_interval_s = {seconds:?}

[effects]
gravity = true
spring_failure = false
contacts = true

[settling]
enabled = false

[time_step]
step_s = {DT:?}

[contact]
friction = {FRICTION:?}
max_iterations = {sweeps}

[[cuboids.pile]]
count = {n}
size_m = [{:?}, {:?}, {:?}]
spacing_m = 1.2
layers = 2
bottom_m = 1.5
layer_height_m = 1.5
tilt_deg = 180.0
yaw_deg = 180.0
speed_m_s = 1.0
seed = 7
density_kg_m3 = {DENSITY:?}
"#,
        SIZE[0], SIZE[1], SIZE[2]
    )
}

/// The validated benchmark scene.
pub fn scene(n: usize, seconds: f64, sweeps: u32) -> Scene {
    scene::parse(&scene_text(n, seconds, sweeps), "debris benchmark")
        .expect("the debris benchmark scene is valid")
}

/// Pose of one cuboid at an instant.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    pub centre: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
}

/// Stability of a pile at the end of a run, measured the same way for every engine.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stability {
    /// Kinetic energy, translational and rotational \[J\].
    pub kinetic: f64,
    /// Deepest vertex below the ground \[m\] (≤ 0).
    pub below_ground: f64,
    /// Deepest overlap of two cuboids \[m\] (≤ 0).
    pub overlap: f64,
    /// Largest displacement of a cuboid over the last [`REST_WINDOW`] \[m\].
    pub drift: f64,
    /// Bodies the engine holds asleep.
    pub asleep: usize,
}

/// What a run of the benchmark gives.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub blocks: usize,
    pub steps: u64,
    /// Wall time of the step loop \[s\].
    pub wall: f64,
    pub stability: Stability,
    /// Island sweep caps hit over the whole run and over the last [`REST_WINDOW`].
    pub cap_hits: u64,
    pub cap_hits_at_rest: u64,
}

impl Outcome {
    pub fn body_steps_per_second(&self) -> f64 {
        self.blocks as f64 * self.steps as f64 / self.wall
    }
}

/// Runs `n` cuboids for `seconds` through [`Simulation::step`].
pub fn run(n: usize, seconds: f64, sweeps: u32) -> Outcome {
    let scene = scene(n, seconds, sweeps);
    let mut sim =
        Simulation::new(&scene, Model::from_scene(&scene)).expect("the debris benchmark builds");
    let steps = (seconds / DT).round() as u64;
    let window = (REST_WINDOW / DT).round() as u64;
    let mut before = Vec::new();
    let mut caps_before = 0;
    let t0 = Instant::now();
    for k in 0..steps {
        if k + window == steps {
            before = poses(&sim);
            caps_before = sim.world.contact.totals.cap_hits;
        }
        sim.step().expect("the debris benchmark stays finite");
    }
    let wall = t0.elapsed().as_secs_f64();
    let w = &sim.world;
    let half = Vector3::from(SIZE) * 0.5;
    Outcome {
        blocks: n,
        steps,
        wall,
        stability: stability(
            &before,
            &poses(&sim),
            &half,
            w.kinetic_energy(),
            w.contact.step.asleep,
        ),
        cap_hits: u64::from(w.contact.totals.cap_hits),
        cap_hits_at_rest: u64::from(w.contact.totals.cap_hits - caps_before),
    }
}

fn poses(sim: &Simulation) -> Vec<Pose> {
    let b = &sim.world.bodies.blocks;
    b.position
        .iter()
        .zip(&b.orientation)
        .map(|(c, q)| Pose {
            centre: *c,
            orientation: *q,
        })
        .collect()
}

/// The stability figures of the end poses `after` (and `before`, the poses
/// [`REST_WINDOW`] earlier) of cuboids of half-extents `half`.
pub fn stability(
    before: &[Pose],
    after: &[Pose],
    half: &Vector3<f64>,
    kinetic: f64,
    asleep: usize,
) -> Stability {
    let rotations: Vec<Matrix3<f64>> = after
        .iter()
        .map(|p| p.orientation.to_rotation_matrix().into_inner())
        .collect();
    let reach = |r: &Matrix3<f64>| {
        Vector3::from_fn(|i, _| (0..3).map(|j| (r[(i, j)] * half[j]).abs()).sum())
    };
    let boxes: Vec<Aabb> = after
        .iter()
        .zip(&rotations)
        .map(|(p, r)| Aabb {
            min: p.centre - reach(r),
            max: p.centre + reach(r),
        })
        .collect();
    let below_ground = boxes.iter().map(|b| b.min.z).fold(0.0, f64::min);
    let mut pairs = Vec::new();
    BroadPhase::new().find_pairs(&boxes, |_| true, |_, _| true, &mut pairs);
    let mut out = [RawContact::default(); MAX_POINTS];
    let mut overlap: f64 = 0.0;
    for &(i, j) in &pairs {
        let pose = |k: usize| BoxPose {
            centre: &after[k].centre,
            orientation: &after[k].orientation,
            rotation: &rotations[k],
            half_extents: half,
        };
        let n = cuboid_cuboid(&pose(i as usize), &pose(j as usize), 0.0, &mut out);
        overlap = out[..n].iter().map(|c| c.gap).fold(overlap, f64::min);
    }
    let drift = before
        .iter()
        .zip(after)
        .map(|(a, b)| (a.centre - b.centre).norm())
        .fold(0.0, f64::max);
    Stability {
        kinetic,
        below_ground,
        overlap,
        drift,
        asleep,
    }
}

/// The cuboids of the benchmark scene, for another engine to start from.
pub fn cuboids(n: usize) -> Vec<Cuboid> {
    scene(n, 1.0, 50).cuboids
}
