//! Timoshenko rail by modal superposition, Eqs. (1)–(4).
//!
//! The rail is a simply supported Timoshenko beam of length `L` (deflection and
//! bending moment vanish at both ends). Deflection and cross-section rotation
//! are expanded as (Eq. 2)
//!
//! ```text
//! w(x,t) = Σ_h sin(k_h x) W_h(t),   φ(x,t) = Σ_h cos(k_h x) U_h(t),   k_h = hπ/L
//! ```
//!
//! Galerkin projection of Eq. (1) (first line times `sin(k_h x)`, second times
//! `cos(k_h x)`, both integrated over `0..L`, with `∫ sin² = ∫ cos² = L/2`) gives
//! for each mode the pair of ODEs that the OCR'd Eq. (3) lost the factors of:
//!
//! ```text
//! m_W Ẅ_h + (L/2) κGA (k_h² W_h − k_h U_h)            = Σ_j P_j sin(k_h x_j) − Σ_i F_i sin(k_h x_i)
//! m_U Ü_h + (L/2) [κGA (U_h − k_h W_h) + EI k_h² U_h] = 0
//! ```
//!
//! with modal masses `m_W = ρA L/2` (kg) and `m_U = ρI L/2` (kg·m²). The
//! coordinates `W_h` (m) and `U_h` (rad) keep their physical meaning (amplitudes
//! of the mode shapes), so the mode shapes are not unit-normalised; the mass
//! matrix is diagonal. Downward deflection is positive.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::defaults as d;
use super::rules::{between, field, open_interval, positive, MAX_MODULUS_PA, MAX_SECTION};
use crate::error::Result;

/// The rail as a scenario gives it (Tables 3–6), SI units in the names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RailSpec {
    /// Mass per unit length ρA (kg/m).
    pub mass_per_length_kg_per_m: f64,
    /// Cross-section area A (m²).
    pub area_m2: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus_pa: f64,
    /// Shear modulus G (Pa); also the G of Eq. (6).
    pub shear_modulus_pa: f64,
    /// Second moment of area I (m⁴).
    pub second_moment_m4: f64,
    /// Timoshenko shear coefficient κ (-).
    pub shear_coefficient: f64,
    /// Poisson's ratio ν of Eq. (6). Default [`d::POISSON_RATIO`].
    #[serde(default = "d::poisson_ratio")]
    pub poisson_ratio: f64,
    /// Rail-head profile radius R_t (m), for Eq. (6). Default [`d::RAIL_PROFILE_RADIUS_M`].
    #[serde(default = "d::rail_profile_radius_m")]
    pub profile_radius_m: f64,
}

impl RailSpec {
    /// Check every value (fields named `prefix.<name>`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| field(prefix, n);
        between(
            &f("mass_per_length_kg_per_m"),
            self.mass_per_length_kg_per_m,
            0.1,
            1e4,
        )?;
        between(&f("area_m2"), self.area_m2, 1e-6, MAX_SECTION)?;
        between(
            &f("youngs_modulus_pa"),
            self.youngs_modulus_pa,
            1e6,
            MAX_MODULUS_PA,
        )?;
        between(
            &f("shear_modulus_pa"),
            self.shear_modulus_pa,
            1e6,
            MAX_MODULUS_PA,
        )?;
        between(
            &f("second_moment_m4"),
            self.second_moment_m4,
            1e-10,
            MAX_SECTION,
        )?;
        positive(&f("shear_coefficient"), self.shear_coefficient, 10.0)?;
        open_interval(
            &f("poisson_ratio"),
            self.poisson_ratio,
            -1.0,
            0.5,
            "a Poisson ratio",
        )?;
        between(&f("profile_radius_m"), self.profile_radius_m, 1e-3, 1e3)
    }

    /// The section of Eqs. (1)–(4).
    pub fn section(&self) -> RailSection {
        RailSection {
            mass_per_length: self.mass_per_length_kg_per_m,
            area: self.area_m2,
            youngs_modulus: self.youngs_modulus_pa,
            shear_modulus: self.shear_modulus_pa,
            second_moment: self.second_moment_m4,
            shear_coefficient: self.shear_coefficient,
        }
    }
}

/// Section and material of the rail (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailSection {
    /// Mass per unit length ρA (kg/m).
    pub mass_per_length: f64,
    /// Cross-section area A (m²).
    pub area: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
    /// Second moment of area I (m⁴).
    pub second_moment: f64,
    /// Timoshenko shear coefficient κ (-).
    pub shear_coefficient: f64,
}

impl RailSection {
    /// Rotary inertia per unit length ρI = (ρA) I / A (kg·m).
    pub fn rotary_inertia_per_length(&self) -> f64 {
        self.mass_per_length * self.second_moment / self.area
    }
    /// Bending stiffness EI (N·m²).
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * self.second_moment
    }
    /// Shear stiffness κGA (N).
    pub fn shear_stiffness(&self) -> f64 {
        self.shear_coefficient * self.shear_modulus * self.area
    }
}

/// The modal rail: `n_modes` sine/cosine mode pairs on a simply supported span.
#[derive(Debug, Clone)]
pub struct ModalRail {
    /// Section properties.
    pub section: RailSection,
    /// Span length L (m).
    pub length: f64,
    /// Wavenumbers k_h = hπ/L (1/m), h = 1..=n_modes.
    pub wavenumber: Vec<f64>,
    /// Modal mass of the deflection coordinates, ρA L/2 (kg).
    pub mass_w: f64,
    /// Modal mass of the rotation coordinates, ρI L/2 (kg·m²).
    pub mass_u: f64,
    /// Stiffness block of every mode (see [`ModalRail::mode_stiffness`]).
    pub stiffness: Vec<ModeStiffness>,
}

/// Per-mode 2×2 stiffness block `[[k_ww, k_wu], [k_wu, k_uu]]` of (W_h, U_h).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeStiffness {
    /// Deflection–deflection entry (N/m).
    pub k_ww: f64,
    /// Deflection–rotation entry (N/rad).
    pub k_wu: f64,
    /// Rotation–rotation entry (N·m/rad).
    pub k_uu: f64,
    /// `k_ww k_uu − k_wu² = (L/2)² κGA EI k⁴`, evaluated without cancellation.
    pub det: f64,
}

impl ModalRail {
    /// `n_modes` modes of a rail span of `length` (m).
    pub fn new(section: RailSection, length: f64, n_modes: usize) -> Self {
        let wavenumber: Vec<f64> = (1..=n_modes).map(|h| h as f64 * PI / length).collect();
        let half = length / 2.0;
        let kga = section.shear_stiffness();
        let ei = section.bending_stiffness();
        let stiffness = wavenumber
            .iter()
            .map(|k| ModeStiffness {
                k_ww: half * kga * k * k,
                k_wu: -half * kga * k,
                k_uu: half * (kga + ei * k * k),
                det: half * half * kga * ei * k * k * k * k,
            })
            .collect();
        ModalRail {
            section,
            length,
            wavenumber,
            mass_w: section.mass_per_length * length / 2.0,
            mass_u: section.rotary_inertia_per_length() * length / 2.0,
            stiffness,
        }
    }

    /// Number of mode pairs.
    pub fn n_modes(&self) -> usize {
        self.wavenumber.len()
    }

    /// Stiffness block of mode h (0-based), from the Galerkin form of Eq. (3):
    /// `k_ww = (L/2) κGA k²`, `k_wu = −(L/2) κGA k`, `k_uu = (L/2)(κGA + EI k²)`.
    pub fn mode_stiffness(&self, h: usize) -> ModeStiffness {
        self.stiffness[h]
    }

    /// [`Self::deflection_shapes`] at `x` (m) in a new vector of the N_c
    /// mode shapes.
    pub fn shapes_at(&self, x: f64) -> Vec<f64> {
        let mut s = vec![0.0; self.n_modes()];
        self.deflection_shapes(x, &mut s);
        s
    }

    /// Deflection mode shapes `sin(k_h x)` for all h, written into `out`.
    /// The first eight come from the Chebyshev recurrence
    /// `sin((h+1)θ) = 2cosθ sin(hθ) − sin((h−1)θ)`; each further block of
    /// eight is the previous block rotated by 8θ
    /// (`sin(a+8θ) = sin a cos 8θ + cos a sin 8θ`, likewise for cos), eight
    /// independent lanes instead of one long dependency chain. Accurate to
    /// ~1e-13 for a few thousand modes (tested against direct sines).
    #[inline(always)]
    pub fn deflection_shapes(&self, x: f64, out: &mut [f64]) {
        const B: usize = 8;
        let theta = PI * x / self.length;
        let (s1, c1) = theta.sin_cos();
        let mut s = [0.0f64; B];
        let mut c = [0.0f64; B];
        // sin(hθ), cos(hθ) for h = 1..=8.
        let (mut sp, mut cp) = (0.0, 1.0);
        let (mut sc, mut cc) = (s1, c1);
        for k in 0..B {
            s[k] = sc;
            c[k] = cc;
            let (sn, cn) = (2.0 * c1 * sc - sp, 2.0 * c1 * cc - cp);
            sp = sc;
            cp = cc;
            sc = sn;
            cc = cn;
        }
        let (sb, cb) = ((B as f64) * theta).sin_cos();
        // Fixed-size chunks: stores, not a memcpy call per block.
        let mut chunks = out.chunks_exact_mut(B);
        for chunk in &mut chunks {
            chunk.copy_from_slice(&s);
            for k in 0..B {
                let (a, b) = (s[k], c[k]);
                s[k] = a * cb + b * sb;
                c[k] = b * cb - a * sb;
            }
        }
        let rest = chunks.into_remainder();
        let m = rest.len();
        rest.copy_from_slice(&s[..m]);
    }

    /// Slopes of the deflection shapes, `k_h cos(k_h x)` (1/m), into `out`.
    pub fn deflection_slopes(&self, x: f64, out: &mut [f64]) {
        let theta = PI * x / self.length;
        let c1 = theta.cos();
        let two_c = 2.0 * c1;
        let (mut prev, mut cur) = (1.0, c1);
        for (o, k) in out.iter_mut().zip(&self.wavenumber) {
            *o = k * cur;
            let next = two_c * cur - prev;
            prev = cur;
            cur = next;
        }
    }

    /// Rotation mode shapes `cos(k_h x)` into `out`.
    pub fn rotation_shapes(&self, x: f64, out: &mut [f64]) {
        let theta = PI * x / self.length;
        let c1 = theta.cos();
        let two_c = 2.0 * c1;
        let (mut prev, mut cur) = (1.0, c1);
        for o in out.iter_mut() {
            *o = cur;
            let next = two_c * cur - prev;
            prev = cur;
            cur = next;
        }
    }

    /// Modal loads of a uniform distributed load q (N/m, downward) over the span:
    /// `∫ q sin(k_h x) dx = q (1 − cos hπ)/k_h` (zero for even h).
    pub fn uniform_load(&self, q: f64) -> Vec<f64> {
        self.wavenumber
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let h = i + 1;
                if h % 2 == 1 {
                    2.0 * q / k
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// Undamped natural frequencies (rad/s) of mode h of the free rail on its
    /// end supports: the two roots of `det(K_h − ω² M_h) = 0`, lowest first.
    pub fn free_mode_frequencies(&self, h: usize) -> (f64, f64) {
        let s = self.mode_stiffness(h);
        let (a, b) = (s.k_ww / self.mass_w, s.k_uu / self.mass_u);
        let c = s.k_wu * s.k_wu / (self.mass_w * self.mass_u);
        let mean = 0.5 * (a + b);
        let disc = (0.25 * (a - b) * (a - b) + c).sqrt();
        let high = mean + disc;
        // Small root from the product of the roots (no cancellation).
        let low = s.det / (self.mass_w * self.mass_u) / high;
        (low.sqrt(), high.sqrt())
    }

    /// Frequency (Hz) of the bending branch at the highest mode kept: the
    /// shortest wavelength the modal rail represents is `2L/N_c`.
    pub fn highest_bending_frequency_hz(&self) -> f64 {
        self.free_mode_frequencies(self.n_modes() - 1).0 / (2.0 * PI)
    }

    /// Highest frequency (Hz) a response of the truncated modal rail is
    /// taken to resolve: [`RESOLVED_FRACTION`] of the highest mode kept.
    /// Above it the response lacks the modes beyond the truncation.
    pub fn resolved_frequency_hz(&self) -> f64 {
        RESOLVED_FRACTION * self.highest_bending_frequency_hz()
    }
}

/// Share of the highest rail mode's frequency up to which spectra and
/// receptances are reported by default: a response near the highest mode
/// kept misses the modes beyond it.
pub const RESOLVED_FRACTION: f64 = 0.8;

/// Pinned-pinned frequency (Hz) of a Timoshenko rail between rigid pinned
/// supports at `spacing`: the bending branch at wavelength `2 × spacing`
/// (`k = π/spacing`), the lower root of the same 2×2 dispersion relation.
pub fn pinned_pinned_frequency_hz(section: RailSection, spacing: f64) -> f64 {
    // A span of one bay, first mode: k = π / spacing.
    ModalRail::new(section, spacing, 1)
        .free_mode_frequencies(0)
        .0
        / (2.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uic60() -> RailSection {
        RailSection {
            mass_per_length: 60.0,
            area: 7.77e-3,
            youngs_modulus: 2.07e11,
            shear_modulus: 8.1e10,
            second_moment: 2.94e-5,
            shear_coefficient: 0.34,
        }
    }

    #[test]
    fn recurrence_matches_direct_sines() {
        let r = ModalRail::new(uic60(), 54.4, 2000);
        let mut s = vec![0.0; 2000];
        let mut c = vec![0.0; 2000];
        let mut d = vec![0.0; 2000];
        let x = 27.123;
        r.deflection_shapes(x, &mut s);
        r.rotation_shapes(x, &mut c);
        r.deflection_slopes(x, &mut d);
        for h in 0..2000 {
            let k = r.wavenumber[h];
            assert!((s[h] - (k * x).sin()).abs() < 1e-11, "h={h}");
            assert!((c[h] - (k * x).cos()).abs() < 1e-11, "h={h}");
            assert!((d[h] - k * (k * x).cos()).abs() < 1e-11 * k, "h={h}");
        }
    }

    #[test]
    fn euler_limit_of_free_mode_frequency() {
        // Long wavelength: the bending branch is the Euler–Bernoulli value
        // ω_E = k² sqrt(EI/ρA) with the first Timoshenko correction
        // ω ≈ ω_E [1 − ½ (k r)² (1 + E/κG)], r² = I/A (rotary inertia + shear).
        let sec = uic60();
        let r = ModalRail::new(sec, 100.0, 3);
        for h in 0..3 {
            let k = r.wavenumber[h];
            let euler = k * k * (sec.bending_stiffness() / sec.mass_per_length).sqrt();
            let kr2 = k * k * sec.second_moment / sec.area;
            let eps =
                kr2 * (1.0 + sec.youngs_modulus / (sec.shear_coefficient * sec.shear_modulus));
            let corrected = euler * (1.0 - 0.5 * eps);
            let (w1, _) = r.free_mode_frequencies(h);
            // The neglected terms are O(ε²).
            assert!(
                (w1 / corrected - 1.0).abs() < eps * eps,
                "h={h}: {w1} vs {corrected}"
            );
            assert!(
                (w1 / euler - 1.0).abs() > 1e-6,
                "the correction is resolved"
            );
        }
    }
}
