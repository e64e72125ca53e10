//! The scenario's run planned: its run section and output settings handed
//! to the one planner, [`crate::simulation::plan`], and the integrator and
//! recording settings.
//!
//! Positions are on the line: for a fixed track the line is the modelled
//! track (0..L); with `track.window = true` the line is unbounded, the
//! excitations lie anywhere on it and the modelled track is a window of N_s
//! sleepers around the wagon (its start, the track origin, advances by whole
//! bays). Sleeper k of the line sits at `(k + ½) d`.

use super::defaults as d;
use super::Scenario;
use crate::model::excitation::Context;
use crate::model::Operation;
use crate::results::SleeperLoadSettings;
use crate::simulation::plan::size_fixed_track;
use crate::simulation::{Plan, RunRequest};
use crate::simulation::{RunSettings, WindowSettings};
use crate::solver::newmark::NewmarkParams;

impl Scenario {
    /// Running speed V (m/s).
    pub fn speed_m_per_s(&self) -> f64 {
        self.run.speed_kmh / 3.6
    }

    /// Length of the modelled track (or window) L = N_s d (m).
    pub fn track_length_m(&self) -> f64 {
        self.model.track_length_m()
    }

    /// Number of sleepers of the modelled track (or window).
    pub fn n_sleepers(&self) -> usize {
        self.model.n_sleepers()
    }

    /// Number of rail modes.
    pub fn rail_modes(&self) -> usize {
        self.model.rail_modes()
    }

    /// How the sleeper loads are recorded, if they are: `[output]
    /// sleeper_loads`, by default on for a train of two or more vehicles.
    pub fn sleeper_load_settings(&self) -> Option<SleeperLoadSettings> {
        let train = self.model.train.len() > 1;
        self.output
            .sleeper_loads
            .unwrap_or(train)
            .then_some(SleeperLoadSettings {
                every: self.output.record_every,
                cycle_threshold_n: self.output.cycle_threshold_n,
            })
    }

    /// The track is a moving window.
    pub fn is_window(&self) -> bool {
        self.model.track.window
    }

    /// Wheel offsets from the vehicle reference point, rear first (m); one
    /// zero offset if the vehicle tables are inconsistent (validation reports it).
    pub fn wheel_offsets(&self) -> Vec<f64> {
        self.model
            .vehicle()
            .map(|v| v.wheel_offsets())
            .unwrap_or_else(|_| vec![0.0])
    }

    /// What the run section and `output.monitor_sleeper` ask of the
    /// planner (the 1-based sleeper of the file made 0-based here, once).
    pub fn run_request(&self) -> RunRequest {
        RunRequest {
            speed_m_per_s: self.speed_m_per_s(),
            duration_s: self.run.duration_s,
            distance_m: self.run.distance_m,
            start_position_m: self.run.start_position_m,
            monitor_sleeper: self.output.monitor_sleeper.map(|m| m.saturating_sub(1)),
            gravity_m_per_s2: self.run.gravity_m_per_s2,
            track_self_weight: self.run.track_self_weight,
        }
    }

    /// The run planned ([`Plan`]).
    pub fn plan(&self) -> Plan {
        Plan::new(&self.model, &self.run_request())
    }

    /// What the excitations see once the run is planned.
    pub fn excitation_context(&self) -> Context {
        let op = self.operation();
        self.model
            .excitation_context(Some(&op))
            .unwrap_or_else(|_| Context {
                default_position_m: self.model.default_defect_position_m(),
                path_m: op.path_m,
                wheels: 1,
                wheel_radius_m: crate::model::defaults::WHEEL_RADIUS_M,
                speed_m_per_s: op.speed_m_per_s,
                wheel_starts_m: Vec::new(),
            })
    }

    /// Leading-wheel position at t = 0 (m on the line)
    /// ([`Plan::start_position_m`]).
    pub fn start_position_m(&self) -> f64 {
        self.plan().start_position_m
    }

    /// Size a fixed track left without `track.sleepers`
    /// ([`size_fixed_track`]).
    pub(super) fn size_fixed_track(&mut self) {
        let req = self.run_request();
        size_fixed_track(&mut self.model, &req);
    }

    /// Smallest wheel distance from a rail end (m).
    pub fn end_margin_m(&self) -> f64 {
        self.model.track.end_margin_m()
    }

    /// Simulated time (s): `run.duration_s`; or `run.distance_m / V`; or
    /// until the rear wheel is 0.05 s of travel past the last defect; or
    /// 0.2 s ([`Plan::duration_s`]).
    pub fn duration_s(&self) -> f64 {
        self.plan().duration_s
    }

    /// Number of time steps: `round(duration / Δt)`.
    pub fn steps(&self) -> usize {
        (self.duration_s() / self.run.dt_s).round() as usize
    }

    /// The stretch of line the wheels cover (m; [`Plan::path_m`]).
    pub fn path_m(&self) -> (f64, f64) {
        self.plan().path_m
    }

    /// Where the modelled track starts on the line at t = 0 (m;
    /// [`Plan::track_origin_m`]).
    pub fn track_origin_m(&self) -> f64 {
        self.plan().track_origin_m
    }

    /// Monitored sleeper (0-based on the line; [`Plan::monitor_sleeper`]).
    pub fn monitor_sleeper(&self) -> usize {
        self.plan().monitor_sleeper
    }

    /// Speed, start, gravity, track origin and path for building the model.
    pub fn operation(&self) -> Operation {
        self.plan().operation
    }

    /// Integrator, recording and window settings of the run.
    pub fn settings(&self) -> RunSettings {
        RunSettings {
            newmark: NewmarkParams {
                dt: self.run.dt_s,
                beta: self.run.newmark_beta,
                gamma: self.run.newmark_gamma,
                contact_tolerance: self.run.contact_tolerance,
                max_iterations: d::CONTACT_ITERATIONS,
            },
            steps: self.steps(),
            record_every: self.output.record_every,
            anti_alias: self.output.anti_alias,
            impacts: self.impact,
            monitor_sleeper: self.monitor_sleeper(),
            settle_s: self.output.settle_s,
            sleeper_loads: self.sleeper_load_settings(),
            window: self.is_window().then(|| WindowSettings {
                front_margin_m: self.end_margin_m(),
            }),
        }
    }
}
