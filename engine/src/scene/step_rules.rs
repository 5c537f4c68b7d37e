//! What a validated scene means for the step, decided in one place: the
//! gravity vector and whether the run settles before t = 0
//! (docs/ARCHITECTURE.md, "The step").

use nalgebra::Vector3;

use super::validate::{G, Scene, Settling};

impl Scene {
    /// Gravitational acceleration of the run [m/s²]: `−G ẑ` with
    /// `[effects] gravity`, none without.
    pub fn gravity(&self) -> Vector3<f64> {
        if self.effects.gravity {
            Vector3::new(0.0, 0.0, -G)
        } else {
            Vector3::zeros()
        }
    }

    /// The settling phase the run has: the scene's `[settling]` when there is a
    /// static load to settle under (gravity or point loads); a scene without
    /// one starts at rest at t = 0 whatever its `[settling]` says, and so
    /// does a scene with load stages (its stages settle it).
    pub fn settling_phase(&self) -> Option<Settling> {
        if !self.stages.is_empty() {
            None
        } else if self.effects.gravity || !self.loads.is_empty() {
            self.settling
        } else {
            None
        }
    }
}
