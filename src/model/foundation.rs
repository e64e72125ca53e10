//! Pads, fasteners, sleepers and the Ahlbeck ballast/subballast pyramid with
//! subgrade, Eqs. (7)–(14).
//!
//! Layer DOFs are numbered sleeper by sleeper (`i * layers + layer`), so that
//! the bed matrices are banded (half-bandwidth = number of layers).
//!
//! Inputs: [`SupportSpec`] (pads, fasteners, sleepers and the bed layers as
//! a scenario gives them); [`SupportSpec::build`] applies Eqs. (7)–(12) and
//! returns the per-support [`SupportProperties`] and the [`Derived`] pyramid values.

use serde::{Deserialize, Serialize};

use super::defaults as d;
use super::rules::{
    between, field, non_negative, open_interval, positive, MAX_DAMPING_N_S_PER_M, MAX_LENGTH_M,
    MAX_MASS_KG, MAX_MODULUS_PA, MAX_STIFFNESS_N_PER_M, MAX_SUBGRADE_MODULUS_N_PER_M3, MIN_MASS_KG,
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
    pub sleeper: SleeperSpec,
    pub ballast: Option<BallastSpec>,
    pub subballast: Option<SubballastSpec>,
    pub subgrade: Option<SubgradeSpec>,
    /// Two layers only: the spring-damper from sleeper to ground.
    pub ballast_support: Option<ElementSpec>,
    #[serde(default)]
    pub rail_seat: RailSeatSpec,
}

/// Quantities derived from the support specification (pyramid model), SI.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Derived {
    pub ballast_stiffness_n_per_m: Option<f64>,
    pub ballast_mass_kg: Option<f64>,
    pub ballast_damping_n_s_per_m: Option<f64>,
    pub subballast_stiffness_n_per_m: Option<f64>,
    pub subballast_mass_kg: Option<f64>,
    pub subballast_damping_n_s_per_m: Option<f64>,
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
                positive("rail_seat.length_m", self.rail_seat.length_m, MAX_LENGTH_M)?;
                positive("rail_seat.width_m", self.rail_seat.width_m, MAX_LENGTH_M)?;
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
                let inputs = "[rail_seat], [ballast], [subballast], [subgrade]";
                for (name, v, max) in [
                    (
                        "ballast block stiffness K_bl, Eq. (7)",
                        kb,
                        MAX_STIFFNESS_N_PER_M,
                    ),
                    ("ballast block mass M_bl, Eq. (9)", mb, MAX_MASS_KG),
                    (
                        "subballast block stiffness K_sb, Eq. (8)",
                        ksb,
                        MAX_STIFFNESS_N_PER_M,
                    ),
                    ("subballast block mass M_sb, Eq. (10)", msb, MAX_MASS_KG),
                    (
                        "subgrade stiffness K_sg, Eq. (11)",
                        ksg,
                        MAX_STIFFNESS_N_PER_M,
                    ),
                    ("ballast damping", cb, MAX_DAMPING_N_S_PER_M),
                    ("subballast damping", csb, MAX_DAMPING_N_S_PER_M),
                ] {
                    if !(v.is_finite() && v >= 0.0 && v <= max) {
                        return Err(Error::Derived {
                            quantity: name.into(),
                            value: format!("{v:e}"),
                            inputs: inputs.into(),
                            rule: format!("must be finite and in [0, {max:e}]"),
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

/// Geometry of the load-spreading pyramid under one rail seat (Fig. 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pyramid {
    /// Effective length L_s of the rail-seat support area (m).
    pub seat_length: f64,
    /// Effective width B_s of the rail-seat support area (m).
    pub seat_width: f64,
    /// Ballast height H_b (m).
    pub ballast_height: f64,
    /// Subballast height H_sb (m).
    pub subballast_height: f64,
    /// Ballast load-spreading (internal friction) angle θ_b (rad); paper: 20°.
    pub ballast_angle: f64,
    /// Subballast load-spreading angle θ_sb (rad); paper: 35°.
    pub subballast_angle: f64,
}

impl Pyramid {
    fn tb(&self) -> f64 {
        self.ballast_angle.tan()
    }
    fn tsb(&self) -> f64 {
        self.subballast_angle.tan()
    }

    /// Ballast block stiffness, Eq. (7) (N/m), for ballast modulus `e_b` (Pa):
    /// `K_bl = 2 tanθ_b (L_s−B_s) E_b / ln[L_s(2 tanθ_b H_b + B_s) / (B_s(2 tanθ_b H_b + L_s))]`.
    /// For `L_s → B_s` the limit `E_b (2 tanθ H + B)B / H` is used (a square seat).
    pub fn ballast_stiffness(&self, e_b: f64) -> f64 {
        let (l, b, h, t) = (
            self.seat_length,
            self.seat_width,
            self.ballast_height,
            self.tb(),
        );
        frustum_stiffness(l, b, h, t, e_b)
    }

    /// Subballast block stiffness, Eq. (8) (N/m): the same frustum law applied
    /// to the subballast layer whose top is the ballast pyramid's base
    /// `(L_s + 2 tanθ_b H_b) × (B_s + 2 tanθ_b H_b)`, spreading at θ_sb.
    pub fn subballast_stiffness(&self, e_sb: f64) -> f64 {
        let grow = 2.0 * self.tb() * self.ballast_height;
        frustum_stiffness(
            self.seat_length + grow,
            self.seat_width + grow,
            self.subballast_height,
            self.tsb(),
            e_sb,
        )
    }

    /// Subgrade stiffness, Eq. (11) (N/m), for subgrade modulus `e_sg` (N/m³):
    /// `E_sg` times the area of the subballast pyramid's base.
    pub fn subgrade_stiffness(&self, e_sg: f64) -> f64 {
        let grow =
            2.0 * self.tsb() * self.subballast_height + 2.0 * self.tb() * self.ballast_height;
        e_sg * (grow + self.seat_length) * (grow + self.seat_width)
    }

    /// Ballast block mass, Eq. (9) (kg): density times the frustum volume
    /// `H_b [L_s B_s + H_b tanθ_b (L_s+B_s) + 4/3 H_b² tan²θ_b]`.
    pub fn ballast_mass(&self, density: f64) -> f64 {
        density
            * frustum_volume(
                self.seat_length,
                self.seat_width,
                self.ballast_height,
                self.tb(),
            )
    }

    /// Subballast block mass, Eq. (10) (kg): density times the volume of the
    /// frustum below the ballast pyramid (the OCR lost the factors H_sb, H_b).
    pub fn subballast_mass(&self, density: f64) -> f64 {
        let grow = 2.0 * self.tb() * self.ballast_height;
        density
            * frustum_volume(
                self.seat_length + grow,
                self.seat_width + grow,
                self.subballast_height,
                self.tsb(),
            )
    }
}

/// Volume (m³) of a frustum with top `l × b`, height `h`, each side face
/// spreading at slope `t` = tanθ: `h [l b + h t (l+b) + 4/3 h² t²]`.
pub fn frustum_volume(l: f64, b: f64, h: f64, t: f64) -> f64 {
    h * (l * b + h * t * (l + b) + 4.0 / 3.0 * h * h * t * t)
}

/// Stiffness (N/m) of an elastic frustum under uniform pressure (Ahlbeck):
/// `∫ dz / (E A(z))` inverted, with `A(z) = (l + 2tz)(b + 2tz)`.
fn frustum_stiffness(l: f64, b: f64, h: f64, t: f64, e: f64) -> f64 {
    let diff = l - b;
    if diff.abs() < 1e-9 * l.max(b) {
        // ∫0^h dz/(b+2tz)² = h / (b (b + 2th))
        return e * b * (b + 2.0 * t * h) / h;
    }
    2.0 * t * diff * e / ((l * (2.0 * t * h + b)) / (b * (2.0 * t * h + l))).ln()
}

/// Viscous damping (N·s/m) for a damping ratio ζ of a mass m on a spring k:
/// `c = 2 ζ sqrt(k m)`.
pub fn damping_from_ratio(ratio: f64, stiffness: f64, mass: f64) -> f64 {
    2.0 * ratio * (stiffness * mass).sqrt()
}

/// Two Kelvin–Voigt elements in series, combined as in Eq. (12):
/// `k1 k2/(k1+k2)` and `c1 c2/(c1+c2)` (the paper's approximation; the exact
/// series connection would need an internal DOF).
pub fn series(a: f64, b: f64) -> f64 {
    if a.is_infinite() {
        return b;
    }
    if b.is_infinite() {
        return a;
    }
    if a + b == 0.0 {
        0.0
    } else {
        a * b / (a + b)
    }
}

/// A massless spring-damper on bed DOFs: between `a` and `b`, or between `a`
/// and fixed ground when `b` is `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedElement {
    pub a: usize,
    pub b: Option<usize>,
    pub stiffness: f64,
    pub damping: f64,
}

/// Properties of one support (the same at every sleeper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportProperties {
    /// Pad + fastener stiffness in parallel (N/m).
    pub pad_stiffness: f64,
    /// Pad + fastener damping in parallel (N·s/m).
    pub pad_damping: f64,
    /// Sleeper mass (kg), per rail seat.
    pub sleeper_mass: f64,
    pub layers: LayerProperties,
}

/// Below-sleeper properties of one support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LayerProperties {
    Two {
        /// Stiffness of sleeper element and ballast spring in series (N/m).
        stiffness: f64,
        /// Damping of sleeper element and ballast damper in series (N·s/m).
        damping: f64,
    },
    Four {
        /// Sleeper element K_s (N/m) and C_s (N·s/m).
        sleeper_stiffness: f64,
        sleeper_damping: f64,
        ballast_mass: f64,
        ballast_stiffness: f64,
        ballast_damping: f64,
        subballast_mass: f64,
        subballast_stiffness: f64,
        subballast_damping: f64,
        subgrade_stiffness: f64,
        subgrade_damping: f64,
        /// Ratio of the longitudinal shear coupling to the vertical values (0.3),
        /// for the ballast and for the subballast layer.
        shear_factor: f64,
        subballast_shear_factor: f64,
    },
}

/// The discrete track bed: masses and massless elements on layer DOFs.
#[derive(Debug, Clone)]
pub struct TrackBed {
    pub n_sleepers: usize,
    pub layers: usize,
    /// Lumped mass of each bed DOF (kg).
    pub mass: Vec<f64>,
    pub elements: Vec<BedElement>,
    /// The support the bed was built from (the same at every sleeper).
    pub properties: SupportProperties,
}

impl TrackBed {
    /// Assemble Eqs. (12)–(14) (four layers) or their two-layer reduction.
    /// Shear springs join neighbouring blocks only; the end blocks have one
    /// neighbour (the paper's `2 K_j` at every block would tie the end blocks
    /// to a fixed virtual neighbour; the ends are far from the wheels either way).
    pub fn new(n_sleepers: usize, p: &SupportProperties) -> Self {
        match p.layers {
            LayerProperties::Two { stiffness, damping } => TrackBed {
                n_sleepers,
                layers: 1,
                mass: vec![p.sleeper_mass; n_sleepers],
                elements: (0..n_sleepers)
                    .map(|i| BedElement {
                        a: i,
                        b: None,
                        stiffness,
                        damping,
                    })
                    .collect(),
                properties: *p,
            },
            LayerProperties::Four {
                sleeper_stiffness,
                sleeper_damping,
                ballast_mass,
                ballast_stiffness,
                ballast_damping,
                subballast_mass,
                subballast_stiffness,
                subballast_damping,
                subgrade_stiffness,
                subgrade_damping,
                shear_factor,
                subballast_shear_factor,
            } => {
                let mut mass = Vec::with_capacity(3 * n_sleepers);
                let mut elements = Vec::new();
                let k_sl = series(sleeper_stiffness, ballast_stiffness);
                let c_sl = series(sleeper_damping, ballast_damping);
                for i in 0..n_sleepers {
                    mass.extend_from_slice(&[p.sleeper_mass, ballast_mass, subballast_mass]);
                    let (s, b, sb) = (3 * i, 3 * i + 1, 3 * i + 2);
                    elements.push(BedElement {
                        a: s,
                        b: Some(b),
                        stiffness: k_sl,
                        damping: c_sl,
                    });
                    elements.push(BedElement {
                        a: b,
                        b: Some(sb),
                        stiffness: subballast_stiffness,
                        damping: subballast_damping,
                    });
                    elements.push(BedElement {
                        a: sb,
                        b: None,
                        stiffness: subgrade_stiffness,
                        damping: subgrade_damping,
                    });
                    if i + 1 < n_sleepers && shear_factor > 0.0 {
                        elements.push(BedElement {
                            a: b,
                            b: Some(b + 3),
                            stiffness: shear_factor * ballast_stiffness,
                            damping: shear_factor * ballast_damping,
                        });
                    }
                    if i + 1 < n_sleepers && subballast_shear_factor > 0.0 {
                        elements.push(BedElement {
                            a: sb,
                            b: Some(sb + 3),
                            stiffness: subballast_shear_factor * subballast_stiffness,
                            damping: subballast_shear_factor * subballast_damping,
                        });
                    }
                }
                TrackBed {
                    n_sleepers,
                    layers: 3,
                    mass,
                    elements,
                    properties: *p,
                }
            }
        }
    }

    /// Stiffness and damping of the element below each sleeper (sleeper
    /// element and ballast in series, Eq. 12; or the two-layer support).
    pub fn sleeper_element(&self) -> (f64, f64) {
        self.elements
            .first()
            .map_or((0.0, 0.0), |e| (e.stiffness, e.damping))
    }

    pub fn n_dofs(&self) -> usize {
        self.mass.len()
    }

    /// Lower band (half-bandwidth = `layers`, row-wise, `(i, j)` at
    /// `i (p+1) + j + p − i`) of `Σ mass(m_k) e_k e_kᵀ + Σ element(e) g gᵀ`,
    /// e.g. `c_m M + c_c C + c_k K` (real) or `K + iωC − ω²M` (complex).
    pub fn band<T>(&self, mass: impl Fn(f64) -> T, element: impl Fn(&BedElement) -> T) -> Vec<T>
    where
        T: Copy + Default + std::ops::AddAssign + std::ops::SubAssign,
    {
        let p = self.layers;
        let idx = |i: usize, j: usize| i * (p + 1) + (j + p - i);
        let mut band = vec![T::default(); self.n_dofs() * (p + 1)];
        for (k, m) in self.mass.iter().enumerate() {
            band[idx(k, k)] += mass(*m);
        }
        for e in &self.elements {
            let v = element(e);
            band[idx(e.a, e.a)] += v;
            if let Some(b) = e.b {
                band[idx(b, b)] += v;
                let (i, j) = if b > e.a { (b, e.a) } else { (e.a, b) };
                band[idx(i, j)] -= v;
            }
        }
        band
    }

    /// Index of the sleeper DOF of sleeper i.
    pub fn sleeper_dof(&self, i: usize) -> usize {
        i * self.layers
    }

    /// Static stiffness (N/m) of one support column below the rail with all
    /// springs in series (pad excluded): sleeper element, ballast, subballast,
    /// subgrade (four layers) or the single support spring (two layers).
    pub fn series_stiffness(p: &SupportProperties) -> f64 {
        match p.layers {
            LayerProperties::Two { stiffness, .. } => stiffness,
            LayerProperties::Four {
                sleeper_stiffness,
                ballast_stiffness,
                subballast_stiffness,
                subgrade_stiffness,
                ..
            } => {
                1.0 / (1.0 / sleeper_stiffness
                    + 1.0 / ballast_stiffness
                    + 1.0 / subballast_stiffness
                    + 1.0 / subgrade_stiffness)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table4() -> Pyramid {
        Pyramid {
            seat_length: 0.18,
            seat_width: 0.164,
            ballast_height: 0.30,
            subballast_height: 0.15,
            ballast_angle: 20f64.to_radians(),
            subballast_angle: 35f64.to_radians(),
        }
    }

    /// Numerical quadrature of ∫ dz/(E A(z)) — an independent check of the
    /// closed forms (7) and (8).
    fn quad_stiffness(l: f64, b: f64, h: f64, t: f64, e: f64) -> f64 {
        let n = 20000;
        let dz = h / n as f64;
        let mut compliance = 0.0;
        for k in 0..n {
            let z = (k as f64 + 0.5) * dz;
            compliance += dz / (e * (l + 2.0 * t * z) * (b + 2.0 * t * z));
        }
        1.0 / compliance
    }

    #[test]
    fn pyramid_stiffness_equals_quadrature() {
        let p = table4();
        let kb = p.ballast_stiffness(130e6);
        let q = quad_stiffness(0.18, 0.164, 0.3, p.tb(), 130e6);
        assert!((kb / q - 1.0).abs() < 1e-7, "{kb} {q}");
        let grow = 2.0 * p.tb() * 0.3;
        let ksb = p.subballast_stiffness(200e6);
        let q = quad_stiffness(0.18 + grow, 0.164 + grow, 0.15, p.tsb(), 200e6);
        assert!((ksb / q - 1.0).abs() < 1e-7);
        // Values for Table 4 (hand computation, Eq. 7, 8, 11).
        assert!((kb - 29.062e6).abs() < 0.01e6, "{kb}");
        assert!((ksb - 312.45e6).abs() < 0.05e6, "{ksb}");
        assert!((p.subgrade_stiffness(65e6) - 23.4305e6).abs() < 0.001e6);
    }

    #[test]
    fn frustum_volume_equals_integral() {
        let p = table4();
        let n = 20000;
        let h = 0.3;
        let dz = h / n as f64;
        let t = p.tb();
        let v: f64 = (0..n)
            .map(|k| {
                let z = (k as f64 + 0.5) * dz;
                (0.18 + 2.0 * t * z) * (0.164 + 2.0 * t * z) * dz
            })
            .sum();
        assert!((p.ballast_mass(1.0) / v - 1.0).abs() < 1e-8);
        // A cube-like check: zero spreading gives a prism.
        assert!((frustum_volume(0.2, 0.3, 0.4, 0.0) - 0.024).abs() < 1e-15);
    }

    #[test]
    fn square_seat_limit_is_continuous() {
        let e = 1e8;
        let k_sq = frustum_stiffness(0.2, 0.2, 0.3, 0.4, e);
        let k_near = frustum_stiffness(0.2 + 1e-6, 0.2, 0.3, 0.4, e);
        assert!((k_sq / k_near - 1.0).abs() < 1e-5);
    }

    #[test]
    fn series_combination() {
        assert_eq!(series(2.0, 2.0), 1.0);
        assert_eq!(series(f64::INFINITY, 3.0), 3.0);
        assert!((damping_from_ratio(0.4, 1e6, 100.0) - 8000.0).abs() < 1e-9);
    }
}
