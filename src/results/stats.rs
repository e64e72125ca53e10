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
}

impl ContactStats {
    pub fn new(n_wheels: usize) -> Self {
        ContactStats {
            max_force_n: vec![f64::NEG_INFINITY; n_wheels],
            time_of_max_s: vec![0.0; n_wheels],
            min_force_n: vec![f64::INFINITY; n_wheels],
            mean_force_n: vec![0.0; n_wheels],
            loss_duration_s: vec![0.0; n_wheels],
            first_loss_s: vec![None; n_wheels],
            samples: 0,
        }
    }
}

impl Observer for ContactStats {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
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
