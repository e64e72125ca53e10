//! Nonlinear Hertz wheel–rail contact, Eqs. (5)–(6).
//!
//! `P = C_H δ^{3/2}` for compression `δ = w_w − w_r(x_j) − w_d > 0`, zero
//! otherwise (the wheel may leave the rail). Units: `C_H` in N/m^{3/2}.

use serde::{Deserialize, Serialize};

use super::rail::RailSpec;
use super::rules::{between, field, note, MAX_HERTZ_N_PER_M1_5};
use crate::error::{Error, Result};

/// How the contact constant is obtained: given (the tables), or Eq. (6).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// C_H (N/m^1.5); computed from Eq. (6) when absent.
    pub hertz_constant_n_per_m1_5: Option<f64>,
    /// Transverse wheel profile radius ρ_w for Eq. (6) (m, negative =
    /// concave); absent = cylindrical tread.
    pub wheel_profile_radius_m: Option<f64>,
}

impl ContactSpec {
    /// Check every value (fields named `prefix.<name>`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        if let Some(c) = self.hertz_constant_n_per_m1_5 {
            between(
                &field(prefix, "hertz_constant_n_per_m1_5"),
                c,
                1e6,
                MAX_HERTZ_N_PER_M1_5,
            )?;
        }
        if let Some(r) = self.wheel_profile_radius_m {
            note(&field(prefix, "wheel_profile_radius_m"), || {
                "finite, non-zero, |x| <= 1e4 (negative = concave)".into()
            });
            if !r.is_finite() || r == 0.0 || r.abs() > 1e4 {
                return Err(Error::invalid(
                    field(prefix, "wheel_profile_radius_m"),
                    r,
                    "must be finite, non-zero and at most 1e4 m in magnitude (negative = concave)",
                ));
            }
        }
        Ok(())
    }

    /// The Hertz law: the given constant, or Eq. (6) from the rail steel and
    /// the radii. A non-finite or non-positive Eq. (6) value (e.g. a wheel
    /// profile radius equal to the rolling radius) is an error naming its inputs.
    pub fn hertz(&self, rail: &RailSpec, wheel_radius_m: f64) -> Result<Hertz> {
        if let Some(c) = self.hertz_constant_n_per_m1_5 {
            return Ok(Hertz { constant: c });
        }
        let c = johnson_constant(
            rail.shear_modulus_pa,
            rail.poisson_ratio,
            wheel_radius_m,
            rail.profile_radius_m,
            self.wheel_profile_radius_m,
        );
        if !(c.is_finite() && c > 0.0 && c <= MAX_HERTZ_N_PER_M1_5) {
            return Err(Error::Derived {
                quantity: "Hertz constant of Eq. (6)".into(),
                value: format!("{c:e} N/m^1.5"),
                inputs: format!(
                    "rail.shear_modulus_pa = {}, rail.poisson_ratio = {}, wheel radius = {wheel_radius_m} m, rail.profile_radius_m = {}, contact.wheel_profile_radius_m = {:?}",
                    rail.shear_modulus_pa, rail.poisson_ratio, rail.profile_radius_m, self.wheel_profile_radius_m
                ),
                rule: format!(
                    "must be finite and in (0, {MAX_HERTZ_N_PER_M1_5:e}]: the profile radius must differ from the rolling radius and give R = ρ_w R_t/(ρ_w − r) > 0, or give contact.hertz_constant_n_per_m1_5"
                ),
            });
        }
        Ok(Hertz { constant: c })
    }
}

/// Hertz contact law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// Hertz constant C_H (N/m^{3/2}).
    pub constant: f64,
}

impl Hertz {
    /// Contact force (N) for compression δ (m), Eq. (5).
    pub fn force(&self, delta: f64) -> f64 {
        if delta > 0.0 {
            self.constant * delta * delta.sqrt()
        } else {
            0.0
        }
    }

    /// Tangent stiffness dP/dδ = 1.5 C_H δ^{1/2} (N/m); zero out of contact.
    pub fn tangent(&self, delta: f64) -> f64 {
        if delta > 0.0 {
            1.5 * self.constant * delta.sqrt()
        } else {
            0.0
        }
    }

    /// Tangent stiffness at a contact force P: `1.5 C_H^{2/3} P^{1/3}` (N/m).
    pub fn tangent_at_force(&self, force: f64) -> f64 {
        self.tangent(self.compression(force))
    }

    /// Compression (m) that carries force P (N): `(P/C_H)^{2/3}`.
    pub fn compression(&self, force: f64) -> f64 {
        if force > 0.0 {
            (force / self.constant).powf(2.0 / 3.0)
        } else {
            0.0
        }
    }

    /// Stored elastic energy (J): `∫ P dδ = (2/5) C_H δ^{5/2}`.
    pub fn energy(&self, delta: f64) -> f64 {
        if delta > 0.0 {
            0.4 * self.constant * delta * delta * delta.sqrt()
        } else {
            0.0
        }
    }
}

/// Hertz constant from Eq. (6) (Johnson 1985, identical wheel and rail steel):
/// `C_H = 4 G sqrt(R_e) / (3 (1 − ν))`, `R_e = sqrt(r R)`.
///
/// `R` combines the rail-head profile radius `R_t` with the wheel's transverse
/// profile radius `ρ_w`: the paper prints `R = ρ_w R_t / (ρ_w − r)` (with the
/// rolling radius r in the denominator, dimensionally odd but as printed);
/// `wheel_profile_radius = None` is a cylindrical tread (`ρ_w → ∞`), for which
/// every reading gives `R = R_t`, the standard `R_e = sqrt(r R_t)`.
pub fn johnson_constant(
    shear_modulus: f64,
    poisson_ratio: f64,
    wheel_radius: f64,
    rail_profile_radius: f64,
    wheel_profile_radius: Option<f64>,
) -> f64 {
    let r_cross = match wheel_profile_radius {
        None => rail_profile_radius,
        Some(rho) => rho * rail_profile_radius / (rho - wheel_radius),
    };
    let re = (wheel_radius * r_cross).sqrt();
    4.0 * shear_modulus * re.sqrt() / (3.0 * (1.0 - poisson_ratio))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_law_and_its_inverse() {
        let h = Hertz { constant: 1e11 };
        let p = 82e3;
        let d = h.compression(p);
        assert!((h.force(d) / p - 1.0).abs() < 1e-12);
        assert_eq!(h.force(-1e-6), 0.0);
        // Tangent by finite difference.
        let fd = (h.force(d * (1.0 + 1e-6)) - h.force(d * (1.0 - 1e-6))) / (2e-6 * d);
        assert!((h.tangent(d) / fd - 1.0).abs() < 1e-8);
        // 1.5 C^(2/3) P^(1/3)
        let closed = 1.5 * h.constant.powf(2.0 / 3.0) * p.powf(1.0 / 3.0);
        assert!((h.tangent_at_force(p) / closed - 1.0).abs() < 1e-12);
        // Energy is the integral of the force.
        let n = 100000;
        let e: f64 = (0..n)
            .map(|k| h.force((k as f64 + 0.5) * d / n as f64) * d / n as f64)
            .sum();
        assert!((h.energy(d) / e - 1.0).abs() < 1e-8);
    }

    /// Eq. (6) against the constants the paper lists for Tables 5 and 6
    /// (0.87e11 and 0.92e11 N/m^1.5, "calculated using formula reported in
    /// this paper"), with G = 81 GPa, ν = 0.27, R_t = 0.3 m.
    #[test]
    fn johnson_constant_against_tables() {
        let t5 = johnson_constant(8.1e10, 0.27, 0.475, 0.3, None);
        let t6 = johnson_constant(8.1e10, 0.27, 0.625, 0.3, None);
        // Closed form: 4G/(3(1-ν)) (r R_t)^{1/4}.
        let f = 4.0 * 8.1e10 / (3.0 * 0.73);
        assert!((t5 - f * (0.475f64 * 0.3).powf(0.25)).abs() < 1.0);
        // Cylindrical tread: 4.5 % and 5.8 % above the tables' values.
        assert!((t5 / 0.87e11 - 1.0).abs() < 0.05, "{t5}");
        assert!((t6 / 0.92e11 - 1.0).abs() < 0.06, "{t6}");
        // Ratio between the two tables (depends only on the wheel radii): 2 %.
        assert!(((t6 / t5) / (0.92 / 0.87) - 1.0).abs() < 0.02);
        // The printed form with a concave worn-wheel profile ρ_w = −2.46 m
        // reproduces both tables to 0.5 %: the paper's tread was not cylindrical.
        let w5 = johnson_constant(8.1e10, 0.27, 0.475, 0.3, Some(-2.46));
        let w6 = johnson_constant(8.1e10, 0.27, 0.625, 0.3, Some(-2.46));
        assert!((w5 / 0.87e11 - 1.0).abs() < 0.005, "{w5}");
        assert!((w6 / 0.92e11 - 1.0).abs() < 0.005, "{w6}");
    }
}
