//! The keys of `[ground_motion]` that say what is done to the records besides
//! scaling: `baseline` (the correction of the integrated motion, default
//! "end-at-rest") and `record_from_s` (where in the record the played part
//! starts, default 0). See `loads::correction`.

use super::{Checker, Origin, R, ToSeg, path};
use crate::loads::Baseline;
use crate::loads::correction::Correction;
use crate::scene::file::RawGroundMotion;

/// The correction asked for, and where `record_from_s` sits (a window that
/// leaves too few samples of a record is found when the record is read).
pub(super) fn check(c: &Checker, g: &RawGroundMotion) -> R<(Correction, Origin)> {
    let p = |k: &str| at!["ground_motion", k];
    let baseline = match g.baseline.as_deref() {
        None => Baseline::EndAtRest,
        Some(name) => Baseline::from_name(name).ok_or_else(|| {
            c.err(
                &p("baseline"),
                format!("unknown baseline correction `{name}`: use \"end-at-rest\" or \"none\""),
            )
        })?,
    };
    let record_from = match g.record_from_s {
        None => 0.0,
        Some(v) => {
            let v = c.non_negative(v, &p("record_from_s"))?;
            if v > super::ground_motion_input::MAX_RECORD_SECONDS {
                return Err(c.err(
                    &p("record_from_s"),
                    format!(
                        "{v} s is beyond any record (at most {} s)",
                        super::ground_motion_input::MAX_RECORD_SECONDS
                    ),
                ));
            }
            v
        }
    };
    let origin = if g.record_from_s.is_some() {
        c.origin(&p("record_from_s"))
    } else {
        c.origin(&at!["ground_motion"])
    };
    Ok((
        Correction {
            baseline,
            record_from,
        },
        origin,
    ))
}
