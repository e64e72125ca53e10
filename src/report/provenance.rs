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
    /// Kind of excitation (`dipped_joint`).
    pub kind: String,
    /// Its parameters in words.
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
    /// Its position (m).
    pub position_m: f64,
}

/// The provenance of an output directory.
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    /// Tool name.
    pub tool: &'static str,
    /// Tool version.
    pub version: &'static str,
    /// The command line, as given.
    pub command: Vec<String>,
    /// Scenario file, as given.
    pub scenario_file: Option<String>,
    /// `--set` overrides, in order.
    pub overrides: Vec<String>,
    /// Scenario title.
    pub title: String,
    /// Resolved operating values in words.
    pub subtitle: String,
    /// Speed (m/s).
    pub speed_m_per_s: f64,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// Number of steps.
    pub steps: usize,
    /// Modelled track length (m).
    pub track_length_m: f64,
    /// Number of sleepers.
    pub sleepers: usize,
    /// Number of rail modes.
    pub rail_modes: usize,
    /// 1-based; the wheels are numbered from the rear.
    pub leading_wheel: usize,
    /// Each wheel's start position and offset.
    pub wheels: Vec<WheelInfo>,
    /// Each excitation.
    pub excitations: Vec<ExcitationInfo>,
    /// The sleeper whose bed the history records.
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
