//! Pads, fasteners, sleepers and the Ahlbeck ballast/subballast pyramid with
//! subgrade, Eqs. (7)–(14).
//!
//! Layer DOFs are numbered sleeper by sleeper (`i * layers + layer`), so that
//! the bed matrices are banded (half-bandwidth = number of layers).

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
    fn tb(&self) -> f64 {
        self.ballast_angle.tan()
    }
    fn tsb(&self) -> f64 {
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
fn frustum_stiffness(l: f64, b: f64, h: f64, t: f64, e: f64) -> f64 {
    let diff = l - b;
    if diff.abs() < 1e-9 * l.max(b) {
        // ∫0^h dz/(b+2tz)² = h / (b (b + 2th))
        return e * b * (b + 2.0 * t * h) / h;
    }
    2.0 * t * diff * e / ((l * (2.0 * t * h + b)) / (b * (2.0 * t * h + l))).ln()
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

/// A massless spring-damper on bed DOFs: between `a` and `b`, or between `a`
/// and fixed ground when `b` is `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedElement {
    pub a: usize,
    pub b: Option<usize>,
    pub stiffness: f64,
    pub damping: f64,
}

/// Which bed layers are modelled below the sleepers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BedLayers {
    /// Sleeper on one spring-damper to ground (the paper's Example 1, Dong 1994).
    Two,
    /// Sleeper, ballast, subballast, subgrade (the paper's full model).
    Four,
}

/// Properties of one support (the same at every sleeper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportProperties {
    /// Pad + fastener stiffness in parallel (N/m).
    pub pad_stiffness: f64,
    /// Pad + fastener damping in parallel (N·s/m).
    pub pad_damping: f64,
    /// Sleeper mass (kg), per rail seat.
    pub sleeper_mass: f64,
    pub layers: LayerProperties,
}

/// Below-sleeper properties of one support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LayerProperties {
    Two {
        /// Stiffness of sleeper element and ballast spring in series (N/m).
        stiffness: f64,
        /// Damping of sleeper element and ballast damper in series (N·s/m).
        damping: f64,
    },
    Four {
        /// Sleeper element K_s (N/m) and C_s (N·s/m).
        sleeper_stiffness: f64,
        sleeper_damping: f64,
        ballast_mass: f64,
        ballast_stiffness: f64,
        ballast_damping: f64,
        subballast_mass: f64,
        subballast_stiffness: f64,
        subballast_damping: f64,
        subgrade_stiffness: f64,
        subgrade_damping: f64,
        /// Ratio of the longitudinal shear coupling to the vertical values (0.3),
        /// for the ballast and for the subballast layer.
        shear_factor: f64,
        subballast_shear_factor: f64,
    },
}

/// The discrete track bed: masses and massless elements on layer DOFs.
#[derive(Debug, Clone)]
pub struct TrackBed {
    pub n_sleepers: usize,
    pub layers: usize,
    /// Lumped mass of each bed DOF (kg).
    pub mass: Vec<f64>,
    pub elements: Vec<BedElement>,
}

impl TrackBed {
    /// Assemble Eqs. (12)–(14) (four layers) or their two-layer reduction.
    /// Shear springs join neighbouring blocks only; the end blocks have one
    /// neighbour (the paper's `2 K_j` at every block would tie the end blocks
    /// to a fixed virtual neighbour; the ends are far from the wheels either way).
    pub fn new(n_sleepers: usize, p: &SupportProperties) -> Self {
        match p.layers {
            LayerProperties::Two { stiffness, damping } => TrackBed {
                n_sleepers,
                layers: 1,
                mass: vec![p.sleeper_mass; n_sleepers],
                elements: (0..n_sleepers)
                    .map(|i| BedElement {
                        a: i,
                        b: None,
                        stiffness,
                        damping,
                    })
                    .collect(),
            },
            LayerProperties::Four {
                sleeper_stiffness,
                sleeper_damping,
                ballast_mass,
                ballast_stiffness,
                ballast_damping,
                subballast_mass,
                subballast_stiffness,
                subballast_damping,
                subgrade_stiffness,
                subgrade_damping,
                shear_factor,
                subballast_shear_factor,
            } => {
                let mut mass = Vec::with_capacity(3 * n_sleepers);
                let mut elements = Vec::new();
                let k_sl = series(sleeper_stiffness, ballast_stiffness);
                let c_sl = series(sleeper_damping, ballast_damping);
                for i in 0..n_sleepers {
                    mass.extend_from_slice(&[p.sleeper_mass, ballast_mass, subballast_mass]);
                    let (s, b, sb) = (3 * i, 3 * i + 1, 3 * i + 2);
                    elements.push(BedElement {
                        a: s,
                        b: Some(b),
                        stiffness: k_sl,
                        damping: c_sl,
                    });
                    elements.push(BedElement {
                        a: b,
                        b: Some(sb),
                        stiffness: subballast_stiffness,
                        damping: subballast_damping,
                    });
                    elements.push(BedElement {
                        a: sb,
                        b: None,
                        stiffness: subgrade_stiffness,
                        damping: subgrade_damping,
                    });
                    if i + 1 < n_sleepers && shear_factor > 0.0 {
                        elements.push(BedElement {
                            a: b,
                            b: Some(b + 3),
                            stiffness: shear_factor * ballast_stiffness,
                            damping: shear_factor * ballast_damping,
                        });
                    }
                    if i + 1 < n_sleepers && subballast_shear_factor > 0.0 {
                        elements.push(BedElement {
                            a: sb,
                            b: Some(sb + 3),
                            stiffness: subballast_shear_factor * subballast_stiffness,
                            damping: subballast_shear_factor * subballast_damping,
                        });
                    }
                }
                TrackBed {
                    n_sleepers,
                    layers: 3,
                    mass,
                    elements,
                }
            }
        }
    }

    pub fn n_dofs(&self) -> usize {
        self.mass.len()
    }

    /// Lower band (half-bandwidth = `layers`, row-wise, `(i, j)` at
    /// `i (p+1) + j + p − i`) of `Σ mass(m_k) e_k e_kᵀ + Σ element(e) g gᵀ`,
    /// e.g. `c_m M + c_c C + c_k K` (real) or `K + iωC − ω²M` (complex).
    pub fn band<T>(&self, mass: impl Fn(f64) -> T, element: impl Fn(&BedElement) -> T) -> Vec<T>
    where
        T: Copy + Default + std::ops::AddAssign + std::ops::SubAssign,
    {
        let p = self.layers;
        let idx = |i: usize, j: usize| i * (p + 1) + (j + p - i);
        let mut band = vec![T::default(); self.n_dofs() * (p + 1)];
        for (k, m) in self.mass.iter().enumerate() {
            band[idx(k, k)] += mass(*m);
        }
        for e in &self.elements {
            let v = element(e);
            band[idx(e.a, e.a)] += v;
            if let Some(b) = e.b {
                band[idx(b, b)] += v;
                let (i, j) = if b > e.a { (b, e.a) } else { (e.a, b) };
                band[idx(i, j)] -= v;
            }
        }
        band
    }

    /// Index of the sleeper DOF of sleeper i.
    pub fn sleeper_dof(&self, i: usize) -> usize {
        i * self.layers
    }

    /// Static stiffness (N/m) of one support column below the rail with all
    /// springs in series (pad excluded): sleeper element, ballast, subballast,
    /// subgrade (four layers) or the single support spring (two layers).
    pub fn series_stiffness(p: &SupportProperties) -> f64 {
        match p.layers {
            LayerProperties::Two { stiffness, .. } => stiffness,
            LayerProperties::Four {
                sleeper_stiffness,
                ballast_stiffness,
                subballast_stiffness,
                subgrade_stiffness,
                ..
            } => {
                1.0 / (1.0 / sleeper_stiffness
                    + 1.0 / ballast_stiffness
                    + 1.0 / subballast_stiffness
                    + 1.0 / subgrade_stiffness)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table4() -> Pyramid {
        Pyramid {
            seat_length: 0.18,
            seat_width: 0.164,
            ballast_height: 0.30,
            subballast_height: 0.15,
            ballast_angle: 20f64.to_radians(),
            subballast_angle: 35f64.to_radians(),
        }
    }

    /// Numerical quadrature of ∫ dz/(E A(z)) — an independent check of the
    /// closed forms (7) and (8).
    fn quad_stiffness(l: f64, b: f64, h: f64, t: f64, e: f64) -> f64 {
        let n = 20000;
        let dz = h / n as f64;
        let mut compliance = 0.0;
        for k in 0..n {
            let z = (k as f64 + 0.5) * dz;
            compliance += dz / (e * (l + 2.0 * t * z) * (b + 2.0 * t * z));
        }
        1.0 / compliance
    }

    #[test]
    fn pyramid_stiffness_equals_quadrature() {
        let p = table4();
        let kb = p.ballast_stiffness(130e6);
        let q = quad_stiffness(0.18, 0.164, 0.3, p.tb(), 130e6);
        assert!((kb / q - 1.0).abs() < 1e-7, "{kb} {q}");
        let grow = 2.0 * p.tb() * 0.3;
        let ksb = p.subballast_stiffness(200e6);
        let q = quad_stiffness(0.18 + grow, 0.164 + grow, 0.15, p.tsb(), 200e6);
        assert!((ksb / q - 1.0).abs() < 1e-7);
        // Values for Table 4 (hand computation, Eq. 7, 8, 11).
        assert!((kb - 29.062e6).abs() < 0.01e6, "{kb}");
        assert!((ksb - 312.45e6).abs() < 0.05e6, "{ksb}");
        assert!((p.subgrade_stiffness(65e6) - 23.4305e6).abs() < 0.001e6);
    }

    #[test]
    fn frustum_volume_equals_integral() {
        let p = table4();
        let n = 20000;
        let h = 0.3;
        let dz = h / n as f64;
        let t = p.tb();
        let v: f64 = (0..n)
            .map(|k| {
                let z = (k as f64 + 0.5) * dz;
                (0.18 + 2.0 * t * z) * (0.164 + 2.0 * t * z) * dz
            })
            .sum();
        assert!((p.ballast_mass(1.0) / v - 1.0).abs() < 1e-8);
        // A cube-like check: zero spreading gives a prism.
        assert!((frustum_volume(0.2, 0.3, 0.4, 0.0) - 0.024).abs() < 1e-15);
    }

    #[test]
    fn square_seat_limit_is_continuous() {
        let e = 1e8;
        let k_sq = frustum_stiffness(0.2, 0.2, 0.3, 0.4, e);
        let k_near = frustum_stiffness(0.2 + 1e-6, 0.2, 0.3, 0.4, e);
        assert!((k_sq / k_near - 1.0).abs() < 1e-5);
    }

    #[test]
    fn series_combination() {
        assert_eq!(series(2.0, 2.0), 1.0);
        assert_eq!(series(f64::INFINITY, 3.0), 3.0);
        assert!((damping_from_ratio(0.4, 1e6, 100.0) - 8000.0).abs() < 1e-9);
    }
}
