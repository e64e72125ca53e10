//! Sampled rail and wheel profiles: the excitation of measured and
//! generated (random) profiles, and their generation from a spectrum.
//!
//! **Generation.** A zero-mean Gaussian profile with the one-sided PSD `S(Ω)`
//! (m²/(rad/m), see [`super::roughness`]) over a wavelength band, as a sum of
//! cosines `z(x) = Σ_k A_k cos(Ω_k x + φ_k)`, `A_k = sqrt(2 S(Ω_k) ΔΩ_k)`,
//! phases uniform in [0, 2π) (Shinozuka & Jan 1972), so that
//! `E[z²] = Σ S ΔΩ → ∫ S dΩ`:
//!
//! * [`Method::Fft`]: the Ω_k on the grid of the inverse FFT
//!   (`Ω_k = 2πk/(N Δx)`), evaluated by one inverse real FFT (realfft) of
//!   size `N` ≥ the profile length: O(N log N); the profile repeats after
//!   `N Δx`, which covers the requested length.
//! * [`Method::Cosines`]: `K` frequencies at random positions (uniform in Ω)
//!   within log-spaced bins over the band (no repetition at all), summed
//!   directly point by point: O(K N).
//!
//! With `random_amplitudes` the cosine pairs get independent Gaussian
//! amplitudes (`a_k, b_k ~ N(0, S ΔΩ)`), and every sample is exactly
//! Gaussian; with random phases only, it is Gaussian as K grows.
//! Reproducible: one ChaCha8 stream per (seed, stream index), the same
//! bytes on every machine and thread count.

use std::f64::consts::PI;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use super::roughness::Spectrum;
use super::Excitation;
use crate::error::{Error, Result};
use crate::model::rules::{num, MAX_POSITION_M};

mod spline;
pub use spline::{bspline_coefficients, SplineProfile};

/// Largest number of samples of one generated or measured profile.
pub const MAX_PROFILE_SAMPLES: usize = 20_000_000;

/// Irregularity samples `depth[k]` at `start + k·spacing` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledProfile {
    /// Position of the first sample (m).
    pub start: f64,
    /// Sample spacing (m).
    pub spacing: f64,
    /// Irregularity at each sample (m, positive down into the rail).
    pub depth: Vec<f64>,
}

impl SampledProfile {
    /// The excitation: the interpolating cubic spline of the samples.
    pub fn excitation(&self) -> SplineProfile {
        SplineProfile::new(self.start, self.spacing, &self.depth)
    }
}

impl SampledProfile {
    /// Position (m) of the last sample.
    pub fn end(&self) -> f64 {
        self.start + self.spacing * (self.depth.len().max(1) - 1) as f64
    }

    /// The samples' rms about zero (m).
    pub fn rms(&self) -> f64 {
        (self.depth.iter().map(|z| z * z).sum::<f64>() / self.depth.len().max(1) as f64).sqrt()
    }

    /// A moving average over `length_m` (centred): the wheel does not follow
    /// wavelengths shorter than its contact patch. Its transfer function is
    /// `sin(Ω l/2)/(Ω l/2)`, the one-dimensional averaging filter of a
    /// contact of length l (cf. Remington 1987; Thompson, *Railway Noise and
    /// Vibration*, 2009, Sec. 5.6, where the 2-D patch filter falls faster).
    pub fn contact_filtered(&self, length_m: f64) -> SampledProfile {
        let half = (length_m / self.spacing / 2.0).round() as usize;
        if half == 0 || self.depth.is_empty() {
            return self.clone();
        }
        let n = self.depth.len();
        let mut prefix = vec![0.0; n + 1];
        for i in 0..n {
            prefix[i + 1] = prefix[i] + self.depth[i];
        }
        let depth = (0..n)
            .map(|i| {
                let a = i.saturating_sub(half);
                let b = (i + half + 1).min(n);
                (prefix[b] - prefix[a]) / (b - a) as f64
            })
            .collect();
        SampledProfile {
            start: self.start,
            spacing: self.spacing,
            depth,
        }
    }
}

/// How a random profile is generated.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Inverse FFT on its frequency grid.
    #[default]
    Fft,
    /// Direct sum of cosines at random log-spaced wavenumbers.
    Cosines,
}

/// What to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct Generation {
    /// The roughness spectrum.
    pub spectrum: Spectrum,
    /// Wavelength band kept (m).
    pub min_wavelength_m: f64,
    /// Longest wavelength generated (m).
    pub max_wavelength_m: f64,
    /// Sample spacing Δx (m).
    pub spacing_m: f64,
    /// Length covered (m), from `start_m`.
    pub length_m: f64,
    /// Start of the profile along the track (m).
    pub start_m: f64,
    /// Random seed.
    pub seed: u64,
    /// Stream index within the seed (excitation index, wheel …).
    pub stream: u64,
    /// How the profile is synthesised.
    pub method: Method,
    /// Number of cosines of [`Method::Cosines`].
    pub cosines: usize,
    /// Draw random amplitudes (Rayleigh) as well as random phases.
    pub random_amplitudes: bool,
}

impl Generation {
    /// A profile of `spectrum` kept between the wavelengths `band` (m),
    /// `length_m` long from x = 0 at a spacing `spacing_m` (m), from `seed`
    /// (stream 0): by the inverse FFT with random phases; set `method`,
    /// `cosines` and `random_amplitudes` for the other forms.
    pub fn new(
        spectrum: Spectrum,
        band: (f64, f64),
        length_m: f64,
        spacing_m: f64,
        seed: u64,
    ) -> Self {
        Generation {
            spectrum,
            min_wavelength_m: band.0,
            max_wavelength_m: band.1,
            spacing_m,
            length_m,
            start_m: 0.0,
            seed,
            stream: 0,
            method: Method::Fft,
            cosines: 1000,
            random_amplitudes: false,
        }
    }

    /// Check the values (fields named `prefix.<name>`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| format!("{prefix}.{n}");
        use crate::model::rules::note;
        note(&f("spacing_m"), || {
            "> 0, <= half the shortest wavelength (Nyquist)".into()
        });
        note(&f("band_m"), || {
            "[shortest, longest] wavelength, 0 < shortest < longest".into()
        });
        note(&f("start_m"), || "finite".into());
        note(&f("length_m"), || {
            format!("> 0, at most {MAX_PROFILE_SAMPLES} samples of spacing_m")
        });
        note(&f("method"), || "\"fft\" or \"cosines\"".into());
        note(&f("seed"), || "integer 0..=2^64 - 1".into());
        // The band first: the default spacing is derived from it.
        if !(self.min_wavelength_m.is_finite()
            && self.max_wavelength_m.is_finite()
            && self.min_wavelength_m > 0.0
            && self.max_wavelength_m > self.min_wavelength_m)
        {
            return Err(Error::invalid(
                f("band_m"),
                format!("[{:?}, {:?}]", self.min_wavelength_m, self.max_wavelength_m),
                "needs 0 < shortest < longest wavelength",
            ));
        }
        if !(self.spacing_m.is_finite() && self.spacing_m > 0.0) {
            return Err(Error::invalid(
                f("spacing_m"),
                self.spacing_m,
                "must be positive",
            ));
        }
        if self.min_wavelength_m < 2.0 * self.spacing_m {
            return Err(Error::invalid(
                f("spacing_m"),
                self.spacing_m,
                format!(
                    "must be at most half the shortest wavelength kept ({} m) (Nyquist)",
                    self.min_wavelength_m
                ),
            ));
        }
        if !(self.start_m.is_finite() && self.start_m.abs() <= MAX_POSITION_M) {
            return Err(Error::invalid(
                f("start_m"),
                self.start_m,
                format!(
                    "must be a position on the line within ±{MAX_POSITION_M:e} m \
                     (beyond it a double cannot resolve the sample spacing)"
                ),
            ));
        }
        if !(self.length_m.is_finite() && self.length_m > 0.0 && self.length_m <= MAX_POSITION_M) {
            return Err(Error::invalid(
                f("length_m"),
                self.length_m,
                format!("must be positive and at most {MAX_POSITION_M:e} m"),
            ));
        }
        let n = self.length_m / self.spacing_m;
        if n > MAX_PROFILE_SAMPLES as f64 {
            return Err(Error::Capacity {
                what: if prefix.starts_with('-') {
                    "the profile".to_string()
                } else {
                    format!("the profile of {prefix}")
                },
                requested: format!("{n:.0} samples"),
                limit: MAX_PROFILE_SAMPLES.to_string(),
                hint: "; use a coarser spacing_m or a shorter run".into(),
            });
        }
        note(&f("cosines"), || {
            "integer in 1..=100000 (method = \"cosines\")".into()
        });
        if self.method == Method::Cosines && !(1..=100_000).contains(&self.cosines) {
            return Err(Error::invalid(
                f("cosines"),
                self.cosines,
                "must be in 1..=100000",
            ));
        }
        if self.method == Method::Fft && self.fft_components_in_band() == 0 {
            // The inverse FFT holds the wavelengths N Δx / k only: none in
            // the band would give an identically zero profile beside a
            // non-zero target rms.
            return Err(Error::invalid(
                f("length_m"),
                self.length_m,
                format!(
                    "is too short for the band [{}, {}] m: the profile's longest wavelength \
                     is {} m ({} samples of {} m on the FFT grid), so no wavelength of the band \
                     fits; lengthen the profile to at least the band's shortest wavelength or \
                     widen the band",
                    num(self.min_wavelength_m),
                    num(self.max_wavelength_m),
                    num(self.fft_grid_length_m()),
                    fast_size(self.samples().max(16)),
                    num(self.spacing_m)
                ),
            ));
        }
        Ok(())
    }

    /// Samples of the profile: `ceil(length / spacing) + 1`.
    pub fn samples(&self) -> usize {
        (self.length_m / self.spacing_m).ceil() as usize + 1
    }

    /// Length of the inverse FFT's grid `N Δx` (m), at least the profile's:
    /// its longest wavelength.
    pub fn fft_grid_length_m(&self) -> f64 {
        fast_size(self.samples().max(16)) as f64 * self.spacing_m
    }

    /// Components of the FFT method inside the band: the `k` of
    /// `1 ≤ k < N/2` whose wavelength `N Δx / k` lies in
    /// `[min_wavelength_m, max_wavelength_m]`.
    pub fn fft_components_in_band(&self) -> usize {
        let nfft = fast_size(self.samples().max(16));
        let d_omega = 2.0 * PI / (nfft as f64 * self.spacing_m);
        (1..nfft / 2)
            .filter(|&k| self.in_band(k as f64 * d_omega))
            .count()
    }

    /// What the outputs should say about this generation: a band reaching
    /// beyond the profile's longest wavelength (its rms then falls short of
    /// the target).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.longest_wavelength_exceeds_grid() {
            let grid = self.fft_grid_length_m();
            let kept = self.spectrum.variance(self.min_wavelength_m, grid);
            let all = self
                .spectrum
                .variance(self.min_wavelength_m, self.max_wavelength_m);
            w.push(format!(
                "the band reaches {} m but the profile holds wavelengths up to {} m only: \
                 its rms can reach {:.1} % of the target sqrt(∫S) over the band; \
                 lengthen the profile (length_m) or shorten the band",
                num(self.max_wavelength_m),
                num(grid),
                100.0 * (kept / all).sqrt()
            ));
        }
        w
    }

    /// Whether the band reaches beyond the FFT grid's longest wavelength:
    /// the target `∫ S dΩ` over the band then counts wavelengths that the
    /// profile cannot hold, and its rms falls short of the target.
    pub fn longest_wavelength_exceeds_grid(&self) -> bool {
        self.method == Method::Fft && self.max_wavelength_m > self.fft_grid_length_m()
    }

    fn rng(&self) -> ChaCha8Rng {
        let mut r = ChaCha8Rng::seed_from_u64(self.seed);
        r.set_stream(self.stream);
        r
    }

    /// Generate the profile (after [`Generation::validate`]).
    pub fn generate(&self) -> SampledProfile {
        let n = self.samples();
        let depth = match self.method {
            Method::Fft => self.by_fft(n),
            Method::Cosines => self.by_cosines(n),
        };
        SampledProfile {
            start: self.start_m,
            spacing: self.spacing_m,
            depth,
        }
    }

    fn in_band(&self, omega: f64) -> bool {
        let lam = 2.0 * PI / omega;
        lam >= self.min_wavelength_m && lam <= self.max_wavelength_m
    }

    fn by_fft(&self, n: usize) -> Vec<f64> {
        let nfft = fast_size(n.max(16));
        let dx = self.spacing_m;
        let d_omega = 2.0 * PI / (nfft as f64 * dx);
        let mut rng = self.rng();
        let mut planner = RealFftPlanner::<f64>::new();
        let c2r = planner.plan_fft_inverse(nfft);
        let mut spec = c2r.make_input_vec();
        // realfft's inverse is unnormalised: x_j = Σ_k X_k e^{+2πijk/N} over
        // the full Hermitian spectrum, so X_k = (a − i·(−b))/2 gives
        // x_j = Σ (a_k cos θ − b_k sin θ) = Σ A_k cos(θ + φ_k).
        for (k, c) in spec.iter_mut().enumerate().take(nfft / 2).skip(1) {
            let omega = k as f64 * d_omega;
            let (a, b) = self.coefficients(&mut rng, omega, d_omega);
            if self.in_band(omega) {
                *c = realfft::num_complex::Complex::new(a / 2.0, b / 2.0);
            }
        }
        let mut out = c2r.make_output_vec();
        // Sizes match by construction: the plan's own buffers.
        let _ = c2r.process(&mut spec, &mut out);
        out.truncate(n);
        out
    }

    /// The cosine pair `a cos θ − b sin θ` of one component (drawn for every
    /// grid point, in or out of the band, so that a band change keeps the
    /// other components).
    fn coefficients(&self, rng: &mut ChaCha8Rng, omega: f64, d_omega: f64) -> (f64, f64) {
        let var = self.spectrum.psd(omega) * d_omega;
        if self.random_amplitudes {
            let a: f64 = rng.sample(StandardNormal);
            let b: f64 = rng.sample(StandardNormal);
            (a * var.sqrt(), b * var.sqrt())
        } else {
            let phi = 2.0 * PI * rng.random::<f64>();
            let amp = (2.0 * var).sqrt();
            (amp * phi.cos(), amp * phi.sin())
        }
    }

    fn by_cosines(&self, n: usize) -> Vec<f64> {
        let k = self.cosines;
        let (lo, hi) = (
            (2.0 * PI / self.max_wavelength_m).ln(),
            (2.0 * PI / self.min_wavelength_m).ln(),
        );
        let mut rng = self.rng();
        let mut z = vec![0.0; n];
        let dx = self.spacing_m;
        for b in 0..k {
            let (e0, e1) = (
                (lo + (hi - lo) * b as f64 / k as f64).exp(),
                (lo + (hi - lo) * (b + 1) as f64 / k as f64).exp(),
            );
            // Uniform in Ω within the bin, so that E[S(Ω_k) ΔΩ_k] is the
            // bin's share of ∫ S dΩ.
            let u: f64 = rng.random();
            let omega = e0 + u * (e1 - e0);
            let (a, bb) = self.coefficients(&mut rng, omega, e1 - e0);
            // a cos(Ω x) − b sin(Ω x) by rotation; renormalised every 1024.
            let (sd, cd) = (omega * dx).sin_cos();
            let (s0, c0) = (omega * self.start_m).sin_cos();
            let (mut s, mut c) = (s0, c0);
            for (i, zi) in z.iter_mut().enumerate() {
                *zi += a * c - bb * s;
                let (s1, c1) = (s * cd + c * sd, c * cd - s * sd);
                s = s1;
                c = c1;
                if i % 1024 == 1023 {
                    let (se, ce) = (omega * (self.start_m + (i + 1) as f64 * dx)).sin_cos();
                    s = se;
                    c = ce;
                }
            }
        }
        z
    }
}

/// A fast FFT size ≥ n: the next power of two if it is within 25 % of n,
/// else the smallest even 2^a 3^b 5^c (both fast for rustfft; powers of two
/// fastest).
pub fn fast_size(n: usize) -> usize {
    let p2 = n.next_power_of_two();
    if (p2 as f64) <= 1.25 * n as f64 {
        return p2;
    }
    let mut m = n + (n % 2);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 2;
    }
}

/// A measured profile: points `(x_m, z_m)`, resampled to `spacing_m` by
/// linear interpolation; `z` in the model's convention (positive = the
/// running surface is lower).
pub fn resample(points: &[(f64, f64)], spacing_m: f64, origin: &str) -> Result<SampledProfile> {
    let err = |m: String| Error::Parse {
        origin: origin.into(),
        message: m,
    };
    if points.len() < 2 {
        return Err(err("a profile needs at least 2 points".into()));
    }
    if points
        .windows(2)
        .any(|w| w[1].0 <= w[0].0 || w[1].0.is_nan())
    {
        return Err(err("x_m must increase strictly from row to row".into()));
    }
    if points.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
        return Err(err("every value must be a finite number".into()));
    }
    let (x0, x1) = (points[0].0, points[points.len() - 1].0);
    let n = ((x1 - x0) / spacing_m).floor() as usize + 1;
    if n > MAX_PROFILE_SAMPLES {
        return Err(err(format!(
            "{n} samples at {spacing_m} m spacing: too many"
        )));
    }
    let mut depth = Vec::with_capacity(n);
    let mut k = 0;
    for i in 0..n {
        let x = x0 + i as f64 * spacing_m;
        while k + 2 < points.len() && points[k + 1].0 < x {
            k += 1;
        }
        let (a, b) = (points[k], points[k + 1]);
        let f = ((x - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
        depth.push(a.1 + f * (b.1 - a.1));
    }
    Ok(SampledProfile {
        start: x0,
        spacing: spacing_m,
        depth,
    })
}

/// Parse a measured profile from CSV text with the header `x_m, z_m` (z
/// positive = the running surface lower, as Eq. (5)'s w_d) or
/// `x_m, height_m` (positive up; stored negated).
pub fn parse_profile(text: &str, origin: &str) -> Result<Vec<(f64, f64)>> {
    let (mut rdr, err) = super::csv_input(text, origin);
    let h = rdr.headers().map_err(|e| err(e.to_string()))?.clone();
    let sign =
        match (h.get(0), h.get(1)) {
            (Some("x_m"), Some("z_m")) => 1.0,
            (Some("x_m"), Some("height_m")) => -1.0,
            _ => return Err(err(
                "the header must be `x_m, z_m` (z positive down) or `x_m, height_m` (positive up)"
                    .into(),
            )),
        };
    let pts = super::two_column_rows(&mut rdr, &err, MAX_PROFILE_SAMPLES)?;
    Ok(pts.into_iter().map(|(x, z)| (x, sign * z)).collect())
}

/// Wheel roughness: a profile around the wheel's circumference, periodic;
/// wheel j meets its sample 0 at rail position `start[j]` (its position at
/// t = 0), and one revolution later again.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelProfile {
    /// 0-based wheels carrying a profile, with their rail position at the
    /// profile's sample 0 and its periodic spline.
    pub wheels: Vec<(usize, f64, SplineProfile)>,
    /// Wheel circumference 2πR (m): the profile repeats at this distance.
    pub circumference: f64,
}

impl WheelProfile {
    /// The wheel profiles of `(wheel, start, samples)`, each sampled at
    /// `spacing` over one circumference.
    pub fn new(wheels: Vec<(usize, f64, Vec<f64>)>, spacing: f64, circumference: f64) -> Self {
        WheelProfile {
            wheels: wheels
                .into_iter()
                .map(|(j, start, z)| (j, start, SplineProfile::periodic(spacing, &z)))
                .collect(),
            circumference,
        }
    }
}

impl Excitation for WheelProfile {
    fn irregularity(&self, wheel: usize, x: f64) -> f64 {
        let Some((_, start, spline)) = self.wheels.iter().find(|w| w.0 == wheel) else {
            return 0.0;
        };
        spline.at((x - start).rem_euclid(self.circumference))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spline_passes_through_the_samples_and_is_zero_outside() {
        let depth = [0.0, 1.0, 3.0, -2.0, 0.5, 4.0];
        let p = SplineProfile::new(1.0, 0.5, &depth);
        for (k, z) in depth.iter().enumerate() {
            assert!((p.at(1.0 + 0.5 * k as f64) - z).abs() < 1e-12, "node {k}");
        }
        assert_eq!(p.at(0.99), 0.0);
        assert_eq!(p.at(3.51), 0.0);
        assert_eq!(p.at(f64::NAN), 0.0);
        let w = SplineProfile::periodic(0.25, &depth);
        for (k, z) in depth.iter().enumerate() {
            assert!(
                (w.at(0.25 * k as f64) - z).abs() < 1e-12,
                "periodic node {k}"
            );
            assert!(
                (w.at(1.5 + 0.25 * k as f64) - z).abs() < 1e-12,
                "one period on"
            );
        }
        // Continuous across the period: just below 1.5 m and just above 0.
        assert!((w.at(1.5 - 1e-9) - w.at(1e-9)).abs() < 1e-6);
    }

    #[test]
    fn the_spline_is_far_more_accurate_than_linear_between_samples() {
        // A sine of wavelength 1 m at Δx = 5 cm: at the midpoints linear
        // interpolation errs by A(1 − cos(πΔx/λ)) = 1.2e-2 A, the cubic
        // spline by O((ΩΔx)⁴).
        let (dx, lambda) = (0.05, 1.0);
        let depth: Vec<f64> = (0..400)
            .map(|k| (2.0 * PI * k as f64 * dx / lambda).sin())
            .collect();
        let p = SplineProfile::new(0.0, dx, &depth);
        let mut worst: f64 = 0.0;
        for k in 50..350 {
            let x = (k as f64 + 0.5) * dx;
            worst = worst.max((p.at(x) - (2.0 * PI * x / lambda).sin()).abs());
        }
        let linear = 1.0 - (PI * dx / lambda).cos();
        assert!(
            worst < 1e-2 * linear,
            "spline {worst:.2e} vs linear {linear:.2e}"
        );
    }
}
