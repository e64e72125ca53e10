//! The undamped and the state-space eigenproblems.

use faer::{Mat, Side};
use num_complex::Complex64;
use serde::Serialize;

use super::energy::{dof_groups, shares, KINETIC_GROUPS};
use crate::error::{Error, Result};
use crate::model::linear::LinearSystem;
use crate::model::system::System;

/// Undamped modes, ascending.
#[derive(Debug, Clone)]
pub struct UndampedModes {
    /// ω² (rad²/s²).
    pub omega2: Vec<f64>,
    /// M-orthonormal shapes, one column per mode.
    pub shapes: Mat<f64>,
}

impl UndampedModes {
    /// Natural frequency of mode `i` (Hz), `ω_i / 2π`.
    pub fn frequency_hz(&self, i: usize) -> f64 {
        self.omega2[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
    }
}

/// All undamped modes of the linear system.
///
/// Solved with faer's `self_adjoint_eigen` on `M^{-1/2} K M^{-1/2}` divided by
/// its largest entry (the eigenvalues are scaled back). The normalisation is
/// needed: faer 0.24.4 is not scale-invariant here: on the unnormalised
/// matrix (entries up to 1e11: rail rotation DOFs have small masses and large
/// stiffness) its eigenvectors of the 1110-DOF Example 2 model have residuals
/// `‖Ay − λy‖/λ` up to 0.84, on the normalised one 1.5e-8 (nalgebra's
/// `SymmetricEigen` agrees, 4× slower). The test
/// `mode_shapes_are_mass_orthonormal_and_diagonalise_stiffness` guards it.
pub fn undamped_modes(lin: &LinearSystem) -> Result<UndampedModes> {
    let n = lin.n_dofs();
    let s: Vec<f64> = lin.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let mut scale = 0.0f64;
    for j in 0..n {
        for i in j..n {
            scale = scale.max((s[i] * lin.stiffness[(i, j)] * s[j]).abs());
        }
    }
    let scale = if scale > 0.0 { scale } else { 1.0 };
    let a = Mat::from_fn(n, n, |i, j| s[i] * lin.stiffness[(i, j)] * s[j] / scale);
    let evd = crate::numeric::sequential(|| a.self_adjoint_eigen(Side::Lower))
        .map_err(|e| Error::Eigen(format!("symmetric eigensolver: {e:?}")))?;
    let omega2: Vec<f64> = (0..n).map(|i| evd.S()[i] * scale).collect();
    let u = evd.U();
    let shapes = Mat::from_fn(n, n, |i, j| s[i] * u[(i, j)]);
    Ok(UndampedModes { omega2, shapes })
}

/// A root of the damped system.
#[derive(Debug, Clone, Serialize)]
pub struct DampedRoot {
    /// |λ|/2π (Hz); for an overdamped (real) root, |λ|/2π as well.
    pub frequency_hz: f64,
    /// −Re λ / |λ| (1 for a real root).
    pub damping_ratio: f64,
    /// Damped frequency Im λ / 2π (Hz).
    pub damped_frequency_hz: f64,
    /// True for a real (non-oscillating) root.
    pub overdamped: bool,
    /// Kinetic-energy shares of the displacement part (|φ_i|² m_i), by group.
    pub kinetic: Vec<f64>,
}

/// Damped roots from the state-space eigenproblem: conjugate pairs once
/// (Im λ > 0), real roots as overdamped; sorted by frequency.
pub fn damped_roots(
    sys: &System,
    lin: &LinearSystem,
    with_shapes: bool,
) -> Result<Vec<DampedRoot>> {
    // Balanced first-order form in y = [M^{1/2} x ; M^{1/2} v / σ]:
    // A = [[0, σ I], [−K̃/σ, −C̃]], K̃ = M^{-1/2} K M^{-1/2}, C̃ likewise,
    // σ = sqrt(max K̃_ii) so both block rows have comparable norms
    // (eigenvalues unchanged; displacement part of a vector = M^{-1/2} y₁).
    let n = lin.n_dofs();
    let sm: Vec<f64> = lin.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let sigma = (0..n)
        .map(|i| lin.stiffness[(i, i)] * sm[i] * sm[i])
        .fold(1.0, f64::max)
        .sqrt();
    let a = Mat::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            if j == n + i {
                sigma
            } else {
                0.0
            }
        } else {
            let r = i - n;
            if j < n {
                -sm[r] * lin.stiffness[(r, j)] * sm[j] / sigma
            } else {
                -sm[r] * lin.damping[(r, j - n)] * sm[j - n]
            }
        }
    });
    let groups = dof_groups(sys);
    let mut roots = Vec::new();
    let tol = 1e-9;
    let push = |lam: Complex64, shape: Option<Vec<f64>>, roots: &mut Vec<DampedRoot>| {
        let mag = lam.norm();
        if mag == 0.0 {
            return;
        }
        let overdamped = lam.im.abs() <= tol * mag;
        if !overdamped && lam.im < 0.0 {
            return;
        }
        let kinetic = shape
            .map(|p| shares(&groups, KINETIC_GROUPS.len(), |i| lin.mass[i] * p[i]))
            .unwrap_or_default();
        roots.push(DampedRoot {
            frequency_hz: mag / (2.0 * std::f64::consts::PI),
            damping_ratio: -lam.re / mag,
            damped_frequency_hz: lam.im.abs() / (2.0 * std::f64::consts::PI),
            overdamped,
            kinetic,
        });
    };
    if with_shapes {
        let evd = crate::numeric::sequential(|| a.eigen())
            .map_err(|e| Error::Eigen(format!("state-space eigensolver: {e:?}")))?;
        let s = evd.S();
        let u = evd.U();
        for k in 0..2 * n {
            let lam: Complex64 = s[k];
            // Displacement part: x_i = y_i / sqrt(m_i), so m_i |x_i|² = |y_i|².
            let p: Vec<f64> = (0..n).map(|i| u[(i, k)].norm_sqr() / lin.mass[i]).collect();
            push(lam, Some(p), &mut roots);
        }
    } else {
        for lam in a
            .eigenvalues()
            .map_err(|e| Error::Eigen(format!("state-space eigenvalues: {e:?}")))?
        {
            push(lam, None, &mut roots);
        }
    }
    roots.sort_by(|x, y| x.frequency_hz.total_cmp(&y.frequency_hz));
    Ok(roots)
}
