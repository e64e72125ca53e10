//! Excitations as a scenario describes them ([`ExcitationSpec`]): the
//! discrete defects of Tables 1–2, random rail roughness from a spectrum, a
//! measured rail profile, random wheel roughness. Validated, resolved (every
//! default filled in) and built into runtime [`Excitation`]s: the schema
//! and positions here, the checks in `validate.rs`, the profiles and the
//! runtime excitations in `build.rs`, descriptions and the resolved form in
//! `describe.rs`.

mod build;
mod describe;
mod validate;

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::profile::Method;
use super::roughness::{Spectrum, TablePsd};
use super::{Anchor, Context, DefectModel};
use crate::error::{Error, Result};
use crate::model::defaults as d;
use crate::model::rules::note;

/// One spectrum name or table file, or several to be summed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum SpectrumNames {
    /// One spectrum's name.
    One(String),
    /// Several names, summed.
    Many(Vec<String>),
}

impl SpectrumNames {
    /// The entries: names (`fra1` … `fra6`, `german_low`, `german_high`,
    /// `iso3095`) or CSV table files (`*.csv`).
    pub fn entries(&self) -> Vec<&str> {
        match self {
            SpectrumNames::One(s) => vec![s.as_str()],
            SpectrumNames::Many(v) => v.iter().map(|s| s.as_str()).collect(),
        }
    }

    /// Entries that name table files.
    pub fn files(&self) -> Vec<&str> {
        self.entries()
            .into_iter()
            .filter(|e| e.to_ascii_lowercase().ends_with(".csv"))
            .collect()
    }

    /// The spectrum, tables taken from `tables` (file name → loaded table).
    pub fn spectrum(&self, tables: &[(String, TablePsd)], field_name: &str) -> Result<Spectrum> {
        note(field_name, || {
            "fra1 … fra6, german_low, german_high, iso3095 or a .csv table; or a list of them (summed)".into()
        });
        let mut parts = Vec::new();
        for e in self.entries() {
            if e.to_ascii_lowercase().ends_with(".csv") {
                let t = tables.iter().find(|(f, _)| f == e).ok_or_else(|| {
                    Error::invalid(
                        field_name,
                        format!("\"{e}\""),
                        "the table file was not loaded (load the scenario with Scenario::load, or fill `tables`)",
                    )
                })?;
                parts.push(Spectrum::Table(t.1.clone()));
            } else {
                parts.push(Spectrum::named(e).map_err(|_| {
                    Error::invalid(
                        field_name,
                        format!("\"{e}\""),
                        "must be fra1 … fra6, german_low, german_high, iso3095 or a .csv table",
                    )
                })?);
            }
        }
        if parts.is_empty() {
            return Err(Error::invalid(
                field_name,
                "[]",
                "needs at least one spectrum",
            ));
        }
        Ok(if parts.len() == 1 {
            parts.remove(0)
        } else {
            Spectrum::Sum(parts)
        })
    }

    fn describe(&self) -> String {
        self.entries()
            .iter()
            .map(|e| {
                std::path::Path::new(e)
                    .file_name()
                    .map(|f| f.to_string_lossy().to_string())
                    .unwrap_or_else(|| e.to_string())
            })
            .collect::<Vec<_>>()
            .join(" + ")
    }
}

/// An excitation as a scenario describes it. For the discrete defects
/// `position_m` (m along the line) defaults to the mid-span point nearest the
/// centre of the modelled track; it is the *start* of an indentation, a weld
/// bump or the first contact of a flat, and the joint itself for a dipped joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExcitationSpec {
    /// Table 1 cosine dip on the rail of `depth_m` over `length_m`.
    RailIndentation {
        /// Where the defect lies on the line (m): its start, or its middle
        /// with `position_at = "centre"`; default: the mid-span point
        /// nearest the centre of the modelled track.
        position_m: Option<f64>,
        /// What `position_m` marks: `"start"` (default) or `"centre"`.
        #[serde(default, skip_serializing_if = "Anchor::is_start")]
        position_at: Anchor,
        /// Length of the dip along the rail (m).
        length_m: f64,
        /// Depth of the dip (m).
        depth_m: f64,
    },
    /// Table 1 cosine dip on one wheel (1-based; default the leading one),
    /// repeating every revolution.
    WheelFlat {
        /// The wheel (1-based, 1 the rear); default the leading one.
        wheel: Option<usize>,
        /// Where the defect lies on the line (m): its start, or its middle
        /// with `position_at = "centre"`; default: the mid-span point
        /// nearest the centre of the modelled track.
        position_m: Option<f64>,
        /// What `position_m` marks: `"start"` (default) or `"centre"`.
        #[serde(default, skip_serializing_if = "Anchor::is_start")]
        position_at: Anchor,
        /// Length of the flat along the tread (m), shorter than the
        /// circumference.
        length_m: f64,
        /// Depth of the flat (m).
        depth_m: f64,
    },
    /// Dipped joint of total angle α1+α2: `impulse` (Table 2, `V0 = (α1+α2) V`)
    /// or `geometry` (two ramps, α1 = α2 unless `angle_in_rad`, falling over
    /// `ramp_length_m`).
    DippedJoint {
        /// Where the defect lies on the line (m): its start, or its middle
        /// with `position_at = "centre"`; default: the mid-span point
        /// nearest the centre of the modelled track.
        position_m: Option<f64>,
        /// What `position_m` marks: `"start"` (default) or `"centre"`.
        #[serde(default, skip_serializing_if = "Anchor::is_start")]
        position_at: Anchor,
        /// Total dip angle α1 + α2 (rad).
        total_angle_rad: f64,
        /// `"impulse"` (Table 2) or `"geometry"` (two ramps).
        #[serde(default)]
        model: DefectModel,
        /// Length of each ramp of the geometry (m).
        #[serde(default = "d::ramp_length")]
        ramp_length_m: f64,
        /// The falling ramp's angle α1 (rad), less than `total_angle_rad`;
        /// default half of it.
        angle_in_rad: Option<f64>,
    },
    /// Raised weld of `height_m`: `impulse` (Table 2, `V0 = V sqrt(2H/r)`) or
    /// `geometry` (cosine bump over `length_m`).
    WeldedJoint {
        /// Where the defect lies on the line (m): its start, or its middle
        /// with `position_at = "centre"`; default: the mid-span point
        /// nearest the centre of the modelled track.
        position_m: Option<f64>,
        /// What `position_m` marks: `"start"` (default) or `"centre"`.
        #[serde(default, skip_serializing_if = "Anchor::is_start")]
        position_at: Anchor,
        /// Height of the weld above the rail (m).
        height_m: f64,
        /// `"impulse"` (Table 2) or `"geometry"` (a cosine bump).
        #[serde(default)]
        model: DefectModel,
        /// Length of the bump of the geometry (m).
        #[serde(default = "d::weld_length")]
        length_m: f64,
    },
    /// Random rail roughness with the one-sided PSD of `spectrum` (summed
    /// if several), kept over `band_m` = [shortest, longest] wavelength (m),
    /// the same rail under every wheel.
    Roughness {
        /// `fra1` … `fra6`, `german_low`, `german_high`, `iso3095` or a CSV
        /// table `wavelength_m, psd` file; a list is summed.
        spectrum: SpectrumNames,
        /// [shortest, longest] wavelength kept (m). Default: the spectrum's
        /// stated band.
        band_m: Option<[f64; 2]>,
        /// Seed of the random phases (ChaCha8): the same seed, the same
        /// profile.
        #[serde(default = "d::seed")]
        seed: u64,
        /// Sample spacing (m); default: a tenth of the shortest wavelength,
        /// at most 5 cm.
        spacing_m: Option<f64>,
        /// Where the profile starts and how long it is (m); default: the
        /// stretch the wheels run over.
        start_m: Option<f64>,
        /// Length of the profile (m); default: the stretch the wheels run
        /// over.
        length_m: Option<f64>,
        /// `"fft"` (inverse FFT) or `"cosines"` (a direct sum).
        #[serde(default)]
        method: Method,
        /// Number of cosines of `method = "cosines"`.
        #[serde(default = "d::cosines")]
        cosines: usize,
        /// Gaussian amplitudes as well as random phases.
        #[serde(default)]
        random_amplitudes: bool,
        /// Length (m) of the contact-patch averaging filter; none by default.
        contact_filter_m: Option<f64>,
        /// Loaded tables of the `.csv` entries of `spectrum` (file, table).
        #[serde(skip)]
        tables: Vec<(String, TablePsd)>,
    },
    /// A measured rail profile: CSV `x_m, z_m` (z positive down, Eq. 5's
    /// w_d) or `x_m, height_m` (positive up), resampled to `spacing_m`, laid
    /// at `offset_m` + x on the line.
    Profile {
        /// The CSV file, relative to the scenario file.
        file: String,
        /// Resampling spacing (m); default: the file's median spacing.
        spacing_m: Option<f64>,
        /// Where the file's x = 0 lies on the line (m).
        #[serde(default)]
        offset_m: f64,
        /// Length (m) of the contact-patch averaging filter; none by default.
        contact_filter_m: Option<f64>,
        /// The file's points, loaded.
        #[serde(skip)]
        points: Vec<(f64, f64)>,
    },
    /// Random wheel roughness, periodic with the circumference, on `wheel`
    /// (1-based; default every wheel, each its own realisation).
    WheelRoughness {
        /// As for `roughness`.
        spectrum: SpectrumNames,
        /// [shortest, longest] wavelength kept (m). Default: the spectrum's
        /// band, up to the circumference.
        band_m: Option<[f64; 2]>,
        /// Seed of the random phases; each wheel its own stream.
        #[serde(default = "d::seed")]
        seed: u64,
        /// Sample spacing round the tread (m); default as for `roughness`.
        spacing_m: Option<f64>,
        /// The wheel (1-based, 1 the rear); default every wheel.
        wheel: Option<usize>,
        /// Gaussian amplitudes as well as random phases.
        #[serde(default)]
        random_amplitudes: bool,
        #[serde(skip)]
        /// Named tables of points the spectra may refer to.
        tables: Vec<(String, TablePsd)>,
    },
}

impl ExcitationSpec {
    /// The `kind` name of the scenario file.
    pub fn kind(&self) -> &'static str {
        match self {
            ExcitationSpec::RailIndentation { .. } => "rail_indentation",
            ExcitationSpec::WheelFlat { .. } => "wheel_flat",
            ExcitationSpec::DippedJoint { .. } => "dipped_joint",
            ExcitationSpec::WeldedJoint { .. } => "welded_joint",
            ExcitationSpec::Roughness { .. } => "roughness",
            ExcitationSpec::Profile { .. } => "profile",
            ExcitationSpec::WheelRoughness { .. } => "wheel_roughness",
        }
    }

    /// A discrete defect (Tables 1–2): an event at a position, which the run
    /// planning places the wagon around. Roughness and profiles are not.
    pub fn is_discrete(&self) -> bool {
        matches!(
            self,
            ExcitationSpec::RailIndentation { .. }
                | ExcitationSpec::WheelFlat { .. }
                | ExcitationSpec::DippedJoint { .. }
                | ExcitationSpec::WeldedJoint { .. }
        )
    }

    fn given_position(&self) -> Option<f64> {
        match self {
            ExcitationSpec::RailIndentation { position_m, .. }
            | ExcitationSpec::WheelFlat { position_m, .. }
            | ExcitationSpec::DippedJoint { position_m, .. }
            | ExcitationSpec::WeldedJoint { position_m, .. } => *position_m,
            _ => None,
        }
    }

    /// The start of a discrete defect marked at `p` by its `position_at`:
    /// `p` itself, or `p` less the distance from the start (the joint, for
    /// a dipped joint) to the middle of its extent.
    fn start_from(&self, p: f64, ctx: &Context) -> f64 {
        let anchor = match self {
            ExcitationSpec::RailIndentation { position_at, .. }
            | ExcitationSpec::WheelFlat { position_at, .. }
            | ExcitationSpec::DippedJoint { position_at, .. }
            | ExcitationSpec::WeldedJoint { position_at, .. } => *position_at,
            _ => Anchor::Start,
        };
        match anchor {
            Anchor::Start => p,
            Anchor::Centre => {
                let (a, b) = self.extent_from(0.0, ctx);
                p - 0.5 * (a + b)
            }
        }
    }

    /// Position (m on the line) of a discrete defect: as given, or the
    /// default position; of a profile, where it starts.
    pub fn position(&self, ctx: &Context) -> f64 {
        match self {
            ExcitationSpec::Roughness { start_m, .. } => start_m.unwrap_or(ctx.path_m.0),
            ExcitationSpec::Profile {
                offset_m, points, ..
            } => offset_m + points.first().map_or(0.0, |p| p.0),
            ExcitationSpec::WheelRoughness { .. } => ctx.path_m.0,
            _ => self.start_from(self.given_position().unwrap_or(ctx.default_position_m), ctx),
        }
    }

    /// The stretch of the line (m) the excitation occupies.
    pub fn extent(&self, ctx: &Context) -> (f64, f64) {
        self.extent_from(self.position(ctx), ctx)
    }

    /// The stretch it occupies when its position is `p`.
    fn extent_from(&self, p: f64, ctx: &Context) -> (f64, f64) {
        match self {
            ExcitationSpec::RailIndentation { length_m, .. }
            | ExcitationSpec::WheelFlat { length_m, .. } => (p, p + length_m),
            ExcitationSpec::DippedJoint {
                model: DefectModel::Geometry,
                ramp_length_m,
                total_angle_rad,
                angle_in_rad,
                ..
            } => {
                let a_in = angle_in_rad.unwrap_or(total_angle_rad / 2.0);
                let out = a_in * ramp_length_m / (total_angle_rad - a_in);
                (p - ramp_length_m, p + out)
            }
            ExcitationSpec::WeldedJoint {
                model: DefectModel::Geometry,
                length_m,
                ..
            } => (p, p + length_m),
            ExcitationSpec::Roughness { length_m, .. } => {
                (p, p + length_m.unwrap_or(ctx.path_m.1 - ctx.path_m.0))
            }
            ExcitationSpec::Profile {
                offset_m, points, ..
            } => (p, offset_m + points.last().map_or(0.0, |q| q.0)),
            ExcitationSpec::WheelRoughness { .. } => ctx.path_m,
            _ => (p, p),
        }
    }

    /// The band (m) a roughness is generated over.
    pub(super) fn band(
        &self,
        spectrum: &Spectrum,
        given: &Option<[f64; 2]>,
        ctx: &Context,
    ) -> (f64, f64) {
        if let Some([a, b]) = given {
            return (*a, *b);
        }
        let (a, b) = spectrum.natural_band_m();
        match self {
            ExcitationSpec::WheelRoughness { .. } => (a, b.min(2.0 * PI * ctx.wheel_radius_m)),
            _ => (a, b),
        }
    }
}
