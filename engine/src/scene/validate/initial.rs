//! Checks of `[[initial_conditions]]` and `[[point_masses]]`: each names a
//! selection and at least one thing to do with it, every number finite and in
//! range, the displacement shape known.

use nalgebra::Vector3;

use super::{Checker, R, Seg, ToSeg, path, selection};
use crate::scene::initial::{
    DisplacementShape, InitialCondition, MAX_INITIAL_COMPONENT, MAX_POINT_MASS_KG, PointMass,
    RawInitial, RawPointMass,
};

/// A vector key, each component finite and within `±MAX_INITIAL_COMPONENT`.
fn vector(c: &Checker, v: Option<[f64; 3]>, p: &[Seg]) -> R<Vector3<f64>> {
    let Some(v) = v else {
        return Ok(Vector3::zeros());
    };
    for (k, x) in v.iter().enumerate() {
        if !(x.is_finite() && x.abs() <= MAX_INITIAL_COMPONENT) {
            let mut at = p.to_vec();
            at.push(Seg::Index(k));
            return Err(c.err(
                &at,
                format!(
                    "must be a finite number of magnitude at most {MAX_INITIAL_COMPONENT}, got {x}"
                ),
            ));
        }
    }
    Ok(Vector3::from(v))
}

/// The validated `[[initial_conditions]]`.
pub(super) fn initial_conditions(c: &Checker, raw: &[RawInitial]) -> R<Vec<InitialCondition>> {
    let mut out = Vec::new();
    for (i, r) in raw.iter().enumerate() {
        let p = |k: &str| at!["initial_conditions", i, k];
        let select = selection(c, &r.select, &p("select"))?;
        let velocity = vector(c, r.velocity_m_s, &p("velocity_m_s"))?;
        let angular_velocity = vector(c, r.angular_velocity_rad_s, &p("angular_velocity_rad_s"))?;
        let displacement = vector(c, r.displacement_m, &p("displacement_m"))?;
        let rotation = vector(c, r.rotation_rad, &p("rotation_rad"))?;
        if [
            &r.velocity_m_s,
            &r.angular_velocity_rad_s,
            &r.displacement_m,
            &r.rotation_rad,
        ]
        .iter()
        .all(|v| v.is_none())
        {
            return Err(c.err(
                &at!["initial_conditions", i],
                "give at least one of `velocity_m_s`, `angular_velocity_rad_s`, \
                 `displacement_m` or `rotation_rad`",
            ));
        }
        let shape = match r.shape.as_deref() {
            None | Some("uniform") => DisplacementShape::Uniform,
            Some("cantilever") => DisplacementShape::Cantilever,
            Some(other) => {
                return Err(c.err(
                    &p("shape"),
                    format!("unknown shape `{other}`: use \"uniform\" or \"cantilever\""),
                ));
            }
        };
        if r.shape.is_some() && r.displacement_m.is_none() {
            return Err(c.err(&p("shape"), "a `shape` spreads `displacement_m`: give it"));
        }
        if r.pivot_m.is_some() && r.rotation_rad.is_none() {
            return Err(c.err(
                &p("pivot_m"),
                "a `pivot_m` is the centre of `rotation_rad`: give it",
            ));
        }
        let pivot = match r.pivot_m {
            None => None,
            Some(_) => Some(vector(c, r.pivot_m, &p("pivot_m"))?),
        };
        out.push(InitialCondition {
            select,
            velocity,
            angular_velocity,
            displacement,
            shape,
            rotation,
            pivot,
        });
    }
    Ok(out)
}

/// The validated `[[point_masses]]`.
pub(super) fn point_masses(c: &Checker, raw: &[RawPointMass]) -> R<Vec<PointMass>> {
    raw.iter()
        .enumerate()
        .map(|(i, r)| {
            let at = at!["point_masses", i, "mass_kg"];
            let mass = c.positive(r.mass_kg, &at)?;
            if mass > MAX_POINT_MASS_KG {
                return Err(c.err(
                    &at,
                    format!("{mass} kg is above the {MAX_POINT_MASS_KG:.0e} kg accepted"),
                ));
            }
            Ok(PointMass {
                select: selection(c, &r.select, &at!["point_masses", i, "select"])?,
                mass,
            })
        })
        .collect()
}
