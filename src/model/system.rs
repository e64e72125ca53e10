//! The coupled wagon–track system, Eq. (25): the vehicle and the track, the
//! Hertz contact between them, the excitations and the motion of the wheels.
//!
//! Global state vector: `[vehicle (n_v) | track]` (see [`Track`]). The vehicle
//! and the track are linear; they couple only through the Hertz forces at the
//! wheels, which act on the wheel DOFs (upward) and on the rail modes through
//! `sin(k_h x_j(t))` (downward).

use std::sync::Arc;

use super::contact::Hertz;
use super::excitation::{self, Excitation, Impulse};
use super::foundation::Derived;
use super::track::Track;
use super::wagon::Vehicle;
use crate::numeric::dot;

/// The complete wagon–track system with its contact and excitation.
#[derive(Debug, Clone)]
pub struct System {
    /// The vehicle (wagon, single wheel or train).
    pub vehicle: Vehicle,
    /// The track.
    pub track: Track,
    /// The Hertz contact law.
    pub hertz: Hertz,
    /// Everything that excites the contact; irregularities add up.
    pub excitations: Vec<Arc<dyn Excitation>>,
    /// Running speed V (m/s).
    pub speed: f64,
    /// Position of the vehicle reference point at t = 0 (m along the line).
    pub start_position: f64,
    /// Position on the line of the modelled track's x = 0 (m): zero for a
    /// fixed track; a moving window advances it by whole sleeper bays.
    pub track_origin: f64,
    /// Gravity (m/s²).
    pub gravity: f64,
    /// Gravity on the track's own masses (m/s²): `gravity`, or 0 without
    /// the track's self-weight.
    pub track_gravity: f64,
    /// Pyramid-model values the support was built from (for reports).
    pub derived: Derived,
    /// A moving window's non-uniform line: the supports it carries as it
    /// moves (`None`: a fixed track, or a uniform one).
    pub line: Option<Arc<super::line::Line>>,
}

impl System {
    /// Number of DOFs (vehicle, rail modes, bed).
    pub fn n_dofs(&self) -> usize {
        self.vehicle.n_dofs() + self.track.n_dofs()
    }
    /// Number of wheels.
    pub fn n_wheels(&self) -> usize {
        self.vehicle.n_wheels()
    }
    /// Position of wheel j on the line at time t: `x_j(t) = x_0 + ξ_j + V t` (m).
    pub fn wheel_position(&self, j: usize, t: f64) -> f64 {
        self.start_position + self.vehicle.wheel_offsets[j] + self.speed * t
    }
    /// Position of wheel j on the modelled track (m, 0..L): where its mode
    /// shapes are evaluated.
    pub fn local_position(&self, j: usize, t: f64) -> f64 {
        self.wheel_position(j, t) - self.track_origin
    }
    /// Whether every sleeper of the track (and of a moving window's line)
    /// has the nominal support, without gaps.
    pub fn track_is_uniform(&self) -> bool {
        self.line.is_none()
            && self.track.gaps.is_empty()
            && super::track::profile(&self.track).is_none()
    }

    /// Sleeper `i` of the line (0-based, counted from x = 0) on the
    /// modelled track: its index there, or `None` off it (a moving window's
    /// sleepers are numbered along the line).
    pub fn local_sleeper(&self, i: usize) -> Option<usize> {
        let ns = self.track.n_sleepers();
        let d = self.track.rail.length / ns as f64;
        let local = i as i64 - (self.track_origin / d).round() as i64;
        (0..ns as i64).contains(&local).then_some(local as usize)
    }
    /// Irregularity under wheel j at time t (m).
    pub fn irregularity(&self, j: usize, t: f64) -> f64 {
        self.irregularity_at(j, self.wheel_position(j, t))
    }
    /// Irregularity under wheel j at rail position x (m).
    pub fn irregularity_at(&self, j: usize, x: f64) -> f64 {
        excitation::irregularity(&self.excitations, j, x)
    }
    /// Rate of change of the irregularity along x (-), by central difference
    /// over ±0.1 mm.
    pub fn irregularity_slope(&self, j: usize, x: f64) -> f64 {
        let h = 1e-4;
        (self.irregularity_at(j, x + h) - self.irregularity_at(j, x - h)) / (2.0 * h)
    }
    /// The impulses (Table 2) of the excitations.
    pub fn impulses(&self) -> Vec<Impulse> {
        self.excitations
            .iter()
            .filter_map(|e| e.impulse())
            .collect()
    }
    /// Contact compression of wheel j: `w_w − w_r(x_j) − w_d` (m), Eq. (5).
    pub fn compression(&self, j: usize, xv: &[f64], xt: &[f64], shapes: &[f64], depth: f64) -> f64 {
        xv[self.vehicle.wheel_dofs[j]] - self.track.rail_deflection(shapes, xt) - depth
    }

    /// Total mechanical energy (J): kinetic + strain + Hertz − work of gravity.
    /// Conserved when all damping is zero and the defects are static.
    pub fn energy(&self, t: f64, xv: &[f64], vv: &[f64], xt: &[f64], vt: &[f64]) -> f64 {
        let mv = &self.vehicle.mass;
        let mt = self.track.mass_diagonal();
        let kinetic = 0.5 * vv.iter().zip(mv).map(|(v, m)| m * v * v).sum::<f64>()
            + 0.5 * vt.iter().zip(&mt).map(|(v, m)| m * v * v).sum::<f64>();
        let xvn = nalgebra::DVector::from_column_slice(xv);
        let strain = 0.5 * (xvn.transpose() * &self.vehicle.stiffness * &xvn)[(0, 0)]
            + self.track.strain_energy(xt);
        let gravity = dot(self.vehicle.load.as_slice(), xv) + dot(&self.track.gravity_load, xt);
        let mut shapes = vec![0.0; self.track.n_modes()];
        let mut hertz = 0.0;
        for j in 0..self.n_wheels() {
            self.track
                .rail
                .deflection_shapes(self.local_position(j, t), &mut shapes);
            let d = self.compression(j, xv, xt, &shapes, self.irregularity(j, t));
            hertz += self.hertz.energy(d);
        }
        kinetic + strain + hertz - gravity
    }
}
