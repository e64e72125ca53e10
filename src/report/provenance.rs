//! `run.json`: where an output came from (tool, version, command line,
//! overrides) and where things were in the run (wheels, excitations,
//! monitored sleeper). Deterministic: no times, no host names.

use serde::Serialize;

use crate::scenario::Scenario;

/// A wheel at the start of the run.
#[derive(Debug, Clone, Serialize)]
pub struct WheelInfo {
    /// 1-based, rear first.
    pub wheel: usize,
    /// Offset from the leading wheel (m, negative behind it).
    pub offset_from_leading_m: f64,
    /// Rail position at t = 0 (m).
    pub start_position_m: f64,
}

/// An excitation as it was resolved.
#[derive(Debug, Clone, Serialize)]
pub struct ExcitationInfo {
    pub kind: String,
    pub description: String,
    /// Rail position (m) of `position_m` after defaults.
    pub position_m: f64,
    /// Stretch of rail it occupies (m).
    pub extent_m: (f64, f64),
}

/// The monitored sleeper.
#[derive(Debug, Clone, Serialize)]
pub struct MonitoredSleeper {
    /// 1-based.
    pub index: usize,
    pub position_m: f64,
}

/// The provenance of an output directory.
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    pub tool: &'static str,
    pub version: &'static str,
    /// The command line, as given.
    pub command: Vec<String>,
    pub scenario_file: Option<String>,
    pub overrides: Vec<String>,
    pub title: String,
    pub subtitle: String,
    pub speed_m_per_s: f64,
    pub duration_s: f64,
    pub dt_s: f64,
    pub steps: usize,
    pub track_length_m: f64,
    pub sleepers: usize,
    pub rail_modes: usize,
    /// 1-based; the wheels are numbered from the rear.
    pub leading_wheel: usize,
    pub wheels: Vec<WheelInfo>,
    pub excitations: Vec<ExcitationInfo>,
    pub monitored_sleeper: MonitoredSleeper,
}

impl Provenance {
    /// The provenance of a run of `sc` started by `command`.
    pub fn new(
        sc: &Scenario,
        command: &[String],
        scenario_file: Option<&str>,
        overrides: &[String],
    ) -> Self {
        let offsets = sc.wheel_offsets();
        let lead = offsets[offsets.len() - 1];
        let x0 = sc.start_position_m();
        let ctx = sc.excitation_context();
        let m = sc.monitor_sleeper();
        Provenance {
            tool: "trackdyn",
            version: env!("CARGO_PKG_VERSION"),
            command: command.to_vec(),
            scenario_file: scenario_file.map(str::to_string),
            overrides: overrides.to_vec(),
            title: sc.title.clone(),
            subtitle: sc.subtitle(),
            speed_m_per_s: sc.speed_m_per_s(),
            duration_s: sc.duration_s(),
            dt_s: sc.run.dt_s,
            steps: sc.steps(),
            track_length_m: sc.track_length_m(),
            sleepers: sc.n_sleepers(),
            rail_modes: sc.rail_modes(),
            leading_wheel: offsets.len(),
            wheels: offsets
                .iter()
                .enumerate()
                .map(|(j, o)| WheelInfo {
                    wheel: j + 1,
                    offset_from_leading_m: o - lead,
                    start_position_m: x0 + o - lead,
                })
                .collect(),
            excitations: sc
                .model
                .excitations
                .iter()
                .map(|e| ExcitationInfo {
                    kind: e.kind().into(),
                    description: e.resolved(&ctx).describe(),
                    position_m: e.position(&ctx),
                    extent_m: e.extent(&ctx),
                })
                .collect(),
            monitored_sleeper: MonitoredSleeper {
                index: m + 1,
                position_m: (m as f64 + 0.5) * sc.model.track.sleeper_spacing_m,
            },
        }
    }
}
