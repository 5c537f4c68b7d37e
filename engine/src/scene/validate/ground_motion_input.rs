//! The keys of `[ground_motion]` that say how the record files are read
//! (`units`, `dt_s`, `x_time`…) and how strong the motion may be (the
//! plausible-PGA limit), checked at load; and the places of every key, so that
//! a problem found later while reading a record still names the scene line.

use std::path::{Path, PathBuf};

use super::{Checker, Origin, R, ToSeg, path};
use crate::loads::record::{AccelerationUnit, MAX_DT, MAX_PLAUSIBLE_PGA_G, MIN_DT, RecordInput};
use crate::scene::file::RawGroundMotion;

/// Longest `duration_s` and `rest_s` accepted [s]: 100 000 s, a day and more,
/// beyond any record or protocol.
pub const MAX_RECORD_SECONDS: f64 = 1e5;

/// How the record files are read.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundMotionInput {
    /// Unit of the record values; `None` where the files must state it.
    pub unit: Option<AccelerationUnit>,
    /// Time step of records given as values only \[s\].
    pub dt: Option<f64>,
    /// Files of times for the x, y, z values.
    pub time_files: [Option<PathBuf>; 3],
    /// A PGA above [`MAX_PLAUSIBLE_PGA_G`] is allowed.
    pub allow_implausible_pga: bool,
    /// The scene wrote `scale` (not the default 1).
    pub scale_given: bool,
    origins: Vec<(&'static str, Origin)>,
    table: Origin,
}

impl GroundMotionInput {
    /// What the record reader needs for the component on axis 0, 1, 2.
    pub fn record_input(&self, axis: usize) -> RecordInput {
        RecordInput {
            unit: self.unit,
            dt: self.dt,
            time_file: self.time_files[axis].clone(),
        }
    }

    /// Where `key` of `[ground_motion]` sits; the table itself when the scene
    /// does not write the key.
    pub fn origin(&self, key: &str) -> &Origin {
        self.origins
            .iter()
            .find(|(k, _)| *k == key)
            .map_or(&self.table, |(_, o)| o)
    }

    /// True when the scene writes `key`.
    pub fn has(&self, key: &str) -> bool {
        self.origins.iter().any(|(k, _)| *k == key)
    }
}

const KEYS: [&str; 13] = [
    "x",
    "y",
    "z",
    "units",
    "dt_s",
    "x_time",
    "y_time",
    "z_time",
    "scale",
    "target_pga_g",
    "levels_g",
    "duration_s",
    "rest_s",
];

pub(super) fn check(
    c: &Checker,
    g: &RawGroundMotion,
    dir: &Path,
    components: &[Option<PathBuf>; 3],
) -> R<GroundMotionInput> {
    let p = |k: &str| at!["ground_motion", k];
    let table = c.doc.as_item().get("ground_motion");
    let written = |k: &str| table.and_then(|t| t.get(k)).is_some();
    let origins = KEYS
        .iter()
        .filter(|k| written(k))
        .map(|&k| (k, c.origin(&p(k))))
        .collect();
    let unit = match &g.units {
        None => None,
        Some(name) => Some(AccelerationUnit::from_name(name).ok_or_else(|| {
            c.err(
                &p("units"),
                format!("unknown unit `{name}`: use \"g\", \"m/s2\" or \"cm/s2\""),
            )
        })?),
    };
    let dt = match g.dt_s {
        None => None,
        Some(v) if v.is_finite() && (MIN_DT..=MAX_DT).contains(&v) => Some(v),
        Some(v) => {
            return Err(c.err(
                &p("dt_s"),
                format!("the time step of a record is between {MIN_DT} and {MAX_DT} s, got {v}"),
            ));
        }
    };
    let mut time_files: [Option<PathBuf>; 3] = Default::default();
    let raw_times = [&g.x_time, &g.y_time, &g.z_time];
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let Some(name) = raw_times[k] else { continue };
        let key = format!("{axis}_time");
        if components[k].is_none() {
            return Err(c.err(&p(&key), format!("no record `{axis}` to give times to")));
        }
        if dt.is_some() {
            return Err(c.err(
                &p(&key),
                "both `dt_s` and a time file give the time step: keep one",
            ));
        }
        let path = PathBuf::from(name);
        let path = if path.is_absolute() {
            path
        } else {
            dir.join(path)
        };
        if !path.is_file() {
            return Err(c.err(&p(&key), format!("time file {} not found", path.display())));
        }
        time_files[k] = Some(path);
    }
    let scale_given = written("scale");
    if scale_given && g.target_pga_g.is_some() {
        return Err(c.err(
            &p("scale"),
            "`scale` and `target_pga_g` both set the amplitude: keep one",
        ));
    }
    let allow = g.allow_implausible_pga;
    let limit = |v: f64, at: &[super::Seg]| {
        if v > MAX_PLAUSIBLE_PGA_G && !allow {
            Err(c.err(
                at,
                format!(
                    "a PGA of {v} g is above the plausible {MAX_PLAUSIBLE_PGA_G} g; \
                     set `allow_implausible_pga = true` if it is meant"
                ),
            ))
        } else {
            Ok(())
        }
    };
    if let Some(t) = g.target_pga_g {
        limit(t, &p("target_pga_g"))?;
    }
    for (i, &l) in g.levels_g.iter().enumerate() {
        limit(l, &at!["ground_motion", "levels_g", i])?;
    }
    for (key, v) in [("duration_s", g.duration_s), ("rest_s", Some(g.rest_s))] {
        if let Some(v) = v
            && v > MAX_RECORD_SECONDS
        {
            return Err(c.err(
                &p(key),
                format!("{v} s is longer than the {MAX_RECORD_SECONDS} s a record may last"),
            ));
        }
    }
    Ok(GroundMotionInput {
        unit,
        dt,
        time_files,
        allow_implausible_pga: allow,
        scale_given,
        origins,
        table: c.origin(&at!["ground_motion"]),
    })
}
