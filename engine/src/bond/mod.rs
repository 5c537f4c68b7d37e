//! Constitutive laws of the zero-length springs tying adjacent blocks (paper §2.2).
//!
//! Every law works on deformations of one spring: `d` normal (positive = tension)
//! and a shear vector in the interface plane. Forces are positive in tension.

pub mod concrete;
pub mod shear;
pub mod steel;

pub use concrete::{ConcreteHistory, ConcreteLaw};
pub use shear::{ShearHistory, ShearLaw};
pub use steel::{SteelHistory, SteelLaw};
