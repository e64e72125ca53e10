//! Sleepers over gaps in the step: the unilateral support elements
//! ([`Gap`]) condensed beside the wheel contacts and solved with them in one
//! Newton loop.
//!
//! The step operator `A = M + γΔt C + βΔt² K` is built without the gap
//! elements (their sleepers hang), so it stays constant through the run:
//! nothing is refactored when a gap opens or closes. A gap element's force
//! `q_i` acts on the track as `−q_i ĝ_i` (`ĝ_i`: +1 on the sleeper, −1 on
//! the block below, in the operator's coordinates; the bed basis is
//! orthonormal, so forces and displacements transform alike). With
//! `y_i = A⁻¹ ĝ_i` (once, at set-up) the compressions at t + Δt are linear
//! in the wheel forces `p` and gap forces `q`:
//!
//! ```text
//! δ_j = c_j − Σ_k F_jk p_k + βΔt² Σ_i (s_j·y_i) q_i
//! u_i = ũ_i + βΔt² (y_i·r₀) + βΔt² Σ_k (s_k·y_i) p_k − βΔt² Σ_l (ĝ_i·y_l) q_l
//! ```
//!
//! (`r₀` the track load of the predictor, `ĝ_i·A⁻¹r₀ = y_i·r₀` by the
//! symmetry of A; `s_j` the rail shapes under wheel j). Newton solves
//! `y − c + F H(y) = 0` for all compressions at once, Hertz's law on the
//! wheels and [`Gap::force_tangent`] on the gaps (the rate `u̇` follows `u`
//! as `γ/(βΔt)`), with a backtracking line search: the gap law is only
//! piecewise smooth. The track accelerations then take `−Σ q_i y_i`.
//! Cost per step: O(n_g n_t) for the projections and updates, and the
//! (n_w + n_g)² Newton system.

use super::NewmarkParams;
use crate::error::{Error, Result};
use crate::model::contact::Hertz;
use crate::model::track::{Gap, Track};
use crate::model::wagon::Vehicle;
use crate::numeric::dot;
use crate::solver::modal::{TrackBasis, TrackSolver};

/// Most sleepers over gaps in one track.
pub const MAX_GAPS: usize = 64;

/// The gap elements' part of the step.
pub(crate) struct GapWork {
    pub(super) gaps: Vec<Gap>,
    /// Offset of the bed in the track vector.
    off: usize,
    nc: usize,
    /// `ĝ_i` (bed part, operator coordinates) and `y_i = A⁻¹ ĝ_i` (whole
    /// track vector).
    g: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    /// `ĝ_iᵀ A⁻¹ ĝ_l`, row-major.
    ggt: Vec<f64>,
    /// This step: `y_i·r₀`, predicted compressions and rates, `s_j·y_i`
    /// (row-major, wheel by gap).
    load: Vec<f64>,
    u_pred: Vec<f64>,
    v_pred: Vec<f64>,
    sy: Vec<f64>,
    /// Gap forces at the end of the last step (N).
    pub(super) force: Vec<f64>,
}

impl GapWork {
    /// Set up the gaps of `track` for the step operator `op`; `None` when
    /// the track has none.
    pub(super) fn new(
        track: &Track,
        basis: &TrackBasis,
        op: &mut TrackSolver,
    ) -> Result<Option<Self>> {
        let n = track.gaps.len();
        if n == 0 {
            return Ok(None);
        }
        if n > MAX_GAPS {
            return Err(Error::Capacity {
                what: "sleepers over gaps (track.variation gap_m)".into(),
                requested: n.to_string(),
                limit: MAX_GAPS.to_string(),
                hint: "a longer void is a stretch of hanging sleepers (support = \"none\")".into(),
            });
        }
        let off = track.bed_offset();
        let (g, y) = gap_responses(track, basis, op);
        let g: Vec<Vec<f64>> = g.into_iter().map(|gs| gs[off..].to_vec()).collect();
        let ggt = (0..n * n)
            .map(|k| dot(&g[k / n], &y[k % n][off..]))
            .collect();
        Ok(Some(GapWork {
            gaps: track.gaps.clone(),
            off,
            nc: track.n_modes(),
            g,
            y,
            ggt,
            load: vec![0.0; n],
            u_pred: vec![0.0; n],
            v_pred: vec![0.0; n],
            sy: Vec::new(),
            force: vec![0.0; n],
        }))
    }

    /// `y_i·r₀` of the predictor's track load `r0` (before it is solved).
    #[inline]
    pub(super) fn project_load(&mut self, r0: &[f64]) {
        for (l, y) in self.load.iter_mut().zip(&self.y) {
            *l = dot(y, r0);
        }
    }

    /// The gap compressions and rates of the predictor (`xt`, `vt`:
    /// operator coordinates).
    #[inline]
    pub(super) fn predict(&mut self, xt: &[f64], vt: &[f64]) {
        for i in 0..self.gaps.len() {
            self.u_pred[i] = dot(&self.g[i], &xt[self.off..]);
            self.v_pred[i] = dot(&self.g[i], &vt[self.off..]);
        }
    }

    /// Solve the wheels' compressions (predictor `cvec`, flexibility
    /// `fmat`, rail shapes `shapes`) together with the gaps'; the wheel
    /// forces returned, the gap forces kept in [`GapWork::force`].
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve(
        &mut self,
        h: Hertz,
        prm: &NewmarkParams,
        force_scale: f64,
        tangent_ref: f64,
        cvec: &[f64],
        fmat: &[f64],
        shapes: &[Vec<f64>],
        t: f64,
        veh: &Vehicle,
    ) -> Result<Vec<f64>> {
        let nw = cvec.len();
        let ng = self.gaps.len();
        let n = nw + ng;
        let bdt2 = prm.beta * prm.dt * prm.dt;
        let rate = prm.gamma / (prm.beta * prm.dt);
        self.sy.clear();
        for s in shapes.iter().take(nw) {
            for y in &self.y {
                self.sy.push(dot(s, &y[..self.nc]));
            }
        }
        let mut c = vec![0.0; n];
        let mut f = vec![0.0; n * n];
        c[..nw].copy_from_slice(cvec);
        for j in 0..nw {
            f[j * n..j * n + nw].copy_from_slice(&fmat[j * nw..(j + 1) * nw]);
            for i in 0..ng {
                let v = -bdt2 * self.sy[j * ng + i];
                f[j * n + nw + i] = v;
                f[(nw + i) * n + j] = v;
            }
        }
        for i in 0..ng {
            c[nw + i] = self.u_pred[i] + bdt2 * self.load[i];
            for l in 0..ng {
                f[(nw + i) * n + nw + l] = bdt2 * self.ggt[i * ng + l];
            }
        }
        // du_i = du0_i + rate·u_i along the step.
        let du0: Vec<f64> = (0..ng)
            .map(|i| self.v_pred[i] - rate * self.u_pred[i])
            .collect();
        let laws = |y: &[f64], force: &mut [f64], tang: &mut [f64]| {
            for j in 0..nw {
                force[j] = h.force(y[j]);
                tang[j] = h.tangent(y[j]);
            }
            for (i, g) in self.gaps.iter().enumerate() {
                let u = y[nw + i];
                (force[nw + i], tang[nw + i]) = g.force_tangent(u, du0[i] + rate * u, rate);
            }
        };
        let residual = |y: &[f64], force: &[f64], res: &mut [f64]| {
            for r in 0..n {
                res[r] = y[r] - c[r] + dot(&f[r * n..(r + 1) * n], force);
            }
            res.iter().map(|v| v * v).sum::<f64>()
        };
        let tol = prm.contact_tolerance * force_scale;
        let iterations = prm.max_iterations.max(1) * 2;
        let mut y = c.clone();
        let (mut force, mut tang, mut res) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut trial, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
        laws(&y, &mut force, &mut tang);
        let mut norm = residual(&y, &force, &mut res);
        for it in 0..iterations {
            for r in 0..n {
                for k in 0..n {
                    jac[r * n + k] = f[r * n + k] * tang[k];
                }
                jac[r * n + r] += 1.0;
            }
            let mut rhs = res.clone();
            let mut step = vec![0.0; n];
            super::contact::solve_small(&mut jac, &mut rhs, &mut step, n);
            let mut worst = 0.0f64;
            for r in 0..n {
                let scale = if r < nw {
                    tang[r].max(tangent_ref)
                } else {
                    tang[r].max(self.gaps[r - nw].stiffness)
                };
                let e = step[r].abs() * scale;
                if !e.is_finite() {
                    return Err(unstable(t, r, veh, &self.gaps, step[r]));
                }
                worst = worst.max(e);
            }
            // Backtracking on the squared residual (the laws have kinks).
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                for r in 0..n {
                    trial[r] = y[r] - alpha * step[r];
                }
                laws(&trial, &mut force, &mut tang);
                let next = residual(&trial, &force, &mut res);
                if next <= norm * (1.0 - 1e-4 * alpha) || next == 0.0 {
                    norm = next;
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                // No decrease along the Newton direction: take the full step
                // (the residual is then at round-off or the kink is exact).
                for r in 0..n {
                    trial[r] = y[r] - step[r];
                }
                laws(&trial, &mut force, &mut tang);
                norm = residual(&trial, &force, &mut res);
            }
            y.copy_from_slice(&trial);
            if worst <= tol && (alpha == 1.0 || !accepted) {
                self.force.copy_from_slice(&force[nw..]);
                return Ok(force[..nw].to_vec());
            }
            if it + 1 == iterations {
                let r = (0..n)
                    .max_by(|&a, &b| step[a].abs().total_cmp(&step[b].abs()))
                    .unwrap_or(0);
                return Err(if r < nw {
                    Error::ContactNotConverged {
                        time: t,
                        wheel: r + 1,
                        iterations: it + 1,
                    }
                } else {
                    Error::GapNotConverged {
                        time: t,
                        sleeper: self.gaps[r - nw].sleeper + 1,
                        iterations: it + 1,
                    }
                });
            }
        }
        Err(Error::ContactNotConverged {
            time: t,
            wheel: 1,
            iterations,
        })
    }

    /// Add the gap forces' share `−Σ q_i y_i` to the track accelerations.
    #[inline]
    pub(super) fn apply(&self, a: &mut [f64]) {
        for (q, y) in self.force.iter().zip(&self.y) {
            if *q != 0.0 {
                for (a, y) in a.iter_mut().zip(y) {
                    *a -= q * y;
                }
            }
        }
    }

    /// The gap forces' share of the rail acceleration under wheel `j`:
    /// `−Σ_i q_i s_j·y_i`.
    #[inline]
    pub(super) fn rail_acceleration(&self, j: usize) -> f64 {
        let ng = self.gaps.len();
        -self
            .force
            .iter()
            .zip(&self.sy[j * ng..(j + 1) * ng])
            .map(|(q, s)| q * s)
            .sum::<f64>()
    }
}

/// Each gap element's load vector `ĝ_i` (+1 on the sleeper, −1 on the
/// block below, in `op`'s coordinates) and `y_i = A⁻¹ ĝ_i` by `op`: the
/// step's and the statics' condensation of the gaps.
pub(crate) fn gap_responses(
    track: &Track,
    basis: &TrackBasis,
    op: &mut TrackSolver,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let (nt, off) = (track.n_dofs(), track.bed_offset());
    track
        .gaps
        .iter()
        .map(|gap| {
            let mut phys = vec![0.0; nt];
            phys[off + gap.upper] = 1.0;
            if let Some(l) = gap.lower {
                phys[off + l] = -1.0;
            }
            let gs = op.to_solver(basis, &phys);
            let mut ys = gs.clone();
            op.solve(&mut ys);
            (gs, ys)
        })
        .unzip()
}

fn unstable(t: f64, r: usize, veh: &Vehicle, gaps: &[Gap], value: f64) -> Error {
    let nw = veh.wheel_dofs.len();
    Error::Unstable {
        time: t,
        quantity: if r < nw {
            format!("contact compression of wheel {} (m)", veh.wheel_name(r))
        } else {
            format!(
                "gap element compression under sleeper {} (m)",
                gaps[r - nw].sleeper + 1
            )
        },
        value,
    }
}
