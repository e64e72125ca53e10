//! One time-domain run: static equilibrium → Newmark time loop with
//! observers → summary. Plain values in, plain values out; no files.

use std::time::Instant;

use crate::analysis::impact::{first_positive_peak, jenkins_reference, p2_mode, ImpactOptions};
use crate::analysis::impact_recorder::ImpactRecorder;
use crate::error::Result;
use crate::model::system::System;
use crate::results::{
    Channel, ContactStats, GapRecorder, History, HistoryRecorder, RowSink, SleeperLoadRecorder,
    SleeperLoadSettings,
};
use crate::solver::newmark::{Newmark, NewmarkParams};
use crate::solver::observe::{notify, Control, Observer};
use crate::solver::statics::{static_equilibrium, track_static_stiffness};
pub use crate::solver::window::WindowSettings;
use crate::solver::State;

pub mod plan;
pub mod summary;
pub use plan::{Plan, RunRequest};
pub use summary::{RunSummary, Timing};

/// How to run a built system.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Newmark-β parameters and the contact Newton's limits.
    pub newmark: NewmarkParams,
    /// Number of time steps.
    pub steps: usize,
    /// Record every n-th step in the history.
    pub record_every: usize,
    /// Low-pass the written history before decimating it
    /// ([`crate::results::decimate`]).
    pub anti_alias: bool,
    /// Sleeper whose bed layers are recorded (0-based on the line: the
    /// sleeper at `(i + ½) d`).
    pub monitor_sleeper: usize,
    /// The track is a window moving with the wagon.
    pub window: Option<WindowSettings>,
    /// How P1 and P2 are read from the contact forces.
    pub impacts: ImpactOptions,
    /// Where the settled window of `summary.json` `readings` starts (s);
    /// `None`: half-way through the run.
    pub settle_s: Option<f64>,
    /// Record every sleeper's loads (`summary.json` `sleeper_loads`); on by
    /// default for a train.
    pub sleeper_loads: Option<SleeperLoadSettings>,
}

/// A system ready to run.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// Title of the run.
    pub title: String,
    /// The resolved operating values in words (for reports).
    pub subtitle: String,
    /// The assembled system.
    pub system: System,
    /// The run's settings.
    pub settings: RunSettings,
}

/// Everything a run produces.
#[derive(Debug)]
pub struct RunOutput {
    /// The recorded history.
    pub history: History,
    /// The summary (`summary.json`).
    pub summary: RunSummary,
    /// Wall times.
    pub timing: Timing,
    /// The state at the end.
    pub final_state: State,
}

impl Simulation {
    /// The integrator of this run, started from the static equilibrium (and
    /// the window set up, if the track moves with the wagon): the loop that
    /// [`Simulation::run`], `trackdyn bench` and the benchmarks drive.
    pub fn integrator(&self) -> Result<Newmark> {
        let state = static_equilibrium(&self.system)?;
        let mut nm = Newmark::new(self.system.clone(), self.settings.newmark, state)?;
        if let Some(w) = self.settings.window {
            nm = nm.with_window(w)?;
        }
        Ok(nm)
    }

    /// Warnings of the built model (the time step against the highest rail
    /// mode kept), as `summary.json` `warnings` carries them.
    pub fn model_warnings(&self) -> Vec<String> {
        crate::solver::newmark::time_step_warning(
            self.system.track.rail.highest_bending_frequency_hz(),
            self.settings.newmark.dt,
        )
        .into_iter()
        .collect()
    }

    /// Static equilibrium, then the time loop. `observers` see the initial
    /// state and every step, after the built-in recorders (history and
    /// contact statistics); any of them can stop the run early.
    pub fn run(&self, observers: &mut [&mut dyn Observer]) -> Result<RunOutput> {
        self.run_streaming(observers, None)
    }

    /// [`Simulation::run`] with the history's rows also streamed to `sink`
    /// (`history.csv` and `history.npy` as the run goes); the channels of a
    /// step are evaluated once for the sink and the in-memory history.
    pub fn run_streaming(
        &self,
        observers: &mut [&mut dyn Observer],
        sink: Option<&mut dyn RowSink>,
    ) -> Result<RunOutput> {
        let start = Instant::now();
        let sys = &self.system;
        let set = &self.settings;
        let mut nm = self.integrator()?;
        let static_loads = nm.state().contact.clone();
        let mut hist = HistoryRecorder::new(
            Channel::standard(sys, set.monitor_sleeper),
            set.record_every,
            set.newmark.dt,
        );
        if let Some(sink) = sink {
            hist = hist.with_sink(sink);
        }
        let mut stats = ContactStats::new(sys.n_wheels(), set.record_every);
        let duration = set.steps as f64 * set.newmark.dt;
        // The P2 mode (for the P2 filter's defaults and the Jenkins
        // reference) only where there is an impact to read.
        let defects = ImpactRecorder::has_spans(sys, duration);
        let p2 = if defects && (set.impacts.needs_p2_mode() || has_dipped_joint(sys)) {
            p2_mode(sys)?
        } else {
            None
        };
        let impact_settings = set.impacts.resolve(p2.as_ref().map(|m| m.frequency_hz));
        let mut impacts = ImpactRecorder::new(sys, duration, impact_settings);
        let mut gaps = GapRecorder::new(&sys.track.gaps);
        let mut loads = set
            .sleeper_loads
            .map(|l| SleeperLoadRecorder::new(l, &static_loads));
        let setup = start.elapsed().as_secs_f64();
        let loop_start = Instant::now();
        let outcome = {
            let mut all: Vec<&mut dyn Observer> = vec![&mut hist, &mut stats, &mut impacts];
            if !sys.track.gaps.is_empty() {
                all.push(&mut gaps);
            }
            if let Some(l) = loads.as_mut() {
                all.push(l);
            }
            all.extend(observers.iter_mut().map(|o| &mut **o as &mut dyn Observer));
            if notify(&mut all, &nm.view()) == Control::Stop {
                crate::solver::newmark::Outcome {
                    steps: 0,
                    stopped: set.steps > 0,
                }
            } else {
                nm.run(set.steps, &mut all)?
            }
        };
        let integration = loop_start.elapsed().as_secs_f64();
        let centre = sys.track.rail.length / 2.0;
        let d = sys.track.sleeper_positions[1] - sys.track.sleeper_positions[0];
        let mid = nearest_midspan(sys, centre);
        let k_mid = track_static_stiffness(sys, mid, static_loads[0])?;
        let k_above = track_static_stiffness(sys, mid + d / 2.0, static_loads[0])?;
        let history = hist.finish();
        let end = nm.state().t;
        let impacts = impacts.finish(end);
        let t_hist = history.column("time_s").unwrap_or_default();
        let first_positive_peak = (0..sys.n_wheels())
            .map(|j| {
                let f = history
                    .channel(&Channel::ContactForce { wheel: j.into() })
                    .map(|c| c.to_vec())
                    .unwrap_or_default();
                first_positive_peak(&t_hist, &f, static_loads[j], 0.05)
            })
            .collect();
        let jenkins = jenkins_reference(sys, &static_loads, p2.as_ref())?;
        let first_defect: Vec<Option<f64>> = impacts
            .iter()
            .map(|w| {
                w.impacts
                    .iter()
                    .filter(|i| i.cause.starts_with("excitation"))
                    .map(|i| i.meets_defect_s)
                    .next()
            })
            .collect();
        let readings = crate::analysis::readings::readings(&history, &first_defect, set.settle_s);
        let (std, p99) = stats.std_and_p99();
        let steps = outcome.steps;
        let mut summary = RunSummary {
            title: self.title.clone(),
            subtitle: self.subtitle.clone(),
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
            foundation_series_stiffness_n_per_m: sys.derived.foundation_series_stiffness_n_per_m,
            max_contact_force_n: stats.max_force_n.clone(),
            time_of_max_contact_force_s: stats.time_of_max_s.clone(),
            min_contact_force_n: stats.min_force_n.clone(),
            mean_contact_force_n: stats.mean_force_n.clone(),
            contact_loss_duration_s: stats.loss_duration_s.clone(),
            impacts,
            impact_settings,
            first_positive_peak,
            jenkins,
            table2_impulses: sys.impulses(),
            first_contact_loss_s: stats.first_loss_s.clone(),
            hertz_constant_n_per_m1_5: sys.hertz.constant,
            rail_modes: sys.track.n_modes(),
            highest_rail_mode_hz: sys.track.rail.highest_bending_frequency_hz(),
            sleepers: sys.track.n_sleepers(),
            monitored_sleeper: set.monitor_sleeper + 1,
            // On the track (a moving window's sleepers are numbered along
            // the whole track, as in `run.json`).
            monitored_sleeper_position_m: (set.monitor_sleeper as f64 + 0.5)
                * sys
                    .track
                    .sleeper_positions
                    .get(1)
                    .map_or(0.0, |x1| x1 - sys.track.sleeper_positions[0]),
            track_length_m: sys.track.rail.length,
            dof_count: sys.n_dofs(),
            steps,
            dt_s: set.newmark.dt,
            duration_s: steps as f64 * set.newmark.dt,
            speed_m_per_s: sys.speed,
            stopped_early: outcome.stopped,
            readings,
            warnings: self.model_warnings(),
            derived: sys.derived.clone(),
            track_profile: match &sys.line {
                Some(l) => l.profile(),
                None => crate::model::track::profile(&sys.track),
            },
            gaps: gaps.finish(end),
            sleeper_loads: loads.map(|l| l.finish(d)),
            axles: Vec::new(),
        };
        summary.axles = summary::axles(sys, &summary);
        let wall = start.elapsed().as_secs_f64();
        let per_step = integration / steps.max(1) as f64;
        let timing = Timing {
            wall_time_s: wall,
            setup_s: setup,
            integration_s: integration,
            steps_per_s: if per_step > 0.0 { 1.0 / per_step } else { 0.0 },
            real_time_factor: if integration > 0.0 {
                steps as f64 * set.newmark.dt / integration
            } else {
                0.0
            },
            threads: rayon::current_num_threads(),
        };
        let (_, final_state) = nm.into_parts();
        Ok(RunOutput {
            history,
            summary,
            timing,
            final_state,
        })
    }
}

fn has_dipped_joint(sys: &System) -> bool {
    sys.excitations.iter().any(|e| e.dipped_joint().is_some())
}

/// Mid-span point between the two sleepers nearest to x.
fn nearest_midspan(sys: &System, x: f64) -> f64 {
    let p = &sys.track.sleeper_positions;
    let d = p[1] - p[0];
    let i = ((x - p[0]) / d).floor().clamp(0.0, (p.len() - 2) as f64) as usize;
    p[i] + d / 2.0
}
