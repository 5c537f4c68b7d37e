//! Turns a raw scene into validated SI data, locating every problem.

use std::path::PathBuf;

use nalgebra::Vector3;
use toml_edit::Document;

use super::error::{Located, SceneError};
use super::file::*;
use super::locate::{Seg, line_col, offset_of, path_string};
use super::material::{ConcreteMaterial, SteelMaterial};
use super::section::{Bar, Section, Stirrups};
use crate::record::MemberKind;

/// A validated scene, SI units throughout.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    /// The file it came from, for messages; relative paths resolve against it.
    pub file: String,
    pub text: String,
    pub end_time: f64,
    pub output_interval: f64,
    pub time_step: TimeStep,
    pub settling: Option<Settling>,
    pub effects: Effects,
    pub frame: FrameSpec,
    pub lattice: LatticeSpec,
    pub sections: Vec<Section>,
    pub loads: Vec<PointLoad>,
    pub events: Vec<EventSpec>,
    pub ground_motion: Option<GroundMotionSpec>,
    pub contact: ContactSpec,
    /// Loose cuboids of the `[cuboids]` section, in block order after the frame's.
    pub cuboids: Vec<super::cuboids::Cuboid>,
    /// Limits on the run's steps and frames, and where the time keys are.
    pub limits: super::time_checks::RunLimits,
}

/// Where a value came from in the scene file, so that checks made later (against
/// the model) can still name the file, line and field.
#[derive(Clone, Debug, PartialEq)]
pub struct Origin {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub field: String,
}

impl Origin {
    pub fn error(&self, reason: impl Into<String>) -> SceneError {
        SceneError::Invalid(Box::new(Located {
            file: self.file.clone(),
            line: self.line,
            column: self.column,
            field: self.field.clone(),
            reason: reason.into(),
        }))
    }
}

/// How the time step is chosen (DESIGN §3.4).
#[derive(Clone, Debug, PartialEq)]
pub enum TimeStep {
    /// A fraction of the estimated critical step.
    SafetyFactor(f64),
    /// A given step \[s\]; refused if above the stability estimate.
    Fixed { step: f64, origin: Origin },
}

/// Gravity settling before t = 0: static loads ramp up under heavy damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settling {
    pub duration: f64,
    pub ramp: f64,
    /// Mass-proportional damping during settling [1/s].
    pub damping: f64,
}

/// The physics a scene calls for; only these stages are built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effects {
    pub gravity: bool,
    /// Nonlinear laws with cracking, yielding and removal; off = linear elastic
    /// springs that never break.
    pub spring_failure: bool,
    pub contacts: bool,
    /// Mass-proportional damping `α` [1/s], on velocity relative to the ground.
    pub mass_damping: f64,
    /// Stiffness-proportional spring dashpots `β` \[s\].
    pub stiffness_damping: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Division {
    BeamColumnJoint,
    SlabColumn,
}

/// Geometry of the frame and which section each member group uses.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSpec {
    pub division: Division,
    pub bays_x: Vec<f64>,
    pub bays_y: Vec<f64>,
    pub storeys: Vec<f64>,
    pub blocks_per_column: u32,
    pub blocks_per_beam: u32,
    /// Section index (into `Scene::sections`) per storey, 1-based storey `s` at `s-1`.
    pub column_section: Vec<usize>,
    pub beam_x_section: Vec<usize>,
    pub beam_y_section: Vec<usize>,
    pub slab_thickness: f64,
    /// Superimposed floor mass [kg/m²].
    pub floor_extra_mass: f64,
    /// Width of floor carried by a planar frame (bays in one direction only) \[m\].
    pub tributary_width: Option<f64>,
    pub foundation_depth: f64,
    /// Where the frame is described, for errors found on the generated model
    /// (the `[cuboids]` section in a scene without a frame, whose `storeys`
    /// are empty).
    pub origin: Origin,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// The paper's: each spring at its lattice centroid.
    Centroid,
    /// Spring positions scaled so the lattice keeps the section's second moments.
    MomentPreserving,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticeSpec {
    /// 1 = the paper's 8 + 8 lattices; `r` gives `4 + 4r` shell and `8r²` core cells.
    pub refinement: u32,
    pub placement: Placement,
    /// Timoshenko shear coefficient κ of the concrete shear springs.
    pub shear_factor: f64,
    pub concrete_poisson: f64,
    pub steel_poisson: f64,
}

/// Which end of each selected member a selection keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemberEnd {
    Bottom,
    Top,
}

/// A set of blocks chosen by member kind, storey, grid lines or ids.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    pub kind: Option<MemberKind>,
    pub storeys: Option<Vec<u32>>,
    pub grid: Option<[u32; 2]>,
    pub line_x: Option<u32>,
    pub line_y: Option<u32>,
    pub blocks: Option<Vec<u32>>,
    /// Keep only the first (`Bottom`) or last (`Top`) block of each member.
    pub end: Option<MemberEnd>,
    pub origin: Origin,
}

/// A constant force shared equally by the selected blocks, ramped in during
/// settling \[N\].
#[derive(Clone, Debug, PartialEq)]
pub struct PointLoad {
    pub select: Selection,
    pub force: Vector3<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum EventAction {
    /// The charge destroys the selected blocks.
    Remove,
    /// Break every spring of the interfaces of the selected blocks.
    Cut,
    /// Add a velocity to the selected blocks [m/s].
    Impulse(Vector3<f64>),
}

/// A scheduled blast or removal (DESIGN §3.6).
#[derive(Clone, Debug, PartialEq)]
pub struct EventSpec {
    pub time: f64,
    pub select: Selection,
    pub action: EventAction,
}

/// Base excitation from records (DESIGN §3.6).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundMotionSpec {
    /// Record files for x, y, z, resolved against the scene's folder.
    pub components: [Option<PathBuf>; 3],
    pub scale: f64,
    /// Target peak ground acceleration [m/s²] of the strongest component.
    pub target_pga: Option<f64>,
    pub time_scale: f64,
    pub start: f64,
    /// Shaking-table protocol: the record played once per level, each scaled
    /// to this peak [m/s²]; empty for a single play.
    pub levels: Vec<f64>,
    /// Part of the record played [s of the record]; the whole record if `None`.
    pub duration: Option<f64>,
    /// Rest between levels \[s\].
    pub rest: f64,
    pub origin: Origin,
    /// How the record files are read, and where each key sits.
    pub input: GroundMotionInput,
}

impl GroundMotionSpec {
    /// Scene-time windows `(peak [m/s²], from, to)` of the levels of a
    /// protocol; empty without one.
    pub fn level_windows(&self) -> Vec<(f64, f64, f64)> {
        let Some(d) = self.duration else {
            return Vec::new();
        };
        let play = d * self.time_scale;
        self.levels
            .iter()
            .enumerate()
            .map(|(k, &a)| {
                let t0 = self.start + k as f64 * (play + self.rest);
                (a, t0, t0 + play + self.rest)
            })
            .collect()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RestitutionSpec {
    Constant(f64),
    /// `e(v) = clamp(e_ref (v / v_ref)^(−k), e_min, e_max)`.
    Concrete {
        e_ref: f64,
        v_ref: f64,
        exponent: f64,
        e_min: f64,
        e_max: f64,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpec {
    pub restitution: RestitutionSpec,
    pub friction: f64,
    pub max_iterations: u32,
}

/// Standard gravity [m/s²].
pub const G: f64 = 9.80665;

struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    doc: Document<String>,
}

fn path(parts: &[&dyn ToSeg]) -> Vec<Seg> {
    parts.iter().map(|p| p.seg()).collect()
}

trait ToSeg {
    fn seg(&self) -> Seg;
}

impl ToSeg for &str {
    fn seg(&self) -> Seg {
        Seg::Key(self.to_string())
    }
}

impl ToSeg for String {
    fn seg(&self) -> Seg {
        Seg::Key(self.clone())
    }
}

impl ToSeg for usize {
    fn seg(&self) -> Seg {
        Seg::Index(*self)
    }
}

macro_rules! at {
    ($($p:expr),* $(,)?) => { path(&[$(&$p as &dyn ToSeg),*]) };
}

type R<T> = Result<T, SceneError>;

/// Block sizes the frame's dimensions imply (zero or negative ones refused).
mod geometry;

impl Checker<'_> {
    fn origin(&self, p: &[Seg]) -> Origin {
        let (line, column) = offset_of(&self.doc, p)
            .map(|o| line_col(self.text, o))
            .unwrap_or((1, 1));
        Origin {
            file: self.file.to_string(),
            line,
            column,
            field: path_string(p),
        }
    }

    fn err(&self, p: &[Seg], reason: impl Into<String>) -> SceneError {
        self.origin(p).error(reason)
    }

    fn positive(&self, v: f64, p: &[Seg]) -> R<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(p, format!("must be a positive number, got {v}")))
        }
    }

    fn non_negative(&self, v: f64, p: &[Seg]) -> R<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(p, format!("must be zero or positive, got {v}")))
        }
    }

    /// A dimensionless ratio expected in `(lo, hi)`, to catch unit mistakes.
    fn ratio(&self, v: f64, lo: f64, hi: f64, p: &[Seg], hint: &str) -> R<f64> {
        if v.is_finite() && v > lo && v < hi {
            Ok(v)
        } else {
            Err(self.err(p, format!("{v} is outside ({lo}, {hi}){hint}")))
        }
    }
}

/// Validates scene text; `file` names it in messages.
pub fn validate(text: &str, file: &str) -> Result<Scene, SceneError> {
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
    let c = Checker { file, text, doc };
    super::ranges::check(&raw, text, &|p, reason| c.err(p, reason))?;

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
    };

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

    let (concrete, steel) = materials(&c, &raw.materials)?;
    let (sections, section_names) = sections(&c, &raw.sections, &concrete, &steel)?;
    let frame = match &raw.frame {
        Some(f) => {
            if !c.doc.contains_key("materials") {
                return Err(c.err(
                    &[],
                    "missing field `materials`: a frame needs its materials",
                ));
            }
            let frame = frame(&c, f, &sections, &section_names)?;
            geometry::check(&c, &frame, &sections)?;
            frame
        }
        None => no_frame(&c, &raw.cuboids)?,
    };
    let cuboids = super::cuboids::validate(&raw.cuboids, &|p, reason| c.err(p, reason), &|name| {
        concrete.iter().find(|m| m.0 == name).map(|m| m.1.density)
    })?;

    let m = &raw.model;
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

    let mut loads = Vec::new();
    for (i, l) in raw.loads.iter().enumerate() {
        let select = selection(&c, &l.select, &at!["loads", i, "select"])?;
        let force = Vector3::from(l.force_kn) * 1e3;
        if !force.iter().all(|v| v.is_finite()) {
            return Err(c.err(&at!["loads", i, "force_kn"], "must be finite"));
        }
        loads.push(PointLoad { select, force });
    }

    let mut events = Vec::new();
    for (i, e) in raw.events.iter().enumerate() {
        let time = c.non_negative(e.at_s, &at!["events", i, "at_s"])?;
        if time > end_time {
            return Err(c.err(
                &at!["events", i, "at_s"],
                format!("event at {time} s is after the end time {end_time} s"),
            ));
        }
        let select = selection(&c, &e.select, &at!["events", i, "select"])?;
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
            select,
            action,
        });
    }

    let ground_motion = match &raw.ground_motion {
        None => None,
        Some(g) => Some(ground_motion(&c, g)?),
    };
    let contact = contact(&c, &raw.contact)?;

    Ok(Scene {
        name: raw.scene.name.clone(),
        file: file.to_string(),
        text: text.to_string(),
        end_time,
        output_interval,
        time_step,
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
    })
}

/// The frame of a scene without `[frame]`: no storeys, no bays, so no blocks;
/// such a scene must have cuboids.
fn no_frame(c: &Checker, cuboids: &super::cuboids::RawCuboids) -> R<FrameSpec> {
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

/// Named concretes with their cohesion and friction, and named steels.
type Materials = (
    Vec<(String, ConcreteMaterial, f64, f64)>,
    Vec<(String, SteelMaterial)>,
);

fn materials(c: &Checker, raw: &RawMaterials) -> R<Materials> {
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

fn sections(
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

fn bars(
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

fn frame(c: &Checker, f: &RawFrame, sections: &[Section], names: &[String]) -> R<FrameSpec> {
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

fn selection(c: &Checker, s: &RawSelect, p: &[Seg]) -> R<Selection> {
    let sub = |k: &str| {
        let mut v = p.to_vec();
        v.push(Seg::Key(k.into()));
        v
    };
    let kind = match &s.kind {
        None => None,
        Some(k) => Some(
            MemberKind::ALL
                .into_iter()
                .find(|m| m.name() == k)
                .ok_or_else(|| {
                    c.err(
                        &sub("kind"),
                        format!(
                            "unknown member kind `{k}`: use column, beam, joint, slab or foundation"
                        ),
                    )
                })?,
        ),
    };
    let storeys = match (s.storey, &s.storeys) {
        (Some(_), Some(_)) => {
            return Err(c.err(&sub("storeys"), "give `storey` or `storeys`, not both"));
        }
        (Some(st), None) => Some(vec![st]),
        (None, Some(v)) => Some(v.clone()),
        (None, None) => None,
    };
    let end = match s.end.as_deref() {
        None => None,
        Some("bottom" | "start") => Some(MemberEnd::Bottom),
        Some("top" | "end") => Some(MemberEnd::Top),
        Some(other) => {
            return Err(c.err(
                &sub("end"),
                format!("unknown end `{other}`: use \"bottom\" or \"top\""),
            ));
        }
    };
    let sel = Selection {
        kind,
        storeys,
        grid: s.grid,
        line_x: s.line_x,
        line_y: s.line_y,
        blocks: s.blocks.clone(),
        end,
        origin: c.origin(p),
    };
    if sel.kind.is_none()
        && sel.storeys.is_none()
        && sel.grid.is_none()
        && sel.line_x.is_none()
        && sel.line_y.is_none()
        && sel.blocks.is_none()
    {
        return Err(c.err(
            p,
            "an empty selection would select every block; name a kind, storey, grid line or blocks",
        ));
    }
    Ok(sel)
}

fn ground_motion(c: &Checker, g: &RawGroundMotion) -> R<GroundMotionSpec> {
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
    Ok(GroundMotionSpec {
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

fn contact(c: &Checker, r: &RawContact) -> R<ContactSpec> {
    let p = |k: &str| at!["contact", k];
    let restitution = match r.restitution.as_str() {
        "constant" => RestitutionSpec::Constant(c.ratio(r.e, -1e-12, 1.0 + 1e-12, &p("e"), "")?),
        "concrete" => {
            let e_min = c.ratio(r.e_min, -1e-12, 1.0 + 1e-12, &p("e_min"), "")?;
            let e_max = c.ratio(r.e_max, -1e-12, 1.0 + 1e-12, &p("e_max"), "")?;
            if e_min > e_max {
                return Err(c.err(&p("e_min"), "e_min exceeds e_max"));
            }
            RestitutionSpec::Concrete {
                e_ref: c.ratio(r.e_ref, 0.0, 1.0 + 1e-12, &p("e_ref"), "")?,
                v_ref: c.positive(r.v_ref_m_s, &p("v_ref_m_s"))?,
                exponent: c.non_negative(r.exponent, &p("exponent"))?,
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
    Ok(ContactSpec {
        restitution,
        friction: c.non_negative(r.friction, &p("friction"))?,
        max_iterations: r.max_iterations,
    })
}

/// The record-reading keys of `[ground_motion]`: units, time steps, amplitude.
mod ground_motion_input;
pub use ground_motion_input::GroundMotionInput;
