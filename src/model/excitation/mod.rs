//! Excitation of the wheel–rail contact: everything that makes the running
//! surfaces uneven or kicks a wheel. One concept, one trait: the integrator
//! asks an [`Excitation`] for the irregularity `w_d` under each wheel (the
//! depth in Eq. (5), m, positive = the surface is lower) and for impulses
//! (Table 2), and knows nothing else. Discrete defects (Tables 1–2) are in
//! [`defects`]; sampled (measured or generated) profiles in [`profile`].
//!
//! A scenario describes excitations with [`ExcitationSpec`]; a library user
//! can also implement [`Excitation`] and add it to a
//! [`System`](crate::model::system::System).

pub mod defects;
pub mod profile;
pub mod roughness;

use std::f64::consts::PI;
use std::fmt::Debug;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::defaults as d;
use super::rules::{field, positive, MAX_LENGTH_M};
use crate::error::{Error, Result};
use defects::{DippedJoint, ImpactVelocity, RailIndentation, WeldRaise, WheelFlat};

/// Largest depth or height of a discrete defect (m): ten times the worst
/// rail or wheel defect in service; beyond it the input is not a defect.
pub const MAX_DEFECT_DEPTH_M: f64 = 0.1;

/// One source of wheel–rail excitation.
pub trait Excitation: Debug + Send + Sync {
    /// Irregularity (m) seen by wheel `wheel` (0-based) at rail position `x` (m).
    fn irregularity(&self, wheel: usize, x: f64) -> f64;
    /// An impact velocity (Table 2) imposed on every wheel that reaches a
    /// rail position, if this excitation is one.
    fn impulse(&self) -> Option<Impulse> {
        None
    }
}

/// Impact velocity applied at a rail position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impulse {
    /// Rail position (m).
    pub position: f64,
    /// Downward (closing) velocity added to the wheel (m/s).
    pub velocity: f64,
}

/// How a joint defect enters the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DefectModel {
    /// Table 2: an impact velocity at the instant the wheel meets the defect.
    #[default]
    Impulse,
    /// The surface shape itself.
    Geometry,
}

/// An excitation as a scenario describes it. `position_m` (m along the
/// track) defaults to the track centre, a mid-span point; it is the start of
/// an indentation, a weld bump or the first contact of a flat, and the joint
/// itself for a dipped joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExcitationSpec {
    /// Table 1 cosine dip on the rail of `depth_m` over `length_m`.
    RailIndentation {
        position_m: Option<f64>,
        length_m: f64,
        depth_m: f64,
    },
    /// Table 1 cosine dip on one wheel (1-based; default the leading one),
    /// repeating every revolution.
    WheelFlat {
        wheel: Option<usize>,
        position_m: Option<f64>,
        length_m: f64,
        depth_m: f64,
    },
    /// Dipped joint of total angle α1+α2: `impulse` (Table 2, `V0 = (α1+α2) V`)
    /// or `geometry` (two ramps, α1 = α2 unless `angle_in_rad`, falling over
    /// `ramp_length_m`).
    DippedJoint {
        position_m: Option<f64>,
        total_angle_rad: f64,
        #[serde(default)]
        model: DefectModel,
        #[serde(default = "d::ramp_length")]
        ramp_length_m: f64,
        angle_in_rad: Option<f64>,
    },
    /// Raised weld of `height_m`: `impulse` (Table 2, `V0 = V sqrt(2H/r)`) or
    /// `geometry` (cosine bump over `length_m`).
    WeldedJoint {
        position_m: Option<f64>,
        height_m: f64,
        #[serde(default)]
        model: DefectModel,
        #[serde(default = "d::weld_length")]
        length_m: f64,
    },
}

impl DefectModel {
    pub fn name(self) -> &'static str {
        match self {
            DefectModel::Impulse => "impulse",
            DefectModel::Geometry => "geometry",
        }
    }
}

/// A number with up to 4 significant digits and no trailing zeros.
pub fn fmt_g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// What an excitation needs to know about the model it acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Context {
    /// Length of the modelled track (m); positions default to its centre.
    pub track_length_m: f64,
    /// Number of wheels.
    pub wheels: usize,
    /// Wheel rolling radius (m).
    pub wheel_radius_m: f64,
    /// Running speed (m/s).
    pub speed_m_per_s: f64,
}

impl ExcitationSpec {
    /// The `kind` name of the scenario file.
    pub fn kind(&self) -> &'static str {
        match self {
            ExcitationSpec::RailIndentation { .. } => "rail_indentation",
            ExcitationSpec::WheelFlat { .. } => "wheel_flat",
            ExcitationSpec::DippedJoint { .. } => "dipped_joint",
            ExcitationSpec::WeldedJoint { .. } => "welded_joint",
        }
    }

    fn given_position(&self) -> Option<f64> {
        match self {
            ExcitationSpec::RailIndentation { position_m, .. }
            | ExcitationSpec::WheelFlat { position_m, .. }
            | ExcitationSpec::DippedJoint { position_m, .. }
            | ExcitationSpec::WeldedJoint { position_m, .. } => *position_m,
        }
    }

    /// Rail position (m): as given, or the track centre.
    pub fn position(&self, ctx: &Context) -> f64 {
        self.given_position().unwrap_or(ctx.track_length_m / 2.0)
    }

    /// The stretch of rail (m) the excitation occupies where a wheel meets it.
    pub fn extent(&self, ctx: &Context) -> (f64, f64) {
        let p = self.position(ctx);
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
            _ => (p, p),
        }
    }

    /// Check every value; fields are named `prefix.<name>`.
    pub fn validate(&self, prefix: &str, ctx: &Context) -> Result<()> {
        let f = |n: &str| field(prefix, n);
        let length = ctx.track_length_m;
        let p = self.position(ctx);
        if !p.is_finite() || p < 0.0 || p > length {
            return Err(Error::invalid(
                f("position_m"),
                p,
                format!("must lie on the track, 0..{length:.3} m"),
            ));
        }
        match self {
            ExcitationSpec::RailIndentation {
                length_m, depth_m, ..
            } => {
                positive(&f("length_m"), *length_m, MAX_LENGTH_M)?;
                positive(&f("depth_m"), *depth_m, MAX_DEFECT_DEPTH_M)?;
                if p + length_m > length {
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
                if let Some(w) = wheel {
                    if *w == 0 || *w > ctx.wheels {
                        return Err(Error::invalid(
                            f("wheel"),
                            w,
                            format!("must be in 1..={}", ctx.wheels),
                        ));
                    }
                }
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
        }
        Ok(())
    }

    /// The runtime excitation (after [`ExcitationSpec::validate`]).
    pub fn build(&self, ctx: &Context) -> Arc<dyn Excitation> {
        let p = self.position(ctx);
        match self {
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
        }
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
        }
    }

    /// The same excitation with every default filled in (position, wheel),
    /// for the resolved scenario of a run.
    pub fn resolved(&self, ctx: &Context) -> ExcitationSpec {
        let mut r = self.clone();
        let p = self.position(ctx);
        match &mut r {
            ExcitationSpec::RailIndentation { position_m, .. }
            | ExcitationSpec::DippedJoint { position_m, .. }
            | ExcitationSpec::WeldedJoint { position_m, .. } => *position_m = Some(p),
            ExcitationSpec::WheelFlat {
                position_m, wheel, ..
            } => {
                *position_m = Some(p);
                wheel.get_or_insert(ctx.wheels);
            }
        }
        r
    }
}

/// Sum of the irregularities of `items` under wheel `wheel` at `x` (m).
pub fn irregularity(items: &[Arc<dyn Excitation>], wheel: usize, x: f64) -> f64 {
    items.iter().map(|e| e.irregularity(wheel, x)).sum()
}
