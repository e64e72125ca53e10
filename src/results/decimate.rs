//! Anti-aliased decimation of a history: a linear-phase FIR low-pass
//! (Kaiser-windowed sinc) applied to every step's row before keeping every
//! R-th, so that a history recorded every R steps holds the signal's
//! content below its Nyquist frequency and nothing folded from above.
//!
//! Design (Kaiser 1974; Oppenheim & Schafer, *Discrete-Time Signal
//! Processing*, §7.6): with the decimated Nyquist frequency
//! `f_N = 1 / (2 R Δt)`, the passband ends at [`PASSBAND`]` · f_N`, the
//! stopband starts at `f_N`, attenuation [`STOPBAND_DB`]. The transition
//! width is `Δf = 0.2 f_N`, i.e. `0.1 / R` cycles per input sample, and
//! the length `N = (A − 7.95) / (14.36 Δf) + 1` taps (A = 60 dB:
//! about 36 R), `β = 0.1102 (A − 8.7)`; the cut-off lies mid-transition at
//! `0.9 f_N`. The taps are scaled to sum to 1 (unit gain at 0 Hz), so a
//! static value passes exactly. The filter is symmetric: the output row
//! at step `m R` uses the steps `m R − D … m R + D` (no delay). Before the
//! first step the first row is repeated, after the last step the last row
//! (the first and last `D` steps are edge-affected). Content between `f_N`
//! and `1.2 f_N` folds into `[0.8, 1] f_N`, outside the passband; content
//! above `1.2 f_N` is attenuated by at least 60 dB.

use std::collections::VecDeque;

/// The passband edge as a fraction of the decimated Nyquist frequency:
/// spectra of an anti-aliased history hold up to this frequency.
pub const PASSBAND: f64 = 0.8;

/// Stopband attenuation (dB).
pub const STOPBAND_DB: f64 = 60.0;

/// Zeroth-order modified Bessel function of the first kind (power series;
/// converges for the arguments of a Kaiser window, β < 20).
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term, mut k) = (1.0, 1.0, 1.0);
    while term > 1e-17 * sum {
        term *= (x / (2.0 * k)).powi(2);
        sum += term;
        k += 1.0;
    }
    sum
}

/// The low-pass taps for decimation by `every` (odd length 2D + 1).
pub fn taps(every: usize) -> Vec<f64> {
    let r = every.max(1) as f64;
    let a = STOPBAND_DB;
    let width = 0.1 / r;
    let n = ((a - 7.95) / (14.36 * width)).ceil() as usize + 1;
    let d = n / 2;
    let beta = 0.1102 * (a - 8.7);
    let fc = 0.9 * 0.5 / r;
    let mut h: Vec<f64> = (0..=2 * d)
        .map(|i| {
            let k = i as f64 - d as f64;
            let sinc = if k == 0.0 {
                2.0 * fc
            } else {
                (2.0 * std::f64::consts::PI * fc * k).sin() / (std::f64::consts::PI * k)
            };
            let t = k / d as f64;
            sinc * bessel_i0(beta * (1.0 - t * t).max(0.0).sqrt()) / bessel_i0(beta)
        })
        .collect();
    let sum: f64 = h.iter().sum();
    h.iter_mut().for_each(|v| *v /= sum);
    h
}

/// A streaming decimator: rows in at every step, filtered rows out at
/// every `every`-th step (steps 0, R, 2R, …), `D` steps late.
#[derive(Debug, Clone)]
pub struct AntiAlias {
    every: usize,
    h: Vec<f64>,
    /// Columns passed through unfiltered (the time).
    exact: Vec<usize>,
    /// The last 2D + 1 rows (the oldest first).
    buf: VecDeque<Vec<f64>>,
    /// Steps pushed.
    pushed: usize,
    /// Rows emitted.
    emitted: usize,
}

impl AntiAlias {
    /// Decimation by `every`; `exact` columns keep the value of the step
    /// they are emitted at.
    pub fn new(every: usize, exact: Vec<usize>) -> Self {
        AntiAlias {
            every: every.max(1),
            h: taps(every),
            exact,
            buf: VecDeque::new(),
            pushed: 0,
            emitted: 0,
        }
    }

    /// Half the filter length (steps).
    pub fn delay(&self) -> usize {
        self.h.len() / 2
    }

    /// The filtered row centred on step `centre`, the buffer holding steps
    /// `pushed − len … pushed − 1` (steps beyond either end take the end's
    /// row).
    fn row_at(&self, centre: usize) -> Vec<f64> {
        let d = self.delay() as i64;
        let first = self.pushed as i64 - self.buf.len() as i64;
        let last = self.pushed as i64 - 1;
        let ncol = self.buf[0].len();
        let mut out = vec![0.0; ncol];
        for (i, w) in self.h.iter().enumerate() {
            let s = (centre as i64 + i as i64 - d).clamp(0, last).max(first);
            let row = &self.buf[(s - first) as usize];
            for (o, v) in out.iter_mut().zip(row) {
                *o += w * v;
            }
        }
        let own = &self.buf[(centre as i64).clamp(first, last) as usize - first as usize];
        for &c in &self.exact {
            out[c] = own[c];
        }
        out
    }

    /// Push the row of the next step; the filtered rows now complete.
    pub fn push(&mut self, row: &[f64]) -> Option<Vec<f64>> {
        self.buf.push_back(row.to_vec());
        self.pushed += 1;
        // Keep steps from (next centre − D): the rows before are not needed.
        let centre = self.emitted * self.every;
        let need_from = centre.saturating_sub(self.delay());
        while self.pushed - self.buf.len() < need_from && self.buf.len() > 1 {
            self.buf.pop_front();
        }
        if self.pushed > centre + self.delay() {
            let r = self.row_at(centre);
            self.emitted += 1;
            // Drop rows no later centre needs.
            let next_from = (self.emitted * self.every).saturating_sub(self.delay());
            while self.pushed - self.buf.len() < next_from && self.buf.len() > 1 {
                self.buf.pop_front();
            }
            return Some(r);
        }
        None
    }

    /// The rows still owed at the end of the run (centres up to the last
    /// step, the steps beyond it taking the last row).
    pub fn finish(mut self) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        if self.buf.is_empty() {
            return out;
        }
        while self.emitted * self.every < self.pushed {
            out.push(self.row_at(self.emitted * self.every));
            self.emitted += 1;
        }
        self.buf.clear();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decimate(x: &[f64], every: usize) -> Vec<f64> {
        let mut a = AntiAlias::new(every, Vec::new());
        let mut out: Vec<f64> = x
            .iter()
            .filter_map(|v| a.push(&[*v]).map(|r| r[0]))
            .collect();
        out.extend(a.finish().into_iter().map(|r| r[0]));
        out
    }

    /// Amplitude of a tone of frequency f (cycles per output sample) in y,
    /// by projection over the samples away from the edges.
    fn amplitude(y: &[f64], f: f64, skip: usize) -> f64 {
        let mid = &y[skip..y.len() - skip];
        let (mut c, mut s) = (0.0, 0.0);
        for (k, v) in mid.iter().enumerate() {
            let ph = 2.0 * std::f64::consts::PI * f * (k + skip) as f64;
            c += v * ph.cos();
            s += v * ph.sin();
        }
        2.0 * (c * c + s * s).sqrt() / mid.len() as f64
    }

    #[test]
    fn one_row_per_step_kept_and_a_constant_passes_exactly() {
        let x = vec![3.25; 1003];
        let y = decimate(&x, 5);
        // Steps 0, 5, ..., 1000.
        assert_eq!(y.len(), 201);
        assert!(y.iter().all(|v| (v - 3.25).abs() < 1e-12));
    }

    #[test]
    fn the_passband_passes_and_a_tone_above_nyquist_is_removed() {
        let every = 5;
        let n = 40_000;
        // The decimated Nyquist is 0.1 cycles per input sample.
        let f_pass = 0.75 * 0.1; // inside the passband (0.8 f_N)
        let f_alias = 1.3 * 0.1; // would fold to 0.7 f_N
        let tone = |f: f64| -> Vec<f64> {
            (0..n)
                .map(|k| (2.0 * std::f64::consts::PI * f * k as f64).sin())
                .collect()
        };
        let skip = 200;
        let y = decimate(&tone(f_pass), every);
        let a = amplitude(&y, f_pass * every as f64, skip);
        assert!((a - 1.0).abs() < 2e-3, "passband gain {a}");
        let y = decimate(&tone(f_alias), every);
        // Where it would fold: 1 − 1.3 f_N·2R … in cycles per output sample.
        let folded = 1.0 - f_alias * every as f64;
        let a = amplitude(&y, folded, skip);
        assert!(a < 1e-3, "alias {a} (60 dB is 1e-3)");
        // Plain decimation keeps it whole.
        let plain: Vec<f64> = tone(f_alias).into_iter().step_by(every).collect();
        assert!((amplitude(&plain, folded, skip) - 1.0).abs() < 1e-2);
    }

    #[test]
    fn the_exact_columns_are_the_steps_own_values() {
        let mut a = AntiAlias::new(4, vec![0]);
        let mut t = Vec::new();
        for k in 0..500 {
            if let Some(r) = a.push(&[k as f64 * 0.1, (k as f64).sin()]) {
                t.push(r[0]);
            }
        }
        t.extend(a.finish().into_iter().map(|r| r[0]));
        assert_eq!(t.len(), 125);
        for (m, v) in t.iter().enumerate() {
            assert_eq!(*v, (4 * m) as f64 * 0.1);
        }
    }
}
