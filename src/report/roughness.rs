//! The outputs of `roughness`: a generated profile (`profile.csv`), its
//! `summary.json` (rms against the target) and figures of the profile and of
//! its Welch PSD over the target PSD.

use std::f64::consts::PI;

use serde::Serialize;

use crate::analysis::spectrum::welch_psd;
use crate::error::Result;
use crate::model::excitation::profile::{Generation, SampledProfile};
use crate::plot::FigureFiles;
use crate::plot::{render, Chart};
use crate::report::Tables;

/// The numbers of a generated profile's `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RoughnessSummary {
    /// Spectrum in words.
    pub spectrum: String,
    /// Random seed.
    pub seed: u64,
    /// Synthesis method.
    pub method: String,
    /// Whether the amplitudes were random too.
    pub random_amplitudes: bool,
    /// [shortest, longest] wavelength kept (m).
    pub band_m: [f64; 2],
    /// Profile length (m).
    pub length_m: f64,
    /// Sample spacing (m).
    pub spacing_m: f64,
    /// Number of samples.
    pub samples: usize,
    /// rms of the generated profile (m).
    pub rms_m: f64,
    /// `sqrt(∫ S dΩ)` over the band (m).
    pub target_rms_m: f64,
    /// Welch segment length (samples) of the PSD figure.
    pub welch_segment: usize,
    /// What the numbers above should be read with (e.g. a band longer
    /// than the profile).
    pub warnings: Vec<String>,
}

/// Welch segment (samples) for a profile: a power of two covering at least
impl RoughnessSummary {
    /// The console's summary, the spectrum called `name`: samples, band,
    /// seed, and the rms against the target's.
    pub fn console_line(&self, name: &str) -> String {
        format!(
            "{name}: {} samples at {} m over {} m, band {}–{} m, seed {}\n  rms {:.4} mm (target sqrt(∫S) {:.4} mm)",
            self.samples,
            self.spacing_m,
            self.length_m,
            self.band_m[0],
            self.band_m[1],
            self.seed,
            self.rms_m * 1e3,
            self.target_rms_m * 1e3
        )
    }
}

/// four of the longest wavelengths, at most an eighth of the samples.
pub fn welch_segment(n: usize, spacing_m: f64, longest_m: f64) -> usize {
    let want = (4.0 * longest_m / spacing_m).ceil() as usize;
    want.next_power_of_two()
        .clamp(256, (n / 8).max(256).next_power_of_two())
}

/// Write the profile, its summary and its figures into `dir`.
pub fn write(
    name: &str,
    gen: &Generation,
    profile: &SampledProfile,
    dir: &mut dyn FigureFiles,
) -> Result<RoughnessSummary> {
    let n = profile.depth.len();
    let mut rows = profile
        .depth
        .iter()
        .enumerate()
        .map(|(i, z)| vec![profile.start + i as f64 * profile.spacing, *z]);
    dir.write_table(
        "profile",
        &["x_m".to_string(), "z_m".to_string()],
        &mut rows,
    )?;
    let seg = welch_segment(n, profile.spacing, gen.max_wavelength_m);
    let summary = RoughnessSummary {
        spectrum: name.to_string(),
        seed: gen.seed,
        method: format!("{:?}", gen.method).to_lowercase(),
        random_amplitudes: gen.random_amplitudes,
        band_m: [gen.min_wavelength_m, gen.max_wavelength_m],
        length_m: profile.end() - profile.start,
        spacing_m: profile.spacing,
        samples: n,
        rms_m: profile.rms(),
        target_rms_m: gen
            .spectrum
            .variance(gen.min_wavelength_m, gen.max_wavelength_m)
            .sqrt(),
        welch_segment: seg,
        warnings: gen.warnings(),
    };
    dir.write_json("summary.json", &summary)?;
    // Profile: the first 200 m at most, in mm.
    let shown = n.min((200.0 / profile.spacing) as usize + 1).max(2.min(n));
    let x: Vec<f64> = (0..shown)
        .map(|i| profile.start + i as f64 * profile.spacing)
        .collect();
    let z: Vec<f64> = profile.depth[..shown].iter().map(|v| v * 1e3).collect();
    render(
        &Chart::new(
            &format!("Profile: {name}, seed {}", gen.seed),
            "Position (m)",
            "Irregularity, positive down (mm)",
        )
        .with("profile", &x, &z),
        "profile",
        dir,
    )?;
    // PSD: Welch (per cycle/m → per rad/m) against the target, by wavelength.
    let (f, g) = welch_psd(&profile.depth, 1.0 / profile.spacing, seg);
    let (mut lam, mut est, mut tgt) = (Vec::new(), Vec::new(), Vec::new());
    for k in 1..f.len() {
        let l = 1.0 / f[k];
        if l >= gen.min_wavelength_m && l <= gen.max_wavelength_m {
            lam.push(l);
            est.push(g[k] / (2.0 * PI));
            tgt.push(gen.spectrum.psd(2.0 * PI * f[k]));
        }
    }
    render(
        &Chart::new(
            &format!("PSD of the profile: {name}"),
            "Wavelength (m)",
            "One-sided PSD (m²/(rad/m))",
        )
        .log(true, true)
        .with("Welch estimate", &lam, &est)
        .with("target spectrum", &lam, &tgt),
        "profile_psd",
        dir,
    )?;
    Ok(summary)
}
