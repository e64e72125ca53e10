//! Run planning: where the wagon starts, how long it runs, where the track
//! window starts, which sleeper is monitored, from the scenario's values and
//! documented defaults.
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

    fn wheel_span_m(&self) -> f64 {
        let o = self.wheel_offsets();
        o[o.len() - 1] - o[0]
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

    /// Positions (m) of the discrete excitations (defects), which the run is
    /// planned around: as given, or the mid-span nearest the track centre.
    fn discrete_positions(&self) -> impl Iterator<Item = f64> + '_ {
        let centre = self.model.default_defect_position_m();
        self.model
            .excitations
            .iter()
            .filter(|e| e.is_discrete())
            .map(move |e| {
                let ctx = Context {
                    default_position_m: centre,
                    path_m: (0.0, 0.0),
                    wheels: 1,
                    wheel_radius_m: 1.0,
                    speed_m_per_s: 0.0,
                    wheel_starts_m: Vec::new(),
                };
                e.position(&ctx)
            })
    }

    /// Leading-wheel position at t = 0 (m on the line): `run.start_position_m`,
    /// or [`d::LEAD_TIME_S`] of travel before the first defect; without
    /// defects, the travel is centred on a fixed track, and a window run
    /// starts with the rear wheel at x = 0.
    pub fn start_position_m(&self) -> f64 {
        self.run.start_position_m.unwrap_or_else(|| {
            let first = self.discrete_positions().fold(f64::INFINITY, f64::min);
            if first.is_finite() {
                first - d::LEAD_TIME_S * self.speed_m_per_s()
            } else if self.is_window() {
                self.wheel_span_m()
            } else {
                0.5 * (self.track_length_m() + self.wheel_span_m()
                    - self.speed_m_per_s() * self.duration_s())
            }
        })
    }

    /// Size a fixed track that the scenario leaves without `track.sleepers`
    /// by the window criterion applied to the whole run: the shortest track
    /// (at least the window of the wheel span, `ceil((span + 2 m)/d) + 1`)
    /// on which every wheel keeps the end margin `m` from both rail ends for
    /// the whole run. The start and the default defect positions may move
    /// with the track (a defect at its centre, a travel centred on it), so
    /// the size is found by growing the track until the run fits; if it
    /// cannot (an explicit start too near x = 0, or more than
    /// [`MAX_SLEEPERS`](crate::model::track::MAX_SLEEPERS) sleepers), the
    /// last size is kept and the placement check reports the rule broken.
    pub(super) fn size_fixed_track(&mut self) {
        use crate::model::track::{window_sleepers, MAX_SLEEPERS};
        if self.is_window() || self.model.track.sleepers.is_some() {
            return;
        }
        let spacing = self.model.track.sleeper_spacing_m;
        let margin = self.end_margin_m();
        let span = self.wheel_span_m();
        // How far (m) the run overshoots the margin at either end with n sleepers.
        let deficit = |s: &mut Self, n: usize| {
            s.model.track.sleepers = Some(n);
            let x0 = s.start_position_m();
            let front = x0 + s.speed_m_per_s() * s.duration_s() + margin - s.track_length_m();
            let rear = margin - (x0 - span);
            (front, rear)
        };
        let mut n = window_sleepers(span, margin, spacing);
        for _ in 0..64 {
            let (front, rear) = deficit(self, n);
            let worst = front.max(rear);
            if !worst.is_finite() || worst <= 0.0 || n >= MAX_SLEEPERS {
                break;
            }
            // The deficit shrinks by `rate` per metre of added track (1 for
            // a fixed start, ½ when the run is centred on the track).
            let (f2, r2) = deficit(self, n + 2);
            let drop = if front >= rear { front - f2 } else { rear - r2 };
            let rate = drop / (2.0 * spacing);
            if rate.is_nan() || rate <= 1e-6 {
                break;
            }
            let grow = (worst / (rate * spacing) - 1e-9).ceil().max(1.0) as usize;
            n = (n + grow).min(MAX_SLEEPERS);
        }
        self.model.track.sleepers = Some(n);
    }

    /// Smallest wheel distance from a rail end (m).
    pub fn end_margin_m(&self) -> f64 {
        self.model.track.end_margin_m()
    }

    /// Simulated time (s): `run.duration_s`; or `run.distance_m / V`; or
    /// until the rear wheel is [`d::LEAD_TIME_S`] of travel past the last
    /// defect; or [`d::PERFECT_TRACK_DURATION_S`] (also at zero speed).
    pub fn duration_s(&self) -> f64 {
        if let Some(t) = self.run.duration_s {
            return t;
        }
        let v = self.speed_m_per_s();
        if let Some(dist) = self.run.distance_m {
            if v > 0.0 {
                return dist / v;
            }
        }
        let last = self.discrete_positions().fold(f64::NEG_INFINITY, f64::max);
        if !last.is_finite() || v <= 0.0 {
            return d::PERFECT_TRACK_DURATION_S;
        }
        let x0 = self.start_position_m();
        // The rear wheel at x0 − span must reach last + lead·V.
        (last + d::LEAD_TIME_S * v - (x0 - self.wheel_span_m())) / v
    }

    /// Number of time steps: `round(duration / Δt)`.
    pub fn steps(&self) -> usize {
        (self.duration_s() / self.run.dt_s).round() as usize
    }

    /// The stretch of line the wheels cover, with the end margin on both sides
    /// for a window (m); the modelled track for a fixed one.
    pub fn path_m(&self) -> (f64, f64) {
        if !self.is_window() {
            return (0.0, self.track_length_m());
        }
        let x0 = self.start_position_m();
        let m = self.end_margin_m();
        let end = x0 + self.speed_m_per_s() * self.duration_s();
        (x0 - self.wheel_span_m() - m, end + m)
    }

    /// Where the modelled track starts on the line at t = 0 (m): 0 for a
    /// fixed track; for a window a whole number of bays, with the leading
    /// wheel within one bay behind `L − end margin`.
    pub fn track_origin_m(&self) -> f64 {
        if !self.is_window() {
            return 0.0;
        }
        let dd = self.model.track.sleeper_spacing_m;
        let front = self.track_length_m() - self.end_margin_m();
        dd * ((self.start_position_m() - front) / dd).ceil()
    }

    /// Monitored sleeper (0-based on the line): `output.monitor_sleeper − 1`,
    /// or the one nearest the first defect, else the one the leading wheel
    /// passes at mid-run (a sleeper whose passage lies in the steady state,
    /// which spectra and the layer histories need; on a window run any
    /// other sleeper is at rest outside the window most of the time).
    pub fn monitor_sleeper(&self) -> usize {
        let spacing = self.model.track.sleeper_spacing_m;
        let last = if self.is_window() {
            usize::MAX
        } else {
            self.n_sleepers().saturating_sub(1)
        };
        self.output
            .monitor_sleeper
            .map(|m| m - 1)
            .unwrap_or_else(|| {
                let x = self.discrete_positions().next().unwrap_or_else(|| {
                    self.start_position_m() + 0.5 * self.speed_m_per_s() * self.duration_s()
                });
                (((x / spacing) - 0.5).round().max(0.0) as usize).min(last)
            })
    }

    /// Speed, start, gravity, track origin and path for building the model.
    pub fn operation(&self) -> Operation {
        Operation {
            speed_m_per_s: self.speed_m_per_s(),
            start_position_m: self.start_position_m(),
            gravity_m_per_s2: self.run.gravity_m_per_s2,
            track_self_weight: self.run.track_self_weight,
            track_origin_m: self.track_origin_m(),
            path_m: self.path_m(),
        }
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
            impacts: crate::analysis::impact::ImpactOptions {
                p1_window_s: self.impact.p1_window_s,
                p2_window_s: self.impact.p2_window_s,
                cutoff_hz: self.impact.cutoff_hz,
            },
            monitor_sleeper: self.monitor_sleeper(),
            settle_s: self.output.settle_s,
            window: self.is_window().then(|| WindowSettings {
                front_margin_m: self.end_margin_m(),
            }),
        }
    }
}
