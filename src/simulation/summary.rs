//! The numbers of a run (`summary.json`), deterministic: the same scenario
//! gives the same bytes. Wall time and machine facts are in [`Timing`].

use serde::Serialize;

use crate::model::foundation::Derived;

/// The summary of one time-domain run. Per-wheel vectors are in wheel order
/// (wheel 1 = rearmost).
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// Scenario title.
    pub title: String,
    /// The resolved operating values (speed, excitations) in words.
    pub subtitle: String,
    /// Static load of each wheel (N).
    pub static_wheel_load_n: Vec<f64>,
    /// Single wheel load over the rail deflection it causes, track alone,
    /// static, at the track centre: at mid-span and above a sleeper (N/m).
    pub track_static_stiffness_n_per_m: f64,
    /// Above a sleeper (N/m).
    pub track_static_stiffness_above_sleeper_n_per_m: f64,
    /// Sleeper, ballast, subballast and subgrade springs in series (N/m);
    /// the paper quotes 26.9 MN/m (Table 4) and 28.8 MN/m (Tables 5, 6).
    pub foundation_series_stiffness_n_per_m: f64,
    /// Largest contact force per wheel (N).
    pub max_contact_force_n: Vec<f64>,
    /// Its time (s).
    pub time_of_max_contact_force_s: Vec<f64>,
    /// Smallest contact force per wheel (N).
    pub min_contact_force_n: Vec<f64>,
    /// Mean contact force per wheel (N).
    pub mean_contact_force_n: Vec<f64>,
    /// Total contact loss per wheel (s).
    pub contact_loss_duration_s: Vec<f64>,
    /// Per wheel: every impact (P1, P2 and their times) and every contact
    /// loss (start, duration) (see [`crate::analysis::impact`]).
    pub impacts: Vec<crate::analysis::impact_recorder::WheelImpacts>,
    /// How the impacts were read.
    pub impact_settings: crate::analysis::impact::ImpactSettings,
    /// Per wheel: the first positive peak after the first unloading below
    /// 95 % of the static load, `(time s, force N)`.
    pub first_positive_peak: Vec<Option<(f64, f64)>>,
    /// The Jenkins et al. (1974) P2 of a dipped joint, from the model.
    pub jenkins: Option<crate::analysis::impact::JenkinsReference>,
    /// The Table 2 impulses of the run: rail position (m) and the closing
    /// velocity given to each wheel there (m/s): `2αV` for a dipped joint,
    /// `V √(2H/r)` for a weld.
    pub table2_impulses: Vec<crate::model::excitation::Impulse>,
    /// First contact loss per wheel (s).
    pub first_contact_loss_s: Vec<Option<f64>>,
    /// max contact force / static wheel load.
    pub peak_factor: Vec<f64>,
    /// Standard deviation and 99th percentile of each wheel's contact force
    /// over the recorded samples (every `output.record_every`-th step), N.
    pub contact_force_std_n: Vec<f64>,
    /// 99th percentile (N).
    pub contact_force_p99_n: Vec<f64>,
    /// Hertz constant C_H (N/m^1.5, Eq. 15).
    pub hertz_constant_n_per_m1_5: f64,
    /// Number of rail modes.
    pub rail_modes: usize,
    /// Frequency of the bending branch of the highest rail mode kept (Hz).
    pub highest_rail_mode_hz: f64,
    /// Number of sleepers.
    pub sleepers: usize,
    /// The sleeper whose bed the history records (1-based) and its
    /// position on the track (m).
    pub monitored_sleeper: usize,
    /// Its position (m).
    pub monitored_sleeper_position_m: f64,
    /// Modelled track length (m).
    pub track_length_m: f64,
    /// Number of DOFs.
    pub dof_count: usize,
    /// Number of time steps.
    pub steps: usize,
    /// Time step (s).
    pub dt_s: f64,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// Speed (m/s).
    pub speed_m_per_s: f64,
    /// The run was stopped by an observer before its planned end.
    pub stopped_early: bool,
    /// Values a validation cites (period, settled means, displacement
    /// rise, suspension force ranges), read off the history.
    pub readings: crate::analysis::readings::Readings,
    /// Inputs that ran but are probably not what was meant (see
    /// `Scenario::warnings` and the time-step rule).
    pub warnings: Vec<String>,
    /// Pyramid-model quantities.
    pub derived: Derived,
    /// The support sleeper by sleeper, on a non-uniform track only
    /// (`[[track.variation]]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track_profile: Option<crate::model::track::TrackProfile>,
    /// The closures of the gaps under sleepers (`gap_m`), per sleeper.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gaps: Vec<crate::results::GapClosures>,
    /// Every sleeper's rail-seat and support loads and load cycles during
    /// the passage (a train's by default; `[output] sleeper_loads`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sleeper_loads: Option<crate::results::SleeperLoads>,
    /// A train's axles by vehicle, the leading first (empty for one
    /// vehicle: the per-wheel vectors above hold it).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub axles: Vec<AxleSummary>,
}

/// One axle of a train: its name, loads and impacts.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxleSummary {
    /// `v2a4`: vehicle 2 from the front, its axle 4 (each vehicle's axles
    /// numbered as the wagon's wheels, 4 leading).
    pub wheel: String,
    /// Vehicle number (1 = leading).
    pub vehicle: usize,
    /// Axle number within the vehicle (4 = its leading axle).
    pub axle: usize,
    /// The train's leading axle.
    pub leading: bool,
    /// Static load (N).
    pub static_load_n: f64,
    /// Largest contact force (N).
    pub max_contact_force_n: f64,
    /// Largest over static force (1).
    pub peak_factor: f64,
    /// Smallest contact force (N).
    pub min_contact_force_n: f64,
    /// The largest P1 and P2 of its impacts (N); None without impacts.
    pub p1_n: Option<f64>,
    /// Largest P2 (N).
    pub p2_n: Option<f64>,
}

/// The [`AxleSummary`] rows of a train, leading vehicle first and each
/// vehicle's leading axle first; empty for one vehicle.
pub fn axles(sys: &crate::model::system::System, s: &RunSummary) -> Vec<AxleSummary> {
    let v = &sys.vehicle;
    if !v.is_train() {
        return Vec::new();
    }
    let nw = v.wheel_dofs.len();
    let mut rows: Vec<AxleSummary> = (0..nw)
        .map(|j| {
            let label = v.wheel_label(j);
            let (vehicle, axle) = parse_label(label).unwrap_or((0, j + 1));
            let impacts = s
                .impacts
                .get(j)
                .map(|w| w.impacts.as_slice())
                .unwrap_or(&[]);
            let largest = |f: fn(&crate::analysis::impact::Impact) -> f64| {
                impacts.iter().map(f).reduce(f64::max)
            };
            AxleSummary {
                wheel: label.to_string(),
                vehicle,
                axle,
                leading: j + 1 == nw,
                static_load_n: s.static_wheel_load_n[j],
                max_contact_force_n: s.max_contact_force_n[j],
                peak_factor: s.peak_factor[j],
                min_contact_force_n: s.min_contact_force_n[j],
                p1_n: largest(|i| i.p1_n),
                p2_n: largest(|i| i.p2_n),
            }
        })
        .collect();
    rows.sort_by_key(|r| (r.vehicle, std::cmp::Reverse(r.axle)));
    rows
}

/// `v2a4` → (2, 4).
fn parse_label(label: &str) -> Option<(usize, usize)> {
    let (v, a) = label.strip_prefix('v')?.split_once('a')?;
    Some((v.parse().ok()?, a.parse().ok()?))
}

/// Wall times and machine facts of a run (`timing.json`): not results, and
/// different on every run.
#[derive(Debug, Clone, Serialize)]
pub struct Timing {
    /// Wall time of the whole run (s).
    pub wall_time_s: f64,
    /// Static equilibrium and factorisation (s).
    pub setup_s: f64,
    /// Time loop with its observers (s).
    pub integration_s: f64,
    /// Time steps per wall-clock second.
    pub steps_per_s: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
    /// Threads used.
    pub threads: usize,
}
