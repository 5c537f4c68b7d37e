//! Member cross-sections: concrete outline, cover, bars, stirrups (SI units).

use super::material::{ConcreteMaterial, SteelMaterial};

/// A longitudinal bar at its true position in the section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bar {
    /// Position \[m\] along the section's width axis (b) and depth axis (h),
    /// measured from the section centre.
    pub y: f64,
    pub z: f64,
    pub diameter: f64,
}

impl Bar {
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.diameter * self.diameter / 4.0
    }
}

/// Transverse reinforcement (stirrups), for the core confinement of eq (8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stirrups {
    pub diameter: f64,
    pub legs: u32,
    pub spacing: f64,
}

/// A rectangular RC section. `b` is the width along the section's first in-plane
/// axis, `h` the depth along the second (vertical for beams).
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    pub name: String,
    pub b: f64,
    pub h: f64,
    pub cover: f64,
    pub concrete: ConcreteMaterial,
    pub steel: SteelMaterial,
    pub bars: Vec<Bar>,
    pub stirrups: Option<Stirrups>,
    /// Mohr–Coulomb cohesion \[Pa\] and friction coefficient of the lattices.
    pub cohesion: f64,
    pub friction: f64,
}

impl Section {
    pub fn area(&self) -> f64 {
        self.b * self.h
    }

    /// Width and depth of the confined core (inside the cover).
    pub fn core(&self) -> (f64, f64) {
        (self.b - 2.0 * self.cover, self.h - 2.0 * self.cover)
    }

    /// Volume ratio of stirrups `ρ_sv = n_sl (b_cor + h_cor) A_sv1 / (b_cor h_cor s)`,
    /// paper eq (8); zero without stirrups.
    pub fn rho_sv(&self) -> f64 {
        let Some(s) = self.stirrups else { return 0.0 };
        let (bc, hc) = self.core();
        let a_sv1 = std::f64::consts::PI * s.diameter * s.diameter / 4.0;
        s.legs as f64 * (bc + hc) * a_sv1 / (bc * hc * s.spacing)
    }

    /// Second moments of the gross concrete section about its two axes
    /// (about the width axis: `b h³/12`; about the depth axis: `h b³/12`).
    pub fn second_moments(&self) -> (f64, f64) {
        (
            self.b * self.h.powi(3) / 12.0,
            self.h * self.b.powi(3) / 12.0,
        )
    }
}
