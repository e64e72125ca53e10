//! The physical model: sub-systems, their parameters and their assembly.
//! No files, no CLI: plain Rust values in, plain Rust values out.
//!
//! | module | job | paper |
//! |---|---|---|
//! | [`wagon`] | 10-DOF wagon or single wheel | Eqs. (15)–(24) |
//! | [`rail`] | modal Timoshenko rail | Eqs. (1)–(4) |
//! | [`foundation`] | pads, sleepers, pyramid ballast/subballast, subgrade | Eqs. (7)–(14) |
//! | [`track`] | track layout and the assembled linear track | Eqs. (1)–(14) |
//! | [`contact`] | Hertz law, Eq. (6) constant | Eqs. (5)–(6) |
//! | [`excitation`] | defects, profiles | Tables 1–2 |
//! | [`system`] | the coupled system, energy | Eq. (25) |
//! | [`linear`] | dense linearised M, C, K | — |
//!
//! [`ModelSpec`] holds every physical parameter (SI, units in the names, the
//! shape of a scenario file); [`ModelSpec::build`] validates it once and
//! assembles the [`System`]. After that nothing can fail on
//! a parameter value.

pub mod contact;
pub mod defaults;
pub mod excitation;
pub mod field;
pub mod foundation;
pub mod line;
pub mod linear;
pub mod rail;
pub mod rules;
pub mod system;
pub mod track;
pub mod train;
pub mod variation;
pub mod vehicle;
pub mod wagon;

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use contact::ContactSpec;
use excitation::{Context, ExcitationSpec};
use foundation::{SupportSpec, TrackBed};
use rail::{ModalRail, RailSpec};
use rules::{finite, non_negative, note};
use system::System;
use track::{Track, TrackSpec};
use vehicle::VehicleSpec;
use wagon::{SingleWheelSpec, WagonSpec};

/// Every physical parameter of a wagon–track model. Exactly one of
/// `wagon` and `single_wheel` is given; the bed tables of `support` match
/// `track.layers`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ModelSpec {
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The paper's 10-DOF wagon (Examples 2–4).
    pub wagon: Option<WagonSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// A single wheel on the rail (Example 1).
    pub single_wheel: Option<SingleWheelSpec>,
    /// Named vehicle types of a train (`[vehicle_types.loaded]`: a
    /// `[wagon]` table each).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub vehicle_types: std::collections::BTreeMap<String, WagonSpec>,
    /// A train (`[[train]]`, the leading vehicle first), instead of `wagon`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub train: Vec<train::TrainVehicleSpec>,
    /// Track size and discretisation.
    pub track: TrackSpec,
    /// Rail section (Table 4).
    pub rail: RailSpec,
    #[serde(flatten)]
    /// Pads, sleepers and the bed layers below them.
    pub support: SupportSpec,
    #[serde(default)]
    /// Hertz contact.
    pub contact: ContactSpec,
    /// Excitations of the contact (defects, profiles); irregularities add up.
    #[serde(default, rename = "excitation", skip_serializing_if = "Vec::is_empty")]
    pub excitations: Vec<ExcitationSpec>,
}

/// How the model is operated in a run: speed, where the wagon starts, gravity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Operation {
    /// Running speed V (m/s).
    pub speed_m_per_s: f64,
    /// Position of the leading wheel at t = 0 (m along the modelled track).
    pub start_position_m: f64,
    /// Gravitational acceleration (m/s²), on every mass.
    pub gravity_m_per_s2: f64,
    /// Whether gravity loads the track's own masses (rail, sleepers, bed)
    /// too; `false`: the vehicle only, as many models do (the track then
    /// starts undeflected by its weight and the contact sees the vehicle's
    /// load alone).
    pub track_self_weight: bool,
    /// Position on the line of the modelled track's start (m): 0 for a
    /// fixed track; the start of the first window for a moving one.
    pub track_origin_m: f64,
    /// The stretch of line (m) the wheels run over in the run: where
    /// generated profiles are laid by default.
    pub path_m: (f64, f64),
}

impl ModelSpec {
    /// The vehicle: exactly one of `wagon`, `single_wheel`, `train`.
    pub fn vehicle(&self) -> Result<VehicleSpec> {
        if !self.train.is_empty() {
            if self.wagon.is_some() || self.single_wheel.is_some() {
                return Err(Error::invalid(
                    "train / wagon / single_wheel",
                    "a train and a vehicle table",
                    "give exactly one of [[train]], [wagon] and [single_wheel]",
                ));
            }
            return VehicleSpec::train(&self.train, &self.vehicle_types);
        }
        match (&self.wagon, &self.single_wheel) {
            (Some(w), None) => Ok(VehicleSpec::Wagon(w.clone())),
            (None, Some(s)) => Ok(VehicleSpec::SingleWheel(s.clone())),
            (Some(_), Some(_)) => Err(Error::invalid(
                "wagon / single_wheel",
                "both given",
                "give exactly one vehicle table",
            )),
            (None, None) => Err(Error::invalid(
                "wagon / single_wheel",
                "none given",
                "give exactly one vehicle table",
            )),
        }
    }

    /// Distance from the rear to the leading wheel (m); 0 if the vehicle
    /// tables are inconsistent (validation reports it).
    pub fn wheel_span_m(&self) -> f64 {
        self.vehicle().map(|v| v.wheel_span_m()).unwrap_or(0.0)
    }

    /// Number of sleepers of the modelled track.
    pub fn n_sleepers(&self) -> usize {
        self.track.n_sleepers(self.wheel_span_m())
    }

    /// Length of the modelled track L = N_s d (m).
    pub fn track_length_m(&self) -> f64 {
        self.track.length_m(self.wheel_span_m())
    }

    /// Number of rail modes.
    pub fn rail_modes(&self) -> usize {
        self.track.rail_modes(self.wheel_span_m())
    }

    /// Where a discrete defect goes by default (m): the mid-span point
    /// nearest the centre of the modelled track (`d × round(N_s/2)`; the
    /// centre itself for an even number of sleepers).
    pub fn default_defect_position_m(&self) -> f64 {
        self.track.sleeper_spacing_m * (self.n_sleepers() as f64 / 2.0).round()
    }

    /// What the excitations see of this model in `op`; without an operation
    /// (before the run is planned) the path is the modelled track, or
    /// unbounded for a window.
    pub fn excitation_context(&self, op: Option<&Operation>) -> Result<Context> {
        let v = self.vehicle()?;
        let offsets = v.wheel_offsets();
        let lead = offsets[offsets.len() - 1];
        let length = self.track_length_m();
        let (path_m, starts) = match op {
            Some(op) => (
                op.path_m,
                offsets
                    .iter()
                    .map(|o| op.start_position_m + o - lead)
                    .collect(),
            ),
            None if self.track.window => ((f64::NEG_INFINITY, f64::INFINITY), Vec::new()),
            None => ((0.0, length), Vec::new()),
        };
        let default_position_m = self.default_defect_position_m();
        Ok(Context {
            default_position_m,
            path_m,
            wheels: offsets.len(),
            wheel_radius_m: v.wheel_radius_m(),
            speed_m_per_s: op.map_or(0.0, |o| o.speed_m_per_s),
            wheel_starts_m: starts,
        })
    }

    /// Check every parameter against its rule; the first violation is
    /// reported with its field (as named in a scenario file), value and rule.
    pub fn validate(&self) -> Result<()> {
        let vehicle = self.vehicle()?;
        vehicle.validate()?;
        self.track.validate("track", vehicle.wheel_span_m())?;
        self.rail.validate("rail")?;
        self.support.validate(self.track.layers)?;
        self.validate_variations()?;
        self.contact.validate("contact")?;
        // Rules serde enforces when it reads the file, stated for `config`.
        note("track.layers", || "\"four\" or \"two\"".into());
        let ctx = self.excitation_context(None)?;
        for (k, e) in self.excitations.iter().enumerate() {
            note(&format!("excitation[{k}].kind"), || {
                "rail_indentation, wheel_flat, dipped_joint, welded_joint, roughness, profile or wheel_roughness".into()
            });
            if e.is_discrete() {
                note(&format!("excitation[{k}].model"), || {
                    "\"impulse\" (Table 2) or \"geometry\"".into()
                });
            }
            if e.is_discrete() || !self.track.window {
                e.validate(&format!("excitation[{k}]"), &ctx)?;
            }
        }
        Ok(())
    }

    /// The support of every sleeper (the track's variations applied) and
    /// the nominal support.
    pub fn supports(
        &self,
    ) -> Result<(
        Vec<foundation::SupportProperties>,
        foundation::SupportProperties,
    )> {
        variation::supports(
            &self.support,
            self.track.layers,
            &self.track.variations,
            &self.track.fields,
            &self.track.sleeper_positions(self.wheel_span_m()),
            false,
        )
    }

    /// The line's supports a moving window passes on `op`'s path: line
    /// sleepers from the first window's to the last's (and one more), or
    /// `None` for a uniform track or a fixed one.
    pub fn line(&self, op: &Operation, gravity: f64) -> Result<Option<line::Line>> {
        if !self.track.window || (self.track.variations.is_empty() && self.track.fields.is_empty())
        {
            return Ok(None);
        }
        let d = self.track.sleeper_spacing_m;
        let ns = self.n_sleepers();
        let k0 = (op.track_origin_m / d).round() as i64;
        // The window's origin ends at most a bay past the path's end minus
        // the window's front part.
        let k1 = ((op.path_m.1 / d).ceil() as i64 + ns as i64 + 2).max(k0 + ns as i64 + 1);
        let n = (k1 - k0) as usize;
        if !self.track.fields.is_empty() && n > field::MAX_FIELD_SLEEPERS {
            return Err(Error::invalid(
                "track.field",
                format!("{n} sleepers of line"),
                format!(
                    "a random field on a moving window is drawn over the line the run passes, at most {} sleepers (its correlation matrix is dense): shorten the run",
                    field::MAX_FIELD_SLEEPERS
                ),
            ));
        }
        let positions: Vec<f64> = (0..n).map(|i| ((k0 + i as i64) as f64 + 0.5) * d).collect();
        let (supports, nominal) = variation::supports(
            &self.support,
            self.track.layers,
            &self.track.variations,
            &self.track.fields,
            &positions,
            true,
        )?;
        Ok(Some(line::Line {
            first: k0,
            spacing: d,
            supports,
            nominal,
            gravity,
        }))
    }

    fn validate_variations(&self) -> Result<()> {
        if self.track.variations.is_empty() && self.track.fields.is_empty() {
            return Ok(());
        }
        if self.track.window {
            // The stretch of line is the run's: checked when built.
            if let Some(k) = self.track.variations.iter().position(|v| v.gap_m.is_some()) {
                return Err(Error::invalid(
                    format!("track.variation[{k}].gap_m"),
                    "with track.window = true",
                    "gaps under sleepers need a fixed track (the nonlinear supports would move through the window); use a fixed track long enough for the run",
                ));
            }
            return variation::check(&self.support, &self.track.variations, &self.track.fields);
        }
        self.supports()?;
        variation::gaps(
            &self.track.variations,
            &self.track.sleeper_positions(self.wheel_span_m()),
            false,
        )
        .map(|_| ())
    }

    /// The sleepers hanging over gaps, and `supports` with their elements
    /// removed (the gap elements act through [`track::Gap::force`]).
    fn gap_elements(
        &self,
        supports: &mut [foundation::SupportProperties],
    ) -> Result<Vec<track::Gap>> {
        let positions = self.track.sleeper_positions(self.wheel_span_m());
        let mut out = Vec::new();
        if self.track.window {
            // No gaps on a moving window (refused by validate).
            return Ok(out);
        }
        for (i, g) in variation::gaps(&self.track.variations, &positions, false)?
            .into_iter()
            .enumerate()
        {
            let Some(gap_m) = g else { continue };
            let s = &mut supports[i];
            let (stiffness, damping) = s.sleeper_element();
            let support = *s;
            s.hang();
            let (upper, lower) = match s.layers {
                foundation::LayerProperties::Two { .. } => (i, None),
                foundation::LayerProperties::Four { .. } => (3 * i, Some(3 * i + 1)),
            };
            out.push(track::Gap {
                sleeper: i,
                gap_m,
                stiffness,
                damping,
                upper,
                lower,
                support,
            });
        }
        Ok(out)
    }

    /// Validate and assemble the coupled system for `op`.
    pub fn build(&self, op: &Operation) -> Result<System> {
        self.validate()?;
        non_negative("speed (m/s)", op.speed_m_per_s, 1e3)?;
        finite("start position (m)", op.start_position_m)?;
        finite("track origin (m)", op.track_origin_m)?;
        non_negative("gravity (m/s²)", op.gravity_m_per_s2, 1e3)?;
        if !(op.path_m.0.is_finite() && op.path_m.1.is_finite() && op.path_m.1 >= op.path_m.0) {
            return Err(Error::invalid(
                "path (m)",
                format!("{:?}", op.path_m),
                "must be a finite stretch of line",
            ));
        }
        let vspec = self.vehicle()?;
        let g = op.gravity_m_per_s2;
        let vehicle = vspec.build(g)?;
        vehicle.check()?;
        let section = self.rail.section();
        let length = self.track_length_m();
        let rail = ModalRail::new(section, length, self.rail_modes());
        let f_max = rail.highest_bending_frequency_hz();
        if !f_max.is_finite() {
            return Err(Error::Derived {
                quantity: "frequency of the highest rail mode".into(),
                value: format!("{f_max}"),
                inputs: "[rail] and [track]".into(),
                rule: "must be finite".into(),
            });
        }
        let (_, derived) = self.support.build(self.track.layers)?;
        let g_track = if op.track_self_weight { g } else { 0.0 };
        let line = self.line(op, g_track)?;
        let (mut supports, support) = match &line {
            Some(l) => (
                (0..self.n_sleepers() as i64)
                    .map(|i| l.support(l.sleeper_at(op.track_origin_m) + i))
                    .collect(),
                l.nominal,
            ),
            None => self.supports()?,
        };
        let gaps = self.gap_elements(&mut supports)?;
        let bed = TrackBed::varied(&supports, &support);
        let track = Track::new(
            rail,
            bed,
            self.track.sleeper_positions(self.wheel_span_m()),
            support.pad_stiffness,
            support.pad_damping,
            g_track,
        )
        .with_pads(
            supports.iter().map(|s| s.pad_stiffness).collect(),
            supports.iter().map(|s| s.pad_damping).collect(),
        )
        .with_gaps(gaps);
        let hertz = self.contact.hertz(&self.rail, vspec.wheel_radius_m())?;
        let ctx = self.excitation_context(Some(op))?;
        let mut excitations = Vec::with_capacity(self.excitations.len());
        for (k, e) in self.excitations.iter().enumerate() {
            e.validate(&format!("excitation[{k}]"), &ctx)?;
            excitations.push(e.build(&ctx)?);
        }
        // Vehicle reference point: the leading wheel has offset max(ξ).
        let lead_offset = vehicle
            .wheel_offsets
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
        Ok(System {
            vehicle,
            track,
            hertz,
            excitations,
            speed: op.speed_m_per_s,
            start_position: op.start_position_m - lead_offset,
            track_origin: op.track_origin_m,
            gravity: g,
            track_gravity: g_track,
            derived,
            line: line.map(Arc::new),
        })
    }
}
