//! Recorded results: time histories (decimated) and per-wheel contact
//! statistics (every step). Both are [`Recorder`]s; others can be added.

use ndarray::Array2;
use serde::Serialize;

use crate::solver::newmark::{Recorder, StepView};

/// A table of time histories: one column per channel, SI units in the names.
#[derive(Debug, Clone)]
pub struct History {
    pub names: Vec<String>,
    /// Rows = samples, columns = channels.
    pub data: Array2<f64>,
}

impl History {
    /// Column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.names.iter().position(|n| n == name)?;
        Some(self.data.column(c).to_vec())
    }
}

/// Records the standard channels every `every` steps: per wheel contact
/// force, wheel and rail displacement at the contact, irregularity; sleeper,
/// ballast and subballast displacement at the monitored sleeper; suspension
/// forces.
#[derive(Debug)]
pub struct HistoryRecorder {
    every: usize,
    monitor: usize,
    names: Vec<String>,
    rows: Vec<f64>,
}

impl HistoryRecorder {
    pub fn new(
        system: &crate::model::system::System,
        every: usize,
        monitor_sleeper: usize,
    ) -> Self {
        let mut names = vec!["time_s".to_string()];
        for j in 1..=system.n_wheels() {
            names.push(format!("contact_force_n_w{j}"));
            names.push(format!("wheel_displacement_m_w{j}"));
            names.push(format!("rail_displacement_m_w{j}"));
            names.push(format!("irregularity_m_w{j}"));
        }
        let layers = ["sleeper", "ballast", "subballast"];
        for l in layers.iter().take(system.track.bed.layers) {
            names.push(format!("{l}_displacement_m"));
        }
        for s in &system.vehicle.suspensions {
            names.push(format!("{}_force_n", s.name));
        }
        HistoryRecorder {
            every: every.max(1),
            monitor: monitor_sleeper,
            names,
            rows: Vec::new(),
        }
    }

    pub fn finish(self) -> History {
        let ncol = self.names.len();
        let nrow = self.rows.len() / ncol;
        History {
            names: self.names,
            data: Array2::from_shape_vec((nrow, ncol), self.rows).expect("row length"),
        }
    }
}

impl Recorder for HistoryRecorder {
    fn record(&mut self, v: &StepView<'_>) {
        if !v.step.is_multiple_of(self.every) {
            return;
        }
        let sys = v.system;
        let nv = sys.vehicle.n_dofs();
        let x = &v.state.x;
        self.rows.push(v.state.t);
        for j in 0..sys.n_wheels() {
            self.rows.push(v.state.contact[j]);
            self.rows.push(x[sys.vehicle.wheel_dofs[j]]);
            self.rows.push(v.rail_under_wheel[j]);
            self.rows.push(v.irregularity[j]);
        }
        let base = nv + sys.track.sleeper_index(self.monitor);
        for l in 0..sys.track.bed.layers {
            self.rows.push(x[base + l]);
        }
        self.rows
            .extend(sys.vehicle.suspension_forces(&x[..nv], &v.state.v[..nv]));
    }
}

/// Per-wheel contact statistics over the whole run, sampled every step.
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

impl Recorder for ContactStats {
    fn record(&mut self, v: &StepView<'_>) {
        self.samples += 1;
        let n = self.samples as f64;
        for (j, &p) in v.state.contact.iter().enumerate() {
            if p > self.max_force_n[j] {
                self.max_force_n[j] = p;
                self.time_of_max_s[j] = v.state.t;
            }
            self.min_force_n[j] = self.min_force_n[j].min(p);
            self.mean_force_n[j] += (p - self.mean_force_n[j]) / n;
            if p <= 0.0 {
                self.loss_duration_s[j] += v.dt;
                self.first_loss_s[j].get_or_insert(v.state.t);
            }
        }
    }
}
