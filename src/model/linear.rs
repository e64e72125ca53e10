//! The coupled system linearised about its static equilibrium, as dense
//! matrices, for eigenanalysis and frequency response.
//!
//! One source of M, C, K: every column of the track's K and C is produced by
//! the very routines the time-domain core uses (`Track::internal_force` on a
//! unit displacement or velocity), the vehicle's matrices are the assembled
//! ones, and the Hertz springs are replaced by their tangent stiffness
//! `k_H = 1.5 C_H^{2/3} P₀^{1/3}` (N/m) at each wheel's static load, acting on
//! the relative displacement `w_w − Σ sin(k_h x_j) W_h` at the wheels' positions.

use faer::Mat;

use super::system::System;

/// A linear contact spring between wheel DOF `wheel_dof` and the rail under
/// it (mode shapes `shapes` at the wheel position).
#[derive(Debug, Clone)]
pub struct ContactSpring {
    /// Wheel (0-based).
    pub wheel: usize,
    /// Its DOF in the global order.
    pub wheel_dof: usize,
    /// Rail position of the wheel (m).
    pub position: f64,
    /// Rail mode shapes at the wheel.
    pub shapes: Vec<f64>,
    /// Tangent stiffness (N/m).
    pub stiffness: f64,
}

/// Dense linearised matrices in the global DOF order.
#[derive(Debug, Clone)]
pub struct LinearSystem {
    /// Diagonal mass matrix (kg, kg·m²).
    pub mass: Vec<f64>,
    /// Damping matrix (N·s/m, N·m·s).
    pub damping: Mat<f64>,
    /// Stiffness matrix with the contact springs (N/m, N·m).
    pub stiffness: Mat<f64>,
    /// The linearised contacts.
    pub contacts: Vec<ContactSpring>,
}

impl LinearSystem {
    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.mass.len()
    }
}

impl System {
    /// The linearised Hertz springs with the wheels at their positions at
    /// time `t`: tangent `k_H = 1.5 C_H^{2/3} P₀^{1/3}` at the static wheel
    /// loads P₀ (Eq. 5 differentiated), rail mode shapes at the wheels.
    pub fn contact_springs(&self, t: f64) -> Vec<ContactSpring> {
        let loads = self.vehicle.static_wheel_loads();
        let nc = self.track.n_modes();
        (0..self.n_wheels())
            .map(|j| {
                let x = self.local_position(j, t);
                let mut shapes = vec![0.0; nc];
                self.track.rail.deflection_shapes(x, &mut shapes);
                ContactSpring {
                    wheel: j,
                    wheel_dof: self.vehicle.wheel_dofs[j],
                    position: x,
                    shapes,
                    stiffness: self.hertz.tangent_at_force(loads[j]),
                }
            })
            .collect()
    }

    /// Linearise about the static equilibrium with the wheels at their
    /// positions at time `t` (contact tangent at the static wheel loads).
    pub fn linearise(&self, t: f64) -> LinearSystem {
        let veh = &self.vehicle;
        let track = &self.track;
        let nv = veh.n_dofs();
        let nt = track.n_dofs();
        let n = nv + nt;
        let mut mass = veh.mass.clone();
        mass.extend(track.mass_diagonal());
        let mut k = Mat::<f64>::zeros(n, n);
        let mut c = Mat::<f64>::zeros(n, n);
        for i in 0..nv {
            for j in 0..nv {
                k[(i, j)] = veh.stiffness[(i, j)];
                c[(i, j)] = veh.damping[(i, j)];
            }
        }
        let zero = vec![0.0; nt];
        let mut unit = vec![0.0; nt];
        let mut col = vec![0.0; nt];
        for j in 0..nt {
            unit[j] = 1.0;
            col.iter_mut().for_each(|v| *v = 0.0);
            track.internal_force(&unit, &zero, &mut col);
            for i in 0..nt {
                k[(nv + i, nv + j)] = col[i];
            }
            col.iter_mut().for_each(|v| *v = 0.0);
            track.internal_force(&zero, &unit, &mut col);
            for i in 0..nt {
                c[(nv + i, nv + j)] = col[i];
            }
            unit[j] = 0.0;
        }
        let nc = track.n_modes();
        let contacts = self.contact_springs(t);
        for c in &contacts {
            // Relative displacement g·x = w_w − Σ s_h W_h: K += k_H g gᵀ.
            let wd = c.wheel_dof;
            let g = |i: usize| -> f64 {
                if i == wd {
                    1.0
                } else if i >= nv && i < nv + nc {
                    -c.shapes[i - nv]
                } else {
                    0.0
                }
            };
            let support: Vec<usize> = std::iter::once(wd).chain(nv..nv + nc).collect();
            for &a in &support {
                for &b in &support {
                    k[(a, b)] += c.stiffness * g(a) * g(b);
                }
            }
        }
        LinearSystem {
            mass,
            damping: c,
            stiffness: k,
            contacts,
        }
    }
}
