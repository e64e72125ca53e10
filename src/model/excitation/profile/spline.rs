//! A sampled profile as a cubic B-spline: its coefficients (periodic or
//! not) and its value and slope anywhere on the line.

use super::*;

/// The rail excitation of a sampled profile: the cubic B-spline through the
/// samples (zero outside the sampled stretch).
///
/// **Why cubic.** A wheel rolling over a *linearly* interpolated profile
/// meets a slope discontinuity at every sample: at speed V that is an
/// excitation at `V/Δx` and its harmonics which the profile does not
/// contain. On the FRA class 4 study (Δx = 5 cm, 80 km/h) it put lines of
/// about 45 N rms at 444, 889, 1333 Hz into the contact force. The images of
/// a sampled signal reconstructed with a kernel H sit at `2πm/Δx ± Ω`; a
/// linear kernel (`sinc²`) leaves them at O((ΩΔx)²), the interpolating cubic
/// B-spline (`sinc⁴` with its prefilter; Unser, IEEE Signal Processing
/// Magazine 16(6), 1999) at O((ΩΔx)⁴), far below the roughness itself. The
/// spline passes through every sample and is C², so the wheel's
/// acceleration is continuous.
#[derive(Debug, Clone, PartialEq)]
pub struct SplineProfile {
    start: f64,
    spacing: f64,
    /// B-spline coefficients, one per sample.
    coef: Vec<f64>,
    periodic: bool,
}

/// Pole of the cubic B-spline prefilter, `√3 − 2`.
const SPLINE_POLE: f64 = -0.267_949_192_431_122_7;

impl SplineProfile {
    /// The interpolating spline of `depth` at `start + k·spacing`, with
    /// mirror-symmetric ends.
    pub fn new(start: f64, spacing: f64, depth: &[f64]) -> Self {
        SplineProfile {
            start,
            spacing,
            coef: bspline_coefficients(depth, false),
            periodic: false,
        }
    }

    /// The periodic spline of `depth` sampled over one period of
    /// `depth.len() · spacing` (a wheel's circumference).
    pub fn periodic(spacing: f64, depth: &[f64]) -> Self {
        SplineProfile {
            start: 0.0,
            spacing,
            coef: bspline_coefficients(depth, true),
            periodic: true,
        }
    }

    /// The spline at `x` (m); zero outside an open profile.
    pub fn at(&self, x: f64) -> f64 {
        let n = self.coef.len();
        if n < 2 {
            return 0.0;
        }
        let mut u = (x - self.start) / self.spacing;
        if !u.is_finite() {
            return 0.0;
        }
        if self.periodic {
            u = u.rem_euclid(n as f64);
        } else if u < 0.0 || u > (n - 1) as f64 {
            return 0.0;
        }
        let i = (u.floor() as i64).min(n as i64 - 1);
        let t = u - i as f64;
        let (t2, t3) = (t * t, t * t * t);
        let w = [
            (1.0 - t).powi(3) / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ];
        let idx = |k: i64| -> usize {
            let n = n as i64;
            if self.periodic {
                k.rem_euclid(n) as usize
            } else {
                // Mirror-symmetric extension: c[−1] = c[1], c[n] = c[n−2].
                let m = if k < 0 {
                    -k
                } else if k >= n {
                    2 * (n - 1) - k
                } else {
                    k
                };
                m.clamp(0, n - 1) as usize
            }
        };
        (0..4)
            .map(|j| w[j] * self.coef[idx(i - 1 + j as i64)])
            .sum()
    }
}

impl Excitation for SplineProfile {
    fn irregularity(&self, _wheel: usize, x: f64) -> f64 {
        self.at(x)
    }
}

/// Coefficients `c` of the cubic B-spline that interpolates `s`
/// (`(c[k−1] + 4c[k] + c[k+1])/6 = s[k]`): the recursive prefilter with the
/// pole `z = √3 − 2`, causal then anti-causal, with mirror-symmetric or
/// periodic boundaries.
pub fn bspline_coefficients(s: &[f64], periodic: bool) -> Vec<f64> {
    let n = s.len();
    if n < 2 {
        return s.to_vec();
    }
    let z = SPLINE_POLE;
    let mut c: Vec<f64> = s.iter().map(|v| 6.0 * v).collect();
    // Terms of z^k below 1e-17 do not matter (|z|^30 < 1e-17).
    let horizon = n.min(32);
    if periodic {
        let zn = z.powi(n as i32);
        let mut sum = c[0];
        let mut zk = z;
        for k in 1..horizon {
            sum += zk * c[n - k];
            zk *= z;
        }
        let c0 = sum / (1.0 - zn);
        let mut plus = vec![0.0; n];
        plus[0] = c0;
        for k in 1..n {
            plus[k] = c[k] + z * plus[k - 1];
        }
        let mut sum = plus[n - 1];
        let mut zk = z;
        for k in 0..horizon.min(n - 1) {
            sum += zk * plus[k];
            zk *= z;
        }
        // c−[n−1] = −z/(1 − zⁿ) (c+[n−1] + z c+[0] + z² c+[1] + …).
        let mut minus = vec![0.0; n];
        minus[n - 1] = -z * sum / (1.0 - zn);
        for k in (0..n - 1).rev() {
            minus[k] = z * (minus[k + 1] - plus[k]);
        }
        return minus;
    }
    // Mirror-symmetric causal initialisation: the signal extended as
    // s[0..n−1], s[n−2..1] with period 2n − 2.
    let period = 2 * n - 2;
    let terms = period.min(40);
    let mirror = |k: usize| if k < n { k } else { period - k };
    let mut sum = 0.0;
    let mut zk = 1.0;
    for k in 0..terms {
        sum += zk * c[mirror(k)];
        zk *= z;
    }
    c[0] = if terms == period {
        sum / (1.0 - z.powi(period as i32))
    } else {
        sum
    };
    for k in 1..n {
        c[k] += z * c[k - 1];
    }
    c[n - 1] = z / (z * z - 1.0) * (c[n - 1] + z * c[n - 2]);
    for k in (0..n - 1).rev() {
        c[k] = z * (c[k + 1] - c[k]);
    }
    c
}
