//! The discrete defects of Tables 1–2: rail indentation, wheel flat,
//! dipped joint and raised weld (as geometry or as impact velocity).
//!
//! An irregularity is a *depth* `w_d` (m, positive = the running surface is
//! lower, so the compression `δ = w_w − w_r − w_d` of Eq. (5) is reduced) at
//! the wheel's rail position `x` (m). Impulse defects (Table 2) instead impose
//! a closing velocity (m/s) on a wheel at the instant it reaches a position.

use std::f64::consts::PI;

use super::{Excitation, Impulse};

/// `a (1 − cos(2π u / L_d)) / 2` for `0 ≤ u ≤ L_d`, else 0 (Table 1).
pub fn cosine_dip(u: f64, length: f64, depth: f64) -> f64 {
    if (0.0..=length).contains(&u) {
        0.5 * depth * (1.0 - (2.0 * PI * u / length).cos())
    } else {
        0.0
    }
}

/// Table 1, rail-surface indentation: one cosine dip of `depth` and `length`
/// starting at rail position `start`; every wheel meets it.
#[derive(Debug, Clone, PartialEq)]
pub struct RailIndentation {
    /// Start of the indentation along the rail (m).
    pub start: f64,
    /// Its length (m).
    pub length: f64,
    /// Its depth (m).
    pub depth: f64,
}

impl Excitation for RailIndentation {
    fn irregularity(&self, _wheel: usize, x: f64) -> f64 {
        cosine_dip(x - self.start, self.length, self.depth)
    }
    fn impact_spans(&self, _wheel: usize, from: f64, to: f64) -> Vec<(f64, f64)> {
        super::span_within(self.start, self.start + self.length, from, to)
    }
}

/// Table 1, out-of-round or (rounded) flat wheel: a cosine dip of `depth` over
/// an arc `length`, on one wheel, repeating every revolution (`circumference`
/// = 2πr). `first_contact` is the rail position where the dip starts on the
/// revolution in progress at t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelFlat {
    /// Wheel (0-based) the flat is on.
    pub wheel: usize,
    /// Rail position of the flat's first contact (m).
    pub first_contact: f64,
    /// Flat length (m).
    pub length: f64,
    /// Flat depth (m).
    pub depth: f64,
    /// Wheel circumference 2πR (m): the flat repeats at this distance.
    pub circumference: f64,
}

impl Excitation for WheelFlat {
    fn irregularity(&self, wheel: usize, x: f64) -> f64 {
        if wheel != self.wheel {
            return 0.0;
        }
        let u = (x - self.first_contact).rem_euclid(self.circumference);
        cosine_dip(u, self.length, self.depth)
    }
    /// Every revolution's strike within the path, on the flat's wheel.
    fn impact_spans(&self, wheel: usize, from: f64, to: f64) -> Vec<(f64, f64)> {
        if wheel != self.wheel || self.circumference.is_nan() || self.circumference <= 0.0 {
            return Vec::new();
        }
        let k0 = ((from - self.first_contact - self.length) / self.circumference).ceil();
        let k1 = ((to - self.first_contact) / self.circumference).floor();
        if !(k0.is_finite() && k1.is_finite()) || k1 - k0 > 1e5 {
            return Vec::new();
        }
        (k0 as i64..=k1 as i64)
            .map(|k| {
                let a = self.first_contact + k as f64 * self.circumference;
                (a, a + self.length)
            })
            .collect()
    }
}

/// A dipped joint as geometry: the surface falls at slope `angle_in` over
/// `ramp_length`, then rises at `angle_out` back to level, the joint at
/// `position` (depth `angle_in × ramp_length`).
#[derive(Debug, Clone, PartialEq)]
pub struct DippedJoint {
    /// Position of the joint (m).
    pub position: f64,
    /// Dip angle on the approach side (rad).
    pub angle_in: f64,
    /// Dip angle on the departure side (rad).
    pub angle_out: f64,
    /// Length of each ramp (m).
    pub ramp_length: f64,
}

impl DippedJoint {
    fn depth_max(&self) -> f64 {
        self.angle_in * self.ramp_length
    }
    fn out_length(&self) -> f64 {
        self.depth_max() / self.angle_out
    }
}

impl Excitation for DippedJoint {
    fn irregularity(&self, _wheel: usize, x: f64) -> f64 {
        let u = x - self.position;
        if u < -self.ramp_length || u > self.out_length() {
            0.0
        } else if u <= 0.0 {
            self.angle_in * (u + self.ramp_length)
        } else {
            self.depth_max() - self.angle_out * u
        }
    }
    /// From the joint (the bottom of the dip, where the wheel lands on the
    /// rising rail) to the end of the rising ramp.
    fn impact_spans(&self, _wheel: usize, from: f64, to: f64) -> Vec<(f64, f64)> {
        super::span_within(self.position, self.position + self.out_length(), from, to)
    }
    fn dipped_joint(&self) -> Option<(f64, f64)> {
        Some((self.position, self.angle_in + self.angle_out))
    }
}

/// A raised weld as geometry: a cosine bump of `height` over `length`
/// starting at `start` (negative depth).
#[derive(Debug, Clone, PartialEq)]
pub struct WeldRaise {
    /// Start of the raise (m).
    pub start: f64,
    /// Its length (m).
    pub length: f64,
    /// Its height (m).
    pub height: f64,
}

impl Excitation for WeldRaise {
    fn irregularity(&self, _wheel: usize, x: f64) -> f64 {
        -cosine_dip(x - self.start, self.length, self.height)
    }
    fn impact_spans(&self, _wheel: usize, from: f64, to: f64) -> Vec<(f64, f64)> {
        super::span_within(self.start, self.start + self.length, from, to)
    }
}

/// Table 2 impulse sources: a closing velocity at a rail position.
/// Dipped joint: `V0 = (α1 + α2) V`; raised weld of height H: `V0 = V sqrt(2H/r)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpactVelocity {
    /// Position where the velocity is imposed (m).
    pub position: f64,
    /// Downward impact velocity (m/s).
    pub velocity: f64,
    /// Total angle 2α (rad) when the impulse models a dipped joint.
    pub joint_angle: Option<f64>,
}

impl ImpactVelocity {
    /// Dipped joint of total angle α1 + α2 (rad) at speed V (m/s).
    pub fn dipped_joint(position: f64, total_angle: f64, speed: f64) -> Self {
        ImpactVelocity {
            position,
            velocity: total_angle * speed,
            joint_angle: Some(total_angle),
        }
    }
    /// Raised weld of height H (m), wheel radius r (m), speed V (m/s).
    pub fn welded_joint(position: f64, height: f64, wheel_radius: f64, speed: f64) -> Self {
        ImpactVelocity {
            position,
            velocity: speed * (2.0 * height / wheel_radius).sqrt(),
            joint_angle: None,
        }
    }
}

impl Excitation for ImpactVelocity {
    fn irregularity(&self, _wheel: usize, _x: f64) -> f64 {
        0.0
    }
    fn impact_spans(&self, _wheel: usize, from: f64, to: f64) -> Vec<(f64, f64)> {
        super::span_within(self.position, self.position, from, to)
    }
    fn dipped_joint(&self) -> Option<(f64, f64)> {
        self.joint_angle.map(|a| (self.position, a))
    }
    fn impulse(&self) -> Option<Impulse> {
        Some(Impulse {
            position: self.position,
            velocity: self.velocity,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indentation_shape() {
        let d = RailIndentation {
            start: 10.0,
            length: 0.15,
            depth: 2.15e-3,
        };
        assert_eq!(d.irregularity(0, 9.99), 0.0);
        assert!((d.irregularity(3, 10.075) - 2.15e-3).abs() < 1e-15);
        assert!(d.irregularity(0, 10.15).abs() < 1e-18);
    }

    #[test]
    fn flat_repeats_every_revolution_on_its_wheel_only() {
        let c = 2.0 * PI * 0.475;
        let f = WheelFlat {
            wheel: 3,
            first_contact: 5.0,
            length: 0.04,
            depth: 0.35e-3,
            circumference: c,
        };
        assert!((f.irregularity(3, 5.02) - 0.35e-3).abs() < 1e-15);
        assert!((f.irregularity(3, 5.02 + 2.0 * c) - 0.35e-3).abs() < 1e-12);
        assert_eq!(f.irregularity(2, 5.02), 0.0);
        assert_eq!(f.irregularity(3, 5.1), 0.0);
    }

    #[test]
    fn dipped_joint_geometry_and_impulses() {
        let j = DippedJoint {
            position: 20.0,
            angle_in: 0.01,
            angle_out: 0.01,
            ramp_length: 0.5,
        };
        assert!((j.irregularity(0, 20.0) - 0.005).abs() < 1e-15);
        assert!((j.irregularity(0, 19.75) - 0.0025).abs() < 1e-15);
        assert!((j.irregularity(0, 20.25) - 0.0025).abs() < 1e-15);
        assert_eq!(j.irregularity(0, 20.6), 0.0);
        let v = 48.7 / 3.6;
        assert!((ImpactVelocity::dipped_joint(1.0, 0.02, v).velocity - 0.02 * v).abs() < 1e-15);
        let w = ImpactVelocity::welded_joint(1.0, 0.5e-3, 0.5, 30.0);
        assert!((w.velocity - 30.0 * (2e-3f64).sqrt()).abs() < 1e-12);
    }
}
