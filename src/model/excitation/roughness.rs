//! Roughness spectra: one-sided displacement power spectral densities of the
//! running surface, from standards and tables, and their conversions.
//!
//! **One convention inside.** Every spectrum is held and evaluated as the
//! *one-sided* PSD `S(Ω)` in m²/(rad/m) of the vertical irregularity, over
//! the wavenumber `Ω = 2π/λ` (rad/m), so that the variance is
//! `σ² = ∫₀^∞ S(Ω) dΩ` (m²). Other forms are converted once, at the
//! boundary (the abscissa and ordinate of a table, [`Abscissa`] and [`Ordinate`]):
//!
//! | form | relation |
//! |---|---|
//! | per cycle/m, one-sided `G(n)`, `n = 1/λ` | `G(n) = 2π S(2πn)` |
//! | two-sided per rad/m `S₂(Ω)`, `Ω ∈ ℝ` | `S₂(Ω) = S(|Ω|)/2` |
//! | time domain at speed V, one-sided, m²/Hz | `G_t(f) = (2π/V) S(2πf/V)` |
//! | one-third-octave band level `L` (dB re r₀ = 1 µm) | `r₀² 10^{L/10} = ∫_band S dΩ` |
//!
//! Band edges of a one-third-octave band of centre wavelength `λ_c` are
//! `λ_c 10^{±1/20}` (base-ten bands, IEC 61260-1).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Reference roughness of band levels (m): 1 µm.
pub const R0_M: f64 = 1e-6;

/// US FRA track classes, vertical profile (Hamid & Yang 1981, in the form
/// used by Zhai, *Vehicle–Track Coupled Dynamics*, 2020, Sec. 3.3, and
/// Chen & Zhai 1999): `S(Ω) = k A_v Ω_c² / [Ω² (Ω² + Ω_c²)]`, k = 0.25,
/// Ω_c = 0.8245 rad/m, A_v in cm²·rad/m below (class 1 roughest, class 6
/// smoothest); S in cm²/(rad/m), here converted to m²/(rad/m). Stated valid
/// for wavelengths 1.524–304.8 m (5–1000 ft).
pub const FRA_AV_CM2_RAD_PER_M: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
/// Ω_c of the FRA spectra (rad/m).
pub const FRA_OMEGA_C: f64 = 0.8245;
/// The FRA spectra's factor k.
pub const FRA_K: f64 = 0.25;
/// Wavelength range (m) the FRA spectra are stated for.
pub const FRA_BAND_M: (f64, f64) = (1.524, 304.8);

/// German spectra (DB/ORE, the "low" and "high disturbance" spectra of
/// high-speed lines, as used by Zhai and in Chinese and European studies),
/// vertical profile: `S(Ω) = A_v Ω_c² / [(Ω² + Ω_r²)(Ω² + Ω_c²)]` m²/(rad/m),
/// Ω_c = 0.8246 rad/m, Ω_r = 0.0206 rad/m, A_v = 4.032e-7 (low) or
/// 1.080e-6 (high) m·rad. Stated for wavelengths 1–80 m (commonly 0.5–80 m).
pub const GERMAN_AV_LOW: f64 = 4.032e-7;
/// A_v of the high-disturbance German spectrum (m·rad).
pub const GERMAN_AV_HIGH: f64 = 1.080e-6;
/// Ω_c of the German spectra (rad/m).
pub const GERMAN_OMEGA_C: f64 = 0.8246;
/// Ω_r of the German spectra (rad/m).
pub const GERMAN_OMEGA_R: f64 = 0.0206;
/// Wavelength range (m) the German spectra are used over.
pub const GERMAN_BAND_M: (f64, f64) = (0.5, 80.0);

/// EN ISO 3095:2013, Figure 2: the rail roughness limit of the reference
/// track for type tests, one-third-octave band levels (dB re 1 µm) at the
/// nominal centre wavelengths (cm), 40 cm … 0.315 cm (also EN 15610:2009,
/// Annex B.9.2, the "2007 TSI limit").
pub const ISO3095_WAVELENGTH_CM: [f64; 22] = [
    40.0, 31.5, 25.0, 20.0, 16.0, 12.5, 10.0, 8.0, 6.3, 5.0, 4.0, 3.15, 2.5, 2.0, 1.6, 1.25, 1.0,
    0.8, 0.63, 0.5, 0.4, 0.315,
];
/// Limit band levels (dB re 1 µm) at [`ISO3095_WAVELENGTH_CM`].
pub const ISO3095_LIMIT_DB: [f64; 22] = [
    17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2, -5.0, -5.6, -6.2, -6.8, -7.4,
    -8.0, -8.6, -9.2, -9.8, -10.4, -11.0,
];

/// Disturbance level of the German spectra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Disturbance {
    /// Low disturbance.
    Low,
    /// High disturbance.
    High,
}

/// The abscissa of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Abscissa {
    /// λ (m).
    WavelengthM,
    /// Ω = 2π/λ (rad/m).
    WavenumberRadPerM,
    /// n = 1/λ (cycle/m).
    SpatialFrequencyCyclesPerM,
}

/// The ordinate of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Ordinate {
    /// One-sided S(Ω), m²/(rad/m).
    PsdM2PerRadPerM,
    /// One-sided G(n), m²/(cycle/m).
    PsdM2PerCyclePerM,
    /// Two-sided S₂(Ω), m²/(rad/m).
    TwoSidedPsdM2PerRadPerM,
    /// One-third-octave band level, dB re 1 µm, at the band centre.
    LevelDbRe1um,
}

/// A spectrum given as points, interpolated log-log between them and zero
/// outside their range (points: Ω in rad/m ascending, S one-sided m²/(rad/m)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct TablePsd {
    /// Wavenumbers Ω (rad/m), ascending.
    pub omega: Vec<f64>,
    /// One-sided PSD S(Ω) at each (m²/(rad/m)).
    pub psd: Vec<f64>,
}

/// A roughness spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Spectrum {
    /// US FRA class 1–6, vertical profile.
    Fra {
        /// FRA class (1–6).
        class: u8,
    },
    /// German high-speed spectra, vertical profile.
    German {
        /// Disturbance level.
        disturbance: Disturbance,
    },
    /// EN ISO 3095:2013 rail roughness limit (band levels, converted).
    Iso3095,
    /// A table of points.
    Table(TablePsd),
    /// The sum of spectra (e.g. long-wave geometry plus short-wave roughness).
    Sum(Vec<Spectrum>),
    /// A spectrum kept only between two wavelengths (m).
    Band {
        /// The spectrum kept.
        spectrum: Box<Spectrum>,
        /// Shortest wavelength kept (m).
        min_wavelength_m: f64,
        /// Longest wavelength kept (m).
        max_wavelength_m: f64,
    },
}

/// Convert one table point to (Ω rad/m, S one-sided m²/(rad/m)); band levels
/// become a PSD with the band's power spread evenly over its width.
pub fn to_canonical(x: f64, y: f64, abscissa: Abscissa, ordinate: Ordinate) -> (f64, f64) {
    let omega = match abscissa {
        Abscissa::WavelengthM => 2.0 * PI / x,
        Abscissa::WavenumberRadPerM => x,
        Abscissa::SpatialFrequencyCyclesPerM => 2.0 * PI * x,
    };
    let s = match ordinate {
        Ordinate::PsdM2PerRadPerM => y,
        Ordinate::PsdM2PerCyclePerM => y / (2.0 * PI),
        Ordinate::TwoSidedPsdM2PerRadPerM => 2.0 * y,
        Ordinate::LevelDbRe1um => level_to_psd(y, omega),
    };
    (omega, s)
}

/// Band edges (Ω_lo, Ω_hi) (rad/m) of the one-third-octave band centred on Ω_c.
pub fn third_octave_edges(omega_c: f64) -> (f64, f64) {
    let r = 10f64.powf(0.05);
    (omega_c / r, omega_c * r)
}

/// The flat PSD (m²/(rad/m)) over the band centred on Ω_c that holds the
/// band level `level_db` (dB re 1 µm).
pub fn level_to_psd(level_db: f64, omega_c: f64) -> f64 {
    let (lo, hi) = third_octave_edges(omega_c);
    R0_M * R0_M * 10f64.powf(level_db / 10.0) / (hi - lo)
}

/// Exact base-ten centre of a nominal band wavelength (m): the nearest
/// `10^{k/10}` m.
pub fn exact_band_wavelength(nominal_m: f64) -> f64 {
    10f64.powf((10.0 * nominal_m.log10()).round() / 10.0)
}

impl TablePsd {
    /// From points in any of the table units; sorted by wavenumber.
    pub fn from_points(
        points: &[(f64, f64)],
        abscissa: Abscissa,
        ordinate: Ordinate,
    ) -> Result<Self> {
        if points.len() < 2 {
            return Err(Error::invalid(
                "roughness table",
                points.len(),
                "needs at least 2 points",
            ));
        }
        let mut p: Vec<(f64, f64)> = Vec::with_capacity(points.len());
        for (k, &(x, y)) in points.iter().enumerate() {
            let bad = !(x.is_finite() && x > 0.0 && y.is_finite())
                || (ordinate != Ordinate::LevelDbRe1um && y < 0.0);
            if bad {
                return Err(Error::invalid(
                    format!("roughness table row {}", k + 1),
                    format!("{x}, {y}"),
                    "needs a positive abscissa and a finite, non-negative PSD (or a finite level)",
                ));
            }
            let (om, psd) = to_canonical(x, y, abscissa, ordinate);
            if ordinate == Ordinate::LevelDbRe1um {
                // Band levels belong to standard bands: snap the (nominal)
                // centre to the exact base-ten centre.
                let lam = 2.0 * PI / om;
                let exact = exact_band_wavelength(lam);
                if (exact / lam - 1.0).abs() > 0.03 {
                    return Err(Error::invalid(
                        format!("roughness table row {}", k + 1),
                        format!("{x}"),
                        "a band level needs a one-third-octave band centre (e.g. 0.1, 0.08, 0.063 m)",
                    ));
                }
                p.push((2.0 * PI / exact, level_to_psd(y, 2.0 * PI / exact)));
            } else {
                p.push((om, psd));
            }
        }
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        if p.windows(2).any(|w| w[0].0 == w[1].0) {
            return Err(Error::invalid(
                "roughness table",
                "a repeated abscissa",
                "every row needs a different wavelength",
            ));
        }
        let mut t = TablePsd {
            omega: p.iter().map(|q| q.0).collect(),
            psd: p.iter().map(|q| q.1.max(1e-300)).collect(),
        };
        if ordinate == Ordinate::LevelDbRe1um {
            t.calibrate_bands(&p);
        }
        Ok(t)
    }

    /// Scale the points so that the log-log interpolant holds each band's
    /// power exactly (band levels are band integrals, not point values).
    fn calibrate_bands(&mut self, target: &[(f64, f64)]) {
        let want: Vec<f64> = target
            .iter()
            .map(|&(w, s)| {
                let (lo, hi) = third_octave_edges(w);
                s * (hi - lo)
            })
            .collect();
        for _ in 0..60 {
            let mut worst = 0.0f64;
            for (k, &(w, _)) in target.iter().enumerate() {
                let (lo, hi) = third_octave_edges(w);
                let have = integrate(|o| self.eval(o), lo, hi);
                if have > 0.0 {
                    let ratio = want[k] / have;
                    worst = worst.max((ratio - 1.0).abs());
                    self.psd[k] *= ratio;
                }
            }
            if worst < 1e-10 {
                break;
            }
        }
    }

    /// Log-log interpolation; the end bands are held flat to their edges
    /// (half a band beyond the outer points), zero beyond.
    pub fn eval(&self, omega: f64) -> f64 {
        let n = self.omega.len();
        let (lo_edge, _) = third_octave_edges(self.omega[0]);
        let (_, hi_edge) = third_octave_edges(self.omega[n - 1]);
        if !(omega >= lo_edge && omega <= hi_edge) {
            return 0.0;
        }
        if omega <= self.omega[0] {
            return self.psd[0];
        }
        if omega >= self.omega[n - 1] {
            return self.psd[n - 1];
        }
        let k = self.omega.partition_point(|&w| w <= omega).clamp(1, n - 1);
        let (w0, w1) = (self.omega[k - 1], self.omega[k]);
        let (s0, s1) = (self.psd[k - 1], self.psd[k]);
        let f = (omega / w0).ln() / (w1 / w0).ln();
        (s0.ln() + f * (s1 / s0).ln()).exp()
    }
}

/// ∫ f over [a, b] by Simpson's rule in log Ω (a, b > 0), 2000 panels.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    if !(b > a && a > 0.0) {
        return 0.0;
    }
    let n = 2000;
    let (la, lb) = (a.ln(), b.ln());
    let h = (lb - la) / n as f64;
    let mut s = 0.0;
    for k in 0..=n {
        let u = la + k as f64 * h;
        let w = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let om = u.exp();
        s += w * f(om) * om;
    }
    s * h / 3.0
}

impl Spectrum {
    /// A spectrum by name: `fra1` … `fra6`, `german_low`, `german_high`,
    /// `iso3095`.
    pub fn named(name: &str) -> Result<Spectrum> {
        let n = name.trim().to_ascii_lowercase();
        match n.as_str() {
            "german_low" => Ok(Spectrum::German {
                disturbance: Disturbance::Low,
            }),
            "german_high" => Ok(Spectrum::German {
                disturbance: Disturbance::High,
            }),
            "iso3095" => Ok(Spectrum::Iso3095),
            _ => {
                if let Some(c) = n.strip_prefix("fra") {
                    if let Ok(class) = c.parse::<u8>() {
                        if (1..=6).contains(&class) {
                            return Ok(Spectrum::Fra { class });
                        }
                    }
                }
                Err(Error::invalid(
                    "spectrum",
                    format!("\"{name}\""),
                    "must be fra1 … fra6, german_low, german_high, iso3095 or a table",
                ))
            }
        }
    }

    /// The EN ISO 3095 limit as a calibrated table.
    pub fn iso3095_table() -> TablePsd {
        let pts: Vec<(f64, f64)> = ISO3095_WAVELENGTH_CM
            .iter()
            .zip(&ISO3095_LIMIT_DB)
            .map(|(l, db)| (exact_band_wavelength(l / 100.0), *db))
            .collect();
        // Points are valid by construction.
        TablePsd::from_points(&pts, Abscissa::WavelengthM, Ordinate::LevelDbRe1um).unwrap_or(
            TablePsd {
                omega: vec![1.0, 2.0],
                psd: vec![0.0, 0.0],
            },
        )
    }

    /// One-sided PSD S(Ω) (m²/(rad/m)) at wavenumber Ω (rad/m).
    pub fn psd(&self, omega: f64) -> f64 {
        if !(omega > 0.0 && omega.is_finite()) {
            return 0.0;
        }
        match self {
            Spectrum::Fra { class } => {
                let av = FRA_AV_CM2_RAD_PER_M[(*class as usize).clamp(1, 6) - 1] * 1e-4;
                let wc2 = FRA_OMEGA_C * FRA_OMEGA_C;
                FRA_K * av * wc2 / (omega * omega * (omega * omega + wc2))
            }
            Spectrum::German { disturbance } => {
                let av = match disturbance {
                    Disturbance::Low => GERMAN_AV_LOW,
                    Disturbance::High => GERMAN_AV_HIGH,
                };
                let wc2 = GERMAN_OMEGA_C * GERMAN_OMEGA_C;
                let wr2 = GERMAN_OMEGA_R * GERMAN_OMEGA_R;
                av * wc2 / ((omega * omega + wr2) * (omega * omega + wc2))
            }
            Spectrum::Iso3095 => iso3095().eval(omega),
            Spectrum::Table(t) => t.eval(omega),
            Spectrum::Sum(parts) => parts.iter().map(|p| p.psd(omega)).sum(),
            Spectrum::Band {
                spectrum,
                min_wavelength_m,
                max_wavelength_m,
            } => {
                let lambda = 2.0 * PI / omega;
                if lambda >= *min_wavelength_m && lambda <= *max_wavelength_m {
                    spectrum.psd(omega)
                } else {
                    0.0
                }
            }
        }
    }

    /// The wavelength range (m) the spectrum is defined or stated for.
    pub fn natural_band_m(&self) -> (f64, f64) {
        match self {
            Spectrum::Fra { .. } => FRA_BAND_M,
            Spectrum::German { .. } => GERMAN_BAND_M,
            Spectrum::Iso3095 => table_band(iso3095()),
            Spectrum::Table(t) => table_band(t),
            Spectrum::Sum(parts) => parts
                .iter()
                .map(|p| p.natural_band_m())
                .fold((f64::INFINITY, 0.0), |a, b| (a.0.min(b.0), a.1.max(b.1))),
            Spectrum::Band {
                min_wavelength_m,
                max_wavelength_m,
                ..
            } => (*min_wavelength_m, *max_wavelength_m),
        }
    }

    /// Variance (m²) over the wavelength band [λ_min, λ_max] (m).
    pub fn variance(&self, min_wavelength_m: f64, max_wavelength_m: f64) -> f64 {
        integrate(
            |o| self.psd(o),
            2.0 * PI / max_wavelength_m,
            2.0 * PI / min_wavelength_m,
        )
    }

    /// One-third-octave band level (dB re 1 µm) of the band centred on λ (m).
    pub fn band_level_db(&self, wavelength_m: f64) -> f64 {
        let (lo, hi) = third_octave_edges(2.0 * PI / wavelength_m);
        10.0 * (integrate(|o| self.psd(o), lo, hi) / (R0_M * R0_M)).log10()
    }
}

fn table_band(t: &TablePsd) -> (f64, f64) {
    let n = t.omega.len();
    let (lo, _) = third_octave_edges(t.omega[0]);
    let (_, hi) = third_octave_edges(t.omega[n - 1]);
    (2.0 * PI / hi, 2.0 * PI / lo)
}

fn iso3095() -> &'static TablePsd {
    use std::sync::OnceLock;
    static T: OnceLock<TablePsd> = OnceLock::new();
    T.get_or_init(Spectrum::iso3095_table)
}

/// The one-sided PSD (m²/Hz) in time of a spatial spectrum passed at speed
/// V (m/s): `G_t(f) = (2π/V) S(2πf/V)`.
pub fn time_psd(spectrum: &Spectrum, frequency_hz: f64, speed_m_per_s: f64) -> f64 {
    2.0 * PI / speed_m_per_s * spectrum.psd(2.0 * PI * frequency_hz / speed_m_per_s)
}

/// Parse a roughness table from CSV text: a header naming the columns with
/// their units (first `wavelength_m`, `wavenumber_rad_per_m` or
/// `spatial_frequency_cycles_per_m`; second `psd_m2_per_rad_per_m`,
/// `psd_m2_per_cycle_per_m`, `two_sided_psd_m2_per_rad_per_m` or
/// `level_db_re_1um`), then one row per point. `origin` names the text in
/// messages.
pub fn parse_table(text: &str, origin: &str) -> Result<TablePsd> {
    let (mut rdr, err) = super::csv_input(text, origin);
    let headers = rdr.headers().map_err(|e| err(e.to_string()))?.clone();
    if headers.len() < 2 {
        return Err(err("needs two columns with units in their names".into()));
    }
    let abscissa = match &headers[0] {
        "wavelength_m" => Abscissa::WavelengthM,
        "wavenumber_rad_per_m" => Abscissa::WavenumberRadPerM,
        "spatial_frequency_cycles_per_m" => Abscissa::SpatialFrequencyCyclesPerM,
        h => {
            return Err(err(format!(
                "first column `{h}`: must be wavelength_m, wavenumber_rad_per_m or spatial_frequency_cycles_per_m"
            )))
        }
    };
    let ordinate = match &headers[1] {
        "psd_m2_per_rad_per_m" => Ordinate::PsdM2PerRadPerM,
        "psd_m2_per_cycle_per_m" => Ordinate::PsdM2PerCyclePerM,
        "two_sided_psd_m2_per_rad_per_m" => Ordinate::TwoSidedPsdM2PerRadPerM,
        "level_db_re_1um" => Ordinate::LevelDbRe1um,
        h => {
            return Err(err(format!(
                "second column `{h}`: must be psd_m2_per_rad_per_m, psd_m2_per_cycle_per_m, two_sided_psd_m2_per_rad_per_m or level_db_re_1um"
            )))
        }
    };
    let pts = super::two_column_rows(&mut rdr, &err, 100_000)?;
    TablePsd::from_points(&pts, abscissa, ordinate)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    /// Each named spectrum at three wavelengths against the published
    /// formula evaluated independently (numpy, written out here).
    #[test]
    fn named_spectra_against_hand_values() {
        // FRA class 4: 0.25 · 0.5376e-4 · 0.8245² / (Ω² (Ω² + 0.8245²)).
        let fra4 = Spectrum::named("fra4").unwrap();
        for (lam, want) in [
            (10.0, 2.153676e-5),
            (1.524, 3.040677e-8),
            (100.0, 3.384735e-3),
        ] {
            let got = fra4.psd(2.0 * PI / lam);
            assert!(
                rel(got, want) < 2e-6,
                "fra4 at {lam} m: {got:e} vs {want:e}"
            );
        }
        // German low: 4.032e-7 · 0.8246² / ((Ω² + 0.0206²)(Ω² + 0.8246²)).
        let gl = Spectrum::named("german_low").unwrap();
        for (lam, want) in [
            (10.0, 6.454665e-7),
            (1.0, 1.729285e-10),
            (80.0, 6.060723e-5),
        ] {
            let got = gl.psd(2.0 * PI / lam);
            assert!(
                rel(got, want) < 2e-6,
                "german_low at {lam} m: {got:e} vs {want:e}"
            );
        }
        // German high is low × 1.080e-6/4.032e-7 at any Ω.
        let gh = Spectrum::named("german_high").unwrap();
        assert!(rel(gh.psd(1.3) / gl.psd(1.3), 1.080e-6 / 4.032e-7) < 1e-12);
        // FRA classes scale with A_v: class 1 / class 6 = 1.2107 / 0.0339.
        let r =
            Spectrum::named("fra1").unwrap().psd(0.5) / Spectrum::named("fra6").unwrap().psd(0.5);
        assert!(rel(r, 1.2107 / 0.0339) < 1e-12);
    }

    /// ISO 3095: the band levels of the converted PSD reproduce the printed
    /// limit at three bands (and every band to 0.01 dB).
    #[test]
    fn iso3095_band_levels_are_reproduced() {
        let s = Spectrum::Iso3095;
        for (l_cm, db) in ISO3095_WAVELENGTH_CM.iter().zip(&ISO3095_LIMIT_DB) {
            let lam = exact_band_wavelength(l_cm / 100.0);
            let got = s.band_level_db(lam);
            assert!((got - db).abs() < 0.01, "{l_cm} cm: {got} vs {db}");
        }
        // Hand: the 10 cm band holds 4.9 dB = 3.090 µm² over
        // Ω ∈ [56.00, 70.50] rad/m (edges 62.83 × 10^{±0.05}), so the PSD
        // there is about 3.090e-12 / 14.50 = 2.13e-13 m²/(rad/m).
        let p = s.psd(2.0 * PI / 0.1);
        assert!(rel(p, 2.13e-13) < 0.03, "{p}");
    }

    #[test]
    fn unit_conversions_keep_the_variance() {
        // A table of the German low spectrum in four unit systems integrates
        // to the same variance as the formula (1–80 m).
        let gl = Spectrum::named("german_low").unwrap();
        let lams: Vec<f64> = (0..200)
            .map(|k| 80.0 * (1.0f64 / 80.0).powf(k as f64 / 199.0))
            .collect();
        let exact = gl.variance(1.0, 80.0);
        let forms: [(Abscissa, Ordinate); 4] = [
            (Abscissa::WavelengthM, Ordinate::PsdM2PerRadPerM),
            (
                Abscissa::WavenumberRadPerM,
                Ordinate::TwoSidedPsdM2PerRadPerM,
            ),
            (
                Abscissa::SpatialFrequencyCyclesPerM,
                Ordinate::PsdM2PerCyclePerM,
            ),
            (Abscissa::WavelengthM, Ordinate::PsdM2PerCyclePerM),
        ];
        for (a, o) in forms {
            let pts: Vec<(f64, f64)> = lams
                .iter()
                .map(|&l| {
                    let om = 2.0 * PI / l;
                    let x = match a {
                        Abscissa::WavelengthM => l,
                        Abscissa::WavenumberRadPerM => om,
                        Abscissa::SpatialFrequencyCyclesPerM => 1.0 / l,
                    };
                    let y = match o {
                        Ordinate::PsdM2PerRadPerM => gl.psd(om),
                        Ordinate::TwoSidedPsdM2PerRadPerM => gl.psd(om) / 2.0,
                        Ordinate::PsdM2PerCyclePerM => 2.0 * PI * gl.psd(om),
                        Ordinate::LevelDbRe1um => unreachable!(),
                    };
                    (x, y)
                })
                .collect();
            let t = Spectrum::Band {
                spectrum: Box::new(Spectrum::Table(TablePsd::from_points(&pts, a, o).unwrap())),
                min_wavelength_m: 1.0,
                max_wavelength_m: 80.0,
            };
            let v = t.variance(1.0, 80.0);
            assert!(rel(v, exact) < 1e-3, "{a:?} {o:?}: {v} vs {exact}");
        }
        // One-sided per cycle/m vs per rad/m: ∫G dn = ∫S dΩ.
        let n_int = integrate(|n| 2.0 * PI * gl.psd(2.0 * PI * n), 1.0 / 80.0, 1.0);
        assert!(rel(n_int, exact) < 1e-9);
        // Time domain at V = 30 m/s: ∫ G_t df over the band = σ².
        let v = 30.0;
        let t_int = integrate(|f| time_psd(&gl, f, v), v / 80.0, v / 1.0);
        assert!(rel(t_int, exact) < 1e-9);
    }

    #[test]
    fn sums_bands_and_tables_from_csv() {
        let sum = Spectrum::Sum(vec![Spectrum::named("fra6").unwrap(), Spectrum::Iso3095]);
        let om = 2.0 * PI / 0.05;
        assert!(
            rel(
                sum.psd(om),
                Spectrum::Iso3095.psd(om) + Spectrum::named("fra6").unwrap().psd(om)
            ) < 1e-12
        );
        let banded = Spectrum::Band {
            spectrum: Box::new(Spectrum::named("fra6").unwrap()),
            min_wavelength_m: 2.0,
            max_wavelength_m: 20.0,
        };
        assert_eq!(banded.psd(2.0 * PI / 1.0), 0.0);
        assert!(banded.psd(2.0 * PI / 5.0) > 0.0);
        let t = parse_table(
            "# measured\nwavelength_m, level_db_re_1um\n0.1, 4.9\n0.05, -1.1\n0.025, -5.6\n",
            "t.csv",
        )
        .unwrap();
        let s = Spectrum::Table(t);
        assert!((s.band_level_db(exact_band_wavelength(0.05)) + 1.1).abs() < 0.01);
        for bad in [
            "lambda, psd\n1, 2\n3, 4\n",
            "wavelength_m, psd_m2_per_rad_per_m\n1, x\n2, 3\n",
            "wavelength_m, psd_m2_per_rad_per_m\n1, 1e-6\n",
            "wavelength_m, psd_m2_per_rad_per_m\n1, -1\n2, 1\n",
        ] {
            assert!(parse_table(bad, "bad.csv").is_err(), "{bad}");
        }
        assert!(Spectrum::named("fra7").is_err());
    }
}
