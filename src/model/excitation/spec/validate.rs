//! The checks of an excitation against its rules and the run.

use std::f64::consts::PI;

use super::ExcitationSpec;
use crate::error::{Error, Result};
use crate::model::excitation::{Context, MAX_DEFECT_DEPTH_M};
use crate::model::rules::{field, note, positive, MAX_LENGTH_M};

impl ExcitationSpec {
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
