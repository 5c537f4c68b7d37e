//! Free fall of a frame whose ground-storey columns are all removed at t = 0
//! (a 2-storey, 1-bay planar frame: 4.2 m and 3.6 m storeys, 6 m bay), after
//! gravity settling, with damping off and contacts on. The upper structure drops
//! as a rigid body, so its lowest point reaches the ground after
//! `τ = (v0 + sqrt(v0² + 2 g h)) / g` from its height `h` and downward speed `v0`
//! at the instant of the removal (`sqrt(2h/g)` from rest); measured is the time
//! of its first impact.

use std::sync::{Arc, Mutex};

use super::{MATERIALS, Settings, StudyError, build, lowest_point, probe, run_to_end};
use crate::pipeline::Phase;
use crate::scene::G;

const NAME: &str = "free fall";

fn scene(s: &Settings) -> String {
    format!(
        r#"
[scene]
name = "free fall"
end_time_s = 0.95
output_interval_s = 0.05

[effects]
gravity = true
spring_failure = false
contacts = true

[settling]
duration_s = 0.6
ramp_s = 0.3
damping_per_s = 30.0

[frame]
division = "beam-column-joint"
bays_x_m = [6.0]
storeys_m = [4.2, 3.6]
blocks_per_column = {n}
blocks_per_beam = {n}
column_section = "column"
beam_section = "beam"

[[events]]
at_s = 0.0
action = "remove"
select = {{ kind = "column", storey = 1 }}

{tables}
{MATERIALS}
"#,
        n = s.blocks_per_member,
        tables = s.tables()
    )
}

#[derive(Default)]
struct Watch {
    /// Time, lowest point and the mean downward speed at the first main step.
    start: Option<(f64, f64, f64)>,
    first_impact: Option<f64>,
}

/// (expected, measured) time to the ground in ms, and the steps.
pub fn run(s: &Settings) -> Result<(f64, f64, u64), StudyError> {
    let mut sim = build(NAME, &scene(s))?;
    let watch = Arc::new(Mutex::new(Watch::default()));
    probe(&mut sim, &watch, |w, st| {
        if w.params.phase != Phase::Main {
            return;
        }
        let b = &w.bodies.blocks;
        let falling: Vec<usize> = (0..b.len())
            .filter(|&i| !b.kinematic[i] && !w.bodies.removed[i])
            .collect();
        if st.start.is_none() {
            let low = falling
                .iter()
                .map(|&i| lowest_point(&w.bodies.blocks, i))
                .fold(f64::INFINITY, f64::min);
            let mass: f64 = falling.iter().map(|&i| b.mass[i]).sum();
            let v: f64 = falling
                .iter()
                .map(|&i| -b.velocity[i].z * b.mass[i])
                .sum::<f64>()
                / mass;
            st.start = Some((w.clock.time, low, v));
        }
        if st.first_impact.is_none() && w.contact.totals.impacts > 0 {
            st.first_impact = Some(w.clock.time);
        }
    });
    let steps = run_to_end(NAME, &mut sim)?;
    let st = watch.lock().unwrap();
    let (t0, h, v0) = st.start.ok_or(StudyError::NoAnswer {
        problem: NAME,
        message: "the main phase never started".into(),
    })?;
    let hit = st.first_impact.ok_or(StudyError::NoAnswer {
        problem: NAME,
        message: "the upper structure never reached the ground".into(),
    })?;
    let expected = t0 + (v0 + (v0 * v0 + 2.0 * G * h).sqrt()) / G;
    Ok((expected * 1e3, hit * 1e3, steps))
}
