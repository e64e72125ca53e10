//! Run planning: where the wagon starts, how long it runs, which sleeper is
//! monitored, from the scenario's values and documented defaults.

use super::defaults as d;
use super::Scenario;
use crate::model::excitation::Context;
use crate::model::Operation;
use crate::simulation::RunSettings;
use crate::solver::newmark::NewmarkParams;

impl Scenario {
    /// Running speed V (m/s).
    pub fn speed_m_per_s(&self) -> f64 {
        self.run.speed_kmh / 3.6
    }

    /// Modelled track length L = N_s d (m).
    pub fn track_length_m(&self) -> f64 {
        self.model.track.length_m()
    }

    /// Number of rail modes.
    pub fn rail_modes(&self) -> usize {
        self.model.track.rail_modes()
    }

    /// Wheel offsets from the vehicle reference point, rear first (m); one
    /// zero offset if the vehicle tables are inconsistent (validation reports it).
    pub fn wheel_offsets(&self) -> Vec<f64> {
        self.model
            .vehicle()
            .map(|v| v.wheel_offsets())
            .unwrap_or_else(|_| vec![0.0])
    }

    fn wheel_span_m(&self) -> f64 {
        let o = self.wheel_offsets();
        o[o.len() - 1] - o[0]
    }

    /// What the excitations see (positions default to the track centre).
    pub fn excitation_context(&self) -> Context {
        let radius = self
            .model
            .vehicle()
            .map(|v| v.wheel_radius_m())
            .unwrap_or(crate::model::defaults::WHEEL_RADIUS_M);
        Context {
            track_length_m: self.track_length_m(),
            wheels: self.wheel_offsets().len(),
            wheel_radius_m: radius,
            speed_m_per_s: self.speed_m_per_s(),
        }
    }

    fn excitation_positions(&self) -> impl Iterator<Item = f64> + '_ {
        let ctx = self.excitation_context();
        self.model.excitations.iter().map(move |e| e.position(&ctx))
    }

    /// Leading-wheel position at t = 0 (m): `run.start_position_m`, or
    /// [`d::LEAD_TIME_S`] of travel before the first excitation; without
    /// excitations the wagon's travel is centred on the track.
    pub fn start_position_m(&self) -> f64 {
        self.run.start_position_m.unwrap_or_else(|| {
            let first = self.excitation_positions().fold(f64::INFINITY, f64::min);
            if first.is_finite() {
                first - d::LEAD_TIME_S * self.speed_m_per_s()
            } else {
                0.5 * (self.track_length_m() + self.wheel_span_m()
                    - self.speed_m_per_s() * self.duration_s())
            }
        })
    }

    /// Smallest wheel distance from a rail end (m).
    pub fn end_margin_m(&self) -> f64 {
        self.model.track.end_margin_m()
    }

    /// Simulated time (s): `run.duration_s`, or until the rear wheel is
    /// [`d::LEAD_TIME_S`] of travel past the last excitation, or
    /// [`d::PERFECT_TRACK_DURATION_S`] without excitations (or at zero speed).
    pub fn duration_s(&self) -> f64 {
        if let Some(t) = self.run.duration_s {
            return t;
        }
        let v = self.speed_m_per_s();
        if self.model.excitations.is_empty() || v <= 0.0 {
            return d::PERFECT_TRACK_DURATION_S;
        }
        let last = self
            .excitation_positions()
            .fold(f64::NEG_INFINITY, f64::max);
        let x0 = self.start_position_m();
        // The rear wheel at x0 − span must reach last + lead·V.
        (last + d::LEAD_TIME_S * v - (x0 - self.wheel_span_m())) / v
    }

    /// Number of time steps: `round(duration / Δt)`.
    pub fn steps(&self) -> usize {
        (self.duration_s() / self.run.dt_s).round() as usize
    }

    /// Monitored sleeper (0-based): `output.monitor_sleeper − 1`, or the one
    /// nearest the first excitation, else the one under the leading wheel at
    /// t = 0.
    pub fn monitor_sleeper(&self) -> usize {
        let ns = self.model.track.sleepers;
        let spacing = self.model.track.sleeper_spacing_m;
        self.output
            .monitor_sleeper
            .map(|m| m - 1)
            .unwrap_or_else(|| {
                let x = self
                    .excitation_positions()
                    .next()
                    .unwrap_or_else(|| self.start_position_m());
                (((x / spacing) - 0.5).round().max(0.0) as usize).min(ns.saturating_sub(1))
            })
    }

    /// Speed, start and gravity for building the model.
    pub fn operation(&self) -> Operation {
        Operation {
            speed_m_per_s: self.speed_m_per_s(),
            start_position_m: self.start_position_m(),
            gravity_m_per_s2: self.run.gravity_m_per_s2,
        }
    }

    /// Integrator and recording settings of the run.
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
            monitor_sleeper: self.monitor_sleeper(),
        }
    }
}
