//! Checks of `[[stages]]`: unique names, a duration or an end condition for
//! each, loads and events that exist and are applied once, the pushover and
//! the ground motion each started by one stage, and nothing of the scene left
//! out of the sequence (a load, gravity, the push or the record that no stage
//! applies would silently never act).

use super::{Checker, R, RawScene, ToSeg, path};
use crate::scene::MAX_END_TIME;
use crate::scene::load_stages::{LoadStage, MAX_END_DRIFT, RawLoadStage, StageEnd};

/// The validated stages of `raw` (empty without `[[stages]]`), and for each
/// event the stage whose start its time counts from.
pub(super) fn check(
    c: &Checker,
    raw: &RawScene,
    gravity: bool,
) -> R<(Vec<LoadStage>, Vec<Option<usize>>)> {
    if raw.stages.is_empty() {
        return Ok((Vec::new(), vec![None; raw.events.len()]));
    }
    if c.doc.contains_key("settling") {
        return Err(c.err(
            &at!["settling"],
            "a scene with [[stages]] does not settle before t = 0: the stages do the settling \
             (a first stage with `gravity = 1.0`, `damping_per_s` and an end condition); \
             remove [settling]",
        ));
    }
    let mut seq = Sequence::new(c, raw)?;
    for (i, s) in raw.stages.iter().enumerate() {
        seq.stage(i, s, gravity)?;
    }
    seq.left_out(gravity)?;
    Ok((seq.stages, seq.event_stage))
}

/// What the stages checked so far have set: the loads applied, gravity's
/// factor, which stage starts the push and the record, where each event sits.
struct Sequence<'a> {
    c: &'a Checker<'a>,
    raw: &'a RawScene,
    load_names: Vec<Option<&'a str>>,
    event_names: Vec<Option<&'a str>>,
    stages: Vec<LoadStage>,
    gravity: f64,
    /// Factor on each load after the stages so far (0 or 1).
    factors: Vec<f64>,
    /// The stage that applied each load, for the messages.
    applied_in: Vec<Option<usize>>,
    event_stage: Vec<Option<usize>>,
    pushed: Option<usize>,
    shaken: Option<usize>,
}

impl<'a> Sequence<'a> {
    fn new(c: &'a Checker<'a>, raw: &'a RawScene) -> R<Self> {
        let load_names: Vec<Option<&str>> = raw.loads.iter().map(|l| l.name.as_deref()).collect();
        let event_names: Vec<Option<&str>> = raw.events.iter().map(|e| e.name.as_deref()).collect();
        unique(c, "loads", &load_names)?;
        unique(c, "events", &event_names)?;
        Ok(Sequence {
            c,
            raw,
            load_names,
            event_names,
            stages: Vec::new(),
            gravity: 0.0,
            factors: vec![0.0; raw.loads.len()],
            applied_in: vec![None; raw.loads.len()],
            event_stage: vec![None; raw.events.len()],
            pushed: None,
            shaken: None,
        })
    }

    /// Checks stage `i` against the stages before it and appends it.
    fn stage(&mut self, i: usize, s: &RawLoadStage, gravity_on: bool) -> R<()> {
        let c = self.c;
        let p = |k: &str| at!["stages", i, k];
        self.name(i, s)?;
        let end = end_condition(c, s, i)?;
        let duration = duration(c, s, i, &end)?;
        let ramp = c.non_negative(s.ramp_s, &p("ramp_s"))?;
        at_most(c, ramp, MAX_END_TIME, "s", &p("ramp_s"))?;
        if duration.is_some_and(|d| ramp > d) {
            return Err(c.err(&p("ramp_s"), "the ramp is longer than the stage"));
        }
        if let Some(g) = s.gravity {
            self.gravity = gravity_factor(c, g, gravity_on, &p("gravity"))?;
        }
        self.apply_loads(i, s)?;
        self.remove_loads(i, s)?;
        self.place_events(i, s, duration)?;
        if s.pushover {
            self.pushover(i, duration)?;
        }
        if s.ground_motion {
            self.ground_motion(i)?;
        }
        self.stages.push(LoadStage {
            name: s.name.clone(),
            duration,
            ramp,
            gravity: self.gravity,
            loads: self.factors.clone(),
            pushover: s.pushover,
            ground_motion: s.ground_motion,
            damping: damping(c, s.damping_per_s, &p("damping_per_s"))?,
            end,
            origin: c.origin(&at!["stages", i]),
        });
        Ok(())
    }

    /// A name, not empty and not another stage's.
    fn name(&self, i: usize, s: &RawLoadStage) -> R<()> {
        let at = at!["stages", i, "name"];
        if s.name.trim().is_empty() {
            return Err(self.c.err(&at, "a stage needs a name"));
        }
        if let Some(k) = self.stages.iter().position(|t| t.name == s.name) {
            return Err(self.c.err(
                &at,
                format!("stage `{}` is already the name of stage {}", s.name, k + 1),
            ));
        }
        Ok(())
    }

    /// The stage's `loads`: each named load applied once and kept.
    fn apply_loads(&mut self, i: usize, s: &RawLoadStage) -> R<()> {
        for (k, name) in s.loads.iter().enumerate() {
            let at = at!["stages", i, "loads", k];
            let l = find(self.c, &self.load_names, name, &at, "loads")?;
            if let Some(j) = self.applied_in[l].filter(|_| self.factors[l] != 0.0) {
                return Err(self.c.err(
                    &at,
                    format!(
                        "load `{name}` is applied in stage `{}` already and stays applied",
                        self.raw.stages[j].name
                    ),
                ));
            }
            self.factors[l] = 1.0;
            self.applied_in[l] = Some(i);
        }
        Ok(())
    }

    /// The stage's `remove_loads`: each a load applied before.
    fn remove_loads(&mut self, i: usize, s: &RawLoadStage) -> R<()> {
        for (k, name) in s.remove_loads.iter().enumerate() {
            let at = at!["stages", i, "remove_loads", k];
            let l = find(self.c, &self.load_names, name, &at, "loads")?;
            if self.factors[l] == 0.0 {
                return Err(self.c.err(
                    &at,
                    format!("load `{name}` is not applied before this stage: nothing to remove"),
                ));
            }
            self.factors[l] = 0.0;
        }
        Ok(())
    }

    /// The stage's `events`: each in one stage, within its duration.
    fn place_events(&mut self, i: usize, s: &RawLoadStage, duration: Option<f64>) -> R<()> {
        for (k, name) in s.events.iter().enumerate() {
            let at = at!["stages", i, "events", k];
            let e = find(self.c, &self.event_names, name, &at, "events")?;
            if let Some(j) = self.event_stage[e] {
                return Err(self.c.err(
                    &at,
                    format!(
                        "event `{name}` is in stage `{}` already",
                        self.raw.stages[j].name
                    ),
                ));
            }
            let at_s = self.raw.events[e].at_s;
            if duration.is_some_and(|d| at_s > d) {
                return Err(self.c.err(
                    &at,
                    format!(
                        "event `{name}` is at {at_s} s from the start of the stage, after its end"
                    ),
                ));
            }
            self.event_stage[e] = Some(i);
        }
        Ok(())
    }

    /// `pushover = true`: one stage, with a duration, and a `[pushover]` to run.
    fn pushover(&mut self, i: usize, duration: Option<f64>) -> R<()> {
        let at = at!["stages", i, "pushover"];
        once(self.c, &mut self.pushed, i, "pushover", self.raw)?;
        if self.raw.pushover.is_none() {
            return Err(self.c.err(&at, "the scene has no [pushover] to run"));
        }
        if duration.is_none() {
            return Err(self.c.err(
                &at,
                "the push reaches its target at the end of the stage: give `duration_s`",
            ));
        }
        Ok(())
    }

    /// `ground_motion = true`: one stage, and a `[ground_motion]` to play.
    fn ground_motion(&mut self, i: usize) -> R<()> {
        once(self.c, &mut self.shaken, i, "ground_motion", self.raw)?;
        if self.raw.ground_motion.is_none() {
            return Err(self.c.err(
                &at!["stages", i, "ground_motion"],
                "the scene has no [ground_motion] to play",
            ));
        }
        Ok(())
    }
}

/// Stage `i`'s `duration_s`, or none when an end condition ends it.
fn duration(c: &Checker, s: &RawLoadStage, i: usize, end: &StageEnd) -> R<Option<f64>> {
    let at = at!["stages", i, "duration_s"];
    let duration = match s.duration_s {
        Some(d) => c.positive(d, &at).map_err(|_| {
            c.err(
                &at,
                format!(
                    "must be a positive number, got {d}; a stage that lasts until a \
                     condition leaves `duration_s` out and gives [stages.end]"
                ),
            )
        })?,
        None if end.any() => return Ok(None),
        None => {
            return Err(c.err(
                &at!["stages", i],
                format!(
                    "stage `{}` never ends: give `duration_s` or an end condition in \
                     [stages.end] (kinetic_below_j, kinetic_fraction, drift, collapse)",
                    s.name
                ),
            ));
        }
    };
    at_most(c, duration, MAX_END_TIME, "s", &at).map(Some)
}

/// A stage's factor on gravity: zero or positive, bounded, and only with
/// gravity on.
fn gravity_factor(c: &Checker, g: f64, gravity_on: bool, at: &[super::Seg]) -> R<f64> {
    if !(g.is_finite() && g >= 0.0) {
        return Err(c.err(at, format!("must be zero or positive, got {g}")));
    }
    at_most(c, g, MAX_GRAVITY_FACTOR, "", at)?;
    if g > 0.0 && !gravity_on {
        return Err(c.err(
            at,
            "gravity is off in [effects]: set `gravity = true` there or drop this key",
        ));
    }
    Ok(g)
}

/// Largest factor on gravity a stage may set: a factor is a load
/// combination's (1.2, 1.35), not a unit.
const MAX_GRAVITY_FACTOR: f64 = 10.0;

/// Refuses `v` above `max` (the plausible range of the key).
fn at_most(c: &Checker, v: f64, max: f64, unit: &str, at: &[super::Seg]) -> R<f64> {
    if v > max {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        return Err(c.err(at, format!("{v}{unit} is over the {max}{unit} accepted")));
    }
    Ok(v)
}

/// A stage's `damping_per_s`, in the range `[settling]` accepts.
fn damping(c: &Checker, v: f64, at: &[super::Seg]) -> R<f64> {
    use crate::scene::ranges::MAX_SETTLING_DAMPING_PER_S as MAX;
    let v = c.non_negative(v, at)?;
    if v > MAX {
        return Err(c.err(
            at,
            format!("{v} 1/s is above the {MAX} 1/s accepted (a unit mistake?)"),
        ));
    }
    Ok(v)
}

/// `[stages.end]` of stage `i`.
fn end_condition(c: &Checker, s: &RawLoadStage, i: usize) -> R<StageEnd> {
    let Some(e) = &s.end else {
        return Ok(StageEnd::default());
    };
    let p = |k: &str| at!["stages", i, "end", k];
    let kinetic_below = match e.kinetic_below_j {
        Some(v) => Some(c.positive(v, &p("kinetic_below_j"))?),
        None => None,
    };
    let kinetic_fraction = match e.kinetic_fraction {
        Some(v) => Some(c.ratio(
            v,
            0.0,
            1.0,
            &p("kinetic_fraction"),
            ": a fraction of the stage's peak kinetic energy",
        )?),
        None => None,
    };
    let drift = match e.drift {
        Some(v) => {
            let d = c.positive(v, &p("drift"))?;
            if d > MAX_END_DRIFT {
                return Err(c.err(
                    &p("drift"),
                    format!("{d} is a drift ratio: at most {MAX_END_DRIFT}; 0.02 is 2 %"),
                ));
            }
            Some(d)
        }
        None => None,
    };
    let end = StageEnd {
        kinetic_below,
        kinetic_fraction,
        drift,
        collapse: e.collapse,
        min: match e.min_s {
            Some(v) => at_most(
                c,
                c.non_negative(v, &p("min_s"))?,
                MAX_END_TIME,
                "s",
                &p("min_s"),
            )?,
            None => 0.0,
        },
    };
    if !end.any() {
        return Err(c.err(
            &at!["stages", i, "end"],
            "no condition: give kinetic_below_j, kinetic_fraction, drift or collapse = true",
        ));
    }
    Ok(end)
}

/// The index of the entry of `table` named `name`.
fn find(
    c: &Checker,
    names: &[Option<&str>],
    name: &str,
    at: &[super::Seg],
    table: &str,
) -> R<usize> {
    names.iter().position(|n| *n == Some(name)).ok_or_else(|| {
        let known: Vec<&str> = names.iter().flatten().copied().collect();
        let known = if known.is_empty() {
            format!("no [[{table}]] entry has a `name`")
        } else {
            format!("the named ones are {}", known.join(", "))
        };
        c.err(
            at,
            format!("unknown {} `{name}`: {known}", &table[..table.len() - 1]),
        )
    })
}

/// Refuses two entries of `table` with the same name.
fn unique(c: &Checker, table: &str, names: &[Option<&str>]) -> R<()> {
    for (i, n) in names.iter().enumerate() {
        if let Some(n) = n
            && names[..i].contains(&Some(n))
        {
            return Err(c.err(
                &at![table, i, "name"],
                format!("`{n}` names another [[{table}]] entry already"),
            ));
        }
    }
    Ok(())
}

/// Marks stage `i` as the one that starts `what`, refusing a second.
fn once(c: &Checker, first: &mut Option<usize>, i: usize, what: &str, raw: &RawScene) -> R<()> {
    if let Some(j) = *first {
        return Err(c.err(
            &at!["stages", i, what],
            format!("stage `{}` starts the {what} already", raw.stages[j].name),
        ));
    }
    *first = Some(i);
    Ok(())
}

impl Sequence<'_> {
    /// Refuses a load, gravity, the pushover or the ground motion that no
    /// stage applies.
    fn left_out(&self, gravity: bool) -> R<()> {
        let (c, raw) = (self.c, self.raw);
        for (k, l) in raw.loads.iter().enumerate() {
            if self.applied_in[k].is_none() {
                let what = match &l.name {
                    Some(n) => format!("load `{n}` is in no stage: add it to a stage's `loads`"),
                    None => "this load is in no stage: give it a `name` and add it to a \
                             stage's `loads`"
                        .to_string(),
                };
                return Err(c.err(&at!["loads", k], what));
            }
        }
        if gravity && self.stages.iter().all(|s| s.gravity == 0.0) {
            return Err(c.err(
                &at!["stages", 0usize],
                "no stage applies gravity: set `gravity = 1.0` in the first stage, or \
                 `[effects] gravity = false`",
            ));
        }
        if raw.pushover.is_some() && self.pushed.is_none() {
            return Err(c.err(
                &at!["pushover"],
                "no stage runs the pushover: set `pushover = true` in one of the [[stages]]",
            ));
        }
        if raw.ground_motion.is_some() && self.shaken.is_none() {
            return Err(c.err(
                &at!["ground_motion"],
                "no stage plays the ground motion: set `ground_motion = true` in one of the \
                 [[stages]]",
            ));
        }
        Ok(())
    }
}
