//! Run planning: where the vehicle starts, how long it runs, where the
//! track window starts and which sleeper is monitored, from a [`ModelSpec`]
//! and a [`RunRequest`] with documented defaults — the one planner of the
//! scenario loader, the jobs, sweeps and programs that build a model in
//! Rust.
//!
//! Positions are on the line: for a fixed track the line is the modelled
//! track (0..L); with `track.window = true` the line is unbounded, the
//! excitations lie anywhere on it and the modelled track is a window of N_s
//! sleepers around the wagon (its start, the track origin, advances by whole
//! bays). Sleeper k of the line (0-based) sits at `(k + ½) d`.

use crate::model::excitation::Context;
use crate::model::{ModelSpec, Operation};

/// Travel time (s) before the first and after the last discrete excitation.
pub const LEAD_TIME_S: f64 = 0.05;
/// Duration (s) of a run without discrete excitations.
pub const PERFECT_TRACK_DURATION_S: f64 = 0.2;

/// What a run asks for; `None` takes the planner's default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunRequest {
    /// Running speed V (m/s).
    pub speed_m_per_s: f64,
    /// Simulated time (s); before `distance_m`.
    pub duration_s: Option<f64>,
    /// Distance travelled (m); the time is `distance / V`.
    pub distance_m: Option<f64>,
    /// Leading-wheel position at t = 0 (m on the line).
    pub start_position_m: Option<f64>,
    /// The monitored sleeper, 0-based on the line.
    pub monitor_sleeper: Option<usize>,
    /// Gravitational acceleration (m/s²).
    pub gravity_m_per_s2: f64,
    /// Whether gravity loads the track's own masses too.
    pub track_self_weight: bool,
}

impl RunRequest {
    /// At `speed_m_per_s`, every other value the planner's default, gravity
    /// 9.81 m/s² on vehicle and track.
    pub fn at_speed(speed_m_per_s: f64) -> Self {
        RunRequest {
            speed_m_per_s,
            duration_s: None,
            distance_m: None,
            start_position_m: None,
            monitor_sleeper: None,
            gravity_m_per_s2: 9.81,
            track_self_weight: true,
        }
    }
}

/// A planned run: every value resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Leading-wheel position at t = 0 (m on the line).
    pub start_position_m: f64,
    /// Simulated time (s).
    pub duration_s: f64,
    /// The monitored sleeper (0-based on the line).
    pub monitor_sleeper: usize,
    /// Where the modelled track starts on the line at t = 0 (m).
    pub track_origin_m: f64,
    /// The stretch of line the wheels cover (m).
    pub path_m: (f64, f64),
    /// Speed, start, gravity, track origin and path for building the model.
    pub operation: Operation,
}

impl Plan {
    /// Plan `req` on `model` (its track sized: see [`size_fixed_track`]).
    pub fn new(model: &ModelSpec, req: &RunRequest) -> Plan {
        let p = Planner { model, req };
        let start_position_m = p.start_position_m();
        let track_origin_m = p.track_origin_m();
        let path_m = p.path_m();
        Plan {
            start_position_m,
            duration_s: p.duration_s(),
            monitor_sleeper: p.monitor_sleeper(),
            track_origin_m,
            path_m,
            operation: Operation {
                speed_m_per_s: req.speed_m_per_s,
                start_position_m,
                gravity_m_per_s2: req.gravity_m_per_s2,
                track_self_weight: req.track_self_weight,
                track_origin_m,
                path_m,
            },
        }
    }

    /// Time steps of Δt `dt_s`: `round(duration / Δt)`.
    pub fn steps(&self, dt_s: f64) -> usize {
        (self.duration_s / dt_s).round() as usize
    }
}

/// The planner's rules on a model and a request.
struct Planner<'a> {
    pub model: &'a ModelSpec,
    pub req: &'a RunRequest,
}

impl Planner<'_> {
    fn speed(&self) -> f64 {
        self.req.speed_m_per_s
    }

    fn window(&self) -> bool {
        self.model.track.window
    }

    /// Distance from the rear to the leading wheel (m).
    pub fn wheel_span_m(&self) -> f64 {
        self.model.wheel_span_m()
    }

    /// Positions (m) of the discrete excitations (defects), which the run is
    /// planned around: as given, or the mid-span nearest the track centre.
    pub fn discrete_positions(&self) -> impl Iterator<Item = f64> + '_ {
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

    /// Leading-wheel position at t = 0 (m on the line): as requested, or
    /// [`LEAD_TIME_S`] of travel before the first defect; without defects,
    /// the travel is centred on a fixed track, and a window run starts with
    /// the rear wheel at x = 0.
    pub fn start_position_m(&self) -> f64 {
        self.req.start_position_m.unwrap_or_else(|| {
            let first = self.discrete_positions().fold(f64::INFINITY, f64::min);
            if first.is_finite() {
                first - LEAD_TIME_S * self.speed()
            } else if self.window() {
                self.wheel_span_m()
            } else {
                0.5 * (self.model.track_length_m() + self.wheel_span_m()
                    - self.speed() * self.duration_s())
            }
        })
    }

    /// Simulated time (s): as requested; or `distance / V`; or until the
    /// rear wheel is [`LEAD_TIME_S`] of travel past the last defect; or
    /// [`PERFECT_TRACK_DURATION_S`] (also at zero speed).
    pub fn duration_s(&self) -> f64 {
        if let Some(t) = self.req.duration_s {
            return t;
        }
        let v = self.speed();
        if let Some(dist) = self.req.distance_m {
            if v > 0.0 {
                return dist / v;
            }
        }
        let last = self.discrete_positions().fold(f64::NEG_INFINITY, f64::max);
        if !last.is_finite() || v <= 0.0 {
            return PERFECT_TRACK_DURATION_S;
        }
        let x0 = self.start_position_m();
        // The rear wheel at x0 − span must reach last + lead·V.
        (last + LEAD_TIME_S * v - (x0 - self.wheel_span_m())) / v
    }

    /// The stretch of line the wheels cover, with the end margin on both
    /// sides for a window (m); the modelled track for a fixed one.
    pub fn path_m(&self) -> (f64, f64) {
        if !self.window() {
            return (0.0, self.model.track_length_m());
        }
        let x0 = self.start_position_m();
        let m = self.model.track.end_margin_m();
        let end = x0 + self.speed() * self.duration_s();
        (x0 - self.wheel_span_m() - m, end + m)
    }

    /// Where the modelled track starts on the line at t = 0 (m): 0 for a
    /// fixed track; for a window a whole number of bays, with the leading
    /// wheel within one bay behind `L − end margin`.
    pub fn track_origin_m(&self) -> f64 {
        if !self.window() {
            return 0.0;
        }
        let dd = self.model.track.sleeper_spacing_m;
        let front = self.model.track_length_m() - self.model.track.end_margin_m();
        dd * ((self.start_position_m() - front) / dd).ceil()
    }

    /// Monitored sleeper (0-based on the line): as requested, or the one
    /// nearest the first defect, else the one the leading wheel passes at
    /// mid-run (a sleeper whose passage lies in the steady state, which
    /// spectra and the layer histories need; on a window run any other
    /// sleeper is at rest outside the window most of the time).
    pub fn monitor_sleeper(&self) -> usize {
        let spacing = self.model.track.sleeper_spacing_m;
        let last = if self.window() {
            usize::MAX
        } else {
            self.model.n_sleepers().saturating_sub(1)
        };
        self.req.monitor_sleeper.unwrap_or_else(|| {
            let x = self.discrete_positions().next().unwrap_or_else(|| {
                self.start_position_m() + 0.5 * self.speed() * self.duration_s()
            });
            (((x / spacing) - 0.5).round().max(0.0) as usize).min(last)
        })
    }
}

/// Size a fixed track that `model` leaves without `track.sleepers` by the
/// window criterion applied to the whole run: the shortest track (at least
/// the window of the wheel span, `ceil((span + 2 m)/d) + 1`) on which every
/// wheel keeps the end margin `m` from both rail ends for the whole run.
/// The start and the default defect positions may move with the track (a
/// defect at its centre, a travel centred on it), so the size is found by
/// growing the track until the run fits; if it cannot (an explicit start
/// too near x = 0, or more than
/// [`MAX_SLEEPERS`](crate::model::track::MAX_SLEEPERS) sleepers), the last
/// size is kept and the placement check reports the rule broken.
pub fn size_fixed_track(model: &mut ModelSpec, req: &RunRequest) {
    use crate::model::track::{window_sleepers, MAX_SLEEPERS};
    if model.track.window || model.track.sleepers.is_some() {
        return;
    }
    let spacing = model.track.sleeper_spacing_m;
    let margin = model.track.end_margin_m();
    let span = model.wheel_span_m();
    // How far (m) the run overshoots the margin at either end with n sleepers.
    let deficit = |model: &mut ModelSpec, n: usize| {
        model.track.sleepers = Some(n);
        let p = Planner {
            model: &*model,
            req,
        };
        let x0 = p.start_position_m();
        let front = x0 + req.speed_m_per_s * p.duration_s() + margin - model.track_length_m();
        let rear = margin - (x0 - span);
        (front, rear)
    };
    let mut n = window_sleepers(span, margin, spacing);
    for _ in 0..64 {
        let (front, rear) = deficit(model, n);
        let worst = front.max(rear);
        if !worst.is_finite() || worst <= 0.0 || n >= MAX_SLEEPERS {
            break;
        }
        // The deficit shrinks by `rate` per metre of added track (1 for
        // a fixed start, ½ when the run is centred on the track).
        let (f2, r2) = deficit(model, n + 2);
        let drop = if front >= rear { front - f2 } else { rear - r2 };
        let rate = drop / (2.0 * spacing);
        if rate.is_nan() || rate <= 1e-6 {
            break;
        }
        let grow = (worst / (rate * spacing) - 1e-9).ceil().max(1.0) as usize;
        n = (n + grow).min(MAX_SLEEPERS);
    }
    model.track.sleepers = Some(n);
}
