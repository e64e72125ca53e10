//! Pads, fasteners, sleepers and the Ahlbeck ballast/subballast pyramid with
//! subgrade, Eqs. (7)–(14).
//!
//! Layer DOFs are numbered sleeper by sleeper (`i * layers + layer`), so that
//! the bed matrices are banded (half-bandwidth = number of layers).
//!
//! Inputs: [`SupportSpec`] (pads, fasteners, sleepers and the bed layers as
//! a scenario gives them); [`SupportSpec::build`] applies Eqs. (7)–(12) and
//! returns the per-support [`SupportProperties`] and the [`Derived`] pyramid values.
//!
//! Here the inputs and their rules; `pyramid.rs` Eqs. (7)–(12) for one rail
//! seat; `bed.rs` the assembled bed of every sleeper ([`TrackBed`]).

mod bed;
mod pyramid;

pub use bed::{BedElement, LayerProperties, SupportProperties, TrackBed};
pub use pyramid::{damping_from_ratio, frustum_volume, series, Pyramid};

use serde::{Deserialize, Serialize};

use super::defaults as d;
use super::rules::{
    between, field, non_negative, open_interval, positive, MAX_DAMPING_N_S_PER_M, MAX_LENGTH_M,
    MAX_MASS_KG, MAX_MODULUS_PA, MAX_STIFFNESS_N_PER_M, MAX_SUBGRADE_MODULUS_N_PER_M3, MIN_MASS_KG,
    MIN_SEAT_M, MIN_SPRING_N_PER_M,
};
use crate::error::{Error, Result};

/// Which bed layers are modelled below the sleepers.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Layers {
    /// Sleeper, ballast, subballast, subgrade (the paper's full model).
    #[default]
    Four,
    /// Sleeper on one spring-damper to ground (the paper's Example 1, Dong 1994).
    Two,
}

/// A massless spring-damper (Kelvin–Voigt element).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    /// Stiffness (N/m).
    #[serde(default)]
    pub stiffness_n_per_m: f64,
    /// Viscous damping (N·s/m).
    #[serde(default)]
    pub damping_n_s_per_m: f64,
}

impl ElementSpec {
    fn validate(&self, prefix: &str) -> Result<()> {
        non_negative(
            &field(prefix, "stiffness_n_per_m"),
            self.stiffness_n_per_m,
            MAX_STIFFNESS_N_PER_M,
        )?;
        non_negative(
            &field(prefix, "damping_n_s_per_m"),
            self.damping_n_s_per_m,
            MAX_DAMPING_N_S_PER_M,
        )
    }
}

/// The sleeper (per rail seat) and, four layers only, the sleeper element
/// K_s, C_s in series with the ballast (Eq. 12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SleeperSpec {
    /// Sleeper mass per rail seat (kg).
    pub mass_kg: f64,
    /// Sleeper element stiffness K_s (N/m): required with four layers,
    /// optional (in series with the support) with two.
    pub stiffness_n_per_m: Option<f64>,
    /// Sleeper element damping C_s (N·s/m), as the stiffness.
    pub damping_n_s_per_m: Option<f64>,
}

/// Ballast layer of the pyramid model, Eqs. (7), (9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BallastSpec {
    /// Elastic modulus E_b (Pa).
    pub youngs_modulus_pa: f64,
    /// Depth H_b (m).
    pub height_m: f64,
    /// Density (kg/m³). Default [`d::BALLAST_DENSITY_KG_PER_M3`]: not in the paper.
    #[serde(default = "d::ballast_density")]
    pub density_kg_per_m3: f64,
    /// Load-spreading angle θ_b (°). Default [`d::BALLAST_ANGLE_DEG`].
    #[serde(default = "d::ballast_angle")]
    pub friction_angle_deg: f64,
    /// Damping as a ratio of critical. Default [`d::LAYER_DAMPING_RATIO`].
    #[serde(default = "d::layer_damping_ratio")]
    pub damping_ratio: f64,
    /// Shear coupling to the neighbouring blocks relative to the vertical
    /// values. Default [`d::SHEAR_FACTOR`].
    #[serde(default = "d::shear_factor")]
    pub shear_factor: f64,
}

/// Subballast layer of the pyramid model, Eqs. (8), (10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubballastSpec {
    /// Elastic modulus E_sb (Pa).
    pub youngs_modulus_pa: f64,
    /// Depth H_sb (m).
    pub height_m: f64,
    /// Density (kg/m³). Default [`d::SUBBALLAST_DENSITY_KG_PER_M3`]: not in the paper.
    #[serde(default = "d::subballast_density")]
    pub density_kg_per_m3: f64,
    /// Load-spreading angle θ_sb (°). Default [`d::SUBBALLAST_ANGLE_DEG`].
    #[serde(default = "d::subballast_angle")]
    pub friction_angle_deg: f64,
    /// Damping as a ratio of critical. Default [`d::LAYER_DAMPING_RATIO`].
    #[serde(default = "d::layer_damping_ratio")]
    pub damping_ratio: f64,
    /// Shear coupling factor. Default [`d::SHEAR_FACTOR`].
    #[serde(default = "d::shear_factor")]
    pub shear_factor: f64,
}

/// Subgrade spring-damper to ground, Eq. (11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubgradeSpec {
    /// Subgrade modulus E_sg (N/m³).
    pub modulus_n_per_m3: f64,
    /// Damping per rail seat (N·s/m). Default [`d::SUBGRADE_DAMPING_N_S_PER_M`].
    #[serde(default = "d::subgrade_damping")]
    pub damping_n_s_per_m: f64,
}

/// Effective rail-seat support area under one rail (Fig. 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RailSeatSpec {
    /// L_s (m). Default [`d::SEAT_LENGTH_M`].
    #[serde(default = "d::seat_length")]
    pub length_m: f64,
    /// B_s (m). Default [`d::SEAT_WIDTH_M`].
    #[serde(default = "d::seat_width")]
    pub width_m: f64,
}

impl Default for RailSeatSpec {
    fn default() -> Self {
        RailSeatSpec {
            length_m: d::SEAT_LENGTH_M,
            width_m: d::SEAT_WIDTH_M,
        }
    }
}

/// Everything between the rail and the ground, as a scenario gives it: the
/// four-layer model needs `ballast`, `subballast`, `subgrade` and the sleeper
/// element; the two-layer model needs `ballast_support`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SupportSpec {
    /// Rail pad (Eq. 4).
    pub pad: ElementSpec,
    /// Fastener, in parallel with the pad (Eq. 4).
    #[serde(default)]
    pub fastener: ElementSpec,
    /// Sleeper (mass and, for two layers, its support).
    pub sleeper: SleeperSpec,
    /// Ballast pyramid (four layers, Eqs. 9–10).
    pub ballast: Option<BallastSpec>,
    /// Subballast pyramid (four layers).
    pub subballast: Option<SubballastSpec>,
    /// Subgrade (four layers, Eq. 13).
    pub subgrade: Option<SubgradeSpec>,
    /// Two layers only: the spring-damper from sleeper to ground.
    pub ballast_support: Option<ElementSpec>,
    #[serde(default)]
    /// Rail seat geometry (seat width for the load spread).
    pub rail_seat: RailSeatSpec,
}

/// Quantities derived from the support specification (pyramid model), SI.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Derived {
    /// Ballast stiffness K_b from the pyramid (N/m, Eq. 10).
    pub ballast_stiffness_n_per_m: Option<f64>,
    /// Ballast block mass M_b (kg, Eq. 9).
    pub ballast_mass_kg: Option<f64>,
    /// Ballast damping (N·s/m).
    pub ballast_damping_n_s_per_m: Option<f64>,
    /// Subballast stiffness (N/m).
    pub subballast_stiffness_n_per_m: Option<f64>,
    /// Subballast block mass (kg).
    pub subballast_mass_kg: Option<f64>,
    /// Subballast damping (N·s/m).
    pub subballast_damping_n_s_per_m: Option<f64>,
    /// Subgrade stiffness K_f (N/m, Eq. 13).
    pub subgrade_stiffness_n_per_m: Option<f64>,
    /// Sleeper, ballast, subballast and subgrade springs in series (N/m).
    pub foundation_series_stiffness_n_per_m: f64,
}

fn angle(field: &str, v: f64) -> Result<()> {
    open_interval(field, v, 0.0, 90.0, "an angle in degrees")
}

/// Rules of a ballast or subballast layer: `[E, H, ρ]` and `[θ, ζ, shear factor]`.
fn granular_layer(name: &str, [e, h, rho]: [f64; 3], [theta, zeta, shear]: [f64; 3]) -> Result<()> {
    let f = |n: &str| field(name, n);
    between(&f("youngs_modulus_pa"), e, 1e3, MAX_MODULUS_PA)?;
    between(&f("height_m"), h, 1e-3, 100.0)?;
    between(&f("density_kg_per_m3"), rho, 1.0, 1e5)?;
    angle(&f("friction_angle_deg"), theta)?;
    non_negative(&f("damping_ratio"), zeta, 100.0)?;
    non_negative(&f("shear_factor"), shear, 100.0)
}

fn required<'a, T>(v: &'a Option<T>, name: &str, layers: &str) -> Result<&'a T> {
    v.as_ref().ok_or_else(|| {
        Error::invalid(
            name,
            "missing",
            format!("required by track.layers = \"{layers}\""),
        )
    })
}

impl SupportSpec {
    /// Check every value and that the tables match `layers`.
    pub fn validate(&self, layers: Layers) -> Result<()> {
        self.pad.validate("pad")?;
        self.fastener.validate("fastener")?;
        positive(
            "pad.stiffness_n_per_m + fastener.stiffness_n_per_m",
            self.pad.stiffness_n_per_m + self.fastener.stiffness_n_per_m,
            MAX_STIFFNESS_N_PER_M,
        )?;
        between(
            "sleeper.mass_kg",
            self.sleeper.mass_kg,
            MIN_MASS_KG,
            MAX_MASS_KG,
        )?;
        // Checked with either layer count: the two-layer model does not use
        // the rail seat, but the resolved scenario.toml records it, and a
        // `nan` there would not read back.
        between(
            "rail_seat.length_m",
            self.rail_seat.length_m,
            MIN_SEAT_M,
            MAX_LENGTH_M,
        )?;
        between(
            "rail_seat.width_m",
            self.rail_seat.width_m,
            MIN_SEAT_M,
            MAX_LENGTH_M,
        )?;
        match layers {
            Layers::Four => {
                for (name, present) in [
                    ("[ballast]", self.ballast.is_some()),
                    ("[subballast]", self.subballast.is_some()),
                    ("[subgrade]", self.subgrade.is_some()),
                ] {
                    if !present {
                        return Err(Error::invalid(
                            name,
                            "missing",
                            "required by track.layers = \"four\"",
                        ));
                    }
                }
                if self.ballast_support.is_some() {
                    return Err(Error::invalid(
                        "[ballast_support]",
                        "given",
                        "only for track.layers = \"two\" (use [ballast], [subballast], [subgrade])",
                    ));
                }
                let ks = *required(
                    &self.sleeper.stiffness_n_per_m,
                    "sleeper.stiffness_n_per_m",
                    "four",
                )?;
                positive("sleeper.stiffness_n_per_m", ks, MAX_STIFFNESS_N_PER_M)?;
                let cs = *required(
                    &self.sleeper.damping_n_s_per_m,
                    "sleeper.damping_n_s_per_m",
                    "four",
                )?;
                non_negative("sleeper.damping_n_s_per_m", cs, MAX_DAMPING_N_S_PER_M)?;
                let b = required(&self.ballast, "[ballast]", "four")?;
                granular_layer(
                    "ballast",
                    [b.youngs_modulus_pa, b.height_m, b.density_kg_per_m3],
                    [b.friction_angle_deg, b.damping_ratio, b.shear_factor],
                )?;
                let sb = required(&self.subballast, "[subballast]", "four")?;
                granular_layer(
                    "subballast",
                    [sb.youngs_modulus_pa, sb.height_m, sb.density_kg_per_m3],
                    [sb.friction_angle_deg, sb.damping_ratio, sb.shear_factor],
                )?;
                let sg = required(&self.subgrade, "[subgrade]", "four")?;
                positive(
                    "subgrade.modulus_n_per_m3",
                    sg.modulus_n_per_m3,
                    MAX_SUBGRADE_MODULUS_N_PER_M3,
                )?;
                non_negative(
                    "subgrade.damping_n_s_per_m",
                    sg.damping_n_s_per_m,
                    MAX_DAMPING_N_S_PER_M,
                )?;
            }
            Layers::Two => {
                for f in ["rail_seat.length_m", "rail_seat.width_m"] {
                    super::rules::note(f, || "unused with track.layers = \"two\"".into());
                }
                for (name, present) in [
                    ("[ballast]", self.ballast.is_some()),
                    ("[subballast]", self.subballast.is_some()),
                    ("[subgrade]", self.subgrade.is_some()),
                ] {
                    if present {
                        return Err(Error::invalid(
                            name,
                            "given",
                            "only for track.layers = \"four\" (use [ballast_support])",
                        ));
                    }
                }
                let b = required(&self.ballast_support, "[ballast_support]", "two")?;
                positive(
                    "ballast_support.stiffness_n_per_m",
                    b.stiffness_n_per_m,
                    MAX_STIFFNESS_N_PER_M,
                )?;
                non_negative(
                    "ballast_support.damping_n_s_per_m",
                    b.damping_n_s_per_m,
                    MAX_DAMPING_N_S_PER_M,
                )?;
                if let Some(k) = self.sleeper.stiffness_n_per_m {
                    positive("sleeper.stiffness_n_per_m", k, MAX_STIFFNESS_N_PER_M)?;
                }
                if let Some(c) = self.sleeper.damping_n_s_per_m {
                    non_negative("sleeper.damping_n_s_per_m", c, MAX_DAMPING_N_S_PER_M)?;
                }
            }
        }
        Ok(())
    }

    /// Eqs. (7)–(12): the properties of one support and the derived pyramid
    /// values. Validates first.
    pub fn build(&self, layers: Layers) -> Result<(SupportProperties, Derived)> {
        self.validate(layers)?;
        let mut derived = Derived::default();
        let layer_props = match layers {
            Layers::Four => {
                // Present: checked by validate.
                let (Some(b), Some(sb), Some(sg), Some(ks), Some(cs)) = (
                    &self.ballast,
                    &self.subballast,
                    &self.subgrade,
                    self.sleeper.stiffness_n_per_m,
                    self.sleeper.damping_n_s_per_m,
                ) else {
                    return Err(Error::invalid(
                        "[ballast]",
                        "missing",
                        "required by track.layers = \"four\"",
                    ));
                };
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
                // Each derived value names the keys it comes from, with
                // their values, and the rule it breaks.
                let v = |k: &str, x: f64| format!("{k} = {}", super::rules::num(x));
                let seat = format!(
                    "{}, {}",
                    v("rail_seat.length_m", self.rail_seat.length_m),
                    v("rail_seat.width_m", self.rail_seat.width_m)
                );
                let ballast_geometry = format!(
                    "{}, {}, {seat}",
                    v("ballast.height_m", b.height_m),
                    v("ballast.friction_angle_deg", b.friction_angle_deg)
                );
                let subballast_geometry = format!(
                    "{}, {}, {ballast_geometry}",
                    v("subballast.height_m", sb.height_m),
                    v("subballast.friction_angle_deg", sb.friction_angle_deg)
                );
                for (name, value, min, max, inputs) in [
                    (
                        "ballast block stiffness K_bl, Eq. (7)",
                        kb,
                        MIN_SPRING_N_PER_M,
                        MAX_STIFFNESS_N_PER_M,
                        format!(
                            "{}, {ballast_geometry}",
                            v("ballast.youngs_modulus_pa", b.youngs_modulus_pa)
                        ),
                    ),
                    (
                        "ballast block mass M_bl, Eq. (9)",
                        mb,
                        0.0,
                        MAX_MASS_KG,
                        format!(
                            "{}, {ballast_geometry}",
                            v("ballast.density_kg_per_m3", b.density_kg_per_m3)
                        ),
                    ),
                    (
                        "subballast block stiffness K_sb, Eq. (8)",
                        ksb,
                        MIN_SPRING_N_PER_M,
                        MAX_STIFFNESS_N_PER_M,
                        format!(
                            "{}, {subballast_geometry}",
                            v("subballast.youngs_modulus_pa", sb.youngs_modulus_pa)
                        ),
                    ),
                    (
                        "subballast block mass M_sb, Eq. (10)",
                        msb,
                        0.0,
                        MAX_MASS_KG,
                        format!(
                            "{}, {subballast_geometry}",
                            v("subballast.density_kg_per_m3", sb.density_kg_per_m3)
                        ),
                    ),
                    (
                        "subgrade stiffness K_sg, Eq. (11)",
                        ksg,
                        MIN_SPRING_N_PER_M,
                        MAX_STIFFNESS_N_PER_M,
                        format!(
                            "{}, the pyramid's base from {subballast_geometry}",
                            v("subgrade.modulus_n_per_m3", sg.modulus_n_per_m3)
                        ),
                    ),
                    (
                        "ballast damping",
                        cb,
                        0.0,
                        MAX_DAMPING_N_S_PER_M,
                        format!(
                            "{}, K_bl and M_bl",
                            v("ballast.damping_ratio", b.damping_ratio)
                        ),
                    ),
                    (
                        "subballast damping",
                        csb,
                        0.0,
                        MAX_DAMPING_N_S_PER_M,
                        format!(
                            "{}, K_sb and M_sb",
                            v("subballast.damping_ratio", sb.damping_ratio)
                        ),
                    ),
                ] {
                    if !(value.is_finite() && value >= min && value <= max) {
                        return Err(Error::Derived {
                            quantity: name.into(),
                            value: format!("{value:e}"),
                            inputs,
                            rule: format!("must be finite and in [{min:e}, {max:e}]"),
                        });
                    }
                }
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
                    sleeper_stiffness: ks,
                    sleeper_damping: cs,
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
            }
            Layers::Two => {
                let Some(bs) = &self.ballast_support else {
                    return Err(Error::invalid(
                        "[ballast_support]",
                        "missing",
                        "required by track.layers = \"two\"",
                    ));
                };
                let ks = self.sleeper.stiffness_n_per_m.unwrap_or(f64::INFINITY);
                let cs = self.sleeper.damping_n_s_per_m.unwrap_or(f64::INFINITY);
                LayerProperties::Two {
                    stiffness: series(ks, bs.stiffness_n_per_m),
                    damping: series(cs, bs.damping_n_s_per_m),
                }
            }
        };
        let support = SupportProperties {
            pad_stiffness: self.pad.stiffness_n_per_m + self.fastener.stiffness_n_per_m,
            pad_damping: self.pad.damping_n_s_per_m + self.fastener.damping_n_s_per_m,
            sleeper_mass: self.sleeper.mass_kg,
            layers: layer_props,
        };
        derived.foundation_series_stiffness_n_per_m = TrackBed::series_stiffness(&support);
        Ok((support, derived))
    }
}

#[cfg(test)]
mod tests;
