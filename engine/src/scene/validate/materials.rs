//! `[materials.*]` and `[sections.*]`: concretes, steels, sections and their bars.

use super::*;

/// Named concretes with their cohesion and friction, and named steels.
type Materials = (
    Vec<(String, ConcreteMaterial, f64, f64)>,
    Vec<(String, SteelMaterial)>,
);

pub(super) fn materials(c: &Checker, raw: &RawMaterials) -> R<Materials> {
    let mut concrete = Vec::new();
    for (name, m) in &raw.concrete {
        let p = |k: &str| at!["materials", "concrete", name.clone(), k];
        let fc = c.positive(m.fc_mpa, &p("fc_mpa"))?;
        let ft = c.positive(m.ft_mpa, &p("ft_mpa"))?;
        let ec = c.positive(m.ec_mpa, &p("ec_mpa"))?;
        if fc > 200.0 {
            return Err(c.err(
                &p("fc_mpa"),
                format!("{fc} MPa is not a concrete strength: the unit is MPa"),
            ));
        }
        if ec < 1000.0 {
            return Err(c.err(
                &p("ec_mpa"),
                format!("{ec} MPa is far too low for concrete: the unit is MPa (e.g. 30000)"),
            ));
        }
        if ft >= fc {
            return Err(c.err(
                &p("ft_mpa"),
                "tensile strength must be below the compressive strength",
            ));
        }
        let eps_co = c.ratio(m.eps_co, 0.0, 0.05, &p("eps_co"), " (a strain, e.g. 0.002)")?;
        let eps_cu = c.ratio(m.eps_cu, 0.0, 0.1, &p("eps_cu"), " (a strain, e.g. 0.0033)")?;
        if eps_cu <= eps_co {
            return Err(c.err(&p("eps_cu"), "ultimate strain must exceed eps_co"));
        }
        if ec * eps_co <= fc {
            return Err(c.err(
                &p("ec_mpa"),
                format!("E_c = {ec} MPa must exceed f_c / eps_co = {:.0} MPa for a compression curve that rises to its peak", fc / eps_co),
            ));
        }
        let density = c.positive(m.density_kg_m3, &p("density_kg_m3"))?;
        if !(500.0..=10000.0).contains(&density) {
            return Err(c.err(
                &p("density_kg_m3"),
                format!("{density} kg/m³ is not a concrete density"),
            ));
        }
        let mat = ConcreteMaterial {
            fc: fc * 1e6,
            ft: ft * 1e6,
            ec: ec * 1e6,
            eps_co,
            eps_cu,
            density,
        };
        let cohesion = match m.cohesion_mpa {
            Some(v) => c.non_negative(v, &p("cohesion_mpa"))? * 1e6,
            None => mat.default_cohesion(),
        };
        let friction = c.non_negative(m.friction, &p("friction"))?;
        concrete.push((name.clone(), mat, cohesion, friction));
    }
    let mut steel = Vec::new();
    for (name, m) in &raw.steel {
        let p = |k: &str| at!["materials", "steel", name.clone(), k];
        let fy = c.positive(m.fy_mpa, &p("fy_mpa"))?;
        let es = c.positive(m.es_mpa, &p("es_mpa"))?;
        if fy > 3000.0 {
            return Err(c.err(
                &p("fy_mpa"),
                format!("{fy} MPa is not a steel yield strength: the unit is MPa"),
            ));
        }
        if es < 10_000.0 {
            return Err(c.err(
                &p("es_mpa"),
                format!("{es} MPa is far too low for steel: the unit is MPa (e.g. 200000)"),
            ));
        }
        steel.push((
            name.clone(),
            SteelMaterial {
                fy: fy * 1e6,
                es: es * 1e6,
                hardening: c.ratio(
                    m.hardening,
                    -1e-12,
                    1.0,
                    &p("hardening"),
                    " (post-yield stiffness ratio)",
                )?,
                eps_su: c.ratio(
                    m.eps_su,
                    fy / es,
                    1.0,
                    &p("eps_su"),
                    " (must exceed the yield strain)",
                )?,
            },
        ));
    }
    Ok((concrete, steel))
}

type NamedSections = (Vec<Section>, Vec<String>);

/// With `bar_buckling`, every section with bars needs ties: their spacing is
/// the length over which a bar buckles once the cover has gone.
pub(super) fn ties_for_buckling(c: &Checker, sections: &[Section], names: &[String]) -> R<()> {
    for (s, name) in sections.iter().zip(names) {
        if !s.bars.is_empty() && s.stirrups.is_none() {
            return Err(c.err(
                &at!["sections", name.clone()],
                "`[effects] bar_buckling` needs `stirrups` in every section with bars \
                 (their spacing is the bars' buckling length)",
            ));
        }
    }
    Ok(())
}

pub(super) fn sections(
    c: &Checker,
    raw: &std::collections::BTreeMap<String, RawSection>,
    concrete: &[(String, ConcreteMaterial, f64, f64)],
    steel: &[(String, SteelMaterial)],
) -> R<NamedSections> {
    let mut out = Vec::new();
    let mut names = Vec::new();
    for (name, s) in raw {
        let p = |k: &str| at!["sections", name.clone(), k];
        let b = c.positive(s.b_mm, &p("b_mm"))? * 1e-3;
        let h = c.positive(s.h_mm, &p("h_mm"))? * 1e-3;
        if b > 10.0 || h > 10.0 {
            return Err(c.err(
                &p("b_mm"),
                "section dimensions are in mm; this is over 10 m",
            ));
        }
        let cover = c.non_negative(s.cover_mm, &p("cover_mm"))? * 1e-3;
        if 2.0 * cover >= b.min(h) {
            return Err(c.err(
                &p("cover_mm"),
                format!(
                    "cover {:.0} mm leaves no core in a {:.0} x {:.0} mm section",
                    cover * 1e3,
                    b * 1e3,
                    h * 1e3
                ),
            ));
        }
        let Some((_, mat, cohesion, friction)) = concrete.iter().find(|(n, ..)| n == &s.concrete)
        else {
            return Err(c.err(
                &p("concrete"),
                format!("no concrete named `{}` in [materials.concrete]", s.concrete),
            ));
        };
        let steel_mat = match &s.steel {
            Some(n) => match steel.iter().find(|(m, _)| m == n) {
                Some((_, m)) => Some(*m),
                None => {
                    return Err(c.err(
                        &p("steel"),
                        format!("no steel named `{n}` in [materials.steel]"),
                    ));
                }
            },
            None => None,
        };
        let stirrups = match &s.stirrups {
            None => None,
            Some(st) => {
                let q = |k: &str| at!["sections", name.clone(), "stirrups", k];
                let st = Stirrups {
                    diameter: c.positive(st.diameter_mm, &q("diameter_mm"))? * 1e-3,
                    legs: st.legs,
                    spacing: c.positive(st.spacing_mm, &q("spacing_mm"))? * 1e-3,
                };
                if st.legs == 0 {
                    return Err(c.err(&q("legs"), "a stirrup has at least one leg"));
                }
                Some(st)
            }
        };
        let stirrup_d = stirrups.map_or(0.0, |s| s.diameter);
        let bars = match &s.bars {
            None => Vec::new(),
            Some(rb) => bars(c, name, rb, b, h, cover, stirrup_d)?,
        };
        let steel_mat = match (steel_mat, bars.is_empty()) {
            (Some(m), _) => m,
            (None, true) => SteelMaterial {
                fy: 1.0,
                es: 1.0,
                hardening: 0.0,
                eps_su: 1.0,
            },
            (None, false) => return Err(c.err(&p("steel"), "a section with bars needs `steel`")),
        };
        out.push(Section {
            name: name.clone(),
            b,
            h,
            cover,
            concrete: *mat,
            steel: steel_mat,
            bars,
            stirrups,
            cohesion: *cohesion,
            friction: *friction,
        });
        names.push(name.clone());
    }
    Ok((out, names))
}

pub(super) fn bars(
    c: &Checker,
    name: &str,
    rb: &RawBars,
    b: f64,
    h: f64,
    cover: f64,
    stirrup_d: f64,
) -> R<Vec<Bar>> {
    let p = |k: &str| at!["sections", name.to_string(), "bars", k];
    let d = c.positive(rb.diameter_mm, &p("diameter_mm"))? * 1e-3;
    // Bar centres sit inside the cover and the stirrup.
    let e = cover + stirrup_d + d / 2.0;
    let (ys, zs) = (b / 2.0 - e, h / 2.0 - e);
    if ys <= 0.0 || zs <= 0.0 {
        return Err(c.err(&p("diameter_mm"), "bars do not fit inside the cover"));
    }
    let even = |n: u32, lo: f64, hi: f64| -> Vec<f64> {
        (0..n)
            .map(|k| {
                if n == 1 {
                    0.5 * (lo + hi)
                } else {
                    lo + (hi - lo) * k as f64 / (n - 1) as f64
                }
            })
            .collect()
    };
    let mut out = Vec::new();
    match rb.layout.as_str() {
        "perimeter" => {
            let Some(n) = rb.count else {
                return Err(c.err(&p("layout"), "layout \"perimeter\" needs `count`"));
            };
            if n < 4 || n % 2 != 0 {
                return Err(c.err(
                    &p("count"),
                    "a perimeter layout needs an even count of at least 4",
                ));
            }
            // Corners, then the rest shared between the faces by their length.
            let extra = (n - 4) / 2;
            let on_b = ((extra as f64) * ys / (ys + zs)).round() as u32;
            let on_h = extra - on_b;
            for y in even(on_b + 2, -ys, ys) {
                out.push(Bar {
                    y,
                    z: -zs,
                    diameter: d,
                });
                out.push(Bar {
                    y,
                    z: zs,
                    diameter: d,
                });
            }
            for z in even(on_h + 2, -zs, zs)
                .into_iter()
                .skip(1)
                .take(on_h as usize)
            {
                out.push(Bar {
                    y: -ys,
                    z,
                    diameter: d,
                });
                out.push(Bar {
                    y: ys,
                    z,
                    diameter: d,
                });
            }
        }
        "top-bottom" => {
            let (Some(top), Some(bottom)) = (rb.top, rb.bottom) else {
                return Err(c.err(
                    &p("layout"),
                    "layout \"top-bottom\" needs `top` and `bottom` bar counts",
                ));
            };
            for (n, z) in [(top, zs), (bottom, -zs)] {
                if n < 2 {
                    return Err(c.err(
                        &p(if z > 0.0 { "top" } else { "bottom" }),
                        "at least 2 bars (one per corner)",
                    ));
                }
                for y in even(n, -ys, ys) {
                    out.push(Bar { y, z, diameter: d });
                }
            }
        }
        "explicit" => {
            let Some(pos) = &rb.positions_mm else {
                return Err(c.err(
                    &p("layout"),
                    "layout \"explicit\" needs `positions_mm = [[y, z], ...]`",
                ));
            };
            for (i, [y, z]) in pos.iter().enumerate() {
                let (y, z) = (y * 1e-3, z * 1e-3);
                if y.abs() + d / 2.0 > b / 2.0 - cover + 1e-9
                    || z.abs() + d / 2.0 > h / 2.0 - cover + 1e-9
                {
                    return Err(c.err(
                        &at!["sections", name.to_string(), "bars", "positions_mm", i],
                        format!(
                            "bar at ({:.0}, {:.0}) mm does not fit inside the cover",
                            y * 1e3,
                            z * 1e3
                        ),
                    ));
                }
                out.push(Bar { y, z, diameter: d });
            }
        }
        other => {
            return Err(c.err(
                &p("layout"),
                format!("unknown bar layout `{other}`: use \"perimeter\", \"top-bottom\" or \"explicit\""),
            ));
        }
    }
    for (i, a) in out.iter().enumerate() {
        for bb in &out[i + 1..] {
            if ((a.y - bb.y).powi(2) + (a.z - bb.z).powi(2)).sqrt() < d {
                return Err(c.err(
                    &p("diameter_mm"),
                    "bars overlap: too many or too thick for the section",
                ));
            }
        }
    }
    Ok(out)
}
