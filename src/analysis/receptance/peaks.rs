//! Resonance peaks of a receptance: found on the grid by prominence, then
//! refined by golden-section search.

use num_complex::Complex64 as C64;
use serde::Serialize;

/// A resonance peak of |H|: found on the grid, then refined between the
/// grid's neighbours of the grid maximum by golden-section search on |H|
/// ([`refine_peak`]) to [`PEAK_RESOLUTION`] of its frequency.
#[derive(Debug, Clone, Serialize)]
pub struct Peak {
    /// The refined peak frequency (Hz).
    pub frequency_hz: f64,
    /// |H| at the refined frequency (m/N).
    pub magnitude_m_per_n: f64,
    /// Name of the mode or feature the peak is matched to.
    pub label: String,
    /// Width of the final bracket of the search (Hz): the peak lies within
    /// it. The grid step at the peak is 100 to 1000 times wider.
    #[serde(default)]
    pub resolution_hz: f64,
}

/// Relative width to which a receptance peak's frequency is refined.
pub const PEAK_RESOLUTION: f64 = 1e-6;

/// The maximum of `mag` on `[lo, hi]` by golden-section search, the bracket
/// narrowed until it is below `rel · hi` wide: (frequency, |H|, bracket
/// width). Assumes one maximum in the bracket (the grid's neighbours of a
/// grid maximum); otherwise it returns a local maximum, never a value below
/// the bracket's best evaluated point.
pub fn refine_peak(mag: &dyn Fn(f64) -> f64, lo: f64, hi: f64, rel: f64) -> (f64, f64, f64) {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (mag(c), mag(d));
    while b - a > rel * hi {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = mag(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = mag(d);
        }
    }
    if fc >= fd {
        (c, fc, b - a)
    } else {
        (d, fd, b - a)
    }
}

/// Local maxima of |H| that stand at least `prominence` (ratio) above the
/// lowest value between them and the nearest higher value on each side.
pub fn peaks(freqs: &[f64], h: &[C64], prominence: f64) -> Vec<(usize, f64)> {
    let m: Vec<f64> = h.iter().map(|v| v.norm()).collect();
    // Lowest value walking from k (exclusive) until a value above m[k].
    let valley = |k: usize, side: &mut dyn Iterator<Item = usize>| -> f64 {
        side.map(|i| m[i])
            .take_while(|&v| v <= m[k])
            .fold(m[k], f64::min)
    };
    (1..m.len().saturating_sub(1))
        .filter(|&k| m[k] > m[k - 1] && m[k] >= m[k + 1])
        .filter(|&k| {
            let left = valley(k, &mut (0..k).rev());
            let right = valley(k, &mut (k + 1..m.len()));
            m[k] >= prominence * left.max(right)
        })
        .map(|k| (k, freqs[k]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::receptance::log_grid;

    #[test]
    fn a_refined_peak_is_the_closed_form_peak_of_one_oscillator() {
        // |H| = 1/sqrt((k − mω²)² + (cω)²) peaks at f_n sqrt(1 − 2ζ²).
        let (m, k, zeta): (f64, f64, f64) = (2.0, 8.0e6, 0.05);
        let wn = (k / m).sqrt();
        let c = 2.0 * zeta * m * wn;
        let mag = |f: f64| {
            let w = 2.0 * std::f64::consts::PI * f;
            1.0 / ((k - m * w * w).powi(2) + (c * w).powi(2)).sqrt()
        };
        let exact = wn / (2.0 * std::f64::consts::PI) * (1.0 - 2.0 * zeta * zeta).sqrt();
        let grid = log_grid(1.0, 5000.0, 2000);
        let h: Vec<C64> = grid.iter().map(|&f| C64::new(mag(f), 0.0)).collect();
        let found = peaks(&grid, &h, 1.05);
        assert_eq!(found.len(), 1);
        let kk = found[0].0;
        let (f, hmax, width) = refine_peak(&mag, grid[kk - 1], grid[kk + 1], PEAK_RESOLUTION);
        assert!(width <= PEAK_RESOLUTION * grid[kk + 1]);
        assert!(
            (f - exact).abs() <= width,
            "{f} against {exact} (width {width})"
        );
        // The grid step is over 100 times coarser.
        assert!(grid[kk + 1] - grid[kk] > 100.0 * width);
        let peak = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt() * k);
        assert!((hmax / peak - 1.0).abs() < 1e-9);
    }

    #[test]
    fn peaks_need_prominence() {
        let f: Vec<f64> = (0..7).map(|k| k as f64).collect();
        let h: Vec<C64> = [1.0, 3.0, 2.9, 2.95, 1.0, 2.0, 1.0]
            .iter()
            .map(|&v| C64::new(v, 0.0))
            .collect();
        // 3.0 stands 3 x above its valleys; 2.95 only 1.02 x above 2.9.
        assert_eq!(peaks(&f, &h, 1.5), vec![(1, 1.0), (5, 5.0)]);
    }
}
