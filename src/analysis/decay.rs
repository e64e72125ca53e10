//! The vertical track decay rate (TDR) of EN 15461 per one-third-octave
//! band, from the model's transfer receptances along the rail.
//!
//! EN 15461 excites the rail head at mid-span and measures the transfer
//! accelerance `A(x_n)` at points `x_n` along the rail (29 points, from 0 to
//! 66 sleeper spans, dense near the excitation). The decay rate of a band
//! is
//!
//! ```text
//! DR = 10 lg(e²)/2 / Σₙ (|A(xₙ)|² / |A(x₀)|²) Δxₙ   (dB/m)
//!    = 4.343 / Σₙ (|A(xₙ)|² / |A(x₀)|²) Δxₙ
//! ```
//!
//! which is exact for one wave decaying as `e^{−βx}` (then
//! `∫₀^∞ e^{−2βx} dx = 1/(2β)` and `DR = 20 lg(e) β = 8.686 β`). Here
//! `|A|²` of a band is the mean of `|H(f)|²` over the band (a flat force
//! spectrum; accelerance and receptance differ by `ω²`, which cancels in the
//! ratio at equal frequency), on [`BAND_SAMPLES`] frequencies spaced
//! evenly inside it, and `Δxₙ` is half the distance between the
//! neighbouring points (half of the first and the last interval at the two
//! ends), the trapezoidal weight of the integral the sum stands for.
//!
//! **Assumptions stated.** The 29 positions [`EN15461_SPANS`] are those
//! that the TSI Noise (2002/735/EC) and EN 15461 tabulate, as the literature
//! reproduces them (Thompson et al., "Comparison of methods for estimating
//! track decay rate", confirm the count of 29); trackdyn did not have the
//! standard's text, so the exact list and the end weight should be checked
//! against it by a user who has. A modelled track is finite: the points
//! beyond the rail end minus [`END_CLEARANCE_SPANS`] spans are left out,
//! and the result says so ([`TrackDecay::truncated`]); that cuts the sum
//! short and raises the decay rate of the bands where the wave is still
//! strong there (the rail's pinned ends also reflect it). The decay rate is
//! the model's: the rail is the paper's beam (vertical bending only), the
//! support the scenario's (uniform or not).

use num_complex::Complex64 as C64;
use serde::Serialize;

use super::receptance::{track_transfer, MAX_FREQUENCY_HZ};
use crate::error::{Error, Result};
use crate::model::track::Track;

/// The measurement positions of EN 15461, in sleeper spans from the
/// excitation (mid-span).
pub const EN15461_SPANS: [f64; 29] = [
    0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0,
    12.0, 14.0, 16.0, 20.0, 24.0, 30.0, 36.0, 42.0, 48.0, 54.0, 66.0,
];

/// Frequencies per band on which `|H|²` is averaged.
pub const BAND_SAMPLES: usize = 8;

/// Points closer than this (sleeper spans) to a rail end are left out.
pub const END_CLEARANCE_SPANS: f64 = 4.0;

/// `10 lg(e)`: dB per neper of `|A|²` (4.343).
const DB_PER_NEPER_SQUARED: f64 = 4.342_944_819_032_518;

/// The one-third-octave bands (base 10, IEC 61260: `f = 1000 · 10^{k/10}`
/// Hz) whose upper edge `f · 10^{1/20}` is at most `f_max` and whose centre
/// is at least `f_min`: (centre, lower edge, upper edge) in Hz.
pub fn third_octave_bands(f_min: f64, f_max: f64) -> Vec<(f64, f64, f64)> {
    let half = 10f64.powf(0.05);
    let k0 = (10.0 * (f_min / 1000.0).log10() - 1e-9).ceil() as i32;
    (k0..)
        .map(|k| 1000.0 * 10f64.powf(k as f64 / 10.0))
        .take_while(|&f| f * half <= f_max * (1.0 + 1e-12))
        .map(|f| (f, f / half, f * half))
        .collect()
}

/// The nominal (printed) centre of a one-third-octave band: 100, 125, 160,
/// 200, 250, 315, 400, 500, 630, 800, … Hz.
pub fn nominal_band_hz(f: f64) -> f64 {
    const NOMINAL: [f64; 10] = [
        100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0, 500.0, 630.0, 800.0,
    ];
    let decade = (f / 100.0).log10().floor();
    let scale = 10f64.powf(decade);
    let r = f / scale;
    NOMINAL
        .iter()
        .chain(std::iter::once(&1000.0))
        .min_by(|a, b| (r / **a).ln().abs().total_cmp(&(r / **b).ln().abs()))
        .map(|n| n * scale)
        .unwrap_or(f)
}

/// The decay rate of `|A(x)|²` sampled at `x` (m, increasing from the
/// excitation `x[0]`) with values `a2` (any unit): `4.343 / Σ (a2ₙ/a2₀) Δxₙ`
/// (dB/m) with trapezoidal weights.
pub fn decay_from_levels(x: &[f64], a2: &[f64]) -> f64 {
    let n = x.len();
    let mut sum = 0.0;
    for k in 0..n {
        let left = if k > 0 { x[k] - x[k - 1] } else { 0.0 };
        let right = if k + 1 < n { x[k + 1] - x[k] } else { 0.0 };
        sum += a2[k] / a2[0] * 0.5 * (left + right);
    }
    DB_PER_NEPER_SQUARED / sum
}

/// The decay rate of one track, per band.
#[derive(Debug, Clone, Serialize)]
pub struct TrackDecay {
    /// Rail position of the excitation (m, on the modelled track).
    pub excitation_m: f64,
    /// +1: the points lie towards larger x; −1: towards smaller x.
    pub direction: f64,
    /// The positions used, from the excitation (m).
    pub positions_m: Vec<f64>,
    /// The same in sleeper spans.
    pub positions_spans: Vec<f64>,
    /// How many of the standard's 29 points were left out (beyond the
    /// modelled rail's end minus [`END_CLEARANCE_SPANS`]).
    pub truncated: usize,
    /// Band centres (Hz, exact base-10) and nominal centres.
    pub bands_hz: Vec<f64>,
    /// Nominal one-third-octave centre frequencies of the bands (Hz).
    pub nominal_bands_hz: Vec<f64>,
    /// Decay rate per band (dB/m).
    pub decay_db_per_m: Vec<f64>,
}

impl TrackDecay {
    /// The EN 15461 decay rate of `track` from an excitation at `at` (m; a
    /// mid-span by the standard), in the bands with centres from `f_min` up to
    /// the last band whose upper edge is at most `f_max` (Hz), measured
    /// towards the end of the track with more room.
    pub fn compute(track: &Track, at: f64, f_min: f64, f_max: f64) -> Result<Self> {
        let len = track.rail.length;
        if !(at.is_finite() && at > 0.0 && at < len) {
            return Err(Error::invalid(
                "--decay-from-m",
                at,
                format!("must lie on the modelled rail, 0 < x < {len:.3} m"),
            ));
        }
        if !(f_min > 0.0 && f_max <= MAX_FREQUENCY_HZ) {
            return Err(Error::invalid(
                "decay-rate bands",
                format!("{f_min}–{f_max} Hz"),
                "need 0 < f_min and f_max ≤ 1e6 Hz",
            ));
        }
        let bands = third_octave_bands(f_min, f_max);
        if bands.is_empty() {
            return Err(Error::invalid(
                "decay-rate bands",
                format!("{f_min}–{f_max} Hz"),
                "no one-third-octave band fits between them",
            ));
        }
        let p = &track.sleeper_positions;
        let span = (p[p.len() - 1] - p[0]) / (p.len() - 1).max(1) as f64;
        let direction = if len - at >= at { 1.0 } else { -1.0 };
        let room = if direction > 0.0 { len - at } else { at } - END_CLEARANCE_SPANS * span;
        let spans: Vec<f64> = EN15461_SPANS
            .iter()
            .copied()
            .filter(|s| s * span <= room)
            .collect();
        if spans.len() < 9 {
            return Err(Error::invalid(
                "track.sleepers",
                track.n_sleepers(),
                format!(
                    "the decay rate needs at least the standard's first 9 points (4 spans) and {END_CLEARANCE_SPANS} spans of rail beyond them on one side of {at:.3} m; the track holds {}",
                    spans.len()
                ),
            ));
        }
        let positions: Vec<f64> = spans.iter().map(|s| s * span).collect();
        let responses: Vec<f64> = positions.iter().map(|x| at + direction * x).collect();
        let mut freqs = Vec::with_capacity(bands.len() * BAND_SAMPLES);
        for &(_, lo, hi) in &bands {
            let df = (hi - lo) / BAND_SAMPLES as f64;
            freqs.extend((0..BAND_SAMPLES).map(|j| lo + (j as f64 + 0.5) * df));
        }
        let h = track_transfer(track, at, &responses, &freqs);
        let decay = bands
            .iter()
            .enumerate()
            .map(|(b, _)| {
                let a2: Vec<f64> = (0..positions.len())
                    .map(|n| {
                        h[n][b * BAND_SAMPLES..(b + 1) * BAND_SAMPLES]
                            .iter()
                            .map(C64::norm_sqr)
                            .sum::<f64>()
                    })
                    .collect();
                decay_from_levels(&positions, &a2)
            })
            .collect();
        Ok(TrackDecay {
            excitation_m: at,
            direction,
            positions_spans: spans.clone(),
            positions_m: positions,
            truncated: EN15461_SPANS.len() - spans.len(),
            nominal_bands_hz: bands.iter().map(|b| nominal_band_hz(b.0)).collect(),
            bands_hz: bands.iter().map(|b| b.0).collect(),
            decay_db_per_m: decay,
        })
    }

    /// The standard's excitation on `track`: the mid-span nearest the rail's
    /// centre (m).
    pub fn default_excitation(track: &Track) -> f64 {
        let p = &track.sleeper_positions;
        let c = 0.5 * track.rail.length;
        p.windows(2)
            .map(|w| 0.5 * (w[0] + w[1]))
            .min_by(|a, b| (a - c).abs().total_cmp(&(b - c).abs()))
            .unwrap_or(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_decaying_wave_gives_its_decay_rate() {
        // |A|² = e^{−2βx} on a dense grid to 200 m: DR = 8.686 β.
        let beta = 0.23;
        let x: Vec<f64> = (0..=20000).map(|k| k as f64 * 0.01).collect();
        let a2: Vec<f64> = x.iter().map(|x| (-2.0 * beta * x).exp()).collect();
        let dr = decay_from_levels(&x, &a2);
        let exact = 20.0 * std::f64::consts::E.log10() * beta;
        assert!((dr / exact - 1.0).abs() < 1e-4, "{dr} against {exact}");
    }

    #[test]
    fn bands_are_the_base_ten_third_octaves() {
        // The 5 kHz band's exact centre is 5011.9 Hz, its upper edge 5623.4 Hz.
        let b = third_octave_bands(100.0, 5624.0);
        assert_eq!(third_octave_bands(100.0, 5623.0).len(), 17);
        assert_eq!(b.len(), 18);
        assert!((b[0].0 - 100.0).abs() < 1e-9);
        assert!((b[17].0 - 5011.872336272722).abs() < 1e-9);
        let nominal: Vec<f64> = b.iter().map(|x| nominal_band_hz(x.0)).collect();
        assert_eq!(
            nominal,
            [
                100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0, 500.0, 630.0, 800.0, 1000.0,
                1250.0, 1600.0, 2000.0, 2500.0, 3150.0, 4000.0, 5000.0
            ]
        );
        // The lower edge of one band is the upper edge of the one before.
        assert!((b[3].1 - b[2].2).abs() < 1e-9);
    }
}
