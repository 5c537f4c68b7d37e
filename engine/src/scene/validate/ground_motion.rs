//! `[ground_motion]`: record files per axis, scaling, protocols.

use super::*;

pub(super) fn ground_motion(c: &Checker, g: &RawGroundMotion) -> R<GroundMotionSpec> {
    let p = |k: &str| at!["ground_motion", k];
    let dir = std::path::Path::new(c.file)
        .parent()
        .map(|d| d.to_path_buf())
        .unwrap_or_default();
    let resolve = |v: &Option<String>| -> Option<PathBuf> {
        v.as_ref().map(|s| {
            let path = PathBuf::from(s);
            if path.is_absolute() {
                path
            } else {
                dir.join(path)
            }
        })
    };
    let components = [resolve(&g.x), resolve(&g.y), resolve(&g.z)];
    if components.iter().all(|c| c.is_none()) {
        return Err(c.err(&at!["ground_motion"], "name at least one record: x, y or z"));
    }
    for (k, comp) in ["x", "y", "z"].iter().zip(&components) {
        if let Some(path) = comp
            && !path.is_file()
        {
            return Err(c.err(&p(k), format!("record file {} not found", path.display())));
        }
    }
    let scale = c.positive(g.scale, &p("scale"))?;
    let target_pga = match g.target_pga_g {
        Some(v) => Some(c.positive(v, &p("target_pga_g"))? * G),
        None => None,
    };
    let levels = g
        .levels_g
        .iter()
        .enumerate()
        .map(|(i, &a)| Ok(c.positive(a, &at!["ground_motion", "levels_g", i])? * G))
        .collect::<R<Vec<f64>>>()?;
    let duration = match g.duration_s {
        Some(d) => Some(c.positive(d, &p("duration_s"))?),
        None => None,
    };
    if !levels.is_empty() {
        if target_pga.is_some() || scale != 1.0 {
            return Err(c.err(
                &p("levels_g"),
                "`levels_g` sets the peak of every level: remove `target_pga_g` and `scale`",
            ));
        }
        if duration.is_none() {
            return Err(c.err(
                &p("levels_g"),
                "a protocol of levels needs `duration_s`, the part of the record played at each",
            ));
        }
    }
    let input = ground_motion_input::check(c, g, &dir, &components)?;
    let correction = ground_motion_correction::check(c, g)?;
    Ok(GroundMotionSpec {
        correction,
        components,
        scale,
        target_pga,
        time_scale: c.positive(g.time_scale, &p("time_scale"))?,
        start: c.non_negative(g.start_s, &p("start_s"))?,
        levels,
        duration,
        rest: c.non_negative(g.rest_s, &p("rest_s"))?,
        origin: c.origin(&at!["ground_motion"]),
        input,
    })
}
