//! Initial conditions and point masses of a scene: `[[initial_conditions]]`
//! sets the motion and the offset of a selection of blocks at t = 0 (free
//! vibration from a displaced shape, a block thrown or spun, a tilted rocking
//! block), and `[[point_masses]]` lumps extra mass on a selection (a column
//! without beams carrying a floor's mass, a tip mass). Both reuse the block
//! selections of loads and events.

use nalgebra::Vector3;
use serde::Deserialize;

use super::file::RawSelect;
use super::validate::Selection;

/// An `[[initial_conditions]]` entry as written.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    pub select: RawSelect,
    pub velocity_m_s: Option<[f64; 3]>,
    pub angular_velocity_rad_s: Option<[f64; 3]>,
    pub displacement_m: Option<[f64; 3]>,
    pub rotation_rad: Option<[f64; 3]>,
    pub pivot_m: Option<[f64; 3]>,
    pub shape: Option<String>,
}

/// A `[[point_masses]]` entry as written.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawPointMass {
    pub select: RawSelect,
    pub mass_kg: f64,
}

/// How a displacement is spread over the selected blocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DisplacementShape {
    /// Every selected block moves by the displacement.
    Uniform,
    /// The deflected shape of a cantilever under a tip load, `u(ξ) = d ξ² (3 − ξ) / 2`
    /// with `ξ = z / z_top` (`z_top` the height of the highest selected block's
    /// centre), each block turned by the slope `du/dz` so that the springs
    /// between blocks see a smooth curvature and not a kink: close to the first
    /// mode of a column, so free vibration from it rings mostly in that mode.
    Cantilever,
}

/// Motion and offset given to a selection at t = 0 (after settling), added to
/// the state there.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialCondition {
    pub select: Selection,
    /// Velocity added to every selected block \[m/s\].
    pub velocity: Vector3<f64>,
    /// Rigid spin of the selection about its centre of mass [rad/s]: each block
    /// gets this angular velocity and the velocity `ω × (x − c)`.
    pub angular_velocity: Vector3<f64>,
    /// Displacement \[m\], spread by `shape`.
    pub displacement: Vector3<f64>,
    pub shape: DisplacementShape,
    /// Rigid rotation of the selection (axis × angle) \[rad\] about `pivot`.
    pub rotation: Vector3<f64>,
    /// Point the rotation turns about \[m\]; the selection's centre of mass if `None`.
    pub pivot: Option<Vector3<f64>>,
}

/// Extra mass shared equally by the selected blocks \[kg\], placed at their
/// centres (it adds weight and translational inertia, no rotational inertia).
#[derive(Clone, Debug, PartialEq)]
pub struct PointMass {
    pub select: Selection,
    pub mass: f64,
}

/// Largest point mass accepted \[kg\]: 10⁹ kg, a million tonnes, beyond any
/// building's storey.
pub const MAX_POINT_MASS_KG: f64 = 1e9;
/// Largest initial speed, spin, displacement or rotation component accepted
/// (in m/s, rad/s, m and rad): beyond it a typo, not an analysis.
pub const MAX_INITIAL_COMPONENT: f64 = 1e3;
