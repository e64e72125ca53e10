//! One time-domain run: static equilibrium, Newmark integration, recording,
//! and the summary numbers. Plain values in, plain values out.

use std::time::Instant;

use serde::Serialize;

use crate::results::{ContactStats, History, HistoryRecorder};
use crate::scenario::{Derived, Model};
use crate::solver::newmark::{Newmark, Recorder};
use crate::solver::statics::{static_equilibrium, track_static_stiffness};
use crate::solver::{SolverError, State};

/// Everything a run produces.
#[derive(Debug)]
pub struct RunOutput {
    pub history: History,
    pub summary: Summary,
    pub final_state: State,
}

/// The numbers of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub title: String,
    pub static_wheel_load_n: Vec<f64>,
    /// Single wheel load over the rail deflection it causes, track alone,
    /// static, at the track centre: at mid-span and above a sleeper (N/m).
    pub track_static_stiffness_n_per_m: f64,
    pub track_static_stiffness_above_sleeper_n_per_m: f64,
    /// Sleeper, ballast, subballast and subgrade springs in series (N/m);
    /// the paper quotes 26.9 MN/m (Table 4) and 28.8 MN/m (Tables 5, 6).
    pub foundation_series_stiffness_n_per_m: f64,
    pub max_contact_force_n: Vec<f64>,
    pub time_of_max_contact_force_s: Vec<f64>,
    pub min_contact_force_n: Vec<f64>,
    pub mean_contact_force_n: Vec<f64>,
    pub contact_loss_duration_s: Vec<f64>,
    pub first_contact_loss_s: Vec<Option<f64>>,
    /// max contact force / static wheel load.
    pub peak_factor: Vec<f64>,
    /// Standard deviation and 99th percentile of each wheel's contact force
    /// over the recorded samples (every `output.record_every`-th step), N.
    pub contact_force_std_n: Vec<f64>,
    pub contact_force_p99_n: Vec<f64>,
    pub hertz_constant_n_per_m1_5: f64,
    pub rail_modes: usize,
    /// Frequency of the bending branch of the highest rail mode kept (Hz).
    pub highest_rail_mode_hz: f64,
    pub sleepers: usize,
    pub track_length_m: f64,
    pub dof_count: usize,
    pub steps: usize,
    pub dt_s: f64,
    pub duration_s: f64,
    pub speed_m_per_s: f64,
    pub wall_time_s: f64,
    pub derived: Derived,
}

/// Run a built model. `progress(step)` is called every 1000 steps.
pub fn simulate(
    model: &Model,
    title: &str,
    progress: &mut dyn FnMut(usize),
) -> Result<RunOutput, SolverError> {
    let start = Instant::now();
    let sys = &model.system;
    let mut state = static_equilibrium(sys)?;
    let static_loads = state.contact.clone();
    let mut hist = HistoryRecorder::new(sys, model.record_every, model.monitor_sleeper);
    let mut stats = ContactStats::new(sys.n_wheels());
    let mut integrator = Newmark::new(sys, model.newmark)?;
    {
        let mut recs: [&mut dyn Recorder; 2] = [&mut hist, &mut stats];
        integrator.record_initial(&state, &mut recs);
        integrator.run(&mut state, model.steps, &mut recs, progress)?;
    }
    let centre = sys.track.rail.length / 2.0;
    let d = sys.track.sleeper_positions[1] - sys.track.sleeper_positions[0];
    let mid = nearest_midspan(sys, centre);
    let k_mid = track_static_stiffness(sys, mid, static_loads[0])?;
    let k_above = track_static_stiffness(sys, mid + d / 2.0, static_loads[0])?;
    let history = hist.finish();
    let (std, p99) = contact_statistics(&history, sys.n_wheels());
    let summary = Summary {
        title: title.to_string(),
        contact_force_std_n: std,
        contact_force_p99_n: p99,
        peak_factor: stats
            .max_force_n
            .iter()
            .zip(&static_loads)
            .map(|(m, s)| m / s)
            .collect(),
        static_wheel_load_n: static_loads,
        track_static_stiffness_n_per_m: k_mid,
        track_static_stiffness_above_sleeper_n_per_m: k_above,
        foundation_series_stiffness_n_per_m: model.derived.foundation_series_stiffness_n_per_m,
        max_contact_force_n: stats.max_force_n.clone(),
        time_of_max_contact_force_s: stats.time_of_max_s.clone(),
        min_contact_force_n: stats.min_force_n.clone(),
        mean_contact_force_n: stats.mean_force_n.clone(),
        contact_loss_duration_s: stats.loss_duration_s.clone(),
        first_contact_loss_s: stats.first_loss_s.clone(),
        hertz_constant_n_per_m1_5: sys.hertz.constant,
        rail_modes: sys.track.n_modes(),
        highest_rail_mode_hz: sys.track.rail.highest_bending_frequency_hz(),
        sleepers: sys.track.n_sleepers(),
        track_length_m: sys.track.rail.length,
        dof_count: sys.n_dofs(),
        steps: model.steps,
        dt_s: model.newmark.dt,
        duration_s: model.steps as f64 * model.newmark.dt,
        speed_m_per_s: sys.speed,
        wall_time_s: start.elapsed().as_secs_f64(),
        derived: model.derived.clone(),
    };
    Ok(RunOutput {
        history,
        summary,
        final_state: state,
    })
}

/// Sample standard deviation and 99th percentile of each wheel's recorded
/// contact force (statrs).
fn contact_statistics(h: &History, n_wheels: usize) -> (Vec<f64>, Vec<f64>) {
    use statrs::statistics::{Data, OrderStatistics, Statistics};
    (1..=n_wheels)
        .map(|j| {
            let p = h
                .column(&format!("contact_force_n_w{j}"))
                .unwrap_or_default();
            let std = p.iter().std_dev();
            let p99 = Data::new(p).percentile(99);
            (if std.is_finite() { std } else { 0.0 }, p99)
        })
        .unzip()
}

/// Mid-span point between the two sleepers nearest to x.
fn nearest_midspan(sys: &crate::model::system::System, x: f64) -> f64 {
    let p = &sys.track.sleeper_positions;
    let d = p[1] - p[0];
    let i = ((x - p[0]) / d).floor().clamp(0.0, (p.len() - 2) as f64) as usize;
    p[i] + d / 2.0
}
