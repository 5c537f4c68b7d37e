//! Checks of `[pushover]`: the direction and pattern known, one control point,
//! the target drift in range, and a main phase that starts from a settled
//! frame.

use super::{Checker, R, Seg, ToSeg, path};
use crate::scene::pushover::{Control, MAX_TARGET_DRIFT, Pattern, PushoverSpec, RawPushover};

pub(super) fn check(c: &Checker, r: &RawPushover, storeys: usize, shaken: bool) -> R<PushoverSpec> {
    let p = |k: &str| at!["pushover", k];
    if shaken {
        return Err(c.err(
            &at!["pushover"],
            "a pushover is quasi-static: remove `[ground_motion]` (or the pushover)",
        ));
    }
    let axis = match r.direction.as_deref() {
        None | Some("x") => 0,
        Some("y") => 1,
        Some(other) => {
            return Err(c.err(
                &p("direction"),
                format!("unknown direction `{other}`: use \"x\" or \"y\""),
            ));
        }
    };
    let control = match (r.control.as_deref(), r.control_block) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                &p("control_block"),
                "give `control` or `control_block`, not both",
            ));
        }
        (None | Some("roof"), None) => Control::Roof,
        (Some(other), None) => {
            return Err(c.err(
                &p("control"),
                format!(
                    "unknown control point `{other}`: use \"roof\" or name a block with `control_block`"
                ),
            ));
        }
        (None, Some(b)) => Control::Block(b),
    };
    let pattern = match (r.pattern.as_deref(), &r.pattern_per_storey) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                &p("pattern_per_storey"),
                "give `pattern` or `pattern_per_storey`, not both",
            ));
        }
        (None | Some("triangular"), None) => Pattern::Triangular,
        (Some("uniform"), None) => Pattern::Uniform,
        (Some(other), None) => {
            return Err(c.err(
                &p("pattern"),
                format!("unknown pattern `{other}`: use \"triangular\" or \"uniform\""),
            ));
        }
        (None, Some(w)) => {
            if w.len() != storeys {
                return Err(c.err(
                    &p("pattern_per_storey"),
                    format!(
                        "{} weights for {storeys} storeys: give one per storey",
                        w.len()
                    ),
                ));
            }
            for (k, &x) in w.iter().enumerate() {
                if !(x.is_finite() && x >= 0.0) {
                    let mut at = p("pattern_per_storey");
                    at.push(Seg::Index(k));
                    return Err(c.err(&at, format!("must be zero or positive, got {x}")));
                }
            }
            if w.iter().all(|&x| x == 0.0) {
                return Err(c.err(
                    &p("pattern_per_storey"),
                    "every weight is zero: nothing would push",
                ));
            }
            Pattern::PerStorey(w.clone())
        }
    };
    let target_drift = c.positive(r.target_drift, &p("target_drift"))?;
    if target_drift > MAX_TARGET_DRIFT {
        return Err(c.err(
            &p("target_drift"),
            format!(
                "{target_drift} is a drift ratio (displacement over height): at most \
                 {MAX_TARGET_DRIFT}; 0.04 is 4 %"
            ),
        ));
    }
    Ok(PushoverSpec {
        axis,
        control,
        pattern,
        target_drift,
        origin: c.origin(&at!["pushover"]),
    })
}
