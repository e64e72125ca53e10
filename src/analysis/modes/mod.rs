//! Eigenanalysis of the linearised coupled system: natural frequencies,
//! damping ratios, mode shapes, energy shares by group and labels.
//!
//! Undamped: `K φ = ω² M φ` with M diagonal, reduced to the symmetric
//! `M^{-1/2} K M^{-1/2} y = ω² y` (faer `self_adjoint_eigen`), `φ = M^{-1/2} y`
//! (M-orthonormal: `ΦᵀMΦ = I`, `ΦᵀKΦ = diag(ω²)`).
//! Damped: the first-order form `ẋ = A x`, `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`
//! (faer non-symmetric eigen): frequency `|λ|/2π`, damping ratio `−Re λ/|λ|`.

mod eigen;
mod energy;
mod label;
pub mod lowest;
pub mod tracking;

pub use eigen::{damped_roots, undamped_modes, DampedRoot, UndampedModes};
pub use energy::{dof_groups, sleeper_node_ratio, strain_energies, KINETIC_GROUPS, STRAIN_GROUPS};
pub use label::{
    classify, contact_band, describe, label, named_modes, per_vehicle, train_classes, ModeFamily,
    ModeInfo, ModeKind, NamedMode, NAMED, PINNED_PINNED,
};

use std::time::Instant;

use crate::error::{Error, Result};
use crate::model::system::System;

/// Everything `modes` computes for one system.
#[derive(Debug, Clone)]
pub struct ModalAnalysis {
    /// The undamped modes, ascending in frequency.
    pub modes: UndampedModes,
    /// Labelled undamped modes up to `max_frequency_hz`.
    pub info: Vec<ModeInfo>,
    /// State-space roots up to `max_frequency_hz`, with their kinds.
    pub damped: Option<Vec<(DampedRoot, ModeKind)>>,
    /// Highest frequency computed (Hz).
    pub max_frequency_hz: f64,
    /// Tangent stiffness of each wheel's contact spring (N/m).
    pub contact_tangent_stiffness_n_per_m: Vec<f64>,
    /// Number of degrees of freedom of the linearised system.
    pub dof_count: usize,
    /// The diagonal mass matrix (kg, kg m²) the shapes are orthonormal in.
    pub mass: Vec<f64>,
    /// Wall times (s): undamped (linearisation, eigen, labels) and damped.
    pub undamped_time_s: f64,
    /// Wall time of the damped (complex) eigen-solve (s), where one ran.
    pub damped_time_s: Option<f64>,
}

impl ModalAnalysis {
    /// Linearise `sys` about its static equilibrium (wheels at t = 0), solve
    /// the undamped eigenproblem and, if `damped`, the state-space one; label
    /// the modes up to `max_hz`.
    pub fn compute(sys: &System, max_hz: f64, damped: bool) -> Result<Self> {
        if !(max_hz.is_finite() && max_hz > 0.0) {
            return Err(Error::invalid(
                "--max-frequency-hz",
                max_hz,
                "must be a positive finite frequency",
            ));
        }
        let t0 = Instant::now();
        let settled = crate::analysis::settled::about_statics(sys)?;
        let sys = &*settled;
        let lin = sys.linearise(0.0);
        let modes = undamped_modes(&lin)?;
        let info = describe(sys, &lin, &modes, max_hz);
        if info.is_empty() {
            return Err(Error::invalid(
                "--max-frequency-hz",
                max_hz,
                format!(
                    "no mode lies below it (the lowest is at {:.3} Hz)",
                    modes.frequency_hz(0)
                ),
            ));
        }
        let undamped_time = t0.elapsed().as_secs_f64();
        let (damped_roots_out, damped_time) = if damped {
            let t1 = Instant::now();
            let r = damped_roots(sys, &lin, true)?;
            let kinds = r
                .into_iter()
                .filter(|r| r.frequency_hz <= max_hz)
                .map(|r| {
                    let k = if r.overdamped {
                        ModeKind::Overdamped
                    } else {
                        classify(&r.kinetic, &[0.0; STRAIN_GROUPS.len()], 1.0)
                    };
                    (r, k)
                })
                .collect();
            (Some(kinds), Some(t1.elapsed().as_secs_f64()))
        } else {
            (None, None)
        };
        Ok(ModalAnalysis {
            contact_tangent_stiffness_n_per_m: lin.contacts.iter().map(|c| c.stiffness).collect(),
            dof_count: lin.n_dofs(),
            mass: lin.mass.clone(),
            modes,
            info,
            damped: damped_roots_out,
            max_frequency_hz: max_hz,
            undamped_time_s: undamped_time,
            damped_time_s: damped_time,
        })
    }

    /// The described modes with their shapes, for tracking across a sweep.
    pub fn mode_set(&self, sys: &System) -> tracking::ModeSet {
        tracking::ModeSet::new(sys, &self.mass, &self.modes.shapes, &self.info)
    }

    /// The named modes with their frequencies and modal damping.
    pub fn named(&self) -> Vec<NamedMode> {
        named_modes(&self.info)
            .into_iter()
            .map(|m| NamedMode {
                label: m.label.clone(),
                mode: m.mode,
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
            })
            .collect()
    }
}
