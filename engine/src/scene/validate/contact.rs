//! `[contact]`: the restitution law, friction, the solver's iterations, the
//! sleep rule of debris at rest and the longest contact step.

use super::*;

pub(super) fn contact(c: &Checker, r: &RawContact) -> R<ContactSpec> {
    let p = |k: &str| at!["contact", k];
    let restitution = match r.restitution.as_str() {
        "constant" => RestitutionLaw::Constant(c.ratio(r.e, -1e-12, 1.0 + 1e-12, &p("e"), "")?),
        "concrete" => {
            let e_min = c.ratio(r.e_min, -1e-12, 1.0 + 1e-12, &p("e_min"), "")?;
            let e_max = c.ratio(r.e_max, -1e-12, 1.0 + 1e-12, &p("e_max"), "")?;
            if e_min > e_max {
                return Err(c.err(&p("e_min"), "e_min exceeds e_max"));
            }
            RestitutionLaw::Concrete {
                e_ref: c.ratio(r.e_ref, 0.0, 1.0 + 1e-12, &p("e_ref"), "")?,
                v_ref: c.positive(r.v_ref_m_s, &p("v_ref_m_s"))?,
                k: c.non_negative(r.exponent, &p("exponent"))?,
                e_min,
                e_max,
            }
        }
        other => {
            return Err(c.err(
                &p("restitution"),
                format!("unknown restitution law `{other}`: use \"concrete\" or \"constant\""),
            ));
        }
    };
    if r.max_iterations == 0 {
        return Err(c.err(&p("max_iterations"), "must be at least 1"));
    }
    let max_step = r.max_step_s;
    if !(max_step.is_finite() && (0.0..=crate::pipeline::MAX_STEP).contains(&max_step)) {
        return Err(c.err(
            &p("max_step_s"),
            format!(
                "must be 0 (a solve every step) or a step up to {} s, got {max_step}",
                crate::pipeline::MAX_STEP
            ),
        ));
    }
    Ok(ContactSpec {
        max_step,
        restitution,
        friction: c.non_negative(r.friction, &p("friction"))?,
        max_iterations: r.max_iterations,
        sleep: r.sleep,
        sleep_speed: c.positive(r.sleep_speed_m_s, &p("sleep_speed_m_s"))?,
        sleep_time: c.non_negative(r.sleep_time_s, &p("sleep_time_s"))?,
    })
}
