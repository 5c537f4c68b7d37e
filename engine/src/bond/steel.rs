//! Reinforcement spring: bilinear kinematic hardening, elastic unloading, fracture
//! at `ε_su` in tension (docs/spring-laws.md); optionally buckling in
//! compression once the cover has crushed ([`super::buckling`]).

use super::buckling::BucklingLaw;
use crate::record::SpringState;

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SteelLaw {
    /// Elastic stiffness `E_s A_s / l_r` [N/m].
    pub k0: f64,
    /// Yield force `f_y A_s` \[N\].
    pub p_y: f64,
    /// Kinematic hardening modulus of the force–deformation curve [N/m], chosen
    /// so the post-yield tangent is `b K` for hardening ratio `b`.
    pub h: f64,
    /// Fracture deformation `ε_su l_r` \[m\] (tension).
    pub d_su: f64,
    /// Buckling after cover crushing (`[effects] bar_buckling`); `None`: the
    /// bar keeps the bilinear law in compression.
    pub buckling: Option<BucklingLaw>,
}

/// Plastic state of a bar.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SteelHistory {
    /// Plastic deformation \[m\].
    pub d_p: f64,
    /// Back force (centre of the elastic range) \[N\].
    pub back: f64,
    /// The cover concrete at the bar has crushed (only with buckling).
    pub cover_crushed: bool,
}

impl SteelLaw {
    pub fn new(material: &crate::scene::SteelMaterial, area: f64, l_r: f64) -> Self {
        let k0 = material.es * area / l_r;
        let b = material.hardening;
        SteelLaw {
            k0,
            p_y: material.fy * area,
            h: b * k0 / (1.0 - b),
            d_su: material.eps_su * l_r,
            buckling: None,
        }
    }

    /// The same bar, buckling by `law` once its cover has crushed.
    pub fn with_buckling(self, law: BucklingLaw) -> Self {
        SteelLaw {
            buckling: Some(law),
            ..self
        }
    }

    /// Force for normal deformation `d` (positive = tension) by a return mapping;
    /// returns the force and the elastic energy stored.
    #[inline]
    pub fn force(&self, d: f64, hist: &mut SteelHistory, state: &mut SpringState) -> (f64, f64) {
        if d > self.d_su {
            *state = SpringState::Fractured;
            return (0.0, 0.0);
        }
        let mut f = self.k0 * (d - hist.d_p);
        let xi = f - hist.back;
        let excess = xi.abs() - self.p_y;
        if excess > 0.0 {
            let dl = excess / (self.k0 + self.h) * xi.signum();
            hist.d_p += dl;
            hist.back += self.h * dl;
            f = self.k0 * (d - hist.d_p);
            *state = SpringState::Yielded;
        }
        if let Some(b) = &self.buckling {
            f = b.limit(self, d, f, hist);
        }
        (f, 0.5 * f * (d - hist.d_p))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::scene::SteelMaterial;

    /// HRB335 bars, shared by the steel laws' tests.
    pub(crate) fn hrb335() -> SteelMaterial {
        SteelMaterial {
            fy: 335e6,
            es: 200e9,
            hardening: 0.01,
            eps_su: 0.10,
        }
    }

    /// One 22 mm bar on an interface with l_r = 0.5 m.
    fn bar() -> SteelLaw {
        let area = std::f64::consts::PI * 0.011 * 0.011;
        SteelLaw::new(&hrb335(), area, 0.5)
    }

    #[test]
    fn elastic_then_hardening_with_ratio_b() {
        let s = bar();
        let mut h = SteelHistory::default();
        let mut st = SpringState::Elastic;
        let d_y = s.p_y / s.k0;
        let (f, _) = s.force(0.5 * d_y, &mut h, &mut st);
        assert!((f - 0.5 * s.p_y).abs() < 1e-6);
        assert_eq!(st, SpringState::Elastic);
        let d = 3.0 * d_y;
        let (f, _) = s.force(d, &mut h, &mut st);
        let expect = s.p_y + 0.01 * s.k0 * (d - d_y);
        assert!((f - expect).abs() < 1e-6 * s.p_y, "{f} vs {expect}");
        assert_eq!(st, SpringState::Yielded);
    }

    #[test]
    fn unloads_elastically_and_yields_in_reverse_with_kinematic_shift() {
        let s = bar();
        let mut h = SteelHistory::default();
        let mut st = SpringState::Elastic;
        let d_y = s.p_y / s.k0;
        let (f_max, _) = s.force(3.0 * d_y, &mut h, &mut st);
        // Elastic unloading by d_y drops the force by p_y.
        let (f, _) = s.force(2.0 * d_y, &mut h, &mut st);
        assert!((f - (f_max - s.p_y)).abs() < 1e-6 * s.p_y);
        // Reverse yielding starts once the force falls 2 p_y below f_max
        // (kinematic hardening: elastic range of width 2 p_y travels with it).
        let (f, _) = s.force(3.0 * d_y - 2.0 * d_y * 0.999, &mut h, &mut st);
        assert!((f - (f_max - 2.0 * s.p_y * 0.999)).abs() < 1e-6 * s.p_y);
        let (f, _) = s.force(3.0 * d_y - 4.0 * d_y, &mut h, &mut st);
        let expect = f_max - 2.0 * s.p_y - 0.01 * s.k0 * 2.0 * d_y;
        assert!((f - expect).abs() < 1e-3 * s.p_y, "{f} vs {expect}");
    }

    #[test]
    fn fractures_past_eps_su_and_stays_removed() {
        let s = bar();
        let mut h = SteelHistory::default();
        let mut st = SpringState::Elastic;
        s.force(0.099 * 0.5, &mut h, &mut st);
        assert_eq!(st, SpringState::Yielded);
        let (f, _) = s.force(0.101 * 0.5, &mut h, &mut st);
        assert_eq!(f, 0.0);
        assert_eq!(st, SpringState::Fractured);
        assert!(st.is_removed());
    }

    #[test]
    fn same_law_in_compression() {
        let s = bar();
        let mut h = SteelHistory::default();
        let mut st = SpringState::Elastic;
        let d_y = s.p_y / s.k0;
        let (f, _) = s.force(-2.0 * d_y, &mut h, &mut st);
        let expect = -(s.p_y + 0.01 * s.k0 * d_y);
        assert!((f - expect).abs() < 1e-6 * s.p_y);
    }
}
