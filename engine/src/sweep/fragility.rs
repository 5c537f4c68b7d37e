//! The collapse fragility curve: the probability of collapse at intensity
//! `x` taken as a lognormal distribution function,
//! `P(collapse | x) = Φ(ln(x / θ) / β)`, with median `θ` and dispersion `β`
//! fitted by maximum likelihood (Baker 2015, "Efficient analytical fragility
//! function fitting using dynamic structural analysis", Earthquake Spectra
//! 31(1)):
//!
//! - from an incremental dynamic analysis, each record's collapse capacity
//!   (the lowest intensity that collapsed the frame) is a sample of the
//!   lognormal: `ln θ` is the mean of the log capacities and `β` their standard
//!   deviation (the likelihood's maximum, divisor `n`); records that never
//!   collapsed up to the highest level enter as censored samples (their
//!   likelihood is the chance the capacity is above that level);
//! - from stripes of runs at fixed intensities (multiple stripe analysis), the
//!   `z_j` collapses of the `n_j` runs at `x_j` are binomial, and
//!   `Σ ln C(n_j, z_j) + z_j ln p_j + (n_j − z_j) ln(1 − p_j)` is maximised.

/// Median and dispersion of a fitted fragility.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// Median collapse intensity θ.
    pub median: f64,
    /// Dispersion β (standard deviation of ln capacity).
    pub beta: f64,
}

impl Fit {
    /// Probability of collapse at intensity `x`.
    pub fn probability(&self, x: f64) -> f64 {
        normal_cdf((x / self.median).ln() / self.beta)
    }
}

/// Standard normal distribution function.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// Runs at one intensity and how many of them collapsed the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stripe {
    pub intensity: f64,
    pub runs: u32,
    pub collapses: u32,
}

/// The fit to IDA capacities: `capacities` of the records that collapsed the
/// frame, `survived` the highest levels of those that never did. `None`
/// with fewer than two capacities or when they are all equal.
pub fn fit_capacities(capacities: &[f64], survived: &[f64]) -> Option<Fit> {
    let logs: Vec<f64> = capacities
        .iter()
        .filter(|x| **x > 0.0)
        .map(|x| x.ln())
        .collect();
    if logs.len() < 2 || logs.len() != capacities.len() {
        return None;
    }
    let n = logs.len() as f64;
    let mu = logs.iter().sum::<f64>() / n;
    let beta = (logs.iter().map(|l| (l - mu).powi(2)).sum::<f64>() / n).sqrt();
    if beta.is_nan() || beta <= 0.0 {
        return None;
    }
    if survived.is_empty() {
        return Some(Fit {
            median: mu.exp(),
            beta,
        });
    }
    let cens: Vec<f64> = survived.iter().map(|x| x.ln()).collect();
    let nll = |p: [f64; 2]| {
        let (mu, beta) = (p[0], p[1].exp());
        let mut l = 0.0;
        for x in &logs {
            let z = (x - mu) / beta;
            l += -0.5 * z * z - beta.ln();
        }
        for c in &cens {
            l += ln(1.0 - normal_cdf((c - mu) / beta));
        }
        -l
    };
    let best = nelder_mead(nll, [mu, beta.ln()]);
    Some(Fit {
        median: best[0].exp(),
        beta: best[1].exp(),
    })
}

/// The binomial maximum-likelihood fit to stripes. `None` unless some runs
/// collapsed and some did not (otherwise the likelihood has no maximum).
pub fn fit_stripes(stripes: &[Stripe]) -> Option<Fit> {
    let runs: u32 = stripes.iter().map(|s| s.runs).sum();
    let collapses: u32 = stripes.iter().map(|s| s.collapses).sum();
    if collapses == 0 || collapses == runs || stripes.iter().any(|s| s.intensity <= 0.0) {
        return None;
    }
    let nll = |p: [f64; 2]| {
        let (mu, beta) = (p[0], p[1].exp());
        let mut l = 0.0;
        for s in stripes {
            let p = normal_cdf((s.intensity.ln() - mu) / beta);
            l += f64::from(s.collapses) * ln(p) + f64::from(s.runs - s.collapses) * ln(1.0 - p);
        }
        -l
    };
    // Start from the runs' mean log intensity and a typical dispersion.
    let mu0 = stripes
        .iter()
        .map(|s| f64::from(s.runs) * s.intensity.ln())
        .sum::<f64>()
        / f64::from(runs);
    let best = nelder_mead(nll, [mu0, 0.4f64.ln()]);
    Some(Fit {
        median: best[0].exp(),
        beta: best[1].exp(),
    })
}

fn ln(p: f64) -> f64 {
    p.max(1e-300).ln()
}

/// Minimum of `f` over two parameters by the Nelder–Mead simplex, to a
/// relative spread of the simplex's values of 1e-12.
fn nelder_mead(f: impl Fn([f64; 2]) -> f64, start: [f64; 2]) -> [f64; 2] {
    let mut s: Vec<([f64; 2], f64)> = [
        start,
        [start[0] + 0.2, start[1]],
        [start[0], start[1] + 0.2],
    ]
    .into_iter()
    .map(|p| (p, f(p)))
    .collect();
    let at =
        |a: [f64; 2], b: [f64; 2], t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
    for _ in 0..5000 {
        s.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = (s[2].1 - s[0].1).abs();
        let size = (s[2].0[0] - s[0].0[0]).abs() + (s[2].0[1] - s[0].0[1]).abs();
        if spread <= 1e-12 * (1.0 + s[0].1.abs()) && size < 1e-9 {
            break;
        }
        let centre = at(s[0].0, s[1].0, 0.5);
        let worst = s[2];
        let reflect = at(centre, worst.0, -1.0);
        let fr = f(reflect);
        if fr < s[0].1 {
            let expand = at(centre, worst.0, -2.0);
            let fe = f(expand);
            s[2] = if fe < fr { (expand, fe) } else { (reflect, fr) };
        } else if fr < s[1].1 {
            s[2] = (reflect, fr);
        } else {
            let contract = at(centre, worst.0, 0.5);
            let fc = f(contract);
            if fc < worst.1 {
                s[2] = (contract, fc);
            } else {
                let best = s[0].0;
                for v in s.iter_mut().skip(1) {
                    v.0 = at(best, v.0, 0.5);
                    v.1 = f(v.0);
                }
            }
        }
    }
    s.sort_by(|a, b| a.1.total_cmp(&b.1));
    s[0].0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lognormal samples of median `m` and dispersion `b` from a fixed-seed
    /// xorshift generator and the Box–Muller transform.
    fn lognormal(n: usize, m: f64, b: f64) -> Vec<f64> {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut uniform = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (u, v) = (uniform(), uniform());
                let z = (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos();
                m * (b * z).exp()
            })
            .collect()
    }

    #[test]
    fn normal_cdf_known_values() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-15);
        assert!((normal_cdf(1.0) - 0.841_344_746_068_543).abs() < 1e-12);
        assert!((normal_cdf(-1.959_963_984_540_054) - 0.025).abs() < 1e-12);
    }

    #[test]
    fn capacities_by_hand() {
        // ln 1 = 0 and ln e = 1: mean 0.5, standard deviation 0.5 (divisor n).
        let f = fit_capacities(&[1.0, std::f64::consts::E], &[]).unwrap();
        assert!((f.median - 0.5f64.exp()).abs() < 1e-12);
        assert!((f.beta - 0.5).abs() < 1e-12);
    }

    #[test]
    fn two_stripes_by_hand() {
        // Two free parameters and two stripes: the maximum puts the curve
        // through both fractions, 1/4 at 0.5 g and 3/4 at 1.0 g. With
        // z = Φ⁻¹(3/4) = 0.674490: β = ln 2 / 2z = 0.513846, θ = √0.5.
        let f = fit_stripes(&[
            Stripe {
                intensity: 0.5,
                runs: 4,
                collapses: 1,
            },
            Stripe {
                intensity: 1.0,
                runs: 4,
                collapses: 3,
            },
        ])
        .unwrap();
        assert!((f.median - 0.5f64.sqrt()).abs() < 1e-6, "{f:?}");
        assert!(
            (f.beta - 2f64.ln() / (2.0 * 0.674_489_750_196_082)).abs() < 1e-6,
            "{f:?}"
        );
    }

    #[test]
    fn recovers_a_known_lognormal_from_capacities() {
        let c = lognormal(4000, 0.8, 0.35);
        let f = fit_capacities(&c, &[]).unwrap();
        assert!((f.median / 0.8 - 1.0).abs() < 0.02, "{f:?}");
        assert!((f.beta / 0.35 - 1.0).abs() < 0.04, "{f:?}");
        // Capacities above 1.0 g censored there (records that survived the
        // highest level): the censored likelihood still finds the parameters.
        let (below, above): (Vec<f64>, Vec<f64>) = c.iter().partition(|&&x| x <= 1.0);
        let f = fit_capacities(&below, &vec![1.0; above.len()]).unwrap();
        assert!((f.median / 0.8 - 1.0).abs() < 0.03, "{f:?}");
        assert!((f.beta / 0.35 - 1.0).abs() < 0.06, "{f:?}");
    }

    #[test]
    fn recovers_a_known_lognormal_from_stripes() {
        let c = lognormal(500, 0.8, 0.35);
        let stripes: Vec<Stripe> = [0.4, 0.6, 0.8, 1.0, 1.3, 1.7]
            .iter()
            .map(|&x| Stripe {
                intensity: x,
                runs: c.len() as u32,
                collapses: c.iter().filter(|&&cap| cap <= x).count() as u32,
            })
            .collect();
        let f = fit_stripes(&stripes).unwrap();
        assert!((f.median / 0.8 - 1.0).abs() < 0.03, "{f:?}");
        assert!((f.beta / 0.35 - 1.0).abs() < 0.08, "{f:?}");
    }

    #[test]
    fn no_fit_without_both_outcomes() {
        let s = [Stripe {
            intensity: 1.0,
            runs: 3,
            collapses: 3,
        }];
        assert_eq!(fit_stripes(&s), None);
        assert_eq!(fit_capacities(&[1.0], &[]), None);
    }
}
