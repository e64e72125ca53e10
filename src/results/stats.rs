//! Per-wheel contact statistics over the whole run, sampled every step.

use serde::Serialize;

use crate::solver::observe::{Control, Observer, StepView};

/// Running maxima, minima, means and contact-loss time of each wheel.
#[derive(Debug, Clone, Serialize)]
pub struct ContactStats {
    pub max_force_n: Vec<f64>,
    pub time_of_max_s: Vec<f64>,
    pub min_force_n: Vec<f64>,
    pub mean_force_n: Vec<f64>,
    /// Total time with zero contact force (s).
    pub loss_duration_s: Vec<f64>,
    /// First instant of contact loss (s), if any.
    pub first_loss_s: Vec<Option<f64>>,
    #[serde(skip)]
    samples: usize,
    /// Every `record_every`-th step's forces, per wheel (what is recorded).
    #[serde(skip)]
    recorded: Vec<Vec<f64>>,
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
            record_every: record_every.max(1),
        }
    }

    /// The recorded samples of wheel j (N).
    pub fn recorded(&self, wheel: usize) -> &[f64] {
        &self.recorded[wheel]
    }

    /// Sample standard deviation and 99th percentile of each wheel's
    /// recorded contact force (statrs), N.
    pub fn std_and_p99(&self) -> (Vec<f64>, Vec<f64>) {
        use statrs::statistics::{Data, OrderStatistics, Statistics};
        self.recorded
            .iter()
            .map(|p| {
                let std = p.iter().std_dev();
                let p99 = Data::new(p.clone()).percentile(99);
                (if std.is_finite() { std } else { 0.0 }, p99)
            })
            .unzip()
    }
}

impl Observer for ContactStats {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        if v.step().is_multiple_of(self.record_every) {
            for (r, &p) in self.recorded.iter_mut().zip(v.contact_forces()) {
                r.push(p);
            }
        }
        self.samples += 1;
        let n = self.samples as f64;
        for (j, &p) in v.contact_forces().iter().enumerate() {
            if p > self.max_force_n[j] {
                self.max_force_n[j] = p;
                self.time_of_max_s[j] = v.time();
            }
            self.min_force_n[j] = self.min_force_n[j].min(p);
            self.mean_force_n[j] += (p - self.mean_force_n[j]) / n;
            if p <= 0.0 {
                self.loss_duration_s[j] += v.dt();
                self.first_loss_s[j].get_or_insert(v.time());
            }
        }
        Control::Continue
    }
}
