//! Li's concrete spring (paper Fig. 5, eqs 2–8; docs/spring-laws.md).
//!
//! Compression envelope: Popovics' curve from the origin with initial slope
//! `K_co` to the peak `(d_cy, p_cy)` (it is Hognestad's parabola when
//! `E_c = 2 f_c / ε_co`, and keeps the elastic stiffness the paper's `K_co` names
//! otherwise), then a straight descent to `0.2 p_cy` at `d_cu`; beyond `d_cu` the
//! spring is crushed. Unloading and reloading run along `K_ced` (eq 5). Tension is
//! linear to `(d_ct, p_ct)` (eqs 3, 7); past it the spring is cracked and carries
//! compression only, once the crack has closed.

use crate::record::SpringState;

/// Parameters of one concrete spring, already multiplied out by its area and
/// representative length.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ConcreteLaw {
    /// Initial stiffness `K_co = E_c A_c / l_r` [N/m].
    pub k0: f64,
    /// Cracking deformation `d_ct = ε_to l_r` \[m\]; `p_ct = K_co d_ct` (eq 7).
    pub d_ct: f64,
    /// Deformation at peak compression `d_cy` \[m\] (eq 4, eq 6 for the core).
    pub d_cy: f64,
    /// Ultimate compression deformation `d_cu` \[m\]: crushed beyond it.
    pub d_cu: f64,
    /// Peak compressive force `p_cy = f_c A_c` \[N\] (eq 4, eq 7 for the core).
    pub p_cy: f64,
    /// Popovics exponent `n = K_co / (K_co − p_cy/d_cy)`, > 1.
    pub n: f64,
}

/// Path-dependent state of a concrete spring. Besides `d_cmax` it caches the
/// unloading line through it (stiffness and zero-force point), which changes
/// only while loading on the envelope, so the common unloaded/reloaded step
/// costs no division and no power. Nothing else is kept: every field is read
/// every step, and the envelope force at `d_cmax` is `k_unload (d_cmax −
/// closing)` should anyone want it.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ConcreteHistory {
    /// Largest compression deformation reached, `d_cmax` (positive) \[m\].
    pub d_cmax: f64,
    /// Unloading stiffness `K_ced` at `d_cmax` (eq 5) [N/m]; 0 before any compression.
    pub k_unload: f64,
    /// Compression deformation where the unloading line reaches zero force \[m\].
    pub closing: f64,
}

/// Residual compression force of the descending branch at `d_cu`, as a
/// fraction of `p_cy` (docs/spring-laws.md).
pub const RESIDUAL_AT_CRUSHING: f64 = 0.2;

impl ConcreteLaw {
    /// Builds the law of a lattice of area `area` \[m²\] on an interface with
    /// representative length `l_r` \[m\] (eq 1). `confinement` is `ρ_sv` of eq 8 for
    /// core lattices and `None` for the shell.
    pub fn new(
        material: &crate::scene::ConcreteMaterial,
        area: f64,
        l_r: f64,
        confinement: Option<f64>,
    ) -> Self {
        let k0 = material.ec * area / l_r;
        let d_ct = material.ft / material.ec * l_r;
        let mut d_cy = material.eps_co * l_r;
        let mut d_cu = material.eps_cu * l_r;
        let mut p_cy = material.fc * area;
        if let Some(rho_sv) = confinement {
            // Confined core, eqs (6) and (7).
            d_cy *= 1.0 + 10.0 * rho_sv;
            d_cu *= 2.0 + 600.0 * rho_sv;
            p_cy *= 1.0 + 10.0 * rho_sv;
        }
        let secant = p_cy / d_cy;
        ConcreteLaw {
            k0,
            d_ct,
            d_cy,
            d_cu: d_cu.max(d_cy * 1.0001),
            p_cy,
            n: k0 / (k0 - secant),
        }
    }

    /// Compressive force on the envelope at compression deformation `c > 0`.
    pub fn envelope(&self, c: f64) -> f64 {
        if c <= self.d_cy {
            let x = c / self.d_cy;
            self.p_cy * self.n * x / (self.n - 1.0 + x.powf(self.n))
        } else {
            let t = (c - self.d_cy) / (self.d_cu - self.d_cy);
            self.p_cy * (1.0 - (1.0 - RESIDUAL_AT_CRUSHING) * t)
        }
    }

    /// Unloading/reloading stiffness, paper eq (5): `K_co (d_cy / d_cmax)^0.2`
    /// once `d_cmax` passed `d_cy`, else `K_co`.
    pub fn unloading_stiffness(&self, d_cmax: f64) -> f64 {
        if d_cmax > self.d_cy {
            self.k0 * (self.d_cy / d_cmax).powf(0.2)
        } else {
            self.k0
        }
    }

    /// Force for normal deformation `d` (positive = tension), updating the history
    /// and the state. Returns the force (positive = tension) and the elastic energy
    /// stored now.
    ///
    /// Nearly every step of a spring is steady: on the cached unloading line in
    /// compression, linear in tension below cracking, or nothing through an open
    /// crack. That path is one multiply with the stiffness picked by selects (no
    /// data-dependent branch); the two transitions, loading on the envelope and
    /// cracking, are rare, well-predicted branches.
    #[inline]
    pub fn force(&self, d: f64, h: &mut ConcreteHistory, state: &mut SpringState) -> (f64, f64) {
        let c = -d;
        // Compression beyond the closing point (negative: the spring is open).
        let u = c - h.closing;
        let cracked = *state == SpringState::Cracked;
        if u > 0.0 && c >= h.d_cmax {
            return self.load_on_envelope(c, h, state);
        }
        if u <= 0.0 && !cracked && -u > self.d_ct {
            *state = SpringState::Cracked;
            return (0.0, 0.0);
        }
        let k = if u > 0.0 {
            h.k_unload
        } else if cracked {
            0.0
        } else {
            self.k0
        };
        let p = k * u;
        // `0.0 - p`, not `-p`: zero force stays +0.
        (0.0 - p, 0.5 * p * u)
    }

    /// Loading past `d_cmax`: on the envelope, moving the unloading line with
    /// it, or crushed beyond `d_cu`.
    #[cold]
    fn load_on_envelope(
        &self,
        c: f64,
        h: &mut ConcreteHistory,
        state: &mut SpringState,
    ) -> (f64, f64) {
        if c > self.d_cu {
            *state = SpringState::Crushed;
            return (0.0, 0.0);
        }
        let p = self.envelope(c);
        let k = self.unloading_stiffness(c);
        *h = ConcreteHistory {
            d_cmax: c,
            k_unload: k,
            closing: c - p / k,
        };
        (-p, 0.5 * p * (c - h.closing))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ConcreteMaterial;

    /// C30 as in docs/ARCHITECTURE.md, "The reference problems", in SI.
    fn c30() -> ConcreteMaterial {
        ConcreteMaterial {
            fc: 20.1e6,
            ft: 2.01e6,
            ec: 30.0e9,
            eps_co: 0.002,
            eps_cu: 0.0033,
            density: 2500.0,
        }
    }

    /// A 0.01 m² lattice on an interface with l_r = 0.5 m.
    fn shell() -> ConcreteLaw {
        ConcreteLaw::new(&c30(), 0.01, 0.5, None)
    }

    #[test]
    fn constants_follow_eqs_3_to_4() {
        let law = shell();
        assert!((law.k0 - 30e9 * 0.01 / 0.5).abs() < 1.0);
        assert!((law.d_ct - 2.01e6 / 30e9 * 0.5).abs() < 1e-15);
        assert!((law.d_cy - 0.001).abs() < 1e-15);
        assert!((law.d_cu - 0.00165).abs() < 1e-15);
        assert!((law.p_cy - 201_000.0).abs() < 1e-6);
        // p_ct = K_co d_ct = f_t A_c (eqs 3 and 7 agree).
        assert!((law.k0 * law.d_ct - 2.01e6 * 0.01).abs() < 1e-6);
    }

    #[test]
    fn core_confinement_follows_eqs_6_to_8() {
        let rho = 0.008;
        let core = ConcreteLaw::new(&c30(), 0.01, 0.5, Some(rho));
        let s = shell();
        assert!((core.d_cy - (1.0 + 10.0 * rho) * s.d_cy).abs() < 1e-15);
        assert!((core.d_cu - (2.0 + 600.0 * rho) * s.d_cu).abs() < 1e-15);
        assert!((core.p_cy - (1.0 + 10.0 * rho) * s.p_cy).abs() < 1e-6);
        assert_eq!(core.k0, s.k0);
    }

    #[test]
    fn envelope_starts_at_k0_and_peaks_at_p_cy() {
        let law = shell();
        let tiny = 1e-9;
        assert!((law.envelope(tiny) / tiny - law.k0).abs() / law.k0 < 1e-3);
        assert!((law.envelope(law.d_cy) - law.p_cy).abs() < 1e-6 * law.p_cy);
        // Peak: slightly before and after are lower.
        assert!(law.envelope(0.99 * law.d_cy) < law.p_cy);
        assert!(law.envelope(1.01 * law.d_cy) < law.p_cy);
        let at_cu = law.envelope(law.d_cu);
        assert!((at_cu - 0.2 * law.p_cy).abs() < 1e-6 * law.p_cy);
    }

    #[test]
    fn tension_cracks_at_d_ct_and_never_carries_tension_again() {
        let law = shell();
        let mut h = ConcreteHistory::default();
        let mut st = SpringState::Elastic;
        let (f, _) = law.force(0.5 * law.d_ct, &mut h, &mut st);
        assert!((f - law.k0 * 0.5 * law.d_ct).abs() < 1e-9);
        assert_eq!(st, SpringState::Elastic);
        let (f, _) = law.force(1.01 * law.d_ct, &mut h, &mut st);
        assert_eq!(f, 0.0);
        assert_eq!(st, SpringState::Cracked);
        let (f, _) = law.force(0.5 * law.d_ct, &mut h, &mut st);
        assert_eq!(f, 0.0, "cracked spring carries no tension");
        // The crack closes: compression is carried again.
        let (f, _) = law.force(-0.2 * law.d_cy, &mut h, &mut st);
        assert!((f + law.envelope(0.2 * law.d_cy)).abs() < 1e-6);
        assert_eq!(st, SpringState::Cracked);
    }

    #[test]
    fn unloading_after_peak_uses_eq_5_and_reloads_on_the_same_line() {
        let law = shell();
        let mut h = ConcreteHistory::default();
        let mut st = SpringState::Elastic;
        let cmax = 1.3 * law.d_cy;
        let (f_peak, _) = law.force(-cmax, &mut h, &mut st);
        let p_peak = law.envelope(cmax);
        assert!((f_peak + p_peak).abs() < 1e-6);
        let k_ced = law.k0 * (law.d_cy / cmax).powf(0.2);
        assert!((law.unloading_stiffness(cmax) - k_ced).abs() < 1e-6);
        // Unload by 0.1 d_cy: the force drops by K_ced * 0.1 d_cy.
        let c = cmax - 0.1 * law.d_cy;
        let (f_un, _) = law.force(-c, &mut h, &mut st);
        assert!((f_un + (p_peak - k_ced * 0.1 * law.d_cy)).abs() < 1e-6);
        // Residual deformation: zero force at c0 = cmax - p/K_ced, and below it.
        let c0 = cmax - p_peak / k_ced;
        let (f0, _) = law.force(-c0, &mut h, &mut st);
        assert!(f0.abs() < 1e-9 * p_peak);
        // Opening past the closing point is tension measured from c0.
        let (ft, _) = law.force(-(c0 - 0.5 * law.d_ct), &mut h, &mut st);
        assert!((ft - law.k0 * 0.5 * law.d_ct).abs() < 1e-6 * p_peak);
        // Reloading retraces the line, then rejoins the envelope at cmax.
        let (f_re, _) = law.force(-c, &mut h, &mut st);
        assert!((f_re - f_un).abs() < 1e-6);
        let (f_on, _) = law.force(-(cmax * 1.05), &mut h, &mut st);
        assert!((f_on + law.envelope(cmax * 1.05)).abs() < 1e-6);
    }

    #[test]
    fn crushes_past_d_cu() {
        let law = shell();
        let mut h = ConcreteHistory::default();
        let mut st = SpringState::Elastic;
        law.force(-0.99 * law.d_cu, &mut h, &mut st);
        assert_eq!(st, SpringState::Elastic);
        let (f, _) = law.force(-1.01 * law.d_cu, &mut h, &mut st);
        assert_eq!(f, 0.0);
        assert_eq!(st, SpringState::Crushed);
    }

    #[test]
    fn stored_energy_of_elastic_tension_is_half_k_d_squared() {
        let law = shell();
        let mut h = ConcreteHistory::default();
        let mut st = SpringState::Elastic;
        let d = 0.7 * law.d_ct;
        let (_, e) = law.force(d, &mut h, &mut st);
        assert!((e - 0.5 * law.k0 * d * d).abs() < 1e-12);
    }
}
