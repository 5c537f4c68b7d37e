//! `[frame]`: bays, storeys, division, block counts and member sections.

use super::*;

pub(super) fn frame(
    c: &Checker,
    f: &RawFrame,
    sections: &[Section],
    names: &[String],
) -> R<FrameSpec> {
    let p = |k: &str| at!["frame", k];
    let division = match f.division.as_str() {
        "beam-column-joint" => Division::BeamColumnJoint,
        "slab-column" => Division::SlabColumn,
        other => {
            return Err(c.err(
                &p("division"),
                format!("unknown division `{other}`: use \"beam-column-joint\" or \"slab-column\""),
            ));
        }
    };
    let lengths = |v: &[f64], key: &str| -> R<Vec<f64>> {
        v.iter()
            .enumerate()
            .map(|(i, x)| {
                let x = c.positive(*x, &at!["frame", key, i])?;
                if x > 100.0 {
                    return Err(c.err(
                        &at!["frame", key, i],
                        format!("{x} m: lengths here are in metres"),
                    ));
                }
                Ok(x)
            })
            .collect()
    };
    let bays_x = lengths(&f.bays_x_m, "bays_x_m")?;
    let bays_y = lengths(&f.bays_y_m, "bays_y_m")?;
    let storeys = lengths(&f.storeys_m, "storeys_m")?;
    if storeys.is_empty() {
        return Err(c.err(&p("storeys_m"), "at least one storey"));
    }
    if f.blocks_per_column == 0 || f.blocks_per_column > 64 {
        return Err(c.err(&p("blocks_per_column"), "must be between 1 and 64"));
    }
    if f.blocks_per_beam == 0 || f.blocks_per_beam > 64 {
        return Err(c.err(&p("blocks_per_beam"), "must be between 1 and 64"));
    }
    let find = |name: &str, path: &[Seg]| -> R<usize> {
        names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| c.err(path, format!("no section named `{name}` in [sections]")))
    };
    let ns = storeys.len();
    let col = find(&f.column_section, &p("column_section"))?;
    let has_beams = !bays_x.is_empty() || !bays_y.is_empty();
    let beam = match (&f.beam_section, has_beams) {
        (Some(b), _) => find(b, &p("beam_section"))?,
        (None, true) => {
            return Err(c.err(&p("beam_section"), "a frame with bays needs `beam_section`"));
        }
        (None, false) => col,
    };
    let mut column_section = vec![col; ns];
    let mut beam_x_section = vec![beam; ns];
    let mut beam_y_section = vec![beam; ns];
    for (i, a) in f.assign.iter().enumerate() {
        let s = find(&a.section, &at!["frame", "assign", i, "section"])?;
        let targets: Vec<&mut Vec<usize>> = match a.kind.as_str() {
            "column" => vec![&mut column_section],
            "beam" => vec![&mut beam_x_section, &mut beam_y_section],
            "beam_x" => vec![&mut beam_x_section],
            "beam_y" => vec![&mut beam_y_section],
            other => {
                return Err(c.err(
                    &at!["frame", "assign", i, "kind"],
                    format!("unknown member group `{other}`: use column, beam, beam_x or beam_y"),
                ));
            }
        };
        for t in targets {
            for &st in &a.storeys {
                if st == 0 || st as usize > ns {
                    return Err(c.err(
                        &at!["frame", "assign", i, "storeys"],
                        format!("storey {st} does not exist (1..={ns})"),
                    ));
                }
                t[st as usize - 1] = s;
            }
        }
    }
    // Beams must fit between the columns they frame into.
    for (bays, key) in [(&bays_x, "bays_x_m"), (&bays_y, "bays_y_m")] {
        for (i, &bay) in bays.iter().enumerate() {
            for &cs in &column_section {
                let w = if key == "bays_x_m" {
                    sections[cs].b
                } else {
                    sections[cs].h
                };
                if bay <= w {
                    return Err(c.err(
                        &at!["frame", key, i],
                        format!("bay of {bay} m is not wider than the column ({w} m)"),
                    ));
                }
            }
        }
    }
    let slab_thickness = c.non_negative(f.slab_thickness_mm, &p("slab_thickness_mm"))? * 1e-3;
    let floor_extra_mass =
        c.non_negative(f.floor_extra_mass_kg_m2, &p("floor_extra_mass_kg_m2"))?;
    let tributary_width = match f.tributary_width_m {
        Some(v) => Some(c.positive(v, &p("tributary_width_m"))?),
        None => None,
    };
    let planar = bays_x.is_empty() != bays_y.is_empty();
    if planar && (slab_thickness > 0.0 || floor_extra_mass > 0.0) && tributary_width.is_none() {
        return Err(c.err(
            &p("tributary_width_m"),
            "a planar frame with a slab or floor mass needs `tributary_width_m`, the width of floor it carries",
        ));
    }
    Ok(FrameSpec {
        division,
        bays_x,
        bays_y,
        storeys,
        blocks_per_column: f.blocks_per_column,
        blocks_per_beam: f.blocks_per_beam,
        column_section,
        beam_x_section,
        beam_y_section,
        slab_thickness,
        floor_extra_mass,
        tributary_width,
        foundation_depth: c.positive(f.foundation_depth_m, &p("foundation_depth_m"))?,
        origin: c.origin(&at!["frame"]),
    })
}

/// The frame of a scene without `[frame]`: no storeys, no bays, so no blocks;
/// such a scene must have cuboids.
pub(super) fn no_frame(c: &Checker, cuboids: &crate::scene::cuboids::RawCuboids) -> R<FrameSpec> {
    if cuboids.block.is_empty() && cuboids.pile.is_empty() {
        return Err(c.err(
            &[],
            "missing field `frame`: a scene needs a `[frame]` or loose `[cuboids]`",
        ));
    }
    Ok(FrameSpec {
        division: Division::BeamColumnJoint,
        bays_x: Vec::new(),
        bays_y: Vec::new(),
        storeys: Vec::new(),
        blocks_per_column: 0,
        blocks_per_beam: 0,
        column_section: Vec::new(),
        beam_x_section: Vec::new(),
        beam_y_section: Vec::new(),
        slab_thickness: 0.0,
        floor_extra_mass: 0.0,
        tributary_width: None,
        foundation_depth: 0.0,
        origin: c.origin(&at!["cuboids"]),
    })
}
