//! Excitations as a scenario describes them ([`ExcitationSpec`]): the
//! discrete defects of Tables 1–2, random rail roughness from a spectrum, a
//! measured rail profile, random wheel roughness. Validated, resolved (every
//! default filled in) and built into runtime [`Excitation`]s.

use std::f64::consts::PI;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::defects::{DippedJoint, ImpactVelocity, RailIndentation, WeldRaise, WheelFlat};
use super::profile::{self, Generation, Method, WheelProfile};
use super::roughness::{Spectrum, TablePsd};
use super::{fmt_g, Anchor, Context, DefectModel, Excitation, MAX_DEFECT_DEPTH_M};
use crate::error::{Error, Result};
use crate::model::defaults as d;
use crate::model::rules::{field, note, positive, MAX_LENGTH_M};

/// One spectrum name or table file, or several to be summed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum SpectrumNames {
    One(String),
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
    fn band(&self, spectrum: &Spectrum, given: &Option<[f64; 2]>, ctx: &Context) -> (f64, f64) {
        if let Some([a, b]) = given {
            return (*a, *b);
        }
        let (a, b) = spectrum.natural_band_m();
        match self {
            ExcitationSpec::WheelRoughness { .. } => (a, b.min(2.0 * PI * ctx.wheel_radius_m)),
            _ => (a, b),
        }
    }

    /// Check every value; fields are named `prefix.<name>`. Positions are
    /// checked against `ctx.path_m`.
    pub fn validate(&self, prefix: &str, ctx: &Context) -> Result<()> {
        let f = |n: &str| field(prefix, n);
        let (lo, hi) = ctx.path_m;
        if self.is_discrete() {
            let p = self.position(ctx);
            note(&f("position_m"), || {
                format!("on the track, {lo:.3}..{hi:.3} m")
            });
            if !p.is_finite() || p < lo || p > hi {
                return Err(Error::invalid(
                    f("position_m"),
                    p,
                    format!("must lie on the track, {lo:.3}..{hi:.3} m"),
                ));
            }
        }
        match self {
            ExcitationSpec::RailIndentation {
                length_m, depth_m, ..
            } => {
                let p = self.position(ctx);
                positive(&f("length_m"), *length_m, MAX_LENGTH_M)?;
                positive(&f("depth_m"), *depth_m, MAX_DEFECT_DEPTH_M)?;
                if p + length_m > hi {
                    return Err(Error::invalid(
                        f("length_m"),
                        length_m,
                        "the indentation must end on the track",
                    ));
                }
            }
            ExcitationSpec::WheelFlat {
                wheel,
                length_m,
                depth_m,
                ..
            } => {
                positive(&f("length_m"), *length_m, MAX_LENGTH_M)?;
                positive(&f("depth_m"), *depth_m, MAX_DEFECT_DEPTH_M)?;
                if *length_m >= 2.0 * PI * ctx.wheel_radius_m {
                    return Err(Error::invalid(
                        f("length_m"),
                        length_m,
                        "must be shorter than the wheel circumference",
                    ));
                }
                check_wheel(&f("wheel"), *wheel, ctx.wheels)?;
            }
            ExcitationSpec::DippedJoint {
                total_angle_rad,
                ramp_length_m,
                angle_in_rad,
                ..
            } => {
                positive(&f("total_angle_rad"), *total_angle_rad, 1.0)?;
                positive(&f("ramp_length_m"), *ramp_length_m, MAX_LENGTH_M)?;
                if let Some(a) = angle_in_rad {
                    positive(&f("angle_in_rad"), *a, 1.0)?;
                    if *a >= *total_angle_rad {
                        return Err(Error::invalid(
                            f("angle_in_rad"),
                            a,
                            "must be less than total_angle_rad",
                        ));
                    }
                }
            }
            ExcitationSpec::WeldedJoint {
                height_m, length_m, ..
            } => {
                positive(&f("height_m"), *height_m, MAX_DEFECT_DEPTH_M)?;
                positive(&f("length_m"), *length_m, MAX_LENGTH_M)?;
            }
            ExcitationSpec::Roughness {
                spectrum,
                tables,
                contact_filter_m,
                ..
            } => {
                let s = spectrum.spectrum(tables, &f("spectrum"))?;
                self.generation(&s, ctx, 0)?.validate(prefix)?;
                if let Some(l) = contact_filter_m {
                    positive(&f("contact_filter_m"), *l, 1.0)?;
                }
            }
            ExcitationSpec::Profile {
                file,
                spacing_m,
                points,
                contact_filter_m,
                ..
            } => {
                if points.len() < 2 {
                    return Err(Error::invalid(
                        f("file"),
                        format!("\"{file}\""),
                        "the profile was not loaded or has fewer than 2 points",
                    ));
                }
                if let Some(dx) = spacing_m {
                    positive(&f("spacing_m"), *dx, 10.0)?;
                }
                if let Some(l) = contact_filter_m {
                    positive(&f("contact_filter_m"), *l, 1.0)?;
                }
            }
            ExcitationSpec::WheelRoughness {
                spectrum,
                tables,
                wheel,
                ..
            } => {
                check_wheel(&f("wheel"), *wheel, ctx.wheels)?;
                let s = spectrum.spectrum(tables, &f("spectrum"))?;
                self.generation(&s, ctx, 0)?.validate(prefix)?;
            }
        }
        Ok(())
    }

    /// Samples this excitation holds in a run in `ctx` (profiles; 0 for the
    /// discrete defects), for the memory estimate; before validation, so
    /// absurd values give a huge count rather than an error.
    pub fn samples(&self, ctx: &Context) -> f64 {
        let count = |len: f64, dx: f64| {
            let n = len / dx;
            if n.is_finite() {
                n.max(0.0) + 1.0
            } else {
                f64::INFINITY
            }
        };
        match self {
            ExcitationSpec::Roughness {
                tables, spectrum, ..
            } => {
                let Ok(s) = spectrum.spectrum(tables, "spectrum") else {
                    return 0.0;
                };
                match self.generation(&s, ctx, 0) {
                    Ok(g) => count(g.length_m, g.spacing_m),
                    Err(_) => 0.0,
                }
            }
            ExcitationSpec::Profile {
                points, spacing_m, ..
            } => {
                let n = points.len() as f64;
                match (spacing_m, points.first(), points.last()) {
                    (Some(dx), Some(a), Some(b)) => n + count(b.0 - a.0, *dx),
                    _ => 2.0 * n,
                }
            }
            ExcitationSpec::WheelRoughness {
                spacing_m, band_m, ..
            } => {
                let circ = 2.0 * PI * ctx.wheel_radius_m;
                let dx = spacing_m.unwrap_or(band_m.map_or(0.005, |b| (b[0] / 10.0).min(0.05)));
                ctx.wheels as f64 * count(circ, dx)
            }
            _ => 0.0,
        }
    }

    /// The one-sided PSD (m²/(rad/m)) a rail roughness is generated from,
    /// kept over its band, and its contact-filter length (m) if any; `None`
    /// for the other kinds.
    pub fn rail_spectrum(&self, ctx: &Context) -> Result<Option<(Spectrum, Option<f64>)>> {
        match self {
            ExcitationSpec::Roughness {
                spectrum,
                tables,
                band_m,
                contact_filter_m,
                ..
            } => {
                let s = spectrum.spectrum(tables, "spectrum")?;
                let (a, b) = self.band(&s, band_m, ctx);
                Ok(Some((
                    Spectrum::Band {
                        spectrum: Box::new(s),
                        min_wavelength_m: a,
                        max_wavelength_m: b,
                    },
                    *contact_filter_m,
                )))
            }
            _ => Ok(None),
        }
    }

    /// The generation of a rail roughness as a run in `ctx` makes it (what
    /// `trackdyn roughness` and reports need to show the very profile);
    /// `None` for the other kinds.
    pub fn rail_generation(&self, ctx: &Context) -> Result<Option<Generation>> {
        match self {
            ExcitationSpec::Roughness {
                spectrum, tables, ..
            } => {
                let s = spectrum.spectrum(tables, "spectrum")?;
                Ok(Some(self.generation(&s, ctx, 0)?))
            }
            _ => Ok(None),
        }
    }

    /// The generation of a roughness (rail, or wheel j's for stream j).
    fn generation(&self, spectrum: &Spectrum, ctx: &Context, stream: u64) -> Result<Generation> {
        match self {
            ExcitationSpec::Roughness {
                band_m,
                seed,
                spacing_m,
                length_m,
                method,
                cosines,
                random_amplitudes,
                ..
            } => {
                let (a, b) = self.band(spectrum, band_m, ctx);
                let start = self.position(ctx);
                Ok(Generation {
                    spectrum: spectrum.clone(),
                    min_wavelength_m: a,
                    max_wavelength_m: b,
                    spacing_m: spacing_m.unwrap_or((a / 10.0).min(0.05)),
                    length_m: length_m.unwrap_or(ctx.path_m.1 - start).max(0.0),
                    start_m: start,
                    seed: *seed,
                    stream,
                    method: *method,
                    cosines: *cosines,
                    random_amplitudes: *random_amplitudes,
                })
            }
            ExcitationSpec::WheelRoughness {
                band_m,
                seed,
                spacing_m,
                random_amplitudes,
                ..
            } => {
                let (a, b) = self.band(spectrum, band_m, ctx);
                let circ = 2.0 * PI * ctx.wheel_radius_m;
                // A whole number of samples around the wheel: exactly periodic.
                let dx0 = spacing_m.unwrap_or((a / 10.0).min(0.05));
                let n = (circ / dx0).ceil().max(4.0);
                Ok(Generation {
                    spectrum: spectrum.clone(),
                    min_wavelength_m: a,
                    max_wavelength_m: b,
                    spacing_m: circ / n,
                    length_m: circ - circ / n,
                    start_m: 0.0,
                    seed: *seed,
                    stream,
                    method: Method::Fft,
                    cosines: 0,
                    random_amplitudes: *random_amplitudes,
                })
            }
            _ => Err(Error::invalid(self.kind(), "-", "is not a roughness")),
        }
    }

    /// The runtime excitation (after [`ExcitationSpec::validate`]).
    pub fn build(&self, ctx: &Context) -> Result<Arc<dyn Excitation>> {
        let p = self.position(ctx);
        Ok(match self {
            ExcitationSpec::RailIndentation {
                length_m, depth_m, ..
            } => Arc::new(RailIndentation {
                start: p,
                length: *length_m,
                depth: *depth_m,
            }),
            ExcitationSpec::WheelFlat {
                wheel,
                length_m,
                depth_m,
                ..
            } => Arc::new(WheelFlat {
                wheel: wheel.map(|w| w - 1).unwrap_or(ctx.wheels - 1),
                first_contact: p,
                length: *length_m,
                depth: *depth_m,
                circumference: 2.0 * PI * ctx.wheel_radius_m,
            }),
            ExcitationSpec::DippedJoint {
                total_angle_rad,
                model,
                ramp_length_m,
                angle_in_rad,
                ..
            } => match model {
                DefectModel::Impulse => Arc::new(ImpactVelocity::dipped_joint(
                    p,
                    *total_angle_rad,
                    ctx.speed_m_per_s,
                )),
                DefectModel::Geometry => {
                    let a_in = angle_in_rad.unwrap_or(total_angle_rad / 2.0);
                    Arc::new(DippedJoint {
                        position: p,
                        angle_in: a_in,
                        angle_out: total_angle_rad - a_in,
                        ramp_length: *ramp_length_m,
                    })
                }
            },
            ExcitationSpec::WeldedJoint {
                height_m,
                model,
                length_m,
                ..
            } => match model {
                DefectModel::Impulse => Arc::new(ImpactVelocity::welded_joint(
                    p,
                    *height_m,
                    ctx.wheel_radius_m,
                    ctx.speed_m_per_s,
                )),
                DefectModel::Geometry => Arc::new(WeldRaise {
                    start: p,
                    length: *length_m,
                    height: *height_m,
                }),
            },
            ExcitationSpec::Roughness {
                spectrum,
                tables,
                contact_filter_m,
                ..
            } => {
                let s = spectrum.spectrum(tables, "roughness spectrum")?;
                let prof = self.generation(&s, ctx, 0)?.generate();
                Arc::new(
                    match contact_filter_m {
                        Some(l) => prof.contact_filtered(*l),
                        None => prof,
                    }
                    .excitation(),
                )
            }
            ExcitationSpec::Profile {
                file,
                spacing_m,
                offset_m,
                contact_filter_m,
                points,
            } => {
                let dx = spacing_m.unwrap_or_else(|| median_spacing(points));
                let shifted: Vec<(f64, f64)> =
                    points.iter().map(|&(x, z)| (x + offset_m, z)).collect();
                let prof = profile::resample(&shifted, dx, file)?;
                Arc::new(
                    match contact_filter_m {
                        Some(l) => prof.contact_filtered(*l),
                        None => prof,
                    }
                    .excitation(),
                )
            }
            ExcitationSpec::WheelRoughness {
                spectrum,
                tables,
                wheel,
                ..
            } => {
                let s = spectrum.spectrum(tables, "wheel roughness spectrum")?;
                let wheels: Vec<usize> = match wheel {
                    Some(w) => vec![w - 1],
                    None => (0..ctx.wheels).collect(),
                };
                let mut per_wheel = Vec::new();
                let mut spacing = 0.0;
                for j in wheels {
                    let g = self.generation(&s, ctx, j as u64)?;
                    spacing = g.spacing_m;
                    let start = ctx.wheel_starts_m.get(j).copied().unwrap_or(0.0);
                    per_wheel.push((j, start, g.generate().depth));
                }
                Arc::new(WheelProfile::new(
                    per_wheel,
                    spacing,
                    2.0 * PI * ctx.wheel_radius_m,
                ))
            }
        })
    }

    /// A short description with its values, for titles and reports.
    pub fn describe(&self) -> String {
        let mm = |m: f64| format!("{} mm", fmt_g(m * 1e3));
        match self {
            ExcitationSpec::RailIndentation {
                length_m, depth_m, ..
            } => format!("rail indentation {} x {}", mm(*length_m), mm(*depth_m)),
            ExcitationSpec::WheelFlat {
                wheel,
                length_m,
                depth_m,
                ..
            } => format!(
                "wheel flat {} x {}{}",
                mm(*length_m),
                mm(*depth_m),
                wheel.map(|w| format!(" on wheel {w}")).unwrap_or_default()
            ),
            ExcitationSpec::DippedJoint {
                total_angle_rad,
                model,
                ..
            } => format!(
                "dipped joint {} rad ({})",
                fmt_g(*total_angle_rad),
                model.name()
            ),
            ExcitationSpec::WeldedJoint {
                height_m, model, ..
            } => format!("raised weld {} ({})", mm(*height_m), model.name()),
            ExcitationSpec::Roughness {
                spectrum,
                band_m,
                seed,
                ..
            } => format!(
                "roughness {}{}, seed {seed}",
                spectrum.describe(),
                band_m
                    .map(|[a, b]| format!(" {}–{} m", fmt_g(a), fmt_g(b)))
                    .unwrap_or_default()
            ),
            ExcitationSpec::Profile { file, .. } => format!(
                "measured profile {}",
                std::path::Path::new(file)
                    .file_name()
                    .map(|f| f.to_string_lossy().to_string())
                    .unwrap_or_default()
            ),
            ExcitationSpec::WheelRoughness {
                spectrum,
                wheel,
                seed,
                ..
            } => format!(
                "wheel roughness {}{}, seed {seed}",
                spectrum.describe(),
                wheel.map(|w| format!(" on wheel {w}")).unwrap_or_default()
            ),
        }
    }

    /// The same excitation with every default filled in (position, wheel,
    /// band, spacing, profile stretch), for the resolved scenario of a run.
    pub fn resolved(&self, ctx: &Context) -> ExcitationSpec {
        let mut r = self.clone();
        let p = self.position(ctx);
        let spectrum_of = |names: &SpectrumNames, tables: &[(String, TablePsd)]| {
            names.spectrum(tables, "spectrum").ok()
        };
        // Resolved: the start, marked as such.
        match &mut r {
            ExcitationSpec::RailIndentation {
                position_m,
                position_at,
                ..
            }
            | ExcitationSpec::DippedJoint {
                position_m,
                position_at,
                ..
            }
            | ExcitationSpec::WeldedJoint {
                position_m,
                position_at,
                ..
            } => {
                *position_m = Some(p);
                *position_at = Anchor::Start;
            }
            ExcitationSpec::WheelFlat {
                position_m,
                position_at,
                wheel,
                ..
            } => {
                *position_m = Some(p);
                *position_at = Anchor::Start;
                wheel.get_or_insert(ctx.wheels);
            }
            ExcitationSpec::Roughness {
                spectrum,
                tables,
                band_m,
                spacing_m,
                start_m,
                length_m,
                ..
            } => {
                if let Some(s) = spectrum_of(spectrum, tables) {
                    if let Ok(g) = self.generation(&s, ctx, 0) {
                        *band_m = Some([g.min_wavelength_m, g.max_wavelength_m]);
                        *spacing_m = Some(g.spacing_m);
                        *start_m = Some(g.start_m);
                        *length_m = Some(g.length_m);
                    }
                }
            }
            ExcitationSpec::Profile {
                spacing_m, points, ..
            } => {
                spacing_m.get_or_insert(median_spacing(points));
            }
            ExcitationSpec::WheelRoughness {
                spectrum,
                tables,
                band_m,
                ..
            } => {
                if let Some(s) = spectrum_of(spectrum, tables) {
                    let (a, b) = self.band(&s, band_m, ctx);
                    *band_m = Some([a, b]);
                }
            }
        }
        r
    }
}

fn check_wheel(field: &str, wheel: Option<usize>, wheels: usize) -> Result<()> {
    note(field, || {
        format!("in 1..={wheels} (1 the rear wheel); none: every wheel")
    });
    if let Some(w) = wheel {
        if w == 0 || w > wheels {
            return Err(Error::invalid(field, w, format!("must be in 1..={wheels}")));
        }
    }
    Ok(())
}

/// Median spacing (m) of a profile's points.
fn median_spacing(points: &[(f64, f64)]) -> f64 {
    let mut d: Vec<f64> = points.windows(2).map(|w| w[1].0 - w[0].0).collect();
    if d.is_empty() {
        return 0.01;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2].max(1e-6)
}
