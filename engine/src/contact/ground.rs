//! The ground: a horizontal plane at a height that follows the ground motion.

use nalgebra::Vector3;

/// Ground plane `z = height`, moving with `velocity` (the foundation's motion in an
/// earthquake, docs/contact-and-ground-motion.md). Its normal is +z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundPlane {
    pub height: f64,
    pub velocity: Vector3<f64>,
}

impl GroundPlane {
    /// A ground plane at rest at `height`.
    pub fn at(height: f64) -> Self {
        GroundPlane {
            height,
            velocity: Vector3::zeros(),
        }
    }
}

impl Default for GroundPlane {
    fn default() -> Self {
        GroundPlane::at(0.0)
    }
}
