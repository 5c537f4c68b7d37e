//! Materials in SI units, converted from the scene's MPa.

/// Concrete (docs/spring-laws.md), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConcreteMaterial {
    /// Prism compressive strength `f_c` \[Pa\].
    pub fc: f64,
    /// Tensile strength `f_t` \[Pa\].
    pub ft: f64,
    /// Elastic modulus `E_c` \[Pa\].
    pub ec: f64,
    /// Strain at compressive strength `ε_co`.
    pub eps_co: f64,
    /// Ultimate compressive strain `ε_cu`.
    pub eps_cu: f64,
    /// Density [kg/m³].
    pub density: f64,
}

impl ConcreteMaterial {
    /// Mohr–Coulomb cohesion of a lattice when the scene gives none:
    /// `c = √(f_c f_t) / 2`, the cohesion of the Mohr–Coulomb line through the
    /// uniaxial tension and compression circles' envelope (tension cut-off form).
    pub fn default_cohesion(&self) -> f64 {
        (self.fc * self.ft).sqrt() / 2.0
    }
}

/// Reinforcing steel, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteelMaterial {
    /// Yield strength \[Pa\].
    pub fy: f64,
    /// Elastic modulus \[Pa\].
    pub es: f64,
    /// Post-yield stiffness as a fraction of `E_s`.
    pub hardening: f64,
    /// Tensile strain at fracture.
    pub eps_su: f64,
}
