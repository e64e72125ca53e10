//! The scenario file: its sections and keys (TOML, SI units in every key
//! name, unknown keys rejected). The model sections are the model's own
//! parameter types ([`ModelSpec`]); this module adds `title`, `[run]` and
//! `[output]`.

use serde::{Deserialize, Serialize};

use super::defaults as d;
use crate::model::ModelSpec;

/// A complete study of one run: what to model, how to run it, what to record.
/// (Deserialized section by section by [`Scenario::from_toml_str`], so that
/// every error names its key path; serialized as one file.)
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Scenario {
    /// Free text naming the study; the resolved values are added to it in
    /// reports (see [`Scenario::subtitle`]).
    #[serde(default)]
    pub title: String,
    /// Speed, duration, time step and the run's options.
    pub run: RunSpec,
    #[serde(flatten)]
    /// The wagon and track.
    pub model: ModelSpec,
    #[serde(default)]
    /// What the run writes.
    pub output: OutputSpec,
    /// How P1 and P2 are read (`[impact]`; see
    /// [`crate::analysis::impact`]).
    #[serde(default)]
    pub impact: crate::analysis::impact::ImpactOptions,
}

/// Every top-level key a scenario file may hold.
pub const TOP_LEVEL_KEYS: [&str; 20] = [
    "title",
    "run",
    "output",
    "impact",
    "wagon",
    "single_wheel",
    "vehicle_types",
    "train",
    "track",
    "rail",
    "pad",
    "fastener",
    "sleeper",
    "ballast",
    "subballast",
    "subgrade",
    "ballast_support",
    "rail_seat",
    "contact",
    "excitation",
];

/// How to run: speed, time, integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Running speed (km/h).
    pub speed_kmh: f64,
    /// Simulated time (s). Default: until the rear wheel is 0.05 s of travel
    /// past the last excitation; without excitations, 0.2 s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// Distance run (m), instead of `duration_s`: duration = distance / V.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance_m: Option<f64>,
    /// Time step Δt (s). Default [`d::DT_S`].
    #[serde(default = "d::dt")]
    pub dt_s: f64,
    /// Position of the leading wheel at t = 0 (m). Default: 0.05 s of travel
    /// before the first excitation; without excitations the travel is centred.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start_position_m: Option<f64>,
    /// Gravity on every mass (m/s²). Default [`d::GRAVITY_M_PER_S2`].
    #[serde(default = "d::gravity")]
    pub gravity_m_per_s2: f64,
    /// Gravity on the track's own masses too. Default true; false loads the
    /// vehicle only.
    #[serde(default = "d::track_self_weight")]
    pub track_self_weight: bool,
    /// Newmark β. Default 1/4 (average acceleration).
    #[serde(default = "d::beta")]
    pub newmark_beta: f64,
    /// Newmark γ. Default 1/2.
    #[serde(default = "d::gamma")]
    pub newmark_gamma: f64,
    /// Contact force tolerance relative to the largest static wheel load.
    /// Default [`d::CONTACT_TOLERANCE`].
    #[serde(default = "d::contact_tolerance")]
    pub contact_tolerance: f64,
}

/// What to record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Record every n-th step in `history.csv`. Default [`d::RECORD_EVERY`].
    #[serde(default = "d::record_every")]
    pub record_every: usize,
    /// Low-pass filter the history before keeping every `record_every`-th
    /// step ([`crate::results::decimate`]: a 60 dB Kaiser FIR, passband to
    /// 0.8 × the recorded Nyquist frequency), so that `history.csv` and
    /// `history.npy` suit spectra (`spectrum --from`). Off by default: a
    /// filtered history no longer holds the sampled peaks (P1 is read from
    /// every step either way, and the figures and `summary.json` use the
    /// unfiltered samples).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub anti_alias: bool,
    /// Sleeper (1-based) whose layers are recorded; default: nearest the
    /// first excitation, else under the leading wheel at t = 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monitor_sleeper: Option<usize>,
    /// The time shown before and after the impact in the impact charts
    /// (s). Default [`crate::report::run::IMPACT_WINDOW_S`]: 12 ms before,
    /// 38 ms after.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impact_window_s: Option<[f64; 2]>,
    /// Where the settled window of `summary.json` `readings` starts (s);
    /// default half-way through the run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settle_s: Option<f64>,
    /// Record every sleeper's rail-seat and support loads and count its
    /// load cycles (`summary.json` `sleeper_loads`, the `sleeper_loads`
    /// figure), sampled every `record_every` steps. Default: on for a
    /// train of two or more vehicles, off otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sleeper_loads: Option<bool>,
    /// Rail-seat load cycles are counted above this range (N). Default:
    /// 10 % of the mean static wheel load.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycle_threshold_n: Option<f64>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            record_every: d::RECORD_EVERY,
            anti_alias: false,
            monitor_sleeper: None,
            impact_window_s: None,
            settle_s: None,
            sleeper_loads: None,
            cycle_threshold_n: None,
        }
    }
}
