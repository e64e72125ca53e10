//! Scenario files (TOML): schema, defaults, `--set` overrides, validation,
//! and the build of the physical model from them.
//!
//! Every key is in SI with its unit in the name. Unknown keys are errors. See
//! `analyses/*.toml` for complete, commented examples and README for the
//! table of assumed defaults.

use std::f64::consts::PI;
use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::contact::{johnson_constant, Hertz};
use crate::model::foundation::{
    damping_from_ratio, LayerProperties, Pyramid, SupportProperties, TrackBed,
};
use crate::model::irregularity::{
    DippedJoint, Excitation, ImpactVelocity, RailIndentation, WeldRaise, WheelFlat,
};
use crate::model::rail::{ModalRail, RailSection};
use crate::model::system::{System, Track};
use crate::model::wagon::{Vehicle, WagonParams};
use crate::solver::newmark::NewmarkParams;

/// Errors of reading, overriding or validating a scenario.
#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("cannot read scenario {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("scenario {path}: {message}")]
    Parse { path: String, message: String },
    #[error("--set {arg}: {message}")]
    Override { arg: String, message: String },
    #[error("invalid scenario: {field} = {value}: {rule}")]
    Invalid {
        field: String,
        value: String,
        rule: String,
    },
}

fn invalid(field: &str, value: impl std::fmt::Display, rule: &str) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        value: value.to_string(),
        rule: rule.into(),
    }
}

/// A complete scenario.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub title: String,
    pub run: RunSpec,
    pub wagon: Option<WagonSpec>,
    pub single_wheel: Option<SingleWheelSpec>,
    pub track: TrackSpec,
    pub rail: RailSpec,
    pub pad: ElementSpec,
    #[serde(default)]
    pub fastener: ElementSpec,
    pub sleeper: SleeperSpec,
    pub ballast: Option<BallastSpec>,
    pub subballast: Option<SubballastSpec>,
    pub subgrade: Option<SubgradeSpec>,
    /// Two-layer track only: the spring-damper from sleeper to ground.
    pub ballast_support: Option<ElementSpec>,
    #[serde(default)]
    pub rail_seat: RailSeatSpec,
    #[serde(default)]
    pub contact: ContactSpec,
    #[serde(default, rename = "defect")]
    pub defects: Vec<DefectSpec>,
    #[serde(default)]
    pub output: OutputSpec,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub speed_kmh: f64,
    /// Simulated time (s). Default: until the rear wheel is 0.05 s of travel
    /// past the last defect; without defects, 0.2 s.
    pub duration_s: Option<f64>,
    #[serde(default = "d_dt")]
    pub dt_s: f64,
    /// Position of the leading wheel at t = 0 (m). Default: 0.05 s of travel
    /// before the first defect; without defects the travel is centred.
    pub start_position_m: Option<f64>,
    #[serde(default = "d_g")]
    pub gravity_m_per_s2: f64,
    #[serde(default = "d_beta")]
    pub newmark_beta: f64,
    #[serde(default = "d_gamma")]
    pub newmark_gamma: f64,
    /// Contact force tolerance relative to the largest static wheel load.
    #[serde(default = "d_ctol")]
    pub contact_tolerance: f64,
}

/// The full wagon (tables list whole-wagon values).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WagonSpec {
    pub body_mass_kg: f64,
    pub body_pitch_inertia_kg_m2: f64,
    pub bogie_mass_kg: f64,
    pub bogie_pitch_inertia_kg_m2: f64,
    /// Not in Tables 4–6: 1000 kg (500 kg per wheel as Table 3).
    #[serde(default = "d_wheelset")]
    pub wheelset_mass_kg: f64,
    /// Per bogie side (the one-rail model has one secondary spring per bogie).
    pub secondary_stiffness_n_per_m: f64,
    pub secondary_damping_n_s_per_m: f64,
    /// Per wheel (axle box).
    pub primary_stiffness_n_per_m: f64,
    pub primary_damping_n_s_per_m: f64,
    /// Full distance between bogie centres (the equations use half of it).
    pub bogie_centre_distance_m: f64,
    /// Full wheelset base (the equations use half of it).
    pub wheelset_base_m: f64,
    pub wheel_radius_m: f64,
    /// Share of body, bogie and wheelset masses and inertias carried by the
    /// modelled rail (0.5: one of two rails).
    #[serde(default = "d_share")]
    pub rail_share: f64,
}

/// One wheel carrying a static load (the paper's Example 1).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingleWheelSpec {
    pub wheel_mass_kg: f64,
    pub static_wheel_load_n: f64,
    #[serde(default = "d_radius")]
    pub wheel_radius_m: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    /// "four" (sleeper, ballast, subballast, subgrade) or "two" (sleeper on a
    /// spring-damper to ground, `[ballast_support]`).
    #[serde(default = "d_layers")]
    pub layers: String,
    #[serde(default = "d_sleepers")]
    pub sleepers: usize,
    pub sleeper_spacing_m: f64,
    /// Number of rail modes N_c; default from `modes_per_bay`.
    pub rail_modes: Option<usize>,
    /// Default criterion: half-waves of the shortest rail mode per sleeper
    /// bay, `N_c = modes_per_bay × sleepers`.
    #[serde(default = "d_modes_per_bay")]
    pub modes_per_bay: f64,
    /// Smallest distance a wheel may come to a rail end (m); default 10 bays.
    pub end_margin_m: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailSpec {
    pub mass_per_length_kg_per_m: f64,
    pub area_m2: f64,
    pub youngs_modulus_pa: f64,
    pub shear_modulus_pa: f64,
    pub second_moment_m4: f64,
    pub shear_coefficient: f64,
    #[serde(default = "d_poisson")]
    pub poisson_ratio: f64,
    /// Rail-head profile radius R_t (m), for Eq. (6).
    #[serde(default = "d_rail_profile")]
    pub profile_radius_m: f64,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    #[serde(default)]
    pub stiffness_n_per_m: f64,
    #[serde(default)]
    pub damping_n_s_per_m: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleeperSpec {
    pub mass_kg: f64,
    /// Sleeper element K_s in series with the ballast (four layers only).
    pub stiffness_n_per_m: Option<f64>,
    pub damping_n_s_per_m: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallastSpec {
    pub youngs_modulus_pa: f64,
    pub height_m: f64,
    /// Not in the paper: 1800 kg/m³ (in-place bulk density of ballast).
    #[serde(default = "d_rho_b")]
    pub density_kg_per_m3: f64,
    #[serde(default = "d_theta_b")]
    pub friction_angle_deg: f64,
    #[serde(default = "d_zeta")]
    pub damping_ratio: f64,
    #[serde(default = "d_shear")]
    pub shear_factor: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubballastSpec {
    pub youngs_modulus_pa: f64,
    pub height_m: f64,
    /// Not in the paper: 2000 kg/m³.
    #[serde(default = "d_rho_sb")]
    pub density_kg_per_m3: f64,
    #[serde(default = "d_theta_sb")]
    pub friction_angle_deg: f64,
    #[serde(default = "d_zeta")]
    pub damping_ratio: f64,
    #[serde(default = "d_shear")]
    pub shear_factor: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubgradeSpec {
    /// Subgrade modulus E_sg (N/m³), Eq. (11).
    pub modulus_n_per_m3: f64,
    /// Not in the paper: 31.15 kN·s/m per rail seat (Zhai's typical value).
    #[serde(default = "d_c_sg")]
    pub damping_n_s_per_m: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailSeatSpec {
    #[serde(default = "d_ls")]
    pub length_m: f64,
    #[serde(default = "d_bs")]
    pub width_m: f64,
}

impl Default for RailSeatSpec {
    fn default() -> Self {
        RailSeatSpec {
            length_m: d_ls(),
            width_m: d_bs(),
        }
    }
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// C_H (N/m^1.5); computed from Eq. (6) when absent.
    pub hertz_constant_n_per_m1_5: Option<f64>,
    /// Transverse wheel profile radius for Eq. (6) (m); absent = cylindrical.
    pub wheel_profile_radius_m: Option<f64>,
}

/// A defect. `position_m` defaults to the track centre (a mid-span point).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DefectSpec {
    /// Table 1 cosine dip on the rail, starting at `position_m`.
    RailIndentation {
        position_m: Option<f64>,
        length_m: f64,
        depth_m: f64,
    },
    /// Table 1 cosine dip on one wheel (1-based, default the leading one),
    /// repeating every revolution; `position_m` is where it first meets the rail.
    WheelFlat {
        wheel: Option<usize>,
        position_m: Option<f64>,
        length_m: f64,
        depth_m: f64,
    },
    /// Dipped joint of total angle α1+α2 at `position_m`: "impulse" (Table 2,
    /// `V0 = (α1+α2) V`) or "geometry" (two ramps, α1 = α2 unless
    /// `angle_in_rad` is given, falling over `ramp_length_m`).
    DippedJoint {
        position_m: Option<f64>,
        total_angle_rad: f64,
        #[serde(default = "d_impulse")]
        model: String,
        #[serde(default = "d_ramp")]
        ramp_length_m: f64,
        angle_in_rad: Option<f64>,
    },
    /// Raised weld of `height_m`: "impulse" (Table 2, `V0 = V sqrt(2H/r)`) or
    /// "geometry" (cosine bump over `length_m`).
    WeldedJoint {
        position_m: Option<f64>,
        height_m: f64,
        #[serde(default = "d_impulse")]
        model: String,
        #[serde(default = "d_weld_len")]
        length_m: f64,
    },
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Record every n-th step in history.csv.
    #[serde(default = "d_every")]
    pub record_every: usize,
    /// Sleeper (1-based) whose layers are recorded; default: nearest the
    /// first defect, else under the leading wheel at t = 0.
    pub monitor_sleeper: Option<usize>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            record_every: d_every(),
            monitor_sleeper: None,
        }
    }
}

fn d_dt() -> f64 {
    1e-5
}
fn d_g() -> f64 {
    9.81
}
fn d_beta() -> f64 {
    0.25
}
fn d_gamma() -> f64 {
    0.5
}
fn d_ctol() -> f64 {
    1e-9
}
fn d_wheelset() -> f64 {
    1000.0
}
fn d_share() -> f64 {
    0.5
}
fn d_radius() -> f64 {
    0.5
}
fn d_layers() -> String {
    "four".into()
}
fn d_sleepers() -> usize {
    100
}
fn d_modes_per_bay() -> f64 {
    4.0
}
fn d_poisson() -> f64 {
    0.27
}
fn d_rail_profile() -> f64 {
    0.3
}
fn d_rho_b() -> f64 {
    1800.0
}
fn d_rho_sb() -> f64 {
    2000.0
}
fn d_theta_b() -> f64 {
    20.0
}
fn d_theta_sb() -> f64 {
    35.0
}
fn d_zeta() -> f64 {
    0.4
}
fn d_shear() -> f64 {
    0.3
}
fn d_c_sg() -> f64 {
    31.15e3
}
fn d_ls() -> f64 {
    0.18
}
fn d_bs() -> f64 {
    0.164
}
fn d_impulse() -> String {
    "impulse".into()
}
fn d_ramp() -> f64 {
    0.5
}
fn d_weld_len() -> f64 {
    0.1
}
fn d_every() -> usize {
    10
}

impl Scenario {
    /// Read a scenario file and apply `--set key=value` overrides.
    pub fn load(path: &Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: p.clone(),
            source,
        })?;
        Self::from_toml_str(&text, overrides, &p)
    }

    /// Parse TOML text, apply overrides, deserialize and validate.
    pub fn from_toml_str(
        text: &str,
        overrides: &[String],
        name: &str,
    ) -> Result<Self, ScenarioError> {
        let mut value: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| ScenarioError::Parse {
                    path: name.into(),
                    message: e.to_string(),
                })?;
        for arg in overrides {
            apply_override(&mut value, arg)?;
        }
        let s: Scenario = toml::Value::Table(value)
            .try_into()
            .map_err(|e: toml::de::Error| ScenarioError::Parse {
                path: name.into(),
                message: e.to_string(),
            })?;
        s.validate()?;
        Ok(s)
    }

    pub fn speed(&self) -> f64 {
        self.run.speed_kmh / 3.6
    }

    pub fn track_length(&self) -> f64 {
        self.track.sleepers as f64 * self.track.sleeper_spacing_m
    }

    /// Number of rail modes: explicit, or `modes_per_bay × sleepers`.
    pub fn rail_modes(&self) -> usize {
        self.track.rail_modes.unwrap_or_else(|| {
            (self.track.modes_per_bay * self.track.sleepers as f64).ceil() as usize
        })
    }

    pub fn wheel_radius(&self) -> f64 {
        match (&self.wagon, &self.single_wheel) {
            (Some(w), _) => w.wheel_radius_m,
            (_, Some(s)) => s.wheel_radius_m,
            _ => d_radius(),
        }
    }

    /// Wheel offsets from the leading wheel... (negative behind it), m.
    fn wheel_offsets(&self) -> Vec<f64> {
        match &self.wagon {
            Some(w) => {
                let (lc, lw) = (w.bogie_centre_distance_m / 2.0, w.wheelset_base_m / 2.0);
                vec![-lc - lw, -lc + lw, lc - lw, lc + lw]
            }
            None => vec![0.0],
        }
    }

    fn defect_position(&self, d: &DefectSpec) -> f64 {
        let p = match d {
            DefectSpec::RailIndentation { position_m, .. }
            | DefectSpec::WheelFlat { position_m, .. }
            | DefectSpec::DippedJoint { position_m, .. }
            | DefectSpec::WeldedJoint { position_m, .. } => *position_m,
        };
        p.unwrap_or(self.track_length() / 2.0)
    }

    /// Leading-wheel position at t = 0 (m). Default: 0.05 s of travel before
    /// the first defect; without defects, the wagon's travel is centred on
    /// the track.
    pub fn start_position(&self) -> f64 {
        self.run.start_position_m.unwrap_or_else(|| {
            let first = self
                .defects
                .iter()
                .map(|d| self.defect_position(d))
                .fold(f64::INFINITY, f64::min);
            if first.is_finite() {
                first - 0.05 * self.speed()
            } else {
                let offsets = self.wheel_offsets();
                let span = offsets[offsets.len() - 1] - offsets[0];
                0.5 * (self.track_length() + span - self.speed() * self.duration())
            }
        })
    }

    pub fn end_margin(&self) -> f64 {
        self.track
            .end_margin_m
            .unwrap_or(10.0 * self.track.sleeper_spacing_m)
    }

    /// Simulated time (s): `run.duration_s`, or the default: the rear wheel
    /// runs 0.05 s past the last defect (the leading wheel starts 0.05 s
    /// before the first one), or 0.2 s without defects (or at zero speed).
    pub fn duration(&self) -> f64 {
        if let Some(d) = self.run.duration_s {
            return d;
        }
        let v = self.speed();
        if self.defects.is_empty() || v <= 0.0 {
            return 0.2;
        }
        let offsets = self.wheel_offsets();
        let span = offsets[offsets.len() - 1] - offsets[0];
        let last = self
            .defects
            .iter()
            .map(|d| self.defect_position(d))
            .fold(f64::NEG_INFINITY, f64::max);
        let x0 = self.start_position();
        // Rear wheel at x0 − span must reach last + 0.05 V.
        (last + 0.05 * v - (x0 - span)) / v
    }

    /// Number of time steps of the run.
    pub fn steps(&self) -> usize {
        (self.duration() / self.run.dt_s).round() as usize
    }

    /// Check every value against its rule; the first violation is reported.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let pos = |f: &str, v: f64| -> Result<(), ScenarioError> {
            if !v.is_finite() {
                return Err(invalid(f, v, "must be a finite number"));
            }
            if v <= 0.0 {
                return Err(invalid(f, v, "must be positive"));
            }
            Ok(())
        };
        let nonneg = |f: &str, v: f64| -> Result<(), ScenarioError> {
            if !v.is_finite() || v < 0.0 {
                return Err(invalid(f, v, "must be a finite number >= 0"));
            }
            Ok(())
        };
        let r = &self.run;
        nonneg("run.speed_kmh", r.speed_kmh)?;
        if let Some(d) = r.duration_s {
            pos("run.duration_s", d)?;
        }
        pos("run.dt_s", r.dt_s)?;
        if r.dt_s > self.duration() {
            return Err(invalid(
                "run.dt_s",
                r.dt_s,
                "must not exceed run.duration_s",
            ));
        }
        nonneg("run.gravity_m_per_s2", r.gravity_m_per_s2)?;
        pos("run.newmark_gamma", r.newmark_gamma)?;
        pos("run.newmark_beta", r.newmark_beta)?;
        if r.newmark_gamma < 0.5 || r.newmark_beta < 0.25 * (0.5 + r.newmark_gamma).powi(2) {
            return Err(invalid(
                "run.newmark_beta",
                r.newmark_beta,
                "needs gamma >= 0.5 and beta >= (gamma + 0.5)^2 / 4 for unconditional stability",
            ));
        }
        pos("run.contact_tolerance", r.contact_tolerance)?;
        match (&self.wagon, &self.single_wheel) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "wagon / single_wheel",
                    "both given",
                    "give exactly one vehicle table",
                ))
            }
            (None, None) => {
                return Err(invalid(
                    "wagon / single_wheel",
                    "none given",
                    "give exactly one vehicle table",
                ))
            }
            (Some(w), None) => {
                pos("wagon.body_mass_kg", w.body_mass_kg)?;
                pos("wagon.body_pitch_inertia_kg_m2", w.body_pitch_inertia_kg_m2)?;
                pos("wagon.bogie_mass_kg", w.bogie_mass_kg)?;
                pos(
                    "wagon.bogie_pitch_inertia_kg_m2",
                    w.bogie_pitch_inertia_kg_m2,
                )?;
                pos("wagon.wheelset_mass_kg", w.wheelset_mass_kg)?;
                pos(
                    "wagon.secondary_stiffness_n_per_m",
                    w.secondary_stiffness_n_per_m,
                )?;
                nonneg(
                    "wagon.secondary_damping_n_s_per_m",
                    w.secondary_damping_n_s_per_m,
                )?;
                pos(
                    "wagon.primary_stiffness_n_per_m",
                    w.primary_stiffness_n_per_m,
                )?;
                nonneg(
                    "wagon.primary_damping_n_s_per_m",
                    w.primary_damping_n_s_per_m,
                )?;
                pos("wagon.bogie_centre_distance_m", w.bogie_centre_distance_m)?;
                pos("wagon.wheelset_base_m", w.wheelset_base_m)?;
                if w.wheelset_base_m >= w.bogie_centre_distance_m {
                    return Err(invalid(
                        "wagon.wheelset_base_m",
                        w.wheelset_base_m,
                        "must be less than wagon.bogie_centre_distance_m",
                    ));
                }
                pos("wagon.wheel_radius_m", w.wheel_radius_m)?;
                pos("wagon.rail_share", w.rail_share)?;
                if w.rail_share > 1.0 {
                    return Err(invalid(
                        "wagon.rail_share",
                        w.rail_share,
                        "must be in (0, 1]",
                    ));
                }
            }
            (None, Some(s)) => {
                pos("single_wheel.wheel_mass_kg", s.wheel_mass_kg)?;
                pos("single_wheel.static_wheel_load_n", s.static_wheel_load_n)?;
                pos("single_wheel.wheel_radius_m", s.wheel_radius_m)?;
            }
        }
        let t = &self.track;
        if t.sleepers < 2 {
            return Err(invalid("track.sleepers", t.sleepers, "must be at least 2"));
        }
        pos("track.sleeper_spacing_m", t.sleeper_spacing_m)?;
        if let Some(n) = t.rail_modes {
            if n == 0 {
                return Err(invalid("track.rail_modes", n, "must be at least 1"));
            }
        }
        pos("track.modes_per_bay", t.modes_per_bay)?;
        if let Some(m) = t.end_margin_m {
            nonneg("track.end_margin_m", m)?;
        }
        let rl = &self.rail;
        pos("rail.mass_per_length_kg_per_m", rl.mass_per_length_kg_per_m)?;
        pos("rail.area_m2", rl.area_m2)?;
        pos("rail.youngs_modulus_pa", rl.youngs_modulus_pa)?;
        pos("rail.shear_modulus_pa", rl.shear_modulus_pa)?;
        pos("rail.second_moment_m4", rl.second_moment_m4)?;
        pos("rail.shear_coefficient", rl.shear_coefficient)?;
        if !(rl.poisson_ratio.is_finite() && rl.poisson_ratio > -1.0 && rl.poisson_ratio < 0.5) {
            return Err(invalid(
                "rail.poisson_ratio",
                rl.poisson_ratio,
                "must be in (-1, 0.5)",
            ));
        }
        pos("rail.profile_radius_m", rl.profile_radius_m)?;
        nonneg("pad.stiffness_n_per_m", self.pad.stiffness_n_per_m)?;
        nonneg("pad.damping_n_s_per_m", self.pad.damping_n_s_per_m)?;
        nonneg(
            "fastener.stiffness_n_per_m",
            self.fastener.stiffness_n_per_m,
        )?;
        nonneg(
            "fastener.damping_n_s_per_m",
            self.fastener.damping_n_s_per_m,
        )?;
        pos(
            "pad.stiffness_n_per_m + fastener.stiffness_n_per_m",
            self.pad.stiffness_n_per_m + self.fastener.stiffness_n_per_m,
        )?;
        pos("sleeper.mass_kg", self.sleeper.mass_kg)?;
        match t.layers.as_str() {
            "four" => {
                for (name, present) in [
                    ("ballast", self.ballast.is_some()),
                    ("subballast", self.subballast.is_some()),
                    ("subgrade", self.subgrade.is_some()),
                ] {
                    if !present {
                        return Err(invalid(
                            &format!("[{name}]"),
                            "missing",
                            "required by track.layers = \"four\"",
                        ));
                    }
                }
                if self.ballast_support.is_some() {
                    return Err(invalid(
                        "[ballast_support]",
                        "given",
                        "only for track.layers = \"two\" (use [ballast], [subballast], [subgrade])",
                    ));
                }
                let ks = self.sleeper.stiffness_n_per_m.ok_or_else(|| {
                    invalid(
                        "sleeper.stiffness_n_per_m",
                        "missing",
                        "required by track.layers = \"four\"",
                    )
                })?;
                pos("sleeper.stiffness_n_per_m", ks)?;
                let cs = self.sleeper.damping_n_s_per_m.ok_or_else(|| {
                    invalid(
                        "sleeper.damping_n_s_per_m",
                        "missing",
                        "required by track.layers = \"four\"",
                    )
                })?;
                nonneg("sleeper.damping_n_s_per_m", cs)?;
                let b = self.ballast.as_ref().unwrap();
                pos("ballast.youngs_modulus_pa", b.youngs_modulus_pa)?;
                pos("ballast.height_m", b.height_m)?;
                pos("ballast.density_kg_per_m3", b.density_kg_per_m3)?;
                angle("ballast.friction_angle_deg", b.friction_angle_deg)?;
                nonneg("ballast.damping_ratio", b.damping_ratio)?;
                nonneg("ballast.shear_factor", b.shear_factor)?;
                let sb = self.subballast.as_ref().unwrap();
                pos("subballast.youngs_modulus_pa", sb.youngs_modulus_pa)?;
                pos("subballast.height_m", sb.height_m)?;
                pos("subballast.density_kg_per_m3", sb.density_kg_per_m3)?;
                angle("subballast.friction_angle_deg", sb.friction_angle_deg)?;
                nonneg("subballast.damping_ratio", sb.damping_ratio)?;
                nonneg("subballast.shear_factor", sb.shear_factor)?;
                let sg = self.subgrade.as_ref().unwrap();
                pos("subgrade.modulus_n_per_m3", sg.modulus_n_per_m3)?;
                nonneg("subgrade.damping_n_s_per_m", sg.damping_n_s_per_m)?;
                pos("rail_seat.length_m", self.rail_seat.length_m)?;
                pos("rail_seat.width_m", self.rail_seat.width_m)?;
            }
            "two" => {
                for (name, present) in [
                    ("ballast", self.ballast.is_some()),
                    ("subballast", self.subballast.is_some()),
                    ("subgrade", self.subgrade.is_some()),
                ] {
                    if present {
                        return Err(invalid(
                            &format!("[{name}]"),
                            "given",
                            "only for track.layers = \"four\" (use [ballast_support])",
                        ));
                    }
                }
                let b = self.ballast_support.as_ref().ok_or_else(|| {
                    invalid(
                        "[ballast_support]",
                        "missing",
                        "required by track.layers = \"two\"",
                    )
                })?;
                pos("ballast_support.stiffness_n_per_m", b.stiffness_n_per_m)?;
                nonneg("ballast_support.damping_n_s_per_m", b.damping_n_s_per_m)?;
                if let Some(k) = self.sleeper.stiffness_n_per_m {
                    pos("sleeper.stiffness_n_per_m", k)?;
                }
                if let Some(c) = self.sleeper.damping_n_s_per_m {
                    nonneg("sleeper.damping_n_s_per_m", c)?;
                }
            }
            other => {
                return Err(invalid(
                    "track.layers",
                    format!("\"{other}\""),
                    "must be \"four\" or \"two\"",
                ))
            }
        }
        if let Some(c) = self.contact.hertz_constant_n_per_m1_5 {
            pos("contact.hertz_constant_n_per_m1_5", c)?;
        }
        if let Some(r) = self.contact.wheel_profile_radius_m {
            if !r.is_finite() || r == 0.0 {
                return Err(invalid(
                    "contact.wheel_profile_radius_m",
                    r,
                    "must be finite and non-zero (negative = concave)",
                ));
            }
        }
        if self.output.record_every == 0 {
            return Err(invalid("output.record_every", 0, "must be at least 1"));
        }
        if let Some(m) = self.output.monitor_sleeper {
            if m == 0 || m > t.sleepers {
                return Err(invalid(
                    "output.monitor_sleeper",
                    m,
                    &format!("must be in 1..={}", t.sleepers),
                ));
            }
        }
        let length = self.track_length();
        let n_wheels = self.wheel_offsets().len();
        for (k, d) in self.defects.iter().enumerate() {
            let f = |name: &str| format!("defect[{k}].{name}");
            let p = self.defect_position(d);
            if !p.is_finite() || p < 0.0 || p > length {
                return Err(invalid(
                    &f("position_m"),
                    p,
                    &format!("must lie on the track, 0..{length:.3} m"),
                ));
            }
            match d {
                DefectSpec::RailIndentation {
                    length_m, depth_m, ..
                } => {
                    pos(&f("length_m"), *length_m)?;
                    pos(&f("depth_m"), *depth_m)?;
                    if p + length_m > length {
                        return Err(invalid(
                            &f("length_m"),
                            length_m,
                            "the indentation must end on the track",
                        ));
                    }
                }
                DefectSpec::WheelFlat {
                    wheel,
                    length_m,
                    depth_m,
                    ..
                } => {
                    pos(&f("length_m"), *length_m)?;
                    pos(&f("depth_m"), *depth_m)?;
                    if *length_m >= 2.0 * PI * self.wheel_radius() {
                        return Err(invalid(
                            &f("length_m"),
                            length_m,
                            "must be shorter than the wheel circumference",
                        ));
                    }
                    if let Some(w) = wheel {
                        if *w == 0 || *w > n_wheels {
                            return Err(invalid(
                                &f("wheel"),
                                w,
                                &format!("must be in 1..={n_wheels}"),
                            ));
                        }
                    }
                }
                DefectSpec::DippedJoint {
                    total_angle_rad,
                    model,
                    ramp_length_m,
                    angle_in_rad,
                    ..
                } => {
                    pos(&f("total_angle_rad"), *total_angle_rad)?;
                    model_name(&f("model"), model)?;
                    pos(&f("ramp_length_m"), *ramp_length_m)?;
                    if let Some(a) = angle_in_rad {
                        pos(&f("angle_in_rad"), *a)?;
                        if *a >= *total_angle_rad {
                            return Err(invalid(
                                &f("angle_in_rad"),
                                a,
                                "must be less than total_angle_rad",
                            ));
                        }
                    }
                }
                DefectSpec::WeldedJoint {
                    height_m,
                    model,
                    length_m,
                    ..
                } => {
                    pos(&f("height_m"), *height_m)?;
                    model_name(&f("model"), model)?;
                    pos(&f("length_m"), *length_m)?;
                }
            }
        }
        // The wagon must stay on the modelled track, away from its ends.
        let margin = self.end_margin();
        let x0 = self.start_position();
        let offsets = self.wheel_offsets();
        let rear = x0 + offsets[0] - offsets[offsets.len() - 1];
        let lead_end = x0 + self.speed() * self.duration();
        if !x0.is_finite() || rear < margin {
            return Err(invalid(
                "run.start_position_m",
                format!("{x0:.3}"),
                &format!("the rear wheel starts at {rear:.3} m, closer than {margin:.3} m (track.end_margin_m) to the track start"),
            ));
        }
        if lead_end > length - margin {
            let max_t = (length - margin - x0) / self.speed().max(1e-12);
            return Err(invalid(
                "run.duration_s",
                format!("{:.4}", self.duration()),
                &format!(
                    "the leading wheel would reach {lead_end:.3} m, beyond {:.3} m (track end minus track.end_margin_m); at most {max_t:.4} s fits: shorten the run or add track.sleepers",
                    length - margin
                ),
            ));
        }
        Ok(())
    }

    /// Build the physical model.
    pub fn build(&self) -> Result<Model, ScenarioError> {
        let g = self.run.gravity_m_per_s2;
        let (vehicle, radius) = match (&self.wagon, &self.single_wheel) {
            (Some(w), _) => {
                let s = w.rail_share;
                let p = WagonParams {
                    body_mass: s * w.body_mass_kg,
                    body_pitch_inertia: s * w.body_pitch_inertia_kg_m2,
                    bogie_mass: s * w.bogie_mass_kg,
                    bogie_pitch_inertia: s * w.bogie_pitch_inertia_kg_m2,
                    wheel_mass: s * w.wheelset_mass_kg,
                    secondary_stiffness: w.secondary_stiffness_n_per_m,
                    secondary_damping: w.secondary_damping_n_s_per_m,
                    primary_stiffness: w.primary_stiffness_n_per_m,
                    primary_damping: w.primary_damping_n_s_per_m,
                    half_bogie_distance: w.bogie_centre_distance_m / 2.0,
                    half_wheelbase: w.wheelset_base_m / 2.0,
                };
                (Vehicle::wagon(&p, g), w.wheel_radius_m)
            }
            (_, Some(s)) => (
                Vehicle::single_wheel(s.wheel_mass_kg, s.static_wheel_load_n, g),
                s.wheel_radius_m,
            ),
            _ => unreachable!("validated"),
        };
        let rl = &self.rail;
        let section = RailSection {
            mass_per_length: rl.mass_per_length_kg_per_m,
            area: rl.area_m2,
            youngs_modulus: rl.youngs_modulus_pa,
            shear_modulus: rl.shear_modulus_pa,
            second_moment: rl.second_moment_m4,
            shear_coefficient: rl.shear_coefficient,
        };
        let ns = self.track.sleepers;
        let d = self.track.sleeper_spacing_m;
        let length = self.track_length();
        let rail = ModalRail::new(section, length, self.rail_modes());
        let positions: Vec<f64> = (0..ns).map(|i| (i as f64 + 0.5) * d).collect();
        let mut derived = Derived::default();
        let layers = if self.track.layers == "four" {
            let b = self.ballast.as_ref().unwrap();
            let sb = self.subballast.as_ref().unwrap();
            let sg = self.subgrade.as_ref().unwrap();
            let pyr = Pyramid {
                seat_length: self.rail_seat.length_m,
                seat_width: self.rail_seat.width_m,
                ballast_height: b.height_m,
                subballast_height: sb.height_m,
                ballast_angle: b.friction_angle_deg.to_radians(),
                subballast_angle: sb.friction_angle_deg.to_radians(),
            };
            let (kb, mb) = (
                pyr.ballast_stiffness(b.youngs_modulus_pa),
                pyr.ballast_mass(b.density_kg_per_m3),
            );
            let (ksb, msb) = (
                pyr.subballast_stiffness(sb.youngs_modulus_pa),
                pyr.subballast_mass(sb.density_kg_per_m3),
            );
            let ksg = pyr.subgrade_stiffness(sg.modulus_n_per_m3);
            let cb = damping_from_ratio(b.damping_ratio, kb, mb);
            let csb = damping_from_ratio(sb.damping_ratio, ksb, msb);
            derived = Derived {
                ballast_stiffness_n_per_m: Some(kb),
                ballast_mass_kg: Some(mb),
                ballast_damping_n_s_per_m: Some(cb),
                subballast_stiffness_n_per_m: Some(ksb),
                subballast_mass_kg: Some(msb),
                subballast_damping_n_s_per_m: Some(csb),
                subgrade_stiffness_n_per_m: Some(ksg),
                ..Derived::default()
            };
            LayerProperties::Four {
                sleeper_stiffness: self.sleeper.stiffness_n_per_m.unwrap(),
                sleeper_damping: self.sleeper.damping_n_s_per_m.unwrap(),
                ballast_mass: mb,
                ballast_stiffness: kb,
                ballast_damping: cb,
                subballast_mass: msb,
                subballast_stiffness: ksb,
                subballast_damping: csb,
                subgrade_stiffness: ksg,
                subgrade_damping: sg.damping_n_s_per_m,
                shear_factor: b.shear_factor,
                subballast_shear_factor: sb.shear_factor,
            }
        } else {
            let bs = self.ballast_support.as_ref().unwrap();
            let ks = self.sleeper.stiffness_n_per_m.unwrap_or(f64::INFINITY);
            let cs = self.sleeper.damping_n_s_per_m.unwrap_or(f64::INFINITY);
            LayerProperties::Two {
                stiffness: crate::model::foundation::series(ks, bs.stiffness_n_per_m),
                damping: crate::model::foundation::series(cs, bs.damping_n_s_per_m),
            }
        };
        let support = SupportProperties {
            pad_stiffness: self.pad.stiffness_n_per_m + self.fastener.stiffness_n_per_m,
            pad_damping: self.pad.damping_n_s_per_m + self.fastener.damping_n_s_per_m,
            sleeper_mass: self.sleeper.mass_kg,
            layers,
        };
        derived.foundation_series_stiffness_n_per_m = TrackBed::series_stiffness(&support);
        let bed = TrackBed::new(ns, &support);
        let track = Track::new(
            rail,
            bed,
            positions,
            support.pad_stiffness,
            support.pad_damping,
            g,
        );
        let hertz = Hertz {
            constant: self.contact.hertz_constant_n_per_m1_5.unwrap_or_else(|| {
                johnson_constant(
                    rl.shear_modulus_pa,
                    rl.poisson_ratio,
                    radius,
                    rl.profile_radius_m,
                    self.contact.wheel_profile_radius_m,
                )
            }),
        };
        let speed = self.speed();
        let n_wheels = vehicle.n_wheels();
        let mut excitation = Excitation::none();
        for dspec in &self.defects {
            let p = self.defect_position(dspec);
            match dspec {
                DefectSpec::RailIndentation {
                    length_m, depth_m, ..
                } => excitation.defects.push(Box::new(RailIndentation {
                    start: p,
                    length: *length_m,
                    depth: *depth_m,
                })),
                DefectSpec::WheelFlat {
                    wheel,
                    length_m,
                    depth_m,
                    ..
                } => excitation.defects.push(Box::new(WheelFlat {
                    wheel: wheel.map(|w| w - 1).unwrap_or(n_wheels - 1),
                    first_contact: p,
                    length: *length_m,
                    depth: *depth_m,
                    circumference: 2.0 * PI * radius,
                })),
                DefectSpec::DippedJoint {
                    total_angle_rad,
                    model,
                    ramp_length_m,
                    angle_in_rad,
                    ..
                } => {
                    if model == "impulse" {
                        excitation
                            .defects
                            .push(Box::new(ImpactVelocity::dipped_joint(
                                p,
                                *total_angle_rad,
                                speed,
                            )));
                    } else {
                        let a_in = angle_in_rad.unwrap_or(total_angle_rad / 2.0);
                        excitation.defects.push(Box::new(DippedJoint {
                            position: p,
                            angle_in: a_in,
                            angle_out: total_angle_rad - a_in,
                            ramp_length: *ramp_length_m,
                        }));
                    }
                }
                DefectSpec::WeldedJoint {
                    height_m,
                    model,
                    length_m,
                    ..
                } => {
                    if model == "impulse" {
                        excitation
                            .defects
                            .push(Box::new(ImpactVelocity::welded_joint(
                                p, *height_m, radius, speed,
                            )));
                    } else {
                        excitation.defects.push(Box::new(WeldRaise {
                            start: p,
                            length: *length_m,
                            height: *height_m,
                        }));
                    }
                }
            }
        }
        // Vehicle reference point: the leading wheel has offset max(ξ).
        let lead_offset = vehicle
            .wheel_offsets
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
        let system = System {
            vehicle,
            track,
            hertz,
            excitation,
            speed,
            start_position: self.start_position() - lead_offset,
            gravity: g,
        };
        let monitor = self
            .output
            .monitor_sleeper
            .map(|m| m - 1)
            .unwrap_or_else(|| {
                let x = self
                    .defects
                    .first()
                    .map(|d| self.defect_position(d))
                    .unwrap_or_else(|| self.start_position());
                (((x / d) - 0.5).round().max(0.0) as usize).min(ns - 1)
            });
        Ok(Model {
            newmark: NewmarkParams {
                dt: self.run.dt_s,
                beta: self.run.newmark_beta,
                gamma: self.run.newmark_gamma,
                contact_tolerance: self.run.contact_tolerance,
                max_iterations: 50,
            },
            steps: self.steps(),
            record_every: self.output.record_every,
            monitor_sleeper: monitor,
            derived,
            system,
        })
    }
}

fn angle(field: &str, v: f64) -> Result<(), ScenarioError> {
    if !(v.is_finite() && v > 0.0 && v < 90.0) {
        return Err(invalid(field, v, "must be an angle in (0, 90) degrees"));
    }
    Ok(())
}

fn model_name(field: &str, m: &str) -> Result<(), ScenarioError> {
    if m != "impulse" && m != "geometry" {
        return Err(invalid(
            field,
            format!("\"{m}\""),
            "must be \"impulse\" or \"geometry\"",
        ));
    }
    Ok(())
}

/// Quantities derived from the scenario (pyramid model), for the summary.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Derived {
    pub ballast_stiffness_n_per_m: Option<f64>,
    pub ballast_mass_kg: Option<f64>,
    pub ballast_damping_n_s_per_m: Option<f64>,
    pub subballast_stiffness_n_per_m: Option<f64>,
    pub subballast_mass_kg: Option<f64>,
    pub subballast_damping_n_s_per_m: Option<f64>,
    pub subgrade_stiffness_n_per_m: Option<f64>,
    pub foundation_series_stiffness_n_per_m: f64,
}

/// The built model and how to run it.
#[derive(Debug)]
pub struct Model {
    pub system: System,
    pub newmark: NewmarkParams,
    pub steps: usize,
    pub record_every: usize,
    /// 0-based sleeper whose layers are recorded.
    pub monitor_sleeper: usize,
    pub derived: Derived,
}

/// Apply one `key.path=value` override to a TOML table. The value is parsed
/// as TOML (number, boolean, string, array), else taken as a bare string.
/// Array elements are addressed by index: `defect.0.depth_m=1e-3`.
pub fn apply_override(root: &mut toml::Table, arg: &str) -> Result<(), ScenarioError> {
    let err = |m: String| ScenarioError::Override {
        arg: arg.into(),
        message: m,
    };
    let (key, raw) = arg
        .split_once('=')
        .ok_or_else(|| err("expected key.path=value".into()))?;
    let key = key.trim();
    if key.is_empty() {
        return Err(err("empty key".into()));
    }
    let value: toml::Value = match format!("v = {}", raw.trim()).parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap(),
        Err(_) => toml::Value::String(raw.trim().to_string()),
    };
    let parts: Vec<&str> = key.split('.').collect();
    let mut node = root;
    for (depth, part) in parts[..parts.len() - 1].iter().enumerate() {
        let next = node
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = match next {
            toml::Value::Table(t) => t,
            toml::Value::Array(a) => {
                let idx: usize = parts[depth + 1].parse().map_err(|_| {
                    err(format!(
                        "`{part}` is an array: address an element by index, e.g. {part}.0.…"
                    ))
                })?;
                let len = a.len();
                let el = a
                    .get_mut(idx)
                    .ok_or_else(|| err(format!("`{part}` has {len} elements, no index {idx}")))?;
                if depth + 2 == parts.len() {
                    return Err(err("cannot replace a whole array element".into()));
                }
                // Skip the index part.
                return set_in(
                    el.as_table_mut()
                        .ok_or_else(|| err(format!("`{part}.{idx}` is not a table")))?,
                    &parts[depth + 2..],
                    value,
                )
                .map_err(err);
            }
            _ => return Err(err(format!("`{part}` is not a table"))),
        };
    }
    node.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

fn set_in(table: &mut toml::Table, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let mut node = table;
    for part in &parts[..parts.len() - 1] {
        node = node
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .ok_or_else(|| format!("`{part}` is not a table"))?;
    }
    node.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}
