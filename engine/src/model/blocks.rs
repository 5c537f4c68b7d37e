//! The set of rigid blocks, structure-of-arrays (Rapier-style sets).

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::record::MemberKind;

/// Where a block sits in the frame: member, kind, storey, grid line.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BlockInfo {
    pub kind: MemberKind,
    pub member: u32,
    pub storey: u32,
    pub grid: [u32; 2],
}

/// All blocks. Index `i` of every array describes block `i`.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct BlockSet {
    /// Half-extents in the body frame \[m\].
    pub half_extents: Vec<Vector3<f64>>,
    pub mass: Vec<f64>,
    pub inv_mass: Vec<f64>,
    /// Principal moments of inertia in the body frame [kg m²].
    pub inertia: Vec<Vector3<f64>>,
    pub inv_inertia: Vec<Vector3<f64>>,
    pub position: Vec<Vector3<f64>>,
    pub orientation: Vec<UnitQuaternion<f64>>,
    /// Rotation matrix of `orientation`, refreshed after every pose update.
    pub rotation: Vec<Matrix3<f64>>,
    pub velocity: Vec<Vector3<f64>>,
    /// World-frame angular velocity, derived from `angular_momentum`.
    pub angular_velocity: Vec<Vector3<f64>>,
    /// World-frame angular momentum: the integrated rotational state, conserved
    /// exactly in free flight, so fast spin stays stable.
    pub angular_momentum: Vec<Vector3<f64>>,
    /// Force and torque accumulated in the current step.
    pub force: Vec<Vector3<f64>>,
    pub torque: Vec<Vector3<f64>>,
    /// Kinematic blocks (foundations) follow a prescribed motion.
    pub kinematic: Vec<bool>,
    pub info: Vec<BlockInfo>,
}

impl BlockSet {
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }

    /// Adds an axis-aligned cuboid at rest. Inertia of a solid cuboid (docs/ARCHITECTURE.md, "The model").
    pub fn push(
        &mut self,
        centre: Vector3<f64>,
        half_extents: Vector3<f64>,
        mass: f64,
        kinematic: bool,
        info: BlockInfo,
    ) -> usize {
        let [a, b, c] = [half_extents.x, half_extents.y, half_extents.z];
        let inertia = Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (mass / 3.0);
        self.half_extents.push(half_extents);
        self.mass.push(mass);
        self.inv_mass.push(if kinematic { 0.0 } else { 1.0 / mass });
        self.inertia.push(inertia);
        self.inv_inertia.push(if kinematic {
            Vector3::zeros()
        } else {
            inertia.map(|v| 1.0 / v)
        });
        self.position.push(centre);
        self.orientation.push(UnitQuaternion::identity());
        self.rotation.push(Matrix3::identity());
        self.velocity.push(Vector3::zeros());
        self.angular_velocity.push(Vector3::zeros());
        self.angular_momentum.push(Vector3::zeros());
        self.force.push(Vector3::zeros());
        self.torque.push(Vector3::zeros());
        self.kinematic.push(kinematic);
        self.info.push(info);
        self.len() - 1
    }

    /// World-frame inverse inertia tensor `R I⁻¹ Rᵀ` of block `i`.
    pub fn inv_inertia_world(&self, i: usize) -> Matrix3<f64> {
        let r = &self.rotation[i];
        r * Matrix3::from_diagonal(&self.inv_inertia[i]) * r.transpose()
    }

    /// Recomputes angular velocity from angular momentum for block `i`.
    pub fn refresh_angular_velocity(&mut self, i: usize) {
        self.angular_velocity[i] = angular_velocity(
            &self.rotation[i],
            &self.angular_momentum[i],
            &self.inv_inertia[i],
        );
    }

    /// Velocity of the material point of block `i` at world point `p`.
    pub fn point_velocity(&self, i: usize, p: &Vector3<f64>) -> Vector3<f64> {
        self.velocity[i] + self.angular_velocity[i].cross(&(p - self.position[i]))
    }
}

/// World angular velocity `ω = R I⁻¹ Rᵀ L` of a block with rotation `r`, world
/// angular momentum `l` and principal inverse inertia `inv_inertia`.
pub fn angular_velocity(
    r: &Matrix3<f64>,
    l: &Vector3<f64>,
    inv_inertia: &Vector3<f64>,
) -> Vector3<f64> {
    r * r.tr_mul(l).component_mul(inv_inertia)
}
