//! Buckling of a longitudinal bar in compression once the cover concrete
//! around it has crushed: Dhakal & Maekawa's average compressive envelope
//! (Dhakal R. P., Maekawa K. 2002, "Modeling for postyield buckling of
//! reinforcement", J. Struct. Eng. 128(9), 1139–1147), docs/spring-laws.md.
//!
//! While the cover holds, it restrains the bar sideways and the bar follows the
//! bilinear steel law in compression as in tension. The cover at a bar crushes
//! when the bar's compressive strain passes the cover concrete's ultimate
//! strain `ε_cu` (bar and cover share the interface's deformation, so this is
//! the strain at which the shell spring at the bar crushes). From then on the
//! bar is held only by the ties, over the tie spacing `L`, and its average
//! compressive stress at strain `ε` (positive in compression) cannot exceed
//!
//! - `σ_l(ε) [1 − (1 − σ*/σ_l*) (ε − ε_y)/(ε* − ε_y)]` for `ε_y < ε ≤ ε*`,
//! - `max(σ* − 0.02 E_s (ε − ε*), 0.2 f_y)` beyond `ε*`,
//!
//! where `σ_l` is the tension envelope (`f_y + b E_s (ε − ε_y)` here), and the
//! intermediate point is `ε*/ε_y = max(55 − 2.3 √(f_y/100) L/D, 7)`,
//! `σ*/σ_l* = α (1.1 − 0.016 √(f_y/100) L/D)` with `σ* ≥ 0.2 f_y`, `f_y` in MPa,
//! `D` the bar diameter and `α` 1.0 for an elastic–perfectly plastic bar,
//! 0.75 for a hardening one (the paper's eqs 5–9).

use super::steel::{SteelHistory, SteelLaw};
use crate::scene::{ConcreteMaterial, SteelMaterial};

/// Residual compressive stress of a buckled bar, as a fraction of `f_y`.
pub const RESIDUAL: f64 = 0.2;

/// Softening slope beyond `ε*`, as a fraction of `E_s`.
pub const SOFTENING: f64 = 0.02;

/// The buckling limit of one bar spring, in force and deformation.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BucklingLaw {
    /// Deformation at which the cover at the bar crushes, `−ε_cu l_r` \[m\]
    /// (negative: compression).
    pub d_cover: f64,
    /// Compressive deformation of the intermediate point, `ε* l_r` \[m\].
    pub d_star: f64,
    /// Compressive force at the intermediate point, `σ* A` \[N\].
    pub p_star: f64,
}

impl BucklingLaw {
    /// The law of a bar of diameter `diameter` \[m\] held by ties at
    /// `spacing` \[m\], in cover `cover`, on an interface of length `l_r` \[m\].
    pub fn new(
        steel: &SteelMaterial,
        cover: &ConcreteMaterial,
        diameter: f64,
        spacing: f64,
        l_r: f64,
    ) -> Self {
        let area = std::f64::consts::PI * diameter * diameter / 4.0;
        let eps_y = steel.fy / steel.es;
        let slenderness = (steel.fy / 1e6 / 100.0).sqrt() * spacing / diameter;
        let eps_star = eps_y * (55.0 - 2.3 * slenderness).max(7.0);
        let sigma_l_star = steel.fy + steel.hardening * steel.es * (eps_star - eps_y);
        let alpha = if steel.hardening > 0.0 { 0.75 } else { 1.0 };
        let sigma_star =
            (alpha * (1.1 - 0.016 * slenderness) * sigma_l_star).max(RESIDUAL * steel.fy);
        BucklingLaw {
            d_cover: -cover.eps_cu * l_r,
            d_star: eps_star * l_r,
            p_star: sigma_star * area,
        }
    }

    /// Largest compressive force \[N\] (positive) the buckled bar of `steel`
    /// carries at compressive deformation `c` \[m\] (positive); unbounded up to
    /// yield, where the envelope starts.
    pub fn capacity(&self, steel: &SteelLaw, c: f64) -> f64 {
        let d_y = steel.p_y / steel.k0;
        if c <= d_y {
            return f64::INFINITY;
        }
        if c <= self.d_star {
            let tangent = steel.k0 * steel.h / (steel.k0 + steel.h);
            let envelope = |c: f64| steel.p_y + tangent * (c - d_y);
            let ratio = self.p_star / envelope(self.d_star);
            envelope(c) * (1.0 - (1.0 - ratio) * (c - d_y) / (self.d_star - d_y))
        } else {
            (self.p_star - SOFTENING * steel.k0 * (c - self.d_star)).max(RESIDUAL * steel.p_y)
        }
    }

    /// The hook of the steel law: notes the cover crushing at deformation `d`
    /// and caps the compressive force `f` of the return mapping at the buckled
    /// capacity, moving the elastic range so that unloading from the cap is
    /// elastic. Returns the force.
    #[inline]
    pub fn limit(&self, steel: &SteelLaw, d: f64, f: f64, hist: &mut SteelHistory) -> f64 {
        if d <= self.d_cover {
            hist.cover_crushed = true;
        }
        if !hist.cover_crushed || f >= 0.0 {
            return f;
        }
        let cap = self.capacity(steel, -d);
        if -f <= cap {
            return f;
        }
        let f = -cap;
        hist.d_p = d - f / steel.k0;
        hist.back = f + steel.p_y;
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bond::steel::tests::hrb335;
    use crate::record::SpringState;

    fn c30() -> ConcreteMaterial {
        ConcreteMaterial {
            fc: 20.1e6,
            ft: 2.01e6,
            ec: 30e9,
            eps_co: 0.002,
            eps_cu: 0.0033,
            density: 2500.0,
        }
    }

    const L_R: f64 = 0.5;
    const D: f64 = 0.022;
    const AREA: f64 = std::f64::consts::PI * 0.011 * 0.011;

    /// A 22 mm HRB335 bar with ties at 200 mm (L/D = 9.09), buckling on.
    fn bar() -> SteelLaw {
        SteelLaw::new(&hrb335(), AREA, L_R).with_buckling(BucklingLaw::new(
            &hrb335(),
            &c30(),
            D,
            0.2,
            L_R,
        ))
    }

    /// Stress \[MPa\] the law gives at compressive strain `eps` on monotonic
    /// loading, the cover having crushed on the way.
    fn stress_at(s: &SteelLaw, eps: f64) -> f64 {
        let mut h = SteelHistory::default();
        let mut st = SpringState::Elastic;
        let mut f = 0.0;
        for k in 1..=2000 {
            let d = -eps * L_R * f64::from(k) / 2000.0;
            f = s.force(d, &mut h, &mut st).0;
        }
        -f / AREA / 1e6
    }

    #[test]
    fn intermediate_point_is_dhakal_maekawa_by_hand() {
        // √(335/100) = 1.83030, L/D = 0.2/0.022 = 9.09091: slenderness 16.6391.
        // ε*/ε_y = 55 − 2.3 × 16.6391 = 16.7300; ε_y = 0.001675, ε* = 0.0280228.
        // σ_l* = 335 + 0.01 × 200 000 × (0.0280228 − 0.001675) = 387.6958 MPa.
        // σ*/σ_l* = 0.75 × (1.1 − 0.016 × 16.6391) = 0.625331: σ* = 242.4382 MPa.
        let b = BucklingLaw::new(&hrb335(), &c30(), D, 0.2, L_R);
        assert!(
            (b.d_star / L_R - 0.0280228).abs() < 1e-6,
            "{}",
            b.d_star / L_R
        );
        let sigma_star = b.p_star / AREA / 1e6;
        assert!((sigma_star - 242.4382).abs() < 1e-2, "{sigma_star}");
        assert!((b.d_cover + 0.0033 * L_R).abs() < 1e-15);
    }

    #[test]
    fn buckled_envelope_matches_hand_values() {
        let s = bar();
        // Before the cover crushes (ε < ε_cu = 0.0033): the bilinear law,
        // 335 + 2000 × (0.003 − 0.001675) = 337.65 MPa.
        assert!((stress_at(&s, 0.003) - 337.65).abs() < 0.05);
        // ε = 0.015, between ε_y and ε*: σ_l = 335 + 2000 × 0.013325 = 361.65,
        // × [1 − 0.374669 × 0.013325 / 0.0263479] = 0.810517 → 293.124 MPa.
        assert!((stress_at(&s, 0.015) - 293.124).abs() < 0.05);
        // ε = 0.035, past ε*: 242.438 − 4000 × (0.035 − 0.0280228) = 214.529 MPa.
        assert!((stress_at(&s, 0.035) - 214.529).abs() < 0.05);
        // ε = 0.08: the residual 0.2 f_y = 67 MPa.
        assert!((stress_at(&s, 0.08) - 67.0).abs() < 0.05);
        // Tension is untouched: 335 + 2000 × (0.035 − 0.001675) = 401.65 MPa.
        let mut h = SteelHistory::default();
        let mut st = SpringState::Elastic;
        let (f, _) = s.force(0.035 * L_R, &mut h, &mut st);
        assert!((f / AREA / 1e6 - 401.65).abs() < 0.05);
    }

    #[test]
    fn without_crushed_cover_or_before_yield_nothing_changes() {
        let plain = SteelLaw::new(&hrb335(), AREA, L_R);
        let s = bar();
        // Strain 0.003 is under ε_cu: same force as the plain law.
        assert!((stress_at(&s, 0.003) - stress_at(&plain, 0.003)).abs() < 1e-9);
        // A bar whose cover crushed, unloaded and reloaded in tension: elastic
        // from the capped point, with the kinematic shift of the cap.
        let mut h = SteelHistory::default();
        let mut st = SpringState::Elastic;
        for k in 1..=100 {
            s.force(-0.035 * L_R * f64::from(k) / 100.0, &mut h, &mut st);
        }
        assert!(h.cover_crushed);
        let (f_cap, _) = s.force(-0.035 * L_R, &mut h, &mut st);
        let step = 0.25 * s.p_y / s.k0;
        let (f, _) = s.force(-0.035 * L_R + step, &mut h, &mut st);
        assert!(
            (f - (f_cap + s.k0 * step)).abs() < 1e-6 * s.p_y,
            "{f} {f_cap}"
        );
    }

    #[test]
    fn stocky_bars_keep_the_floor_of_seven_yield_strains() {
        // L/D = 1: ε*/ε_y = 55 − 2.3 × 1.8303 = 50.79; a slender bar, L/D = 30:
        // 55 − 126.3 < 7, so ε* = 7 ε_y and σ* = max(…, 0.2 f_y) = 67 MPa.
        let stocky = BucklingLaw::new(&hrb335(), &c30(), D, D, L_R);
        assert!((stocky.d_star / L_R / 0.001675 - 50.7903).abs() < 1e-3);
        let slender = BucklingLaw::new(&hrb335(), &c30(), D, 30.0 * D, L_R);
        assert!((slender.d_star / L_R / 0.001675 - 7.0).abs() < 1e-9);
        assert!((slender.p_star / AREA / 1e6 - 67.0).abs() < 1e-6);
    }
}
