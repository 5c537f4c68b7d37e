//! Constitutive laws of the zero-length springs tying adjacent blocks (paper §2.2).
//!
//! Every law works on the deformation of one spring in its interface frame:
//! `d[0]` normal (positive = tension), `d[1..3]` shear in the plane. Forces are
//! positive in tension.

pub mod buckling;
pub mod concrete;
pub mod shear;
pub mod steel;

pub use buckling::BucklingLaw;
pub use concrete::{ConcreteHistory, ConcreteLaw};
pub use shear::{ShearHistory, ShearLaw};
pub use steel::{SteelHistory, SteelLaw};

use crate::record::SpringState;

/// The law of one spring slot.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SpringLaw {
    Concrete {
        normal: ConcreteLaw,
        shear: ShearLaw,
    },
    Steel {
        normal: SteelLaw,
        shear: ShearLaw,
    },
    /// Padding slot of an interface with fewer springs than the stride.
    Unused,
}

/// History of one spring, for either law: the by-spring view for evaluating a
/// single spring ([`SpringLaw::update`]). A model stores each part only for
/// the springs whose law has it (`crate::model::SpringSet`), so that a bar
/// does not carry a concrete history through memory every step, nor a lattice
/// a steel one.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpringHistory {
    pub concrete: ConcreteHistory,
    pub steel: SteelHistory,
    pub shear: ShearHistory,
}

impl SpringLaw {
    /// Initial normal and shear stiffness [N/m]: the bound for stable steps and
    /// the basis of stiffness-proportional dashpots.
    pub fn initial_stiffness(&self) -> (f64, f64) {
        match self {
            SpringLaw::Concrete { normal, shear } => (normal.k0, shear.k),
            SpringLaw::Steel { normal, shear } => (normal.k0, shear.k),
            SpringLaw::Unused => (0.0, 0.0),
        }
    }

    /// Force `[normal, shear1, shear2]` for deformation `d`, and the elastic
    /// energy stored. With `linear`, the spring is linear elastic and unbreakable
    /// (scenes without `spring_failure`).
    #[inline]
    pub fn update(
        &self,
        d: [f64; 3],
        h: &mut SpringHistory,
        state: &mut SpringState,
        linear: bool,
    ) -> ([f64; 3], f64) {
        if linear {
            let (kn, ks) = self.initial_stiffness();
            return linear_spring(kn, ks, d);
        }
        match self {
            SpringLaw::Concrete { normal, shear } => {
                concrete_spring(normal, shear, d, &mut h.concrete, &mut h.shear, state)
            }
            SpringLaw::Steel { normal, shear } => {
                steel_spring(normal, shear, d, &mut h.steel, &mut h.shear, state)
            }
            SpringLaw::Unused => ([0.0; 3], 0.0),
        }
    }
}

/// A linear elastic, unbreakable spring of stiffness `kn` (normal) and `ks`
/// (shear): its force for deformation `d` and the energy stored.
#[inline]
pub fn linear_spring(kn: f64, ks: f64, d: [f64; 3]) -> ([f64; 3], f64) {
    let f = [kn * d[0], ks * d[1], ks * d[2]];
    let e = 0.5 * (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
    (f, e)
}

/// A concrete lattice spring: the normal law, then shear capped by
/// Mohr–Coulomb on that normal force (friction only once cracked). Each
/// history is passed on its own, so callers may store them apart.
#[inline]
pub fn concrete_spring(
    normal: &ConcreteLaw,
    shear: &ShearLaw,
    d: [f64; 3],
    h: &mut ConcreteHistory,
    hs: &mut ShearHistory,
    state: &mut SpringState,
) -> ([f64; 3], f64) {
    let normal = normal.force(d[0], h, state);
    // Friction only once cracked.
    let cracked = *state == SpringState::Cracked;
    with_shear(normal, shear, d, cracked, hs, state)
}

/// A reinforcement spring: the bar's normal law, then dowel action.
#[inline]
pub fn steel_spring(
    normal: &SteelLaw,
    shear: &ShearLaw,
    d: [f64; 3],
    h: &mut SteelHistory,
    hs: &mut ShearHistory,
    state: &mut SpringState,
) -> ([f64; 3], f64) {
    let normal = normal.force(d[0], h, state);
    with_shear(normal, shear, d, false, hs, state)
}

/// The shear of a spring whose normal law gave `(force, energy)`: none once
/// the normal law removed it, else the shear law on that normal force.
#[inline]
fn with_shear(
    (fn_, en): (f64, f64),
    shear: &ShearLaw,
    d: [f64; 3],
    cracked: bool,
    hs: &mut ShearHistory,
    state: &SpringState,
) -> ([f64; 3], f64) {
    if state.is_removed() {
        return ([0.0; 3], 0.0);
    }
    let (fs, es) = shear.force([d[1], d[2]], fn_, cracked, hs);
    ([fn_, fs[0], fs[1]], en + es)
}

/// A concrete and a steel law of unit figures, for the tests of the spring
/// layouts (which care where a law's history goes, not what it holds).
#[cfg(test)]
pub(crate) fn unit_laws() -> (SpringLaw, SpringLaw) {
    let shear = ShearLaw {
        k: 1.0,
        cohesion: 1.0,
        friction: 0.0,
    };
    let concrete = SpringLaw::Concrete {
        normal: ConcreteLaw {
            k0: 1.0,
            d_ct: 1.0,
            d_cy: 1.0,
            d_cu: 2.0,
            p_cy: 1.0,
            n: 2.0,
        },
        shear,
    };
    let steel = SpringLaw::Steel {
        normal: SteelLaw {
            k0: 1.0,
            p_y: 1.0,
            h: 0.0,
            d_su: 1.0,
            buckling: None,
        },
        shear,
    };
    (concrete, steel)
}
