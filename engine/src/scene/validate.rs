//! Turns a raw scene into validated SI data, locating every problem. The
//! checks are split by section of the file (`validate/`); `validate` runs them
//! in order.

use std::path::PathBuf;

use nalgebra::Vector3;
use toml_edit::Document;

use super::error::{Located, SceneError};
use super::file::*;
use super::locate::{Seg, line_col};
use super::material::{ConcreteMaterial, SteelMaterial};
use super::section::{Bar, Section, Stirrups};
use crate::record::MemberKind;

#[macro_use]
mod checker;
mod contact;
mod frame;
/// Block sizes the frame's dimensions imply (zero or negative ones refused).
mod geometry;
mod ground_motion;
/// Baseline correction and window of the ground-motion records.
mod ground_motion_correction;
/// Initial conditions and point masses.
mod initial;
/// The load stages.
mod load_stages;
mod materials;
/// The displacement-controlled pushover.
mod pushover;
mod selection;
mod spec;

use checker::{Checker, R, ToSeg, path};
use contact::contact;
use frame::{frame, no_frame};
use ground_motion::ground_motion;
use materials::{materials, sections, ties_for_buckling};
use selection::selection;
pub use spec::*;

/// Validates scene text; `file` names it in messages: the TOML parsed, the
/// value ranges checked, then each part of the scene in the order of the file.
pub fn validate(text: &str, file: &str) -> Result<Scene, SceneError> {
    let (raw, doc) = parse(text, file)?;
    let c = &Checker { file, text, doc };
    super::ranges::check(&raw, text, &|p, reason| c.err(p, reason))?;
    let (end_time, output_interval) = run_times(c, &raw)?;
    let time_step = time_step(c, &raw)?;
    let mass_scaling = mass_scaling(c, &raw)?;
    let effects = effects(c, &raw)?;
    let settling = settling(c, &raw)?;
    let limits = super::time_checks::check(
        &raw,
        &|p: &[&str]| {
            c.origin(
                &p.iter()
                    .map(|k| Seg::Key(k.to_string()))
                    .collect::<Vec<_>>(),
            )
        },
        end_time,
        &time_step,
        settling,
    )?;
    let (concrete, steel) = materials(c, &raw.materials)?;
    let (sections, section_names) = sections(c, &raw.sections, &concrete, &steel)?;
    if effects.bar_buckling {
        ties_for_buckling(c, &sections, &section_names)?;
    }
    let frame = match &raw.frame {
        Some(f) => {
            if !c.doc.contains_key("materials") {
                return Err(c.err(
                    &[],
                    "missing field `materials`: a frame needs its materials",
                ));
            }
            let frame = frame(c, f, &sections, &section_names)?;
            geometry::check(c, &frame, &sections)?;
            frame
        }
        None => no_frame(c, &raw.cuboids)?,
    };
    let cuboids = super::cuboids::validate(&raw.cuboids, &|p, reason| c.err(p, reason), &|name| {
        concrete.iter().find(|m| m.0 == name).map(|m| m.1.density)
    })?;
    let lattice = lattice(c, &raw.model)?;
    let loads = loads(c, &raw.loads)?;
    let mut events = events(c, &raw.events, end_time)?;
    let (stages, event_stage) = load_stages::check(c, &raw, effects.gravity)?;
    for (e, stage) in events.iter_mut().zip(event_stage) {
        e.stage = stage;
    }
    let ground_motion = match &raw.ground_motion {
        None => None,
        Some(g) => Some(ground_motion(c, g)?),
    };
    let contact = contact(c, &raw.contact)?;
    let pushover = match &raw.pushover {
        None => None,
        Some(p) => Some(pushover::check(
            c,
            p,
            frame.storeys.len(),
            ground_motion.is_some(),
        )?),
    };
    Ok(Scene {
        name: raw.scene.name.clone(),
        file: file.to_string(),
        text: text.to_string(),
        end_time,
        output_interval,
        time_step,
        mass_scaling,
        settling,
        effects,
        frame,
        lattice,
        sections,
        loads,
        events,
        ground_motion,
        contact,
        cuboids,
        limits,
        initial_conditions: initial::initial_conditions(c, &raw.initial_conditions)?,
        point_masses: initial::point_masses(c, &raw.point_masses)?,
        pushover,
        stages,
    })
}

/// The raw structures and the located document of `text`; a TOML syntax or
/// type error names its line and column.
fn parse(text: &str, file: &str) -> R<(RawScene, Document<String>)> {
    let raw: RawScene = toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
        SceneError::Invalid(Box::new(Located {
            file: file.to_string(),
            line,
            column,
            field: String::new(),
            reason: e.message().trim().to_string(),
        }))
    })?;
    let doc = Document::parse(text.to_string()).map_err(|e| {
        SceneError::Invalid(Box::new(Located {
            file: file.to_string(),
            line: 1,
            column: 1,
            field: String::new(),
            reason: e.to_string(),
        }))
    })?;
    Ok((raw, doc))
}

/// `[scene] end_time_s` and `output_interval_s`.
fn run_times(c: &Checker, raw: &RawScene) -> R<(f64, f64)> {
    let end_time = c.positive(raw.scene.end_time_s, &at!["scene", "end_time_s"])?;
    let output_interval = c.positive(
        raw.scene.output_interval_s,
        &at!["scene", "output_interval_s"],
    )?;
    if output_interval > end_time {
        return Err(c.err(
            &at!["scene", "output_interval_s"],
            format!("output interval {output_interval} s exceeds the end time {end_time} s"),
        ));
    }
    Ok((end_time, output_interval))
}

/// `[time_step]`: a safety factor on the critical step (0.5 by default) or a
/// fixed step.
fn time_step(c: &Checker, raw: &RawScene) -> R<TimeStep> {
    let time_step = match (raw.time_step.safety_factor, raw.time_step.step_s) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                &at!["time_step", "step_s"],
                "give either `safety_factor` or `step_s`, not both",
            ));
        }
        (None, Some(step)) => TimeStep::Fixed {
            step: c.positive(step, &at!["time_step", "step_s"])?,
            origin: c.origin(&at!["time_step", "step_s"]),
        },
        (sf, None) => {
            let sf = sf.unwrap_or(0.5);
            if !(sf > 0.0 && sf <= 1.0) {
                return Err(c.err(
                    &at!["time_step", "safety_factor"],
                    format!(
                        "must be in (0, 1], got {sf}: above 1 the explicit integration is unstable"
                    ),
                ));
            }
            TimeStep::SafetyFactor(sf)
        }
    };
    Ok(time_step)
}

/// `[time_step] mass_scaling`: a positive target step, at most the 1 ms cap
/// on any step, and a share of added mass in [0, 1].
fn mass_scaling(
    c: &Checker,
    raw: &RawScene,
) -> R<Option<crate::dynamics::mass_scaling::MassScalingSpec>> {
    let Some(m) = &raw.time_step.mass_scaling else {
        return Ok(None);
    };
    let p = |k: &str| at!["time_step", "mass_scaling", k];
    let target = c.positive(m.target_step_s, &p("target_step_s"))?;
    if target > crate::pipeline::MAX_STEP {
        return Err(c.err(
            &p("target_step_s"),
            format!(
                "{target} s is above the {} s cap on any step",
                crate::pipeline::MAX_STEP
            ),
        ));
    }
    let share = m.max_added_share;
    if !(share.is_finite() && (0.0..=1.0).contains(&share)) {
        return Err(c.err(
            &p("max_added_share"),
            format!("must be a share in [0, 1] of a member kind's mass, got {share}"),
        ));
    }
    Ok(Some(crate::dynamics::mass_scaling::MassScalingSpec {
        target_step: target,
        max_added_share: share,
    }))
}

/// `[effects]`.
fn effects(c: &Checker, raw: &RawScene) -> R<Effects> {
    let effects = Effects {
        gravity: raw.effects.gravity,
        spring_failure: raw.effects.spring_failure,
        contacts: raw.effects.contacts,
        mass_damping: c.non_negative(
            raw.effects.damping.mass_proportional_per_s,
            &at!["effects", "damping", "mass_proportional_per_s"],
        )?,
        stiffness_damping: c.non_negative(
            raw.effects.damping.stiffness_proportional_s,
            &at!["effects", "damping", "stiffness_proportional_s"],
        )?,
        bar_buckling: raw.effects.bar_buckling,
    };
    Ok(effects)
}

/// `[settling]`, when enabled.
fn settling(c: &Checker, raw: &RawScene) -> R<Option<Settling>> {
    let settling = if raw.settling.enabled {
        let s = &raw.settling;
        let duration = c.positive(s.duration_s, &at!["settling", "duration_s"])?;
        let ramp = c.non_negative(s.ramp_s, &at!["settling", "ramp_s"])?;
        if ramp > duration {
            return Err(c.err(
                &at!["settling", "ramp_s"],
                "ramp is longer than the settling phase",
            ));
        }
        Some(Settling {
            duration,
            ramp,
            damping: c.non_negative(s.damping_per_s, &at!["settling", "damping_per_s"])?,
        })
    } else {
        None
    };
    Ok(settling)
}

/// `[model]`: the lattice refinement, spring placement and elastic constants.
fn lattice(c: &Checker, m: &RawModel) -> R<LatticeSpec> {
    let placement = match m.spring_placement.as_str() {
        "centroid" => Placement::Centroid,
        "moment-preserving" => Placement::MomentPreserving,
        other => {
            return Err(c.err(
                &at!["model", "spring_placement"],
                format!("unknown placement `{other}`: use \"centroid\" or \"moment-preserving\""),
            ));
        }
    };
    if m.lattice_refinement == 0 || m.lattice_refinement > 8 {
        return Err(c.err(
            &at!["model", "lattice_refinement"],
            "must be between 1 and 8",
        ));
    }
    let lattice = LatticeSpec {
        refinement: m.lattice_refinement,
        placement,
        shear_factor: c.ratio(
            m.shear_factor,
            0.0,
            1.0 + 1e-12,
            &at!["model", "shear_factor"],
            "",
        )?,
        concrete_poisson: c.ratio(
            m.concrete_poisson,
            -1.0,
            0.5,
            &at!["model", "concrete_poisson"],
            "",
        )?,
        steel_poisson: c.ratio(
            m.steel_poisson,
            -1.0,
            0.5,
            &at!["model", "steel_poisson"],
            "",
        )?,
    };
    Ok(lattice)
}

/// `[[loads]]`: point loads in kN turned into N.
fn loads(c: &Checker, raw: &[RawLoad]) -> R<Vec<PointLoad>> {
    let mut loads = Vec::new();
    for (i, l) in raw.iter().enumerate() {
        let select = selection(c, &l.select, &at!["loads", i, "select"])?;
        let force = Vector3::from(l.force_kn) * 1e3;
        if !force.iter().all(|v| v.is_finite()) {
            return Err(c.err(&at!["loads", i, "force_kn"], "must be finite"));
        }
        loads.push(PointLoad { select, force });
    }
    Ok(loads)
}

/// `[[events]]`, each at or before the end time.
fn events(c: &Checker, raw: &[RawEvent], end_time: f64) -> R<Vec<EventSpec>> {
    let mut events = Vec::new();
    for (i, e) in raw.iter().enumerate() {
        let time = c.non_negative(e.at_s, &at!["events", i, "at_s"])?;
        if time > end_time {
            return Err(c.err(
                &at!["events", i, "at_s"],
                format!("event at {time} s is after the end time {end_time} s"),
            ));
        }
        let select = selection(c, &e.select, &at!["events", i, "select"])?;
        let action = match (e.action.as_str(), e.velocity_m_s) {
            ("remove", None) => EventAction::Remove,
            ("cut", None) => EventAction::Cut,
            ("impulse", Some(v)) => EventAction::Impulse(Vector3::from(v)),
            ("impulse", None) => {
                return Err(c.err(
                    &at!["events", i, "action"],
                    "an `impulse` needs `velocity_m_s = [vx, vy, vz]`",
                ));
            }
            ("remove" | "cut", Some(_)) => {
                return Err(c.err(
                    &at!["events", i, "velocity_m_s"],
                    "only an `impulse` takes a velocity",
                ));
            }
            (other, _) => {
                return Err(c.err(
                    &at!["events", i, "action"],
                    format!("unknown action `{other}`: use \"remove\", \"cut\" or \"impulse\""),
                ));
            }
        };
        events.push(EventSpec {
            time,
            stage: None,
            select,
            action,
        });
    }
    Ok(events)
}

/// The record-reading keys of `[ground_motion]`: units, time steps, amplitude.
mod ground_motion_input;
pub use ground_motion_input::GroundMotionInput;
