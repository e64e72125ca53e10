//! Parameters drawn per Monte Carlo run: `--sample KEY=DIST` with `DIST`
//! one of `normal:MEAN:SD`, `lognormal:MEAN:COV`, `uniform:LO:HI`.
//!
//! A draw is the distribution's quantile at a uniform `u ∈ (0, 1)` from
//! the run's own ChaCha8 stream, so a run's parameters, like its roughness
//! seeds, depend on the master seed and the run's index only.

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, LogNormal, Normal};

use crate::error::Error;
use crate::Result;

/// A distribution of one parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Distribution {
    /// Normal of mean `mean` and standard deviation `sd` (> 0).
    Normal {
        /// Mean (units of the key).
        mean: f64,
        /// Standard deviation (units of the key).
        sd: f64,
    },
    /// Log-normal of mean `mean` (> 0) and coefficient of variation `cov`
    /// (> 0): `ln X ~ N(μ, σ²)` with `σ² = ln(1 + cov²)`,
    /// `μ = ln mean − σ²/2` (so `E X = mean`, `sd X = cov · mean`). For a
    /// stiffness or a mass, which must stay positive.
    LogNormal {
        /// Mean (units of the key).
        mean: f64,
        /// Coefficient of variation (1).
        cov: f64,
    },
    /// Uniform on `[lo, hi]` (`lo < hi`).
    Uniform {
        /// Lower bound (units of the key).
        lo: f64,
        /// Upper bound (units of the key).
        hi: f64,
    },
}

impl Distribution {
    /// The quantile at `u ∈ (0, 1)`.
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Distribution::Normal { mean, sd } => Normal::new(mean, sd)
                .map(|d| d.inverse_cdf(u))
                .unwrap_or(f64::NAN),
            Distribution::LogNormal { mean, cov } => {
                let s2 = (1.0 + cov * cov).ln();
                LogNormal::new(mean.ln() - 0.5 * s2, s2.sqrt())
                    .map(|d| d.inverse_cdf(u))
                    .unwrap_or(f64::NAN)
            }
            Distribution::Uniform { lo, hi } => lo + u * (hi - lo),
        }
    }

    /// The mean and standard deviation.
    pub fn moments(&self) -> (f64, f64) {
        match *self {
            Distribution::Normal { mean, sd } => (mean, sd),
            Distribution::LogNormal { mean, cov } => (mean, cov * mean),
            Distribution::Uniform { lo, hi } => (0.5 * (lo + hi), (hi - lo) / 12f64.sqrt()),
        }
    }
}

/// One sampled parameter: a dotted scenario key and its distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Dotted scenario key drawn.
    pub key: String,
    /// The distribution drawn from.
    pub dist: Distribution,
}

impl Sample {
    /// `KEY=normal:MEAN:SD`, `KEY=lognormal:MEAN:COV` or
    /// `KEY=uniform:LO:HI`.
    pub fn parse(arg: &str) -> Result<Self> {
        let bad = |rule: &str| Error::invalid("--sample", arg, rule.to_string());
        let (key, spec) = arg.split_once('=').ok_or_else(|| {
            bad("must be KEY=normal:MEAN:SD, KEY=lognormal:MEAN:COV or KEY=uniform:LO:HI")
        })?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("needs a dotted scenario key before '='"));
        }
        let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(bad(
                "a distribution is NAME:A:B (normal:MEAN:SD, lognormal:MEAN:COV, uniform:LO:HI)",
            ));
        }
        let num = |s: &str| -> Result<f64> {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("'{s}' is not a finite number")))
        };
        let (a, b) = (num(parts[1])?, num(parts[2])?);
        let dist = match parts[0] {
            "normal" if b > 0.0 => Distribution::Normal { mean: a, sd: b },
            "normal" => return Err(bad("the standard deviation must be > 0")),
            "lognormal" if a > 0.0 && b > 0.0 => Distribution::LogNormal { mean: a, cov: b },
            "lognormal" => return Err(bad("a log-normal needs MEAN > 0 and COV > 0")),
            "uniform" if a < b => Distribution::Uniform { lo: a, hi: b },
            "uniform" => return Err(bad("a uniform needs LO < HI")),
            other => {
                return Err(bad(&format!(
                    "unknown distribution '{other}' (normal, lognormal, uniform)"
                )))
            }
        };
        Ok(Sample {
            key: key.to_string(),
            dist,
        })
    }
}

pub use crate::numeric::open_unit;

/// Pearson's correlation of `x` and `y` (NaN when either is constant).
pub fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len()) as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    sxy / (sxx * syy).sqrt()
}

/// A generous range of values a key of this unit takes on a real track or
/// wagon (by the unit suffix of its name), and what such a key is: a
/// sampled value outside it is legal for the scenario's rules but most
/// likely a unit slip (`lognormal:44:0.3` for a pad of 44 MN/m).
pub fn plausible_range(key: &str) -> Option<(f64, f64, &'static str)> {
    // Longer suffixes first: `_n_per_m3` before `_n_per_m`.
    const RANGES: [(&str, f64, f64, &str); 10] = [
        ("_n_per_m3", 1e5, 1e11, "a foundation modulus (N/m³)"),
        ("_n_s_per_m", 10.0, 1e8, "a damping (N·s/m)"),
        ("_n_per_m", 1e4, 1e11, "a stiffness (N/m)"),
        ("_kg_per_m3", 100.0, 2e4, "a density (kg/m³)"),
        ("_kg_per_m", 5.0, 300.0, "a mass per length (kg/m)"),
        ("_kg_m2", 1.0, 1e8, "an inertia (kg·m²)"),
        ("_kg", 0.1, 1e6, "a mass (kg)"),
        ("_pa", 1e5, 1e12, "a modulus (Pa)"),
        ("_kmh", 0.5, 600.0, "a speed (km/h)"),
        ("_n", 100.0, 1e7, "a force (N)"),
    ];
    RANGES
        .iter()
        .find(|(suffix, ..)| key.ends_with(suffix))
        .map(|&(_, lo, hi, what)| (lo, hi, what))
}

/// The warnings of a study's samples over its realisations: a coefficient
/// of variation above 1 (a normal then draws negative values one time in
/// six, a log-normal's draws are dominated by a few large ones), and drawn
/// values outside [`plausible_range`].
pub fn sample_warnings(samples: &[Sample], values: &[Vec<f64>]) -> Vec<String> {
    let mut w = Vec::new();
    for (j, s) in samples.iter().enumerate() {
        let (mean, sd) = s.dist.moments();
        let cov = sd / mean.abs();
        if cov > 1.0 {
            w.push(format!(
                "--sample {}: coefficient of variation {cov:.3} above 1 (mean {mean:.4e}, sd {sd:.4e})",
                s.key
            ));
        }
        let Some((lo, hi, what)) = plausible_range(&s.key) else {
            continue;
        };
        let drawn: Vec<f64> = values.iter().filter_map(|v| v.get(j).copied()).collect();
        let outside = drawn.iter().filter(|v| !(lo..=hi).contains(*v)).count();
        if outside > 0 {
            let (a, b) = drawn
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            w.push(format!(
                "--sample {}: {outside} of {} draws lie outside {lo:e}–{hi:e}, the plausible range of {what} (drawn {a:.4e} to {b:.4e}): a unit slip?",
                s.key,
                drawn.len()
            ));
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_errors() {
        let s = Sample::parse("pad.stiffness_n_per_m=lognormal:1.2e8:0.2").unwrap();
        assert_eq!(s.key, "pad.stiffness_n_per_m");
        assert_eq!(
            s.dist,
            Distribution::LogNormal {
                mean: 1.2e8,
                cov: 0.2
            }
        );
        for bad in [
            "x",
            "=normal:1:2",
            "k=normal:1",
            "k=normal:1:0",
            "k=lognormal:-1:0.1",
            "k=uniform:2:1",
            "k=gamma:1:2",
            "k=normal:a:1",
        ] {
            let e = Sample::parse(bad).unwrap_err().to_string();
            assert!(e.contains("--sample") && e.contains(bad), "{e}");
        }
    }

    /// Quantiles against closed forms: the normal median and its 97.5 %
    /// point (1.959964 sd), the log-normal median `mean/√(1+cov²)`, the
    /// uniform midpoint.
    #[test]
    fn quantiles() {
        let n = Distribution::Normal { mean: 3.0, sd: 2.0 };
        assert!((n.quantile(0.5) - 3.0).abs() < 1e-12);
        assert!((n.quantile(0.975) - (3.0 + 2.0 * 1.959_963_984_540_054)).abs() < 1e-8);
        let l = Distribution::LogNormal {
            mean: 10.0,
            cov: 0.5,
        };
        assert!((l.quantile(0.5) - 10.0 / 1.25f64.sqrt()).abs() < 1e-9);
        let u = Distribution::Uniform { lo: 1.0, hi: 3.0 };
        assert_eq!(u.quantile(0.25), 1.5);
        assert!(open_unit(0) > 0.0 && open_unit(u64::MAX) < 1.0);
    }

    /// Sample moments of 20 000 log-normal draws from evenly spread `u`
    /// approach the stated mean and standard deviation.
    #[test]
    fn lognormal_moments() {
        let d = Distribution::LogNormal {
            mean: 5.0,
            cov: 0.3,
        };
        let n = 20_000;
        let x: Vec<f64> = (0..n)
            .map(|i| d.quantile((i as f64 + 0.5) / n as f64))
            .collect();
        let m = x.iter().sum::<f64>() / n as f64;
        let sd = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt();
        assert!((m - 5.0).abs() / 5.0 < 1e-3, "{m}");
        assert!((sd - 1.5).abs() / 1.5 < 1e-2, "{sd}");
        let y: Vec<f64> = x.iter().map(|v| 2.0 * v + 1.0).collect();
        assert!((correlation(&x, &y) - 1.0).abs() < 1e-12);
    }
}
