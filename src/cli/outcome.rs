//! The outcome lines of `rubble run`: collapse or not, drift per storey,
//! response peaks, damage and the first yield (docs/results.md).

use engine::metrics::CollapseReport;
use engine::pipeline::Simulation;

/// Prints the outcome of a finished run.
pub fn print_outcome(sim: &Simulation) {
    if let Some(c) = sim.collapse() {
        print!("{}", outcome(c));
    }
}

/// The outcome as text, one `label  text` line each.
pub fn outcome(c: &CollapseReport) -> String {
    let mut out = String::new();
    let mut line = |label: &str, text: String| out.push_str(&format!("{label:<10} {text}\n"));
    if c.collapsed {
        let at = c.collapse_time.unwrap_or(0.0);
        let trigger = c
            .trigger
            .map(|t| format!(", triggered at {t:.3} s"))
            .unwrap_or_default();
        let lasted = c
            .duration
            .map(|d| format!(", lasted {d:.2} s"))
            .unwrap_or_default();
        let moving = if c.still_moving {
            " (still moving at the end)"
        } else {
            ""
        };
        line("collapse", format!("at {at:.3} s{trigger}{lasted}{moving}"));
        if let Some(m) = &c.mode {
            line("mode", m.clone());
        }
        for (s, t) in &c.storey_failures {
            line("", format!("storey {s} came down at {t:.3} s"));
        }
        line(
            "roof",
            format!(
                "down {:.2} m, moved {:.2} m towards {:.0} deg (relative to the ground); columns tilted {:.1} deg",
                c.roof_drop, c.roof_drift, c.overturning_direction_deg, c.overturning_angle_deg
            ),
        );
    } else {
        line(
            "collapse",
            format!(
                "no collapse (roof down {:.1} mm relative to the ground)",
                c.roof_drop * 1e3
            ),
        );
    }
    // The peaks are taken until a collapse begins; after it a "residual drift"
    // would be the rubble's lean, so a collapse reports the peaks alone.
    let p = &c.peaks;
    let before = match (c.collapsed, c.collapse_time) {
        (true, Some(t)) => format!(" (before the collapse at {t:.3} s)"),
        (true, None) => " (before the collapse)".to_string(),
        _ => String::new(),
    };
    for (k, d) in p.drift.iter().enumerate() {
        let residual = p.residual_drift.get(k).copied().unwrap_or(0.0);
        let text = if c.collapsed {
            format!("storey {}: peak {:.3} %{before}", k + 1, d * 100.0)
        } else {
            format!(
                "storey {}: peak {:.3} %, residual {:.3} %",
                k + 1,
                d * 100.0,
                residual * 100.0
            )
        };
        line(if k == 0 { "drift" } else { "" }, text);
    }
    let roof = if c.collapsed {
        format!("roof displacement peak {:.4} m", p.roof_displacement)
    } else {
        format!(
            "roof displacement peak {:.4} m, residual {:.4} m",
            p.roof_displacement, p.residual_roof_displacement
        )
    };
    line(
        "response",
        format!(
            "{roof}; roof acceleration peak {:.3} m/s2{before}",
            p.roof_acceleration
        ),
    );
    line(
        "",
        format!(
            "base shear peak x {:.1} kN, y {:.1} kN; vertical reaction peak {:.1} kN",
            p.base_shear[0] / 1e3,
            p.base_shear[1] / 1e3,
            p.vertical_reaction / 1e3
        ),
    );
    if p.ground.iter().any(|&g| g > 0.0) {
        line(
            "ground",
            format!(
                "peak acceleration {:.3} m/s2 ({:.3} g), velocity {:.3} m/s, displacement {:.3} m",
                p.ground[0],
                p.ground[0] / engine::scene::G,
                p.ground[1],
                p.ground[2]
            ),
        );
    }
    let d = &c.damage;
    line(
        "springs",
        format!(
            "{} cracked, {} yielded, {} crushed, {} fractured; {} interfaces separated",
            d.cracked, d.yielded, d.crushed, d.fractured, d.separated
        ),
    );
    match &c.first_yield {
        Some((t, _, place)) => line("yield", format!("first at {t:.3} s, {place}")),
        None => line("yield", "no spring yielded".into()),
    }
    out
}
