//! The capacity curve of a pushover and the points read off it.
//!
//! The yield point is that of the bilinear idealisation of Park (1988,
//! "Evaluation of ductility of structures and structural assemblages from
//! laboratory testing", Bull. NZ Soc. Earthq. Eng. 22(3)): the secant through
//! the curve at 75 % of the peak base shear, extended to the peak, gives the
//! yield displacement. The ultimate point is the first after the peak where
//! the base shear has fallen to 80 % of the peak (the same paper's 20 % drop);
//! a curve that never falls that far has none.

/// One sample of the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapacityPoint {
    /// Control-point displacement from its settled place, along the push \[m\].
    pub displacement: f64,
    /// Displacement over the control point's height (roof drift ratio).
    pub drift: f64,
    /// Base shear: the lateral load applied, summed over the pattern, which
    /// the foundations carry in static equilibrium \[N\].
    pub base_shear: f64,
    /// The foundations' horizontal reaction along the push at that step \[N\]:
    /// the base shear plus the inertia of the frame's vibration (spikes where
    /// springs crack and release their force at once).
    pub reaction: f64,
    /// Kinetic energy of the frame \[J\].
    pub kinetic: f64,
    /// Work of the lateral load so far \[J\].
    pub work: f64,
}

/// The curve, in push order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CapacityCurve {
    pub points: Vec<CapacityPoint>,
    /// Height of the control point above the foundations \[m\].
    pub height: f64,
}

/// Points read off a curve; displacements \[m\], shears \[N\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyPoints {
    /// Yield of the idealised bilinear curve (Park's 75 % secant).
    pub yield_displacement: f64,
    pub yield_shear: f64,
    /// Highest base shear and where it was reached.
    pub peak_displacement: f64,
    pub peak_shear: f64,
    /// First point past the peak at 80 % of it, if the curve got there.
    pub ultimate_displacement: Option<f64>,
    /// Initial stiffness of the idealisation, `0.75 V_peak / u(0.75 V_peak)` \[N/m\].
    pub stiffness: f64,
    /// Largest kinetic energy over the work put in by then, past the first 10 %
    /// of the push: how quasi-static the push was. (Early on, the kinetic
    /// energy of moving at the push rate is not small next to the little work
    /// done yet, however slow the push.)
    pub kinetic_ratio: f64,
}

/// The base shear of `pts` as a centred moving average over `2 half + 1`
/// samples (fewer at the ends).
pub fn smoothed(pts: &[CapacityPoint], half: usize) -> Vec<f64> {
    let n = pts.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            pts[a..b].iter().map(|p| p.base_shear).sum::<f64>() / (b - a) as f64
        })
        .collect()
}

impl CapacityCurve {
    /// Yield, peak and ultimate points; `None` for a curve without a positive
    /// peak. They are read on the base shear smoothed over 2 % of the push
    /// ([`smoothed`]), so that the scatter of springs cracking one by one and
    /// of the servo is not taken for the peak or for a drop past it.
    pub fn key_points(&self) -> Option<KeyPoints> {
        let pts = &self.points;
        let shear = smoothed(pts, (pts.len() / 100).max(1));
        let (ip, &peak_shear) = shear.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
        if !(peak_shear.is_finite() && peak_shear > 0.0) {
            return None;
        }
        // The first crossing of 75 % of the peak, interpolated.
        let level = 0.75 * peak_shear;
        let k = shear[..=ip].iter().position(|&v| v >= level)?;
        let u75 = if k == 0 {
            pts[0].displacement
        } else {
            let (a, b) = (pts[k - 1].displacement, pts[k].displacement);
            a + (b - a) * (level - shear[k - 1]) / (shear[k] - shear[k - 1])
        };
        if !(u75.is_finite() && u75 > 0.0) {
            return None;
        }
        let stiffness = level / u75;
        let ultimate = (ip..pts.len())
            .find(|&i| shear[i] <= 0.8 * peak_shear)
            .map(|i| pts[i].displacement);
        let peak = CapacityPoint {
            base_shear: peak_shear,
            ..pts[ip]
        };
        let end = pts.last().map_or(0.0, |p| p.displacement.abs());
        let kinetic_ratio = pts
            .iter()
            .filter(|p| p.displacement.abs() > 0.1 * end && p.work > 0.0)
            .map(|p| p.kinetic / p.work)
            .fold(0.0, f64::max);
        Some(KeyPoints {
            yield_displacement: peak.base_shear / stiffness,
            yield_shear: peak.base_shear,
            peak_displacement: peak.displacement,
            peak_shear: peak.base_shear,
            ultimate_displacement: ultimate,
            stiffness,
            kinetic_ratio,
        })
    }

    /// The curve as CSV: drift, displacement \[m\], base shear and the
    /// foundations' reaction \[kN\], kinetic energy and work \[kJ\].
    pub fn csv(&self) -> String {
        let mut s = String::from(
            "roof_drift,displacement_m,base_shear_kn,reaction_kn,kinetic_kj,work_kj\n",
        );
        for p in &self.points {
            s.push_str(&format!(
                "{:.6},{:.6},{:.4},{:.4},{:.6},{:.6}\n",
                p.drift,
                p.displacement,
                p.base_shear / 1e3,
                p.reaction / 1e3,
                p.kinetic / 1e3,
                p.work / 1e3
            ));
        }
        s
    }

    /// A table of `rows` points spread evenly over the push, then the key points.
    pub fn table(&self, rows: usize) -> String {
        let mut s = String::from("  drift %   displacement mm   base shear kN   reaction kN\n");
        let n = self.points.len();
        if n > 0 {
            let rows = rows.clamp(2, n.max(2));
            for r in 0..rows {
                let p = &self.points[(r * (n - 1)) / (rows - 1).max(1)];
                s.push_str(&format!(
                    "  {:>7.3}   {:>15.2}   {:>13.1}   {:>10.1}\n",
                    p.drift * 100.0,
                    p.displacement * 1e3,
                    p.base_shear / 1e3,
                    p.reaction / 1e3
                ));
            }
        }
        match self.key_points() {
            None => s.push_str("  no positive base shear: no yield or peak\n"),
            Some(k) => {
                let d = |u: f64| 100.0 * u / self.height;
                s.push_str(&format!(
                    "  yield (Park, 75 % secant): drift {:.3} %, base shear {:.1} kN\n",
                    d(k.yield_displacement),
                    k.yield_shear / 1e3
                ));
                s.push_str(&format!(
                    "  peak: drift {:.3} %, base shear {:.1} kN\n",
                    d(k.peak_displacement),
                    k.peak_shear / 1e3
                ));
                match k.ultimate_displacement {
                    Some(u) => s.push_str(&format!(
                        "  ultimate (20 % drop): drift {:.3} %, ductility {:.2}\n",
                        d(u),
                        u / k.yield_displacement
                    )),
                    None => {
                        s.push_str("  ultimate: the base shear never fell 20 % below the peak\n")
                    }
                }
                s.push_str(&format!(
                    "  quasi-static: kinetic energy at most {:.3} % of the work put in\n",
                    100.0 * k.kinetic_ratio
                ));
            }
        }
        s
    }

    /// Named figures for the run summary (SI units, drifts as ratios).
    pub fn metrics(&self) -> Vec<(String, f64)> {
        let Some(k) = self.key_points() else {
            return Vec::new();
        };
        let h = self.height;
        let mut m = vec![
            ("pushover_yield_drift".to_string(), k.yield_displacement / h),
            ("pushover_yield_base_shear_n".to_string(), k.yield_shear),
            ("pushover_peak_drift".to_string(), k.peak_displacement / h),
            ("pushover_peak_base_shear_n".to_string(), k.peak_shear),
            ("pushover_stiffness_n_m".to_string(), k.stiffness),
            ("pushover_kinetic_over_work".to_string(), k.kinetic_ratio),
        ];
        if let Some(u) = k.ultimate_displacement {
            m.push(("pushover_ultimate_drift".to_string(), u / h));
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An elastic–perfectly-plastic curve: stiffness 1000 N/m, yield at 0.1 m,
    /// then a fall after 0.3 m.
    fn curve() -> CapacityCurve {
        let points = (0..=500)
            .map(|k| {
                let u = k as f64 * 0.001;
                let v = if u <= 0.1 {
                    1000.0 * u
                } else if u <= 0.3 {
                    100.0
                } else {
                    100.0 - 500.0 * (u - 0.3)
                };
                CapacityPoint {
                    displacement: u,
                    drift: u / 2.0,
                    base_shear: v,
                    reaction: v,
                    kinetic: 0.0,
                    work: 1.0,
                }
            })
            .collect();
        CapacityCurve {
            points,
            height: 2.0,
        }
    }

    #[test]
    fn key_points_of_an_elastic_plastic_curve() {
        let k = curve().key_points().unwrap();
        assert!((k.stiffness - 1000.0).abs() < 1e-6, "{k:?}");
        assert!((k.yield_displacement - 0.1).abs() < 1e-9, "{k:?}");
        assert!((k.peak_shear - 100.0).abs() < 1e-12);
        // 80 % of the peak: 100 − 500 (u − 0.3) = 80 at u = 0.34.
        assert!(
            (k.ultimate_displacement.unwrap() - 0.34).abs() < 1.5e-3,
            "{k:?}"
        );
        let t = curve().table(5);
        assert!(t.contains("ductility 3.4"), "{t}");
        let csv = curve().csv();
        assert_eq!(csv.lines().count(), 502);
        assert!(
            csv.lines()
                .nth(101)
                .unwrap()
                .starts_with("0.050000,0.100000,0.1000")
        );
    }

    /// The same curve with ±25 % scatter on every other sample (springs
    /// cracking one at a time, the servo): the key points are read on the
    /// smoothed curve, so a single high sample is no peak and a single low one
    /// no ultimate point.
    #[test]
    fn scatter_is_not_taken_for_the_peak_or_a_drop() {
        let mut noisy = curve();
        for (k, p) in noisy.points.iter_mut().enumerate() {
            if k > 0 {
                p.base_shear *= if k % 2 == 0 { 1.25 } else { 0.75 };
            }
        }
        let k = noisy.key_points().unwrap();
        assert!((k.peak_shear - 100.0).abs() < 3.0, "{k:?}");
        assert!((k.yield_displacement - 0.1).abs() < 0.01, "{k:?}");
        assert!(
            (k.ultimate_displacement.unwrap() - 0.34).abs() < 0.01,
            "{k:?}"
        );
    }
}
