//! Spectra of recorded signals (realfft, over rustfft): Welch power spectral
//! densities with the conventions of `scipy.signal.welch`, a streaming
//! accumulator that computes them while a run goes, one-sided amplitude
//! spectra, one-third-octave band levels and spectral peaks.
//!
//! **Welch, as scipy** (`scipy.signal.welch` 1.17, checked against stored
//! scipy output to 1e-10 in `tests/spectrum.rs`): segments of `nperseg`
//! samples starting every `nperseg − noverlap` samples (default overlap
//! `nperseg/2`), samples that do not fill a last segment dropped; each
//! segment detrended (default: its mean removed), multiplied by the periodic
//! Hann window `w[i] = ½ − ½cos(2πi/nperseg)`, transformed; the squared
//! magnitudes averaged over segments and scaled by `1/(fs Σw²)` (density,
//! units²/Hz) or `1/(Σw)²` (spectrum, units²); one-sided: every bin doubled
//! but DC and, for even `nperseg`, the Nyquist bin. So `∫ PSD df` over
//! 0..fs/2 is the mean square of the detrended signal (Parseval).
//!
//! **Bands**: one-third-octave bands of base ten (IEC 61260-1:2014): exact
//! centres `f_m = 1000 · 10^{n/10}` Hz, edges `f_m 10^{±1/20}`, named by the
//! nominal (preferred) frequencies 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8
//! × 10^k. Band power is the PSD integrated over the band, each bin taken
//! as the rectangle `[f_k − Δf/2, f_k + Δf/2]` and split where a band edge
//! cuts it, so that adjacent bands' powers add up to the total.

use std::f64::consts::PI;

use realfft::RealFftPlanner;
use serde::Serialize;

use crate::error::{Error, Result};

/// Periodic Hann window of length n (as scipy.signal.get_window("hann", n)).
pub fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
        .collect()
}

/// Frequency (Hz) of the largest spectral peak of `signal` sampled at `fs`
/// (Hz), above `min_hz`: mean removed, Hann window, zero-padded to 16× the
/// next power of two, refined by a parabola through the log-magnitudes of the
/// Least-squares amplitude of a sinusoid of frequency `f` (Hz) in the
/// samples `y` at times `t` (s), with a mean fitted too: `√(b_s² + b_c²)` of
/// `y ≈ ȳ + b_s sin 2πft + b_c cos 2πft` (units of `y`).
pub fn sine_amplitude(t: &[f64], y: &[f64], f: f64) -> f64 {
    let w = 2.0 * PI * f;
    let n = t.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        let (s, c) = (w * ti).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += (yi - mean) * s;
        yc += (yi - mean) * c;
    }
    let det = ss * cc - sc * sc;
    let (bs, bc) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
    (bs * bs + bc * bc).sqrt()
}

/// peak bin and its neighbours. Accurate to a small fraction of `fs/len`.
pub fn dominant_frequency(signal: &[f64], fs: f64, min_hz: f64) -> Option<f64> {
    let n = signal.len();
    if n < 8 {
        return None;
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let w = hann(n);
    let nfft = (n.next_power_of_two()) * 16;
    let mut buf = vec![0.0; nfft];
    for i in 0..n {
        buf[i] = (signal[i] - mean) * w[i];
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nfft);
    let mut spec = fft.make_output_vec();
    fft.process(&mut buf, &mut spec).ok()?;
    let df = fs / nfft as f64;
    let k0 = ((min_hz / df).ceil() as usize).max(1);
    let mag: Vec<f64> = spec.iter().map(|c| c.norm()).collect();
    let k = (k0..mag.len() - 1).max_by(|&a, &b| mag[a].total_cmp(&mag[b]))?;
    let (a, b, c) = (mag[k - 1].ln(), mag[k].ln(), mag[k + 1].ln());
    let denom = a - 2.0 * b + c;
    let shift = if denom.abs() > 0.0 {
        0.5 * (a - c) / denom
    } else {
        0.0
    };
    Some((k as f64 + shift) * df)
}

/// What is removed from each segment before the window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Detrend {
    /// Nothing (scipy `detrend=False`).
    None,
    /// The segment's mean (scipy's default, `'constant'`).
    Constant,
    /// The segment's least-squares straight line (`'linear'`).
    Linear,
}

/// Scaling of the averaged periodogram.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scaling {
    /// Power spectral density, units²/Hz (scipy's default, `'density'`).
    Density,
    /// Power spectrum, units² (`'spectrum'`).
    Spectrum,
}

/// Parameters of a Welch estimate (scipy's names and defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WelchParams {
    /// Samples per segment.
    pub nperseg: usize,
    /// Samples shared by consecutive segments; default `nperseg / 2`.
    pub noverlap: Option<usize>,
    /// Detrending of each segment.
    pub detrend: Detrend,
    /// Density or spectrum scaling.
    pub scaling: Scaling,
}

impl WelchParams {
    /// scipy's defaults with `nperseg` samples per segment.
    pub fn new(nperseg: usize) -> Self {
        WelchParams {
            nperseg,
            noverlap: None,
            detrend: Detrend::Constant,
            scaling: Scaling::Density,
        }
    }

    fn overlap(&self) -> usize {
        self.noverlap.unwrap_or(self.nperseg / 2)
    }

    /// Check the parameters (fields named `prefix.<name>`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        if !(2..=1 << 24).contains(&self.nperseg) {
            return Err(Error::invalid(
                format!("{prefix}nperseg"),
                self.nperseg,
                "a segment needs 2 ..= 16777216 samples",
            ));
        }
        if self.overlap() >= self.nperseg {
            return Err(Error::invalid(
                format!("{prefix}noverlap"),
                self.overlap(),
                format!("must be less than nperseg = {}", self.nperseg),
            ));
        }
        Ok(())
    }
}

/// A one-sided spectrum estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Psd {
    /// Bin frequencies (Hz), `k fs / nperseg`.
    pub frequency_hz: Vec<f64>,
    /// Density (units²/Hz) or spectrum (units²) per bin.
    pub psd: Vec<f64>,
    /// Segments averaged.
    pub segments: usize,
    /// The rms of each segment after detrending, before the window (units):
    /// their spread tells a steady state from a transient
    /// ([`Psd::segment_rms_ratio`]).
    pub segment_rms: Vec<f64>,
    /// Sampling rate (Hz).
    pub fs: f64,
    /// The parameters it was computed with.
    pub params: WelchParams,
}

/// A signal whose largest segment rms exceeds its smallest by more than
/// this factor (12 dB) is not a steady state: its PSD is that of a
/// transient (a passage, an impact) averaged with quiet segments. For a
/// stationary Gaussian signal the ratio of two segment rms values of `N`
/// independent samples is `1 ± O(1/√N)`; 4 is out of reach of that even
/// for narrow-band signals and a handful of segments.
pub const NONSTATIONARY_RMS_RATIO: f64 = 4.0;

impl Psd {
    /// The largest segment rms over the smallest (∞ when a segment is
    /// silent, 1 with one segment or none).
    pub fn segment_rms_ratio(&self) -> f64 {
        let (lo, hi) = self
            .segment_rms
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        if self.segment_rms.len() < 2 || hi == 0.0 {
            1.0
        } else if lo == 0.0 {
            f64::INFINITY
        } else {
            hi / lo
        }
    }

    /// Whether the segments look alike ([`NONSTATIONARY_RMS_RATIO`]).
    pub fn stationary(&self) -> bool {
        self.segment_rms_ratio() <= NONSTATIONARY_RMS_RATIO
    }

    /// Bin width (Hz).
    pub fn df(&self) -> f64 {
        self.fs / self.params.nperseg as f64
    }

    /// `∫ PSD df` between `f_lo` and `f_hi` (Hz), bins as rectangles of
    /// width Δf split at the limits (units²; density scaling).
    pub fn power_between(&self, f_lo: f64, f_hi: f64) -> f64 {
        let df = self.df();
        let nyq = self.fs / 2.0;
        if f_hi.partial_cmp(&f_lo) != Some(std::cmp::Ordering::Greater) || self.psd.is_empty() {
            return 0.0;
        }
        // Bins are uniformly spaced: only those that can overlap.
        let n = self.psd.len();
        let k0 = ((f_lo / df).floor() as usize).saturating_sub(1).min(n);
        let k1 = (((f_hi / df).ceil() as usize) + 2).min(n);
        self.frequency_hz[k0..k1]
            .iter()
            .zip(&self.psd[k0..k1])
            .map(|(&f, &p)| {
                let a = (f - df / 2.0).max(0.0);
                let b = (f + df / 2.0).min(nyq);
                let overlap = (b.min(f_hi) - a.max(f_lo)).max(0.0);
                p * overlap
            })
            .sum()
    }
}

/// Welch's estimate of `x` sampled at `fs` (Hz), as `scipy.signal.welch`.
pub fn welch(x: &[f64], fs: f64, params: &WelchParams) -> Result<Psd> {
    let mut acc = WelchAccumulator::new(fs, *params)?;
    for &v in x {
        acc.push(v);
    }
    Ok(acc.finish())
}

/// The one-sided PSD of `x` by Welch with scipy's defaults and `nperseg`
/// samples per segment (shorter signals: one segment of all of it).
/// Returns (frequencies in Hz, PSD in units²/Hz).
pub fn welch_psd(x: &[f64], fs: f64, nperseg: usize) -> (Vec<f64>, Vec<f64>) {
    let n = nperseg.min(x.len()).max(2);
    match welch(x, fs, &WelchParams::new(n)) {
        Ok(p) => (p.frequency_hz, p.psd),
        Err(_) => (Vec::new(), Vec::new()),
    }
}

/// Welch's estimate computed while the samples arrive: each full segment is
/// transformed and added at once, so memory is one segment whatever the
/// length of the record. Identical to [`welch`] on the same samples.
pub struct WelchAccumulator {
    fs: f64,
    params: WelchParams,
    window: Vec<f64>,
    buf: Vec<f64>,
    work: Vec<f64>,
    spec: Vec<realfft::num_complex::Complex<f64>>,
    fft: std::sync::Arc<dyn realfft::RealToComplex<f64>>,
    sum: Vec<f64>,
    segments: usize,
    segment_rms: Vec<f64>,
}

impl std::fmt::Debug for WelchAccumulator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WelchAccumulator")
            .field("fs", &self.fs)
            .field("params", &self.params)
            .field("segments", &self.segments)
            .finish()
    }
}

impl WelchAccumulator {
    /// An accumulator of Welch segments at sampling rate `fs` (Hz).
    pub fn new(fs: f64, params: WelchParams) -> Result<Self> {
        params.validate("")?;
        if !(fs.is_finite() && fs > 0.0) {
            return Err(Error::invalid("fs", fs, "a sampling rate must be positive"));
        }
        let n = params.nperseg;
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let spec = fft.make_output_vec();
        Ok(WelchAccumulator {
            fs,
            params,
            window: hann(n),
            buf: Vec::with_capacity(2 * n),
            work: vec![0.0; n],
            sum: vec![0.0; n / 2 + 1],
            spec,
            fft,
            segments: 0,
            segment_rms: Vec::new(),
        })
    }

    /// Add one sample.
    pub fn push(&mut self, v: f64) {
        self.buf.push(v);
        if self.buf.len() == self.params.nperseg {
            self.segment();
            let step = self.params.nperseg - self.params.overlap();
            self.buf.drain(..step);
        }
    }

    /// Segments complete so far.
    pub fn segments(&self) -> usize {
        self.segments
    }

    fn segment(&mut self) {
        let n = self.params.nperseg;
        let seg = &self.buf[..n];
        match self.params.detrend {
            Detrend::None => self.work.copy_from_slice(seg),
            Detrend::Constant => {
                let m = seg.iter().sum::<f64>() / n as f64;
                for (w, s) in self.work.iter_mut().zip(seg) {
                    *w = s - m;
                }
            }
            Detrend::Linear => {
                // Least squares a + b i over i = 0..n−1.
                let nf = n as f64;
                let im = (nf - 1.0) / 2.0;
                let sm = seg.iter().sum::<f64>() / nf;
                let (mut sxy, mut sxx) = (0.0, 0.0);
                for (i, s) in seg.iter().enumerate() {
                    let di = i as f64 - im;
                    sxy += di * (s - sm);
                    sxx += di * di;
                }
                let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
                for (i, (w, s)) in self.work.iter_mut().zip(seg).enumerate() {
                    *w = s - sm - b * (i as f64 - im);
                }
            }
        }
        let ms = self.work.iter().map(|w| w * w).sum::<f64>() / n as f64;
        for (w, h) in self.work.iter_mut().zip(&self.window) {
            *w *= h;
        }
        // The lengths match the plan by construction.
        if self.fft.process(&mut self.work, &mut self.spec).is_ok() {
            for (s, c) in self.sum.iter_mut().zip(&self.spec) {
                *s += c.norm_sqr();
            }
            self.segments += 1;
            self.segment_rms.push(ms.sqrt());
        }
    }

    /// The estimate (zeros if no segment was complete).
    pub fn finish(self) -> Psd {
        let n = self.params.nperseg;
        let scale = match self.params.scaling {
            Scaling::Density => 1.0 / (self.fs * self.window.iter().map(|w| w * w).sum::<f64>()),
            Scaling::Spectrum => 1.0 / self.window.iter().sum::<f64>().powi(2),
        };
        let nbins = n / 2 + 1;
        let last = if n.is_multiple_of(2) {
            nbins - 1
        } else {
            nbins
        };
        let psd = self
            .sum
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let one_sided = if k > 0 && k < last { 2.0 } else { 1.0 };
                one_sided * s * scale / self.segments.max(1) as f64
            })
            .collect();
        Psd {
            frequency_hz: (0..nbins).map(|k| k as f64 * self.fs / n as f64).collect(),
            psd,
            segments: self.segments,
            segment_rms: self.segment_rms,
            fs: self.fs,
            params: self.params,
        }
    }
}

/// One-sided amplitude spectrum of `x` sampled at `fs`: mean removed, the
/// whole record under a periodic Hann window, `A_k = 2|X_k|/Σw` (k > 0) so
/// that a sinusoid of amplitude A centred on a bin reads A there.
/// Returns (frequencies in Hz, amplitudes in units).
pub fn amplitude_spectrum(x: &[f64], fs: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    if n < 2 {
        return (Vec::new(), Vec::new());
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let w = hann(n);
    let sw: f64 = w.iter().sum();
    let mut buf: Vec<f64> = x.iter().zip(&w).map(|(v, h)| (v - mean) * h).collect();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut spec = fft.make_output_vec();
    if fft.process(&mut buf, &mut spec).is_err() {
        return (Vec::new(), Vec::new());
    }
    let freqs = (0..spec.len()).map(|k| k as f64 * fs / n as f64).collect();
    let amp = spec
        .iter()
        .enumerate()
        .map(|(k, c)| {
            if k == 0 {
                c.norm() / sw
            } else {
                2.0 * c.norm() / sw
            }
        })
        .collect();
    (freqs, amp)
}

/// One one-third-octave band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Band {
    /// Nominal centre frequency (Hz), e.g. 31.5.
    pub nominal_hz: f64,
    /// Exact centre `1000 · 10^{n/10}` (Hz).
    pub centre_hz: f64,
    /// Lower band edge (Hz).
    pub lower_hz: f64,
    /// Upper band edge (Hz).
    pub upper_hz: f64,
    /// PSD integrated over the band (units²).
    pub power: f64,
    /// `10 log10(power / reference²)` (dB).
    pub level_db: f64,
}

/// Nominal (preferred) frequencies of a decade of one-third-octave bands.
const NOMINAL: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];

/// Band `n` (centre `1000 · 10^{n/10}` Hz): (nominal, centre, lower, upper).
pub fn third_octave(n: i32) -> (f64, f64, f64, f64) {
    let centre = 1000.0 * 10f64.powf(n as f64 / 10.0);
    let decade = (n + 30).div_euclid(10) - 3;
    let nominal = NOMINAL[(n + 30).rem_euclid(10) as usize] * 10f64.powi(decade + 3);
    (
        nominal,
        centre,
        centre * 10f64.powf(-0.05),
        centre * 10f64.powf(0.05),
    )
}

/// The one-third-octave bands whose centres lie in `[f_min, f_max]` (Hz),
/// with the power of `psd` in each and its level re `reference`.
pub fn third_octave_bands(psd: &Psd, f_min: f64, f_max: f64, reference: f64) -> Vec<Band> {
    if !(f_min > 0.0 && f_max >= f_min) {
        return Vec::new();
    }
    let n0 = (10.0 * (f_min / 1000.0).log10()).ceil() as i32;
    let n1 = (10.0 * (f_max / 1000.0).log10()).floor() as i32;
    (n0..=n1)
        .map(|n| {
            let (nominal, centre, lo, hi) = third_octave(n);
            let power = psd.power_between(lo, hi);
            Band {
                nominal_hz: nominal,
                centre_hz: centre,
                lower_hz: lo,
                upper_hz: hi,
                power,
                level_db: 10.0 * (power / (reference * reference)).log10(),
            }
        })
        .collect()
}

/// Local maxima of `values` with their prominence in dB (`10 log10` of the
/// values), the definition of `scipy.signal.peak_prominences`: the peak's
/// height above the higher of the two lowest points between it and the
/// nearest higher value on either side (or the end). Only indices in
/// `range` are candidates; peaks are returned by index.
pub fn peaks_db(
    values: &[f64],
    range: std::ops::Range<usize>,
    min_prominence_db: f64,
) -> Vec<(usize, f64)> {
    let db: Vec<f64> = values
        .iter()
        .map(|v| 10.0 * v.max(1e-300).log10())
        .collect();
    let n = db.len();
    let (lo, hi) = (range.start.max(1), range.end.min(n.saturating_sub(1)));
    (lo..hi)
        .filter(|&k| db[k] > db[k - 1] && db[k] >= db[k + 1])
        .filter_map(|k| {
            let base = |it: &mut dyn Iterator<Item = usize>| {
                let mut m = db[k];
                for i in it {
                    if db[i] > db[k] {
                        break;
                    }
                    m = m.min(db[i]);
                }
                m
            };
            let left = base(&mut (0..k).rev());
            let right = base(&mut (k + 1..n));
            let prom = db[k] - left.max(right);
            (prom >= min_prominence_db).then_some((k, prom))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Segments alike (white noise) are a steady state; a burst in one
    /// segment of ten is not, and a silent segment gives an infinite ratio.
    #[test]
    fn a_burst_is_not_a_steady_state() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let noise: Vec<f64> = (0..20_480).map(|_| rng.random::<f64>() - 0.5).collect();
        let p = welch(&noise, 1000.0, &WelchParams::new(2048)).unwrap();
        assert_eq!(p.segment_rms.len(), 19);
        assert!(
            p.stationary() && p.segment_rms_ratio() < 1.2,
            "{}",
            p.segment_rms_ratio()
        );
        let burst: Vec<f64> = noise
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if (10_000..11_000).contains(&i) {
                    100.0 * v
                } else {
                    0.01 * v
                }
            })
            .collect();
        let p = welch(&burst, 1000.0, &WelchParams::new(2048)).unwrap();
        assert!(!p.stationary() && p.segment_rms_ratio() > 100.0);
        let mut quiet = noise.clone();
        quiet[..4096].iter_mut().for_each(|v| *v = 0.0);
        let p = welch(&quiet, 1000.0, &WelchParams::new(2048)).unwrap();
        assert_eq!(p.segment_rms_ratio(), f64::INFINITY);
        assert!(!p.stationary());
    }

    #[test]
    fn dominant_frequency_of_a_sinusoid() {
        let fs = 10000.0;
        let f = 52.03;
        let s: Vec<f64> = (0..2000)
            .map(|i| 3.0 + (2.0 * PI * f * i as f64 / fs).sin())
            .collect();
        let est = dominant_frequency(&s, fs, 1.0).unwrap();
        // 2000 samples: bin width 5 Hz; interpolation gets well inside it.
        assert!((est / f - 1.0).abs() < 2e-3, "{est}");
    }

    #[test]
    fn welch_integrates_to_the_variance() {
        // Parseval: ∫ PSD df = mean square of a zero-mean sinusoid = A²/2.
        let fs = 1000.0;
        let a = 2.0;
        let s: Vec<f64> = (0..20000)
            .map(|i| a * (2.0 * PI * 62.5 * i as f64 / fs).sin())
            .collect();
        let (f, p) = welch_psd(&s, fs, 256);
        let df = f[1] - f[0];
        let power: f64 = p.iter().sum::<f64>() * df;
        assert!((power / (a * a / 2.0) - 1.0).abs() < 1e-3, "{power}");
        // The peak sits in the bin of 62.5 Hz (bin width 3.90625 Hz, exact bin 16).
        let k = (0..p.len()).max_by(|&i, &j| p[i].total_cmp(&p[j])).unwrap();
        assert_eq!(k, 16);
    }

    #[test]
    fn band_centres_and_names() {
        let (nom, c, lo, hi) = third_octave(0);
        assert_eq!((nom, c), (1000.0, 1000.0));
        assert!((lo - 891.25).abs() < 0.01 && (hi - 1122.02).abs() < 0.01);
        assert_eq!(third_octave(-15).0, 31.5);
        assert!((third_octave(-15).1 - 31.62).abs() < 0.01);
        assert_eq!(third_octave(-13).0, 50.0);
        assert_eq!(third_octave(3).0, 2000.0);
        assert_eq!(third_octave(-30).0, 1.0);
        assert_eq!(third_octave(-29).0, 1.25);
    }

    #[test]
    fn peaks_are_found_by_prominence() {
        // Two peaks of 20 dB and 3 dB on a flat floor.
        let mut v = vec![1.0; 100];
        v[30] = 100.0;
        v[60] = 2.0;
        let p = peaks_db(&v, 0..100, 6.0);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].0, 30);
        assert!((p[0].1 - 20.0).abs() < 1e-9);
    }
}
