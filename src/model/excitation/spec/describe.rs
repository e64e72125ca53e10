//! Descriptions for titles and reports, and the resolved form (every
//! default filled in).

use super::build::median_spacing;
use super::{ExcitationSpec, SpectrumNames};
use crate::model::excitation::roughness::TablePsd;
use crate::model::excitation::{fmt_g, Anchor, Context};

impl ExcitationSpec {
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
            ExcitationSpec::Roughness { seed, .. } => format!(
                "roughness {}, seed {seed}",
                self.roughness_spectrum().unwrap_or_default()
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

    /// A rail roughness's spectrum and band without the seed ("fra4
    /// 1.5–30 m"), `None` for other excitations.
    pub fn roughness_spectrum(&self) -> Option<String> {
        match self {
            ExcitationSpec::Roughness {
                spectrum, band_m, ..
            } => Some(format!(
                "{}{}",
                spectrum.describe(),
                band_m
                    .map(|[a, b]| format!(" {}–{} m", fmt_g(a), fmt_g(b)))
                    .unwrap_or_default()
            )),
            _ => None,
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
