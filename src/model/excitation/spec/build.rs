//! Profiles to generate and the runtime excitations.

use std::f64::consts::PI;
use std::sync::Arc;

use super::ExcitationSpec;
use crate::error::{Error, Result};
use crate::model::excitation::defects::{
    DippedJoint, ImpactVelocity, RailIndentation, WeldRaise, WheelFlat,
};
use crate::model::excitation::profile::{self, Generation, Method, WheelProfile};
use crate::model::excitation::roughness::Spectrum;
use crate::model::excitation::{Context, DefectModel, Excitation};

impl ExcitationSpec {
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
    pub(super) fn generation(
        &self,
        spectrum: &Spectrum,
        ctx: &Context,
        stream: u64,
    ) -> Result<Generation> {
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
}

/// Median spacing (m) of a profile's points.
pub(super) fn median_spacing(points: &[(f64, f64)]) -> f64 {
    let mut d: Vec<f64> = points.windows(2).map(|w| w[1].0 - w[0].0).collect();
    if d.is_empty() {
        return 0.01;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2].max(1e-6)
}
