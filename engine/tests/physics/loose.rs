//! Scenes of loose cuboids (`[[cuboids.block]]`) run by the production step,
//! `Simulation::step`: the contact known-answer tests and the hard cases.

#![allow(dead_code)]

use nalgebra::{UnitQuaternion, Vector3};

use engine::contact::{ContactParams, ContactStats};
use engine::model::Model;
use engine::pipeline::stages::contacts;
use engine::pipeline::{Simulation, World};
use engine::scene;

/// One cuboid of a test scene.
#[derive(Clone, Debug)]
pub struct Block {
    centre: [f64; 3],
    half: [f64; 3],
    /// Roll, pitch, yaw \[rad\].
    rpy: (f64, f64, f64),
    velocity: [f64; 3],
    spin: [f64; 3],
    fixed: bool,
}

/// A concrete cuboid (the default density, 2500 kg/m³) centred at `centre`.
pub fn block(centre: [f64; 3], half: [f64; 3]) -> Block {
    Block {
        centre,
        half,
        rpy: (0.0, 0.0, 0.0),
        velocity: [0.0; 3],
        spin: [0.0; 3],
        fixed: false,
    }
}

impl Block {
    pub fn fixed(mut self) -> Block {
        self.fixed = true;
        self
    }

    pub fn turned(mut self, q: UnitQuaternion<f64>) -> Block {
        self.rpy = q.euler_angles();
        self
    }

    pub fn moving(mut self, v: Vector3<f64>) -> Block {
        self.velocity = v.into();
        self
    }

    pub fn spinning(mut self, w: Vector3<f64>) -> Block {
        self.spin = w.into();
        self
    }

    fn toml(&self) -> String {
        let v = |a: [f64; 3]| format!("[{:?}, {:?}, {:?}]", a[0], a[1], a[2]);
        let (r, p, y) = self.rpy;
        format!(
            "[[cuboids.block]]\nsize_m = {}\nposition_m = {}\norientation_deg = {}\n\
             velocity_m_s = {}\nangular_velocity_rad_s = {}\nfixed = {}\n",
            v(self.half.map(|h| 2.0 * h)),
            v(self.centre),
            v([r.to_degrees(), p.to_degrees(), y.to_degrees()]),
            v(self.velocity),
            v(self.spin),
            self.fixed
        )
    }
}

/// The text of a scene of `cuboids` (TOML of `[[cuboids.*]]` tables) with
/// contacts, no springs and no settling, at a fixed step `dt`.
pub fn scene_text(cuboids: &str, gravity: bool, dt: f64, extra: &str) -> String {
    format!(
        "[scene]\nname = \"loose cuboids\"\nend_time_s = 100.0\noutput_interval_s = 1.0\n\n\
         [effects]\ngravity = {gravity}\nspring_failure = false\ncontacts = true\n\n\
         [settling]\nenabled = false\n\n[time_step]\nstep_s = {dt:?}\n\n{extra}\n{cuboids}"
    )
}

/// A scene of loose cuboids and the simulation of it.
pub struct Loose {
    pub sim: Simulation,
    pub scene: scene::Scene,
}

impl Loose {
    /// `blocks` on the ground under gravity (or not), at `dt`.
    pub fn new(blocks: &[Block], gravity: bool, dt: f64) -> Loose {
        Loose::with(blocks, gravity, dt, "")
    }

    /// As [`Loose::new`], with `extra` scene tables (e.g. `[contact]`).
    pub fn with(blocks: &[Block], gravity: bool, dt: f64, extra: &str) -> Loose {
        let cuboids: String = blocks.iter().map(Block::toml).collect();
        Loose::from_text(&scene_text(&cuboids, gravity, dt, extra))
    }

    pub fn from_text(text: &str) -> Loose {
        let scene = scene::parse(text, "loose.toml").unwrap_or_else(|e| panic!("{e}"));
        let model = Model::from_scene(&scene);
        let sim = Simulation::new(&scene, model).unwrap_or_else(|e| panic!("{e}"));
        Loose { sim, scene }
    }

    /// The contact parameters the scene's `[contact]` gives the stage.
    pub fn params(&self) -> ContactParams {
        contacts::params(&self.scene.contact)
    }

    pub fn w(&self) -> &World {
        &self.sim.world
    }

    /// One production step (it checks the state stays finite); the contact
    /// figures of the step.
    pub fn step(&mut self) -> ContactStats {
        self.sim.step().unwrap_or_else(|e| panic!("{e}"));
        self.sim.world.contact.step
    }

    /// Kinetic plus gravitational potential energy (from z = 0 of each
    /// block's reference, the origin before a run) \[J\].
    pub fn energy(&self) -> f64 {
        self.w().kinetic_energy() + self.w().potential_energy()
    }

    /// Asserts the contact energy balance since the start (energy `e0`): what
    /// the blocks lost is what the impacts and friction took, less the
    /// position correction's work, within 0.1 % of it.
    pub fn assert_contact_balance(&self, e0: f64) {
        let t = &self.w().contact.totals;
        let lost = t.impact_loss + t.friction_loss - t.correction_work;
        assert!(
            (e0 - self.energy() - lost).abs() < 1e-3 * lost,
            "{e0} {} {lost}",
            self.energy()
        );
    }

    /// Largest energy allowed: the start plus what velocity Verlet shows at
    /// rest. A resting block leaves each step at ½gΔt upward (the contact
    /// impulse of a whole step comes after the second half-kick), so its
    /// end-of-step energy sits up to ½m(gΔt)² above its true value.
    pub fn ceiling(&self, e0: f64) -> f64 {
        let w = self.w();
        let b = &w.bodies.blocks;
        let g_dt = w.params.gravity.norm() * w.params.dt;
        let slack: f64 = (0..b.len())
            .filter(|&i| !b.kinematic[i])
            .map(|i| 0.5 * b.mass[i] * g_dt * g_dt)
            .sum();
        e0 + slack + 1e-9 * e0.abs()
    }

    /// Height of block `i`'s lowest vertex \[m\].
    pub fn lowest(&self, i: usize) -> f64 {
        lowest(self.w(), i)
    }
}

/// Height of block `i`'s lowest vertex in `w` \[m\].
pub fn lowest(w: &World, i: usize) -> f64 {
    let b = &w.bodies.blocks;
    let reach: f64 = (0..3)
        .map(|j| (b.rotation[i][(2, j)] * b.half_extents[i][j]).abs())
        .sum();
    b.position[i].z - reach
}
