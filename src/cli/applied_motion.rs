//! The ground motion a run applies, printed with the run's header: the records,
//! the units and layout they were read in, the scale and the peak ground
//! acceleration per axis, so that a wrong unit or scale shows before the run.

use engine::record::AppliedGroundMotion;

/// The lines printed for `applied` (none without ground motion).
pub fn lines(applied: Option<&AppliedGroundMotion>) -> Vec<String> {
    let Some(a) = applied else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (axis, c) in ["x", "y", "z"].iter().zip(&a.components) {
        if let Some(c) = c {
            out.push(format!(
                "{axis}: {} ({}, {}, dt {} s, record PGA {:.3} g)",
                c.file, c.format, c.unit, c.dt, c.record_pga_g
            ));
        }
    }
    let scale = match a.scales.as_slice() {
        [s] => format!("scale {s:.4}"),
        s => format!(
            "scale {:.4} to {:.4} over {} levels",
            s.first().copied().unwrap_or(0.0),
            s.last().copied().unwrap_or(0.0),
            s.len()
        ),
    };
    let pga: Vec<String> = ["x", "y", "z"]
        .iter()
        .zip(&a.components)
        .zip(a.pga_g)
        .filter(|((_, c), _)| c.is_some())
        .map(|((axis, _), p)| format!("{axis} {p:.3} g"))
        .collect();
    out.push(format!("{scale}, applied PGA {}", pga.join(", ")));
    out
}

pub fn print(applied: Option<&AppliedGroundMotion>) {
    for (k, l) in lines(applied).iter().enumerate() {
        let label = if k == 0 { "ground" } else { "" };
        println!("{label:<10} {l}");
    }
}
