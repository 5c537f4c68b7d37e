//! Raw serde structures of a scene file: what the engineer writes, units in the
//! key names. Every table rejects unknown keys.

use std::collections::BTreeMap;

use serde::Deserialize;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawScene {
    pub scene: RawMeta,
    #[serde(default)]
    pub effects: RawEffects,
    #[serde(default)]
    pub time_step: RawTimeStep,
    #[serde(default)]
    pub settling: RawSettling,
    /// Absent in a scene of loose cuboids only.
    pub frame: Option<RawFrame>,
    #[serde(default)]
    pub model: RawModel,
    #[serde(default)]
    pub materials: RawMaterials,
    #[serde(default)]
    pub sections: BTreeMap<String, RawSection>,
    #[serde(default)]
    pub loads: Vec<RawLoad>,
    #[serde(default)]
    pub events: Vec<RawEvent>,
    pub ground_motion: Option<RawGroundMotion>,
    #[serde(default)]
    pub contact: RawContact,
    #[serde(default)]
    pub initial_conditions: Vec<super::initial::RawInitial>,
    #[serde(default)]
    pub point_masses: Vec<super::initial::RawPointMass>,
    pub pushover: Option<super::pushover::RawPushover>,
    #[serde(default)]
    pub stages: Vec<super::load_stages::RawLoadStage>,
    #[serde(default)]
    pub cuboids: super::cuboids::RawCuboids,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawMeta {
    pub name: String,
    pub end_time_s: f64,
    pub output_interval_s: f64,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, default)]
pub struct RawEffects {
    pub gravity: bool,
    pub spring_failure: bool,
    pub contacts: bool,
    pub damping: RawDamping,
    pub bar_buckling: bool,
}

impl Default for RawEffects {
    fn default() -> Self {
        RawEffects {
            gravity: true,
            spring_failure: true,
            contacts: false,
            damping: RawDamping::default(),
            bar_buckling: false,
        }
    }
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RawDamping {
    pub mass_proportional_per_s: f64,
    pub stiffness_proportional_s: f64,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct RawTimeStep {
    pub safety_factor: Option<f64>,
    pub step_s: Option<f64>,
    /// Raise the limits on the steps and frames of a run.
    pub max_steps: Option<f64>,
    pub max_frames: Option<f64>,
    /// Selective mass scaling (`{ target_step_s, max_added_share }`).
    pub mass_scaling: Option<RawMassScaling>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawMassScaling {
    pub target_step_s: f64,
    #[serde(default = "default_added_share")]
    pub max_added_share: f64,
}

/// Most mass added to a member kind by default: 5 % of its own.
fn default_added_share() -> f64 {
    0.05
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, default)]
pub struct RawSettling {
    pub enabled: bool,
    pub duration_s: f64,
    pub ramp_s: f64,
    pub damping_per_s: f64,
}

impl Default for RawSettling {
    fn default() -> Self {
        RawSettling {
            enabled: true,
            duration_s: 1.0,
            ramp_s: 0.5,
            damping_per_s: 20.0,
        }
    }
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawFrame {
    pub division: String,
    #[serde(default)]
    pub bays_x_m: Vec<f64>,
    #[serde(default)]
    pub bays_y_m: Vec<f64>,
    pub storeys_m: Vec<f64>,
    #[serde(default = "default_blocks_per_member")]
    pub blocks_per_column: u32,
    #[serde(default = "default_blocks_per_member")]
    pub blocks_per_beam: u32,
    pub column_section: String,
    pub beam_section: Option<String>,
    #[serde(default)]
    pub slab_thickness_mm: f64,
    #[serde(default)]
    pub floor_extra_mass_kg_m2: f64,
    pub tributary_width_m: Option<f64>,
    #[serde(default = "default_foundation_depth")]
    pub foundation_depth_m: f64,
    #[serde(default)]
    pub assign: Vec<RawAssign>,
}

fn default_blocks_per_member() -> u32 {
    super::DEFAULT_BLOCKS_PER_MEMBER
}

fn default_foundation_depth() -> f64 {
    0.5
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawAssign {
    pub kind: String,
    pub storeys: Vec<u32>,
    pub section: String,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, default)]
pub struct RawModel {
    pub lattice_refinement: u32,
    pub spring_placement: String,
    pub shear_factor: f64,
    pub concrete_poisson: f64,
    pub steel_poisson: f64,
}

impl Default for RawModel {
    fn default() -> Self {
        RawModel {
            lattice_refinement: 1,
            spring_placement: "moment-preserving".into(),
            shear_factor: 5.0 / 6.0,
            concrete_poisson: 0.2,
            steel_poisson: 0.3,
        }
    }
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct RawMaterials {
    #[serde(default)]
    pub concrete: BTreeMap<String, RawConcrete>,
    #[serde(default)]
    pub steel: BTreeMap<String, RawSteel>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawConcrete {
    pub fc_mpa: f64,
    pub ft_mpa: f64,
    pub ec_mpa: f64,
    pub eps_co: f64,
    pub eps_cu: f64,
    pub density_kg_m3: f64,
    pub cohesion_mpa: Option<f64>,
    #[serde(default = "default_friction")]
    pub friction: f64,
}

fn default_friction() -> f64 {
    0.6
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawSteel {
    pub fy_mpa: f64,
    pub es_mpa: f64,
    #[serde(default = "default_hardening")]
    pub hardening: f64,
    #[serde(default = "default_eps_su")]
    pub eps_su: f64,
}

fn default_hardening() -> f64 {
    0.01
}

fn default_eps_su() -> f64 {
    0.10
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawSection {
    pub b_mm: f64,
    pub h_mm: f64,
    pub cover_mm: f64,
    pub concrete: String,
    pub steel: Option<String>,
    pub bars: Option<RawBars>,
    pub stirrups: Option<RawStirrups>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawBars {
    pub layout: String,
    pub diameter_mm: f64,
    pub count: Option<u32>,
    pub top: Option<u32>,
    pub bottom: Option<u32>,
    pub positions_mm: Option<Vec<[f64; 2]>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawStirrups {
    pub diameter_mm: f64,
    pub legs: u32,
    pub spacing_mm: f64,
}

#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct RawSelect {
    pub kind: Option<String>,
    pub storey: Option<u32>,
    pub storeys: Option<Vec<u32>>,
    pub grid: Option<[u32; 2]>,
    pub line_x: Option<u32>,
    pub line_y: Option<u32>,
    pub blocks: Option<Vec<u32>>,
    pub end: Option<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawLoad {
    /// The name a load stage applies it by.
    pub name: Option<String>,
    pub select: RawSelect,
    pub force_kn: [f64; 3],
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawEvent {
    /// The name a load stage lists it by.
    pub name: Option<String>,
    pub at_s: f64,
    pub select: RawSelect,
    pub action: String,
    pub velocity_m_s: Option<[f64; 3]>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawGroundMotion {
    pub x: Option<String>,
    pub y: Option<String>,
    pub z: Option<String>,
    #[serde(default = "one")]
    pub scale: f64,
    pub target_pga_g: Option<f64>,
    #[serde(default = "one")]
    pub time_scale: f64,
    #[serde(default)]
    pub start_s: f64,
    /// Shaking-table protocol: the record played once per level, peaks in g.
    #[serde(default)]
    pub levels_g: Vec<f64>,
    /// Part of the record played at each level [s of the record].
    pub duration_s: Option<f64>,
    /// Rest between levels [s of the scene].
    #[serde(default)]
    pub rest_s: f64,
    /// Unit of the record values: "g", "m/s2" or "cm/s2" (an `.AT2` states it).
    pub units: Option<String>,
    /// Time step of records given as values only [s].
    pub dt_s: Option<f64>,
    /// Files of the times of the x, y, z values, one per line.
    pub x_time: Option<String>,
    pub y_time: Option<String>,
    pub z_time: Option<String>,
    /// Opt-in for a peak ground acceleration above the plausible limit.
    #[serde(default)]
    pub allow_implausible_pga: bool,
    /// Baseline correction: "end-at-rest" (default) or "none".
    pub baseline: Option<String>,
    /// Start of the part of the record played [s of the record].
    pub record_from_s: Option<f64>,
}

fn one() -> f64 {
    1.0
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, default)]
pub struct RawContact {
    pub restitution: String,
    pub e: f64,
    pub e_ref: f64,
    pub v_ref_m_s: f64,
    pub exponent: f64,
    pub e_min: f64,
    pub e_max: f64,
    pub friction: f64,
    pub max_iterations: u32,
    pub sleep: bool,
    pub sleep_speed_m_s: f64,
    pub sleep_time_s: f64,
    pub max_step_s: f64,
}

impl Default for RawContact {
    /// The default concrete law of the contact model
    /// ([`crate::contact::RestitutionLaw::CONCRETE`]), written out once there.
    fn default() -> Self {
        let crate::contact::RestitutionLaw::Concrete {
            e_ref,
            v_ref,
            k,
            e_min,
            e_max,
        } = crate::contact::RestitutionLaw::CONCRETE
        else {
            unreachable!("the default restitution law is the concrete one")
        };
        let sleep = crate::contact::ContactParams::default();
        RawContact {
            restitution: "concrete".into(),
            e: e_ref,
            e_ref,
            v_ref_m_s: v_ref,
            exponent: k,
            e_min,
            e_max,
            friction: 0.6,
            max_iterations: 50,
            sleep: sleep.sleep,
            sleep_speed_m_s: sleep.sleep_speed,
            sleep_time_s: sleep.sleep_time,
            max_step_s: 0.0,
        }
    }
}
