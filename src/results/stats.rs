//! Per-wheel contact statistics over the whole run, sampled every step.
//!
//! Memory is bounded whatever the run length: maxima, minima, means and the
//! standard deviation are running values (Welford); the 99th percentile is
//! taken over the recorded samples, kept up to [`MAX_SAMPLES`] per wheel and
//! beyond that decimated by halving (every other sample kept, the interval
//! doubled), like the in-memory history.

use serde::Serialize;

use crate::solver::observe::{Control, Observer, StepView};

/// Most recorded samples kept per wheel for the percentile.
pub const MAX_SAMPLES: usize = 1 << 20;

/// Running maxima, minima, means and contact-loss time of each wheel.
#[derive(Debug, Clone, Serialize)]
pub struct ContactStats {
    /// Largest contact force per wheel (N).
    pub max_force_n: Vec<f64>,
    /// Its time (s).
    pub time_of_max_s: Vec<f64>,
    /// Smallest contact force per wheel (N).
    pub min_force_n: Vec<f64>,
    /// Mean contact force per wheel (N).
    pub mean_force_n: Vec<f64>,
    /// Total time with zero contact force (s).
    pub loss_duration_s: Vec<f64>,
    /// First instant of contact loss (s), if any.
    pub first_loss_s: Vec<Option<f64>>,
    #[serde(skip)]
    samples: usize,
    /// Every `keep_every`-th step's forces, per wheel (what is recorded,
    /// decimated once there are more than [`MAX_SAMPLES`]).
    #[serde(skip)]
    recorded: Vec<Vec<f64>>,
    #[serde(skip)]
    keep_every: usize,
    /// Running count, mean and sum of squared deviations (Welford) of the
    /// recorded samples, per wheel.
    #[serde(skip)]
    welford: Vec<(f64, f64, f64)>,
    #[serde(skip)]
    record_every: usize,
}

impl ContactStats {
    /// Statistics of `n_wheels`; standard deviation and percentiles over
    /// every `record_every`-th step (the recorded samples).
    pub fn new(n_wheels: usize, record_every: usize) -> Self {
        ContactStats {
            max_force_n: vec![f64::NEG_INFINITY; n_wheels],
            time_of_max_s: vec![0.0; n_wheels],
            min_force_n: vec![f64::INFINITY; n_wheels],
            mean_force_n: vec![0.0; n_wheels],
            loss_duration_s: vec![0.0; n_wheels],
            first_loss_s: vec![None; n_wheels],
            samples: 0,
            recorded: vec![Vec::new(); n_wheels],
            keep_every: record_every.max(1),
            welford: vec![(0.0, 0.0, 0.0); n_wheels],
            record_every: record_every.max(1),
        }
    }

    /// The kept samples of wheel j (N): every `keep_every()`-th step.
    pub fn recorded(&self, wheel: usize) -> &[f64] {
        &self.recorded[wheel]
    }

    /// Steps between kept samples.
    pub fn keep_every(&self) -> usize {
        self.keep_every
    }

    /// Sample standard deviation (n − 1) of every recorded sample and 99th
    /// percentile ([`crate::signal::order::percentile`], numpy's convention)
    /// of the kept ones, of each wheel's contact force, N.
    pub fn std_and_p99(&self) -> (Vec<f64>, Vec<f64>) {
        self.recorded
            .iter()
            .zip(&self.welford)
            .map(|(p, &(n, _, m2))| {
                let std = if n > 1.0 {
                    (m2 / (n - 1.0)).sqrt()
                } else {
                    0.0
                };
                let p99 = crate::signal::order::percentile_of(p, 99.0);
                (if std.is_finite() { std } else { 0.0 }, p99)
            })
            .unzip()
    }
}

impl Observer for ContactStats {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        self.add(v.step(), v.time(), v.dt(), v.contact_forces());
        Control::Continue
    }
}

impl ContactStats {
    /// Take the contact forces of step `step` (at `time`, of length `dt`).
    pub fn add(&mut self, step: usize, time: f64, dt: f64, forces: &[f64]) {
        if step.is_multiple_of(self.record_every) {
            for (w, &p) in self.welford.iter_mut().zip(forces) {
                w.0 += 1.0;
                let d = p - w.1;
                w.1 += d / w.0;
                w.2 += d * (p - w.1);
            }
        }
        if step.is_multiple_of(self.keep_every) {
            for (r, &p) in self.recorded.iter_mut().zip(forces) {
                r.push(p);
            }
            if self
                .recorded
                .first()
                .is_some_and(|r| r.len() >= MAX_SAMPLES)
            {
                for r in &mut self.recorded {
                    let kept: Vec<f64> = r.iter().step_by(2).copied().collect();
                    *r = kept;
                }
                self.keep_every *= 2;
            }
        }
        self.samples += 1;
        let n = self.samples as f64;
        for (j, &p) in forces.iter().enumerate() {
            if p > self.max_force_n[j] {
                self.max_force_n[j] = p;
                self.time_of_max_s[j] = time;
            }
            self.min_force_n[j] = self.min_force_n[j].min(p);
            self.mean_force_n[j] += (p - self.mean_force_n[j]) / n;
            if p <= 0.0 {
                self.loss_duration_s[j] += dt;
                self.first_loss_s[j].get_or_insert(time);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_std_equals_two_pass_and_the_kept_samples_stay_bounded() {
        let mut s = ContactStats::new(1, 3);
        let f = |k: usize| 1e5 + 2e4 * ((k as f64) * 0.37).sin() + (k % 7) as f64;
        let steps = 3 * MAX_SAMPLES + 17;
        for k in 0..steps {
            s.add(k, k as f64 * 1e-5, 1e-5, &[f(k)]);
        }
        let rec: Vec<f64> = (0..steps).step_by(3).map(f).collect();
        let n = rec.len() as f64;
        let mean = rec.iter().sum::<f64>() / n;
        let two_pass = (rec.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let (std, p99) = s.std_and_p99();
        assert!(
            (std[0] / two_pass - 1.0).abs() < 1e-12,
            "{} vs {two_pass}",
            std[0]
        );
        // Halved once: every 6th step kept, fewer than MAX_SAMPLES of them.
        assert_eq!(s.keep_every(), 6);
        assert!(s.recorded(0).len() < MAX_SAMPLES);
        assert_eq!(s.recorded(0)[1], f(6));
        // The 99th percentile of a sine of amplitude 2e4 about 1e5: close to
        // 1e5 + 2e4 sin(0.49 π) = 119 951 N (the +0..6 N ripple aside).
        assert!((p99[0] - 119_951.0).abs() < 50.0, "{}", p99[0]);
    }
}
