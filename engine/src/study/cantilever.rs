//! Elastic cantilever column (4 m, 500 × 500 mm, 8 bars of 22 mm) against beam
//! theory with shear (Timoshenko): the static tip deflection under a 20 kN tip
//! load, and the first free-vibration period (Dunkerley's combination of the
//! bending and shear frequencies). Springs are linear (`spring_failure = false`).

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use super::{MATERIALS, Settings, StudyError, build, probe, run_to_end};

const NAME: &str = "cantilever";
/// Length \[m\] and tip load \[N\].
pub const LENGTH: f64 = 4.0;
pub const LOAD: f64 = 20e3;

/// The cantilever's scene: `blocks` blocks, linear springs, no gravity, run
/// to `end_s`; `damping` is an `[effects]` line (or empty), `settling` adds the
/// second of heavily damped settling a static load is ramped in, and `extra`
/// is appended (loads, events, model tables). The study and the engine's
/// reference tests build the same column from here.
pub fn scene_text(blocks: u32, end_s: f64, damping: &str, settling: bool, extra: &str) -> String {
    let settling = if settling {
        "[settling]\nduration_s = 1.0\nramp_s = 0.3\ndamping_per_s = 60.0\n"
    } else {
        ""
    };
    format!(
        r#"
[scene]
name = "cantilever"
end_time_s = {end_s}
output_interval_s = 0.01

[effects]
gravity = false
spring_failure = false
{damping}

{settling}
[frame]
division = "beam-column-joint"
storeys_m = [{LENGTH}]
blocks_per_column = {blocks}
column_section = "column"

{extra}
{MATERIALS}
"#
    )
}

fn scene(s: &Settings, extra: &str, damping: &str) -> String {
    let end = if damping.is_empty() { 0.3 } else { 0.02 };
    let extra = format!("{}\n{extra}", s.tables());
    scene_text(s.blocks_per_member, end, damping, true, &extra)
}

/// `[[events]]` giving the column's `blocks` blocks (above the foundation,
/// block 0) initial velocities in the first mode's shape, 0.05 m/s at the tip.
pub fn first_mode_kick(blocks: u32) -> String {
    let n = blocks as usize;
    let l = LENGTH / n as f64;
    let mut extra = String::new();
    for k in 0..n {
        let z = l * (k as f64 + 0.5);
        let phi = 1.0 - (PI * z / (2.0 * LENGTH)).cos();
        extra.push_str(&format!(
            "[[events]]\nat_s = 0.0\naction = \"impulse\"\nvelocity_m_s = [{:.6}, 0, 0]\nselect = {{ blocks = [{}] }}\n",
            0.05 * phi,
            k + 1
        ));
    }
    extra
}

/// Section properties as modelled: gross concrete plus bars.
pub struct Section {
    /// Bending stiffness \[N m²\].
    pub ei: f64,
    /// Shear stiffness \[N\].
    pub ga: f64,
    /// \[kg/m\].
    pub mass_per_length: f64,
}

/// The 500 × 500 column with 8 bars of 22 mm.
pub fn section() -> Section {
    let (b, h) = (0.5f64, 0.5f64);
    let (ec, es) = (30e9, 200e9);
    let (gc, gs) = (ec / 2.4, es / 2.6);
    let a_bar = PI * 0.011f64.powi(2);
    // 8 bars at 30 + 8 + 11 mm from the faces: 3 per face.
    let e = 0.25 - 0.049;
    Section {
        ei: ec * b * h.powi(3) / 12.0 + es * a_bar * 6.0 * e * e,
        ga: 5.0 / 6.0 * gc * b * h + gs * 8.0 * a_bar,
        mass_per_length: 2500.0 * b * h,
    }
}

/// Beam theory with shear: the deflection under [`LOAD`] at a lever arm `arm` \[m\].
pub fn deflection_at(arm: f64) -> f64 {
    let p = section();
    LOAD * arm.powi(3) / (3.0 * p.ei) + LOAD * arm / p.ga
}

/// Beam-theory deflection at the load point. The load acts at the centre of the
/// top block, which is rigid above the last interface: the elastic length is
/// `L − l/2` for blocks of length `l`.
pub fn expected_deflection(blocks: u32) -> f64 {
    deflection_at(LENGTH - LENGTH / blocks as f64 / 2.0)
}

/// First period of the uniform Timoshenko cantilever, Dunkerley's estimate \[s\].
pub fn expected_period() -> f64 {
    let p = section();
    let beta = 1.875_104_07_f64;
    let w_bend = beta * beta * (p.ei / (p.mass_per_length * LENGTH.powi(4))).sqrt();
    let w_shear = PI / (2.0 * LENGTH) * (p.ga / p.mass_per_length).sqrt();
    let w = (1.0 / (1.0 / (w_bend * w_bend) + 1.0 / (w_shear * w_shear))).sqrt();
    2.0 * PI / w
}

/// Tip deflection after settling under the ramped tip load: (expected, measured)
/// in mm, and the steps taken.
pub fn deflection(s: &Settings) -> Result<(f64, f64, u64), StudyError> {
    let load = format!(
        "[[loads]]\nselect = {{ kind = \"column\", end = \"top\" }}\nforce_kn = [{}, 0, 0]\n",
        LOAD / 1e3
    );
    let text = scene(s, &load, "damping = { mass_proportional_per_s = 60.0 }");
    let mut sim = build(NAME, &text)?;
    let steps = run_to_end(NAME, &mut sim)?;
    let top = s.blocks_per_member as usize; // block 0 is the foundation
    let x0 = sim.header().model.initial_positions[top][0];
    let got = sim.world.bodies.blocks.position[top].x - x0;
    Ok((
        expected_deflection(s.blocks_per_member) * 1e3,
        got * 1e3,
        steps,
    ))
}

/// Free vibration from initial velocities in the first mode's shape, undamped;
/// the period from the mean spacing of the top's downward zero crossings:
/// (expected, measured) in ms, and the steps.
pub fn period(s: &Settings) -> Result<(f64, f64, u64), StudyError> {
    let n = s.blocks_per_member as usize;
    let extra = first_mode_kick(s.blocks_per_member);
    let mut sim = build(NAME, &scene(s, &extra, ""))?;
    let top = n;
    let x0 = sim.header().model.initial_positions[top][0];
    // (last offset, last time, crossing times)
    let state = Arc::new(Mutex::new((0.0f64, 0.0f64, Vec::<f64>::new())));
    probe(&mut sim, &state, move |w, (last, t_last, crossings)| {
        let x = w.bodies.blocks.position[top].x - x0;
        if *last > 0.0 && x <= 0.0 {
            crossings.push(*t_last + (w.clock.time - *t_last) * *last / (*last - x));
        }
        *last = x;
        *t_last = w.clock.time;
    });
    let steps = run_to_end(NAME, &mut sim)?;
    let c = &state.lock().unwrap().2;
    if c.len() < 3 {
        return Err(StudyError::NoAnswer {
            problem: NAME,
            message: format!("only {} zero crossings of the tip", c.len()),
        });
    }
    let measured = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    Ok((expected_period() * 1e3, measured * 1e3, steps))
}
