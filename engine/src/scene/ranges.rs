//! Finiteness and plausible ranges of the scene's numbers, and the lengths of
//! its vectors, checked before anything is built from them.
//!
//! The rest of validation checks signs, units and consistency; these checks
//! bound what those leave open (upper limits, NaN in values nothing else
//! reads before the engine, counts that size allocations), so that a typo such
//! as `1e308` or `4294967295` gets a located error instead of an overflow, an
//! aborted allocation or a run that blows up with a block's name. Each range is
//! documented next to its key in docs/scene-format.md.

use super::error::SceneError;
use super::file::RawScene;
use super::locate::Seg;

type R = Result<(), SceneError>;

/// Builds the located error for a key path (the validator's `err`).
pub(super) type ErrAt<'a> = &'a dyn Fn(&[Seg], String) -> SceneError;

/// Most longitudinal bars in one section.
pub const MAX_BARS: u32 = 1000;
/// Most legs of one stirrup set.
pub const MAX_STIRRUP_LEGS: u32 = 32;
/// Largest stirrup diameter [mm].
pub const MAX_STIRRUP_DIAMETER_MM: f64 = 50.0;
/// Largest stirrup spacing [mm].
pub const MAX_STIRRUP_SPACING_MM: f64 = 10_000.0;
/// Largest concrete modulus [MPa] (ultra-high-performance concrete is ~60 GPa).
pub const MAX_CONCRETE_MODULUS_MPA: f64 = 200_000.0;
/// Largest steel modulus [MPa] (steels are ~200 GPa).
pub const MAX_STEEL_MODULUS_MPA: f64 = 500_000.0;
/// Largest friction coefficient, of the lattices and of contacts.
pub const MAX_FRICTION: f64 = 2.0;
/// Largest mass-proportional damping [1/s].
pub const MAX_MASS_DAMPING_PER_S: f64 = 1000.0;
/// Largest stiffness-proportional damping [s].
pub const MAX_STIFFNESS_DAMPING_S: f64 = 1.0;
/// Largest settling damping [1/s].
pub const MAX_SETTLING_DAMPING_PER_S: f64 = 10_000.0;
/// Largest slab thickness [mm].
pub const MAX_SLAB_MM: f64 = 2000.0;
/// Largest superimposed floor mass [kg/m²].
pub const MAX_FLOOR_MASS_KG_M2: f64 = 50_000.0;
/// Largest tributary width and foundation depth [m].
pub const MAX_FRAME_LENGTH_M: f64 = 100.0;
/// Largest component of a point load [kN] (100 GN: far above any building's weight).
pub const MAX_FORCE_KN: f64 = 1e8;
/// Largest component of an impulse velocity [m/s] (blast fragments fly at a
/// few km/s; faster is a unit mistake).
pub const MAX_VELOCITY_M_S: f64 = 1e5;
/// Largest reference speed of the restitution law [m/s].
pub const MAX_V_REF_M_S: f64 = 1000.0;
/// Largest exponent of the restitution law.
pub const MAX_RESTITUTION_EXPONENT: f64 = 10.0;
/// Most sweeps of the successive-impact loop.
pub const MAX_CONTACT_ITERATIONS: u32 = 100_000;
/// Largest sleep speed [m/s] (a block this fast is not at rest).
pub const MAX_SLEEP_SPEED_M_S: f64 = 1.0;
/// Longest sleep time [s].
pub const MAX_SLEEP_TIME_S: f64 = 1e4;

struct Ranges<'a> {
    err: ErrAt<'a>,
}

fn key(k: &str) -> Seg {
    Seg::Key(k.to_string())
}

fn keys(parts: &[&str]) -> Vec<Seg> {
    parts.iter().map(|k| key(k)).collect()
}

/// A number with its unit, if it has one.
fn qty(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        format!("{v}")
    } else {
        format!("{v} {unit}")
    }
}

fn with(p: &[Seg], more: &[Seg]) -> Vec<Seg> {
    p.iter().chain(more).cloned().collect()
}

impl Ranges<'_> {
    /// A value whose sign and finiteness the validator checks: bounded above.
    fn at_most(&self, v: f64, hi: f64, unit: &str, p: &[Seg]) -> R {
        if v.is_finite() && v > hi {
            Err((self.err)(
                p,
                format!(
                    "{} is above the plausible maximum of {}",
                    qty(v, unit),
                    qty(hi, unit)
                ),
            ))
        } else {
            Ok(())
        }
    }

    /// A value nothing else checks: finite and within `[lo, hi]`.
    fn within(&self, v: f64, lo: f64, hi: f64, unit: &str, p: &[Seg]) -> R {
        if !v.is_finite() {
            Err((self.err)(p, format!("must be a finite number, got {v}")))
        } else if v < lo || v > hi {
            Err((self.err)(
                p,
                format!(
                    "{} is outside the plausible range [{lo}, {hi}]{}",
                    qty(v, unit),
                    if unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {unit}")
                    }
                ),
            ))
        } else {
            Ok(())
        }
    }

    fn count_at_most(&self, n: u32, hi: u32, what: &str, p: &[Seg]) -> R {
        if n > hi {
            Err((self.err)(p, format!("{n} {what}: at most {hi}")))
        } else {
            Ok(())
        }
    }

    /// The array at `p` in the parsed text has exactly `n` components (serde
    /// reads a fixed-size array from its first `n` and ignores the rest).
    fn length(&self, value: Option<&toml::Value>, n: usize, p: &[Seg]) -> R {
        match value.and_then(|v| v.as_array()) {
            Some(a) if a.len() != n => Err((self.err)(
                p,
                format!("expected a vector of {n} components, got {}", a.len()),
            )),
            _ => Ok(()),
        }
    }
}

/// Checks the ranges of every numeric field of `raw` and the vector lengths
/// in `text` (which parsed into `raw`).
pub(super) fn check(raw: &RawScene, text: &str, err: ErrAt) -> R {
    let r = Ranges { err };
    let tree: toml::Table = toml::from_str(text).unwrap_or_default();
    effects_and_settling(&r, raw)?;
    frame(&r, raw)?;
    materials(&r, raw)?;
    sections(&r, raw, &tree)?;
    loads_and_events(&r, raw, &tree)?;
    contact(&r, raw)
}

fn effects_and_settling(r: &Ranges, raw: &RawScene) -> R {
    let d = &raw.effects.damping;
    r.at_most(
        d.mass_proportional_per_s,
        MAX_MASS_DAMPING_PER_S,
        "1/s",
        &keys(&["effects", "damping", "mass_proportional_per_s"]),
    )?;
    r.at_most(
        d.stiffness_proportional_s,
        MAX_STIFFNESS_DAMPING_S,
        "s",
        &keys(&["effects", "damping", "stiffness_proportional_s"]),
    )?;
    if raw.settling.enabled {
        r.at_most(
            raw.settling.damping_per_s,
            MAX_SETTLING_DAMPING_PER_S,
            "1/s",
            &keys(&["settling", "damping_per_s"]),
        )?;
    }
    Ok(())
}

fn frame(r: &Ranges, raw: &RawScene) -> R {
    let Some(f) = &raw.frame else {
        return Ok(());
    };
    let p = |k: &str| keys(&["frame", k]);
    r.at_most(
        f.slab_thickness_mm,
        MAX_SLAB_MM,
        "mm",
        &p("slab_thickness_mm"),
    )?;
    r.at_most(
        f.floor_extra_mass_kg_m2,
        MAX_FLOOR_MASS_KG_M2,
        "kg/m²",
        &p("floor_extra_mass_kg_m2"),
    )?;
    if let Some(w) = f.tributary_width_m {
        r.at_most(w, MAX_FRAME_LENGTH_M, "m", &p("tributary_width_m"))?;
    }
    r.at_most(
        f.foundation_depth_m,
        MAX_FRAME_LENGTH_M,
        "m",
        &p("foundation_depth_m"),
    )
}

fn materials(r: &Ranges, raw: &RawScene) -> R {
    for (name, m) in &raw.materials.concrete {
        let p = |k: &str| keys(&["materials", "concrete", name, k]);
        r.at_most(m.ec_mpa, MAX_CONCRETE_MODULUS_MPA, "MPa", &p("ec_mpa"))?;
        if let Some(c) = m.cohesion_mpa {
            // Cohesion is a shear strength: below the compressive strength.
            let hi = if m.fc_mpa.is_finite() && m.fc_mpa > 0.0 {
                m.fc_mpa
            } else {
                f64::MAX
            };
            r.within(c, 0.0, hi, "MPa", &p("cohesion_mpa"))?;
        }
        r.within(m.friction, 0.0, MAX_FRICTION, "", &p("friction"))?;
    }
    for (name, m) in &raw.materials.steel {
        let p = |k: &str| keys(&["materials", "steel", name, k]);
        r.at_most(m.es_mpa, MAX_STEEL_MODULUS_MPA, "MPa", &p("es_mpa"))?;
    }
    Ok(())
}

fn sections(r: &Ranges, raw: &RawScene, tree: &toml::Table) -> R {
    for (name, s) in &raw.sections {
        let here = keys(&["sections", name]);
        let node = tree.get("sections").and_then(|v| v.get(name));
        if let Some(b) = &s.bars {
            let p = |k: &str| with(&here, &[key("bars"), key(k)]);
            for (k, n) in [("count", b.count), ("top", b.top), ("bottom", b.bottom)] {
                if let Some(n) = n {
                    r.count_at_most(n, MAX_BARS, "bars", &p(k))?;
                }
            }
            if let Some(pos) = &b.positions_mm {
                let at = |i: usize| with(&p("positions_mm"), &[Seg::Index(i)]);
                if pos.len() > MAX_BARS as usize {
                    return Err((r.err)(
                        &p("positions_mm"),
                        format!("{} bars: at most {MAX_BARS}", pos.len()),
                    ));
                }
                let given = node
                    .and_then(|v| v.get("bars"))
                    .and_then(|v| v.get("positions_mm"))
                    .and_then(|v| v.as_array());
                for (i, [y, z]) in pos.iter().enumerate() {
                    r.length(given.and_then(|a| a.get(i)), 2, &at(i))?;
                    for v in [y, z] {
                        if !v.is_finite() {
                            return Err((r.err)(
                                &at(i),
                                format!("bar position must be finite, got {v}"),
                            ));
                        }
                    }
                }
            }
        }
        if let Some(st) = &s.stirrups {
            let p = |k: &str| with(&here, &[key("stirrups"), key(k)]);
            r.at_most(
                st.diameter_mm,
                MAX_STIRRUP_DIAMETER_MM,
                "mm",
                &p("diameter_mm"),
            )?;
            r.count_at_most(st.legs, MAX_STIRRUP_LEGS, "stirrup legs", &p("legs"))?;
            r.at_most(
                st.spacing_mm,
                MAX_STIRRUP_SPACING_MM,
                "mm",
                &p("spacing_mm"),
            )?;
        }
    }
    Ok(())
}

fn loads_and_events(r: &Ranges, raw: &RawScene, tree: &toml::Table) -> R {
    let given = |table: &str, i: usize, k: &str| {
        tree.get(table)
            .and_then(|v| v.as_array())
            .and_then(|a| a.get(i))
            .and_then(|v| v.get(k))
    };
    let grid = |table: &str, i: usize| {
        tree.get(table)
            .and_then(|v| v.as_array())
            .and_then(|a| a.get(i))
            .and_then(|v| v.get("select"))
            .and_then(|v| v.get("grid"))
    };
    let at = |table: &str, i: usize, k: &[&str]| {
        let mut p = vec![key(table), Seg::Index(i)];
        p.extend(k.iter().map(|k| key(k)));
        p
    };
    for (i, l) in raw.loads.iter().enumerate() {
        let p = at("loads", i, &["force_kn"]);
        r.length(given("loads", i, "force_kn"), 3, &p)?;
        r.length(grid("loads", i), 2, &at("loads", i, &["select", "grid"]))?;
        for f in l.force_kn {
            r.within(f, -MAX_FORCE_KN, MAX_FORCE_KN, "kN", &p)?;
        }
    }
    for (i, e) in raw.events.iter().enumerate() {
        r.length(grid("events", i), 2, &at("events", i, &["select", "grid"]))?;
        if let Some(v) = e.velocity_m_s {
            let p = at("events", i, &["velocity_m_s"]);
            r.length(given("events", i, "velocity_m_s"), 3, &p)?;
            for c in v {
                r.within(c, -MAX_VELOCITY_M_S, MAX_VELOCITY_M_S, "m/s", &p)?;
            }
        }
    }
    Ok(())
}

fn contact(r: &Ranges, raw: &RawScene) -> R {
    let c = &raw.contact;
    let p = |k: &str| keys(&["contact", k]);
    r.within(c.friction, 0.0, MAX_FRICTION, "", &p("friction"))?;
    r.at_most(c.v_ref_m_s, MAX_V_REF_M_S, "m/s", &p("v_ref_m_s"))?;
    r.at_most(c.exponent, MAX_RESTITUTION_EXPONENT, "", &p("exponent"))?;
    r.count_at_most(
        c.max_iterations,
        MAX_CONTACT_ITERATIONS,
        "iterations",
        &p("max_iterations"),
    )?;
    r.at_most(
        c.sleep_speed_m_s,
        MAX_SLEEP_SPEED_M_S,
        "m/s",
        &p("sleep_speed_m_s"),
    )?;
    r.at_most(c.sleep_time_s, MAX_SLEEP_TIME_S, "s", &p("sleep_time_s"))
}

#[cfg(test)]
#[path = "ranges_tests.rs"]
mod tests;
