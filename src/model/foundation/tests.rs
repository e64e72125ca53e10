//! The pyramid against hand calculations, and the bed.

use super::pyramid::frustum_stiffness;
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
