//! Drop test: the top block of a 500 × 500 mm column is released flat from
//! 1 m above the foundation by removing the blocks under it at t = 0 (no
//! settling, so it starts at rest and unstressed). It hits the foundation and the
//! ground at `v = sqrt(2 g h)` and rebounds to `e(v)² h`, `e` from the impact law.

use std::sync::{Arc, Mutex};

use super::{ImpactLaw, MATERIALS, Settings, StudyError, build, lowest_point, probe, run_to_end};
use crate::contact::RestitutionLaw;
use crate::scene::G;

const NAME: &str = "rebound";
/// Drop height \[m\]: the removed blocks' length.
pub const HEIGHT: f64 = 1.0;
const BLOCK: f64 = 0.5;

fn scene(s: &Settings) -> String {
    let removed = (HEIGHT / BLOCK).round() as usize;
    let ids: Vec<String> = (1..=removed).map(|i| i.to_string()).collect();
    format!(
        r#"
[scene]
name = "drop test"
end_time_s = 1.0
output_interval_s = 0.05

[effects]
gravity = true
spring_failure = false
contacts = true

[settling]
enabled = false

[frame]
division = "beam-column-joint"
storeys_m = [{len}]
blocks_per_column = {n}
column_section = "column"

[[events]]
at_s = 0.0
action = "remove"
select = {{ blocks = [{ids}] }}

{tables}
{MATERIALS}
"#,
        len = HEIGHT + BLOCK,
        n = removed + 1,
        ids = ids.join(", "),
        tables = s.tables()
    )
}

/// The coefficient of the law at approach speed `v`.
pub fn coefficient(law: ImpactLaw, v: f64) -> f64 {
    match law {
        ImpactLaw::Concrete => RestitutionLaw::CONCRETE.coefficient(v),
        ImpactLaw::Constant(e) => e,
    }
}

/// (expected, measured) rebound height in mm, and the steps. The block count
/// and lattice are fixed by the geometry; only the impact law and the step
/// matter here.
pub fn run(s: &Settings) -> Result<(f64, f64, u64), StudyError> {
    let mut sim = build(NAME, &scene(s))?;
    let top = (HEIGHT / BLOCK).round() as usize + 1;
    // (bounced, peak height, came down again)
    let state = Arc::new(Mutex::new((false, f64::NEG_INFINITY, false)));
    probe(&mut sim, &state, move |w, (bounced, peak, done)| {
        let vz = w.bodies.blocks.velocity[top].z;
        if *done {
            return;
        }
        if w.contact.totals.impacts > 0 && vz > 0.0 {
            *bounced = true;
        }
        if *bounced {
            *peak = peak.max(lowest_point(&w.bodies.blocks, top));
            *done = vz < 0.0;
        }
    });
    let steps = run_to_end(NAME, &mut sim)?;
    let (bounced, peak, done) = *state.lock().unwrap();
    if !bounced || !done {
        return Err(StudyError::NoAnswer {
            problem: NAME,
            message: "the block did not rebound and come down within the run".into(),
        });
    }
    let e = coefficient(s.impact_law, (2.0 * G * HEIGHT).sqrt());
    Ok((e * e * HEIGHT * 1e3, peak * 1e3, steps))
}
