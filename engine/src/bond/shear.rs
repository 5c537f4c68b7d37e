//! Shear of a spring: elastic with a slip cap (docs/spring-laws.md). Concrete lattices
//! cap at Mohr–Coulomb `c A + μ max(0, −F_n)` (friction only once cracked); bars
//! act as dowels capped at `f_y A / √3`. The cap is a return mapping on the slip.

/// Parameters of the shear response of one spring.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShearLaw {
    /// Elastic shear stiffness `κ G A / l_r` (concrete) or `G_s A_s / l_r` [N/m].
    pub k: f64,
    /// Cohesive (or dowel) capacity \[N\].
    pub cohesion: f64,
    /// Friction coefficient on the normal compression (0 for dowels).
    pub friction: f64,
}

/// Accumulated slip in the interface plane \[m\].
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShearHistory {
    pub slip: [f64; 2],
}

impl ShearLaw {
    /// Shear force for the in-plane deformation `s`, given the normal force `f_n`
    /// (positive = tension) and whether cohesion is lost (cracked concrete).
    /// Returns the force and the elastic energy stored in shear.
    #[inline]
    pub fn force(
        &self,
        s: [f64; 2],
        f_n: f64,
        cohesion_lost: bool,
        h: &mut ShearHistory,
    ) -> ([f64; 2], f64) {
        let mut f = [self.k * (s[0] - h.slip[0]), self.k * (s[1] - h.slip[1])];
        let cohesion = if cohesion_lost { 0.0 } else { self.cohesion };
        let cap = cohesion + self.friction * (-f_n).max(0.0);
        let mag2 = f[0] * f[0] + f[1] * f[1];
        if mag2 > cap * cap {
            let scale = if mag2 > 0.0 { cap / mag2.sqrt() } else { 0.0 };
            f = [f[0] * scale, f[1] * scale];
            h.slip = [s[0] - f[0] / self.k, s[1] - f[1] / self.k];
        }
        // Stored energy ½ F·(s − slip), free of divisions.
        let e = 0.5 * (f[0] * (s[0] - h.slip[0]) + f[1] * (s[1] - h.slip[1]));
        (f, e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> ShearLaw {
        ShearLaw {
            k: 1.0e8,
            cohesion: 1.0e4,
            friction: 0.6,
        }
    }

    #[test]
    fn elastic_below_cap() {
        let mut h = ShearHistory::default();
        let (f, e) = law().force([5e-5, 0.0], 0.0, false, &mut h);
        assert!((f[0] - 5e3).abs() < 1e-9);
        assert!((e - 0.5 * 1e8 * 25e-10).abs() < 1e-9);
    }

    #[test]
    fn mohr_coulomb_cap_grows_with_compression_only() {
        let mut h = ShearHistory::default();
        let (f, _) = law().force([1e-3, 0.0], -1e4, false, &mut h);
        assert!((f[0] - (1e4 + 0.6 * 1e4)).abs() < 1e-6);
        let mut h = ShearHistory::default();
        let (f, _) = law().force([1e-3, 0.0], 1e4, false, &mut h);
        assert!((f[0] - 1e4).abs() < 1e-6, "tension adds no capacity");
    }

    #[test]
    fn slip_is_permanent_and_unloading_is_elastic() {
        let l = law();
        let mut h = ShearHistory::default();
        l.force([1e-3, 0.0], 0.0, false, &mut h);
        assert!((h.slip[0] - (1e-3 - 1e4 / 1e8)).abs() < 1e-15);
        // Back to zero deformation: the force reverses elastically.
        let (f, _) = l.force([0.0, 0.0], 0.0, false, &mut h);
        assert!((f[0] + 1e4).abs() < 1e-6);
    }

    #[test]
    fn cracked_concrete_transfers_shear_by_friction_only() {
        let l = law();
        let mut h = ShearHistory::default();
        let (f, _) = l.force([0.0, 1e-3], 0.0, true, &mut h);
        assert_eq!(f, [0.0, 0.0]);
        let mut h = ShearHistory::default();
        let (f, _) = l.force([0.0, 1e-3], -2e4, true, &mut h);
        assert!((f[1] - 1.2e4).abs() < 1e-6);
    }

    #[test]
    fn cap_is_isotropic_in_the_plane() {
        let l = law();
        let mut h = ShearHistory::default();
        let (f, _) = l.force([1e-3, 1e-3], 0.0, false, &mut h);
        let mag = (f[0] * f[0] + f[1] * f[1]).sqrt();
        assert!((mag - 1e4).abs() < 1e-6);
        assert!((f[0] - f[1]).abs() < 1e-9);
    }
}
