//! What a spectral analysis needs to know of a scenario beyond the model:
//! the wheel radius (wheel-revolution frequencies), the characteristic
//! wavelengths of its excitations, and its rail roughness for the
//! frequency-domain prediction.

use super::Scenario;
use crate::analysis::prediction::RoughnessInput;
pub use crate::analysis::response_spectra::SpectralInputs;
use crate::analysis::spectrum::dominant_frequency;
use crate::error::Result;
use crate::model::excitation::roughness::Spectrum;
use crate::model::excitation::ExcitationSpec;
use crate::model::vehicle::VehicleSpec;

impl Scenario {
    /// The spectral inputs of this scenario.
    pub fn spectral_inputs(&self) -> Result<SpectralInputs> {
        let ctx = self.excitation_context();
        let v = self.speed_m_per_s();
        let vehicle = self.model.vehicle()?;
        let wheel_radius_m = vehicle.wheel_radius_m();
        let mut wavelengths = Vec::new();
        // A fixed point of the track (the monitored sleeper) feels the
        // wheels pass: the bogies every L_c, the axles of a bogie L_w apart
        // (a train's leading vehicle's).
        let first = match &vehicle {
            VehicleSpec::Wagon(w) => Some(w),
            VehicleSpec::Train(t) => t.first().map(|v| &v.0),
            VehicleSpec::SingleWheel(_) => None,
        };
        if let Some(w) = first {
            wavelengths.push((w.bogie_centre_distance_m, "bogie passing V/L_c".to_string()));
            wavelengths.push((w.wheelset_base_m, "axle passing V/L_w".to_string()));
        }
        let mut spectra = Vec::new();
        let mut filter = None;
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for (i, e) in self.model.excitations.iter().enumerate() {
            if let ExcitationSpec::Profile { points, .. } = e {
                if points.len() > 8 {
                    // Uniform resampling at the median spacing, then the
                    // dominant spatial frequency.
                    let x0 = points[0].0;
                    let x1 = points[points.len() - 1].0;
                    let dx = (x1 - x0) / (points.len() - 1) as f64;
                    let z: Vec<f64> = points.iter().map(|p| p.1).collect();
                    if let Some(n) = dominant_frequency(&z, 1.0 / dx, 1.0 / (x1 - x0)) {
                        wavelengths.push((
                            1.0 / n,
                            format!("V/λ of the profile of excitation {}", i + 1),
                        ));
                    }
                }
            }
            if let Some((s, cf)) = e.rail_spectrum(&ctx)? {
                if let Spectrum::Band {
                    min_wavelength_m,
                    max_wavelength_m,
                    ..
                } = &s
                {
                    lo = lo.min(*min_wavelength_m);
                    hi = hi.max(*max_wavelength_m);
                }
                spectra.push(s);
                filter = filter.or(cf);
            }
        }
        let roughness = (!spectra.is_empty()).then(|| RoughnessInput {
            spectrum: if spectra.len() == 1 {
                spectra.remove(0)
            } else {
                Spectrum::Sum(spectra)
            },
            contact_filter_m: filter,
        });
        Ok(SpectralInputs {
            speed_m_per_s: v,
            sleeper_spacing_m: self.model.track.sleeper_spacing_m,
            wheel_radius_m,
            wheel_excitation: self.model.excitations.iter().any(|e| {
                matches!(
                    e,
                    ExcitationSpec::WheelFlat { .. } | ExcitationSpec::WheelRoughness { .. }
                )
            }),
            wavelengths,
            roughness_band_hz: (roughness.is_some() && v > 0.0).then(|| (v / hi, v / lo)),
            roughness,
        })
    }
}
