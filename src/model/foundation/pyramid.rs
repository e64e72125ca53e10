//! The load-spreading pyramid under one rail seat, Eqs. (7)–(12): frustum
//! volumes and stiffnesses, damping from a ratio, springs in series.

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
    pub(super) fn tb(&self) -> f64 {
        self.ballast_angle.tan()
    }
    pub(super) fn tsb(&self) -> f64 {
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
pub(super) fn frustum_stiffness(l: f64, b: f64, h: f64, t: f64, e: f64) -> f64 {
    let diff = l - b;
    if diff.abs() < 1e-9 * l.max(b) {
        // ∫0^h dz/(b+2tz)² = h / (b (b + 2th))
        return e * b * (b + 2.0 * t * h) / h;
    }
    let x = 2.0 * t * h;
    if x == 0.0 {
        // No spreading: a column of the seat's area.
        return e * l * b / h;
    }
    if x < 1e-3 * l.min(b) {
        // A nearly vertical face: the logarithm of a ratio within 1e-3 of
        // one loses its digits (0/0 = inf at θ = 1e-300°), so take it as
        // the difference of two log1p; the result tends to E l b / h.
        return 2.0 * t * diff * e / ((x / b).ln_1p() - (x / l).ln_1p());
    }
    2.0 * t * diff * e / ((l * (x + b)) / (b * (x + l))).ln()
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

#[cfg(test)]
mod tests {
    use super::frustum_stiffness;

    /// A nearly vertical face is a column `E l b / h`: at θ = 1e-300°
    /// (tan θ = 1.7e-302) the ratio's logarithm was 0/0 = inf.
    #[test]
    fn a_vertical_face_is_a_column() {
        let (l, b, h, e) = (0.75, 0.55, 0.35, 1.3e8);
        let column = e * l * b / h;
        for t in [0.0, 1e-302, 1e-200, 1e-12] {
            let k = frustum_stiffness(l, b, h, t, e);
            assert!(
                (k / column - 1.0).abs() < 1e-10,
                "t = {t:e}: {k} vs {column}"
            );
        }
        // Continuous across the switch between the two forms (x = 1e-3 b):
        // the closed form at small t, K = E l b / h (1 + t h (1/l + 1/b) + …),
        // both sides within 1e-9 of each other.
        let t_switch = 1e-3 * b / (2.0 * h);
        let below = frustum_stiffness(l, b, h, t_switch * (1.0 - 1e-9), e);
        let above = frustum_stiffness(l, b, h, t_switch * (1.0 + 1e-9), e);
        assert!((below / above - 1.0).abs() < 1e-9, "{below} vs {above}");
        let first_order = column * (1.0 + t_switch * h * (1.0 / l + 1.0 / b));
        assert!(
            (below / first_order - 1.0).abs() < 1e-6,
            "{below} vs {first_order}"
        );
    }
}
