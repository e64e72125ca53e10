//! Statistics of a sample of run results (Monte Carlo): mean, standard
//! deviation, percentiles with confidence intervals, and fitted normal and
//! Gumbel (largest-value) distributions with their Kolmogorov–Smirnov
//! goodness of fit. Distributions from statrs.

use serde::Serialize;
use statrs::distribution::{Binomial, ContinuousCDF, DiscreteCDF, Gumbel, Normal, StudentsT};

/// The percentiles reported (%).
pub const PERCENTILES: [f64; 4] = [50.0, 95.0, 99.0, 99.9];

/// A value with its 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// 95 % confidence interval; None where the sample is too small.
    pub ci95: Option<(f64, f64)>,
}

/// A fitted distribution and its goodness of fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fit {
    /// Normal: mean and standard deviation; Gumbel: location μ and scale β.
    pub location: f64,
    /// Scale parameter (units of the data).
    pub scale: f64,
    /// Kolmogorov–Smirnov statistic `D = sup |F_n − F|` and its asymptotic
    /// p-value (parameters fitted from the same sample: the p-value is
    /// then conservative, i.e. too large).
    pub ks_statistic: f64,
    /// Kolmogorov–Smirnov p-value of the fit (1).
    pub ks_p_value: f64,
}

/// Everything reported of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Number of finite samples.
    pub n: usize,
    /// Mean with the Student-t interval `x̄ ± t_{0.975, n−1} s/√n`.
    pub mean: Estimate,
    /// Sample standard deviation (n − 1).
    pub std: f64,
    /// Smallest sample.
    pub min: f64,
    /// Largest sample.
    pub max: f64,
    /// `(p, estimate)`: the percentile by linear interpolation between
    /// order statistics (numpy's default), and the distribution-free
    /// interval of order statistics `[x_(l), x_(u)]` with `l`, `u` from
    /// the Binomial(n, p) quantiles at 2.5 % and 97.5 %.
    pub percentiles: Vec<(f64, Estimate)>,
    /// Normal fit (None for fewer than 3 samples or zero spread).
    pub normal: Option<Fit>,
    /// Gumbel (largest values) fit (same rule).
    pub gumbel: Option<Fit>,
}

pub use crate::signal::order::percentile;

/// Maximum-likelihood Gumbel (largest value) fit: the scale solves
/// `β = x̄ − Σ x e^{−x/β} / Σ e^{−x/β}` (Newton from the moment estimate
/// `β = s √6/π`), then `μ = −β ln(mean e^{−x/β})`. Shifted by the mean
/// for conditioning. None if it does not converge.
pub fn fit_gumbel(x: &[f64]) -> Option<(f64, f64)> {
    let n = x.len() as f64;
    if x.len() < 3 {
        return None;
    }
    let m = x.iter().sum::<f64>() / n;
    let y: Vec<f64> = x.iter().map(|v| v - m).collect();
    let s = (y.iter().map(|v| v * v).sum::<f64>() / (n - 1.0)).sqrt();
    if s.is_nan() || s <= 0.0 {
        return None;
    }
    let mut b = s * 6f64.sqrt() / std::f64::consts::PI;
    for _ in 0..100 {
        let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
        for v in &y {
            let e = (-v / b).exp();
            s0 += e;
            s1 += v * e;
            s2 += v * v * e;
        }
        // g(β) = β − ȳ + s1/s0 (ȳ = 0); g' = 1 + (s2 s0 − s1²)/(β² s0²).
        let g = b + s1 / s0;
        let dg = 1.0 + (s2 * s0 - s1 * s1) / (b * b * s0 * s0);
        let step = g / dg;
        b -= step;
        if !(b > 0.0 && b.is_finite()) {
            return None;
        }
        if step.abs() < 1e-12 * s {
            let mu = -b * (y.iter().map(|v| (-v / b).exp()).sum::<f64>() / n).ln();
            return Some((mu + m, b));
        }
    }
    None
}

/// Kolmogorov–Smirnov `D` of sorted `x` against `cdf`, and the asymptotic
/// p-value `Q_KS(λ)` with Stephens' correction
/// `λ = (√n + 0.12 + 0.11/√n) D`.
pub fn ks(sorted: &[f64], cdf: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let n = sorted.len() as f64;
    let mut d = 0.0f64;
    for (i, v) in sorted.iter().enumerate() {
        let f = cdf(*v);
        d = d
            .max((f - i as f64 / n).abs())
            .max(((i + 1) as f64 / n - f).abs());
    }
    let lambda = (n.sqrt() + 0.12 + 0.11 / n.sqrt()) * d;
    // Q_KS(λ) = 2 Σ (−1)^{k−1} e^{−2k²λ²}.
    let mut q = 0.0;
    for k in 1..=100 {
        let t = 2.0 * (-1f64).powi(k - 1) * (-2.0 * (k * k) as f64 * lambda * lambda).exp();
        q += t;
        if t.abs() < 1e-12 {
            break;
        }
    }
    (d, q.clamp(0.0, 1.0))
}

/// The summary of a sample (finite values).
pub fn summarise(x: &[f64]) -> Option<Summary> {
    let n = x.len();
    if n == 0 || x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut s: Vec<f64> = x.to_vec();
    s.sort_by(f64::total_cmp);
    let nf = n as f64;
    let mean = s.iter().sum::<f64>() / nf;
    let std = if n > 1 {
        (s.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (nf - 1.0)).sqrt()
    } else {
        0.0
    };
    let mean_ci = (n > 1)
        .then(|| StudentsT::new(0.0, 1.0, nf - 1.0).ok())
        .flatten()
        .map(|t| {
            let h = t.inverse_cdf(0.975) * std / nf.sqrt();
            (mean - h, mean + h)
        });
    let percentiles = PERCENTILES
        .iter()
        .map(|&p| {
            let ci = Binomial::new(p / 100.0, n as u64).ok().and_then(|b| {
                let (l, u) = (b.inverse_cdf(0.025), b.inverse_cdf(0.975) + 1);
                (l >= 1 && (u as usize) <= n).then(|| (s[l as usize - 1], s[u as usize - 1]))
            });
            (
                p,
                Estimate {
                    value: percentile(&s, p),
                    ci95: ci,
                },
            )
        })
        .collect();
    let normal = (std > 0.0)
        .then(|| Normal::new(mean, std).ok())
        .flatten()
        .map(|d| {
            let (k, p) = ks(&s, &|v| d.cdf(v));
            Fit {
                location: mean,
                scale: std,
                ks_statistic: k,
                ks_p_value: p,
            }
        });
    let gumbel = fit_gumbel(&s).and_then(|(mu, beta)| {
        let d = Gumbel::new(mu, beta).ok()?;
        let (k, p) = ks(&s, &|v| d.cdf(v));
        Some(Fit {
            location: mu,
            scale: beta,
            ks_statistic: k,
            ks_p_value: p,
        })
    });
    Some(Summary {
        n,
        mean: Estimate {
            value: mean,
            ci95: mean_ci,
        },
        std,
        min: s[0],
        max: s[n - 1],
        percentiles,
        normal,
        gumbel,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use statrs::distribution::ContinuousCDF;

    fn gumbel_sample(n: usize, mu: f64, beta: f64, seed: u64) -> Vec<f64> {
        let mut r = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let u: f64 = rand::RngExt::random_range(&mut r, 1e-12..1.0);
                mu - beta * (-(u.ln())).ln()
            })
            .collect()
    }

    #[test]
    fn percentiles_as_numpy() {
        let s = [1.0, 2.0, 3.0, 4.0];
        // numpy.percentile([1,2,3,4], [50, 95]) = [2.5, 3.85].
        assert!((percentile(&s, 50.0) - 2.5).abs() < 1e-12);
        assert!((percentile(&s, 95.0) - 3.85).abs() < 1e-12);
    }

    /// The Gumbel fit recovers the parameters of a sample of 10 000 within 5 %.
    #[test]
    fn gumbel_fit_recovers_its_parameters() {
        let x = gumbel_sample(10_000, 150e3, 8e3, 7);
        let (mu, beta) = fit_gumbel(&x).unwrap();
        assert!(
            (mu / 150e3 - 1.0).abs() < 0.05 && (beta / 8e3 - 1.0).abs() < 0.05,
            "{mu} {beta}"
        );
        let s = summarise(&x).unwrap();
        let g = s.gumbel.unwrap();
        let nfit = s.normal.unwrap();
        // The Gumbel fits its own sample; the normal does not.
        assert!(
            g.ks_p_value > 0.05 && nfit.ks_p_value < 1e-3,
            "{g:?} {nfit:?}"
        );
        // The Gumbel CDF at the fitted parameters at μ is e^{−1}.
        let d = Gumbel::new(g.location, g.scale).unwrap();
        assert!((d.cdf(g.location) - (-1f64).exp()).abs() < 1e-12);
    }

    /// The confidence interval of the mean shrinks as 1/√N.
    #[test]
    fn the_mean_interval_shrinks_as_one_over_root_n() {
        let w = |n: usize| {
            let s = summarise(&gumbel_sample(n, 0.0, 1.0, 11)).unwrap();
            let (a, b) = s.mean.ci95.unwrap();
            b - a
        };
        let (w100, w400, w1600) = (w(100), w(400), w(1600));
        assert!((w100 / w400 / 2.0 - 1.0).abs() < 0.2, "{}", w100 / w400);
        assert!((w400 / w1600 / 2.0 - 1.0).abs() < 0.2, "{}", w400 / w1600);
    }
}
