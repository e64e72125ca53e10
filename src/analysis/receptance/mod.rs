//! Direct frequency response `H(ω) = (K − ω² M + iω C)⁻¹` of the track alone
//! and of the coupled wagon–track system, exploiting the same structure as
//! the time-domain solver.
//!
//! Track: `A(ω) = A₀(ω) + U P(ω) Uᵀ` with the rail's 2×2 blocks per mode
//! (the rail itself is undamped), the banded bed (complex symmetric, LDLᵀ)
//! and the pads `P = k_p + iω c_p`; Woodbury with the `N_s × N_s` capacitance
//! `P⁻¹ + Sᵀ D S + Eᵀ B⁻¹ E`, where `Sᵀ D S = C diag(Σ_{h→m} D_h) Cᵀ` for
//! uniformly spaced sleepers (the folding of [`crate::solver::shapes`]).
//! Coupled: the Hertz tangent springs add a rank-n_w term, solved by a second
//! Woodbury step on top of the track and the 10×10 vehicle.

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, MatRef, Par};
use num_complex::Complex64 as C64;
use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::linear::LinearSystem;
use crate::model::rail::pinned_pinned_frequency_hz;
use crate::model::system::System;
use crate::model::track::Track;
use crate::solver::shapes::ShapeMatrix;

mod peaks;
mod study;
pub use peaks::{peaks, refine_peak, Peak, PEAK_RESOLUTION};
pub use study::ReceptanceAnalysis;

/// Highest frequency of the default grid (Hz), before the rail's limit.
pub const DEFAULT_F_MAX_HZ: f64 = 5000.0;

/// The default top of the grid (Hz): [`DEFAULT_F_MAX_HZ`], or the highest
/// frequency the truncated modal rail resolves
/// ([`ModalRail::resolved_frequency_hz`](crate::model::rail::ModalRail::resolved_frequency_hz)),
/// whichever is lower. Above it the rail lacks the modes that shape the
/// response.
pub fn default_max_frequency_hz(sys: &System) -> f64 {
    DEFAULT_F_MAX_HZ.min(sys.track.rail.resolved_frequency_hz())
}

/// Complex symmetric banded `A = L D Lᵀ` (no pivoting; the damped bed
/// matrix has a dominant diagonal).
type ComplexBand = crate::numeric::band::SymmetricBand<C64>;

/// The track operator at one frequency.
pub(crate) struct TrackAt<'a> {
    track: &'a Track,
    /// Inverse 2×2 rail blocks `[a, b, d]` (real: the rail is undamped).
    rail: Vec<[f64; 3]>,
    bed: ComplexBand,
    cap: faer::linalg::solvers::PartialPivLu<C64>,
}

impl<'a> TrackAt<'a> {
    fn new(track: &'a Track, shapes: &ShapeMatrix, omega: f64) -> Self {
        let nc = track.n_modes();
        let ns = track.n_sleepers();
        let r = &track.rail;
        let w2 = omega * omega;
        let rail: Vec<[f64; 3]> = (0..nc)
            .map(|h| {
                let s = r.mode_stiffness(h);
                let a = s.k_ww - w2 * r.mass_w;
                let d = s.k_uu - w2 * r.mass_u;
                let det = w2 * w2 * r.mass_w * r.mass_u
                    - w2 * (r.mass_w * s.k_uu + r.mass_u * s.k_ww)
                    + s.det;
                [d / det, -s.k_wu / det, a / det]
            })
            .collect();
        let bed_m = &track.bed;
        let p = bed_m.layers;
        let nb = bed_m.n_dofs();
        let band = bed_m.band(
            |m| C64::new(-w2 * m, 0.0),
            |e| C64::new(e.stiffness, omega * e.damping),
        );
        let idx = |i: usize, j: usize| i * (p + 1) + (j + p - i);
        let bed = ComplexBand::new(nb, p, C64::new(1.0, 0.0), |i, j| band[idx(i, j)]);
        let pad_inv: Vec<C64> = (0..ns)
            .map(|i| {
                C64::new(1.0, 0.0) / C64::new(track.pad_stiffness[i], omega * track.pad_damping[i])
            })
            .collect();
        // Rail part of the capacitance, real.
        let rail_part: Mat<f64> = match shapes {
            ShapeMatrix::Folded { index, sign, c, .. } => {
                let mut dfold = vec![0.0; ns];
                for h in 0..nc {
                    if sign[h] != 0.0 {
                        dfold[index[h]] += rail[h][0];
                    }
                }
                let scaled = Mat::from_fn(ns, ns, |i, m| c[(i, m)] * dfold[m]);
                let mut out = Mat::zeros(ns, ns);
                matmul(
                    out.as_mut(),
                    Accum::Replace,
                    scaled.as_ref(),
                    c.transpose(),
                    1.0,
                    Par::Seq,
                );
                out
            }
            ShapeMatrix::Dense(s) => {
                let scaled = Mat::from_fn(nc, ns, |h, i| rail[h][0] * s[(h, i)]);
                let mut out = Mat::zeros(ns, ns);
                matmul(
                    out.as_mut(),
                    Accum::Replace,
                    s.transpose(),
                    scaled.as_ref(),
                    1.0,
                    Par::Seq,
                );
                out
            }
        };
        let mut cap = Mat::<C64>::from_fn(ns, ns, |i, j| C64::new(rail_part[(i, j)], 0.0));
        let mut col = vec![C64::new(0.0, 0.0); nb];
        for i in 0..ns {
            col.iter_mut().for_each(|v| *v = C64::new(0.0, 0.0));
            col[bed_m.sleeper_dof(i)] = C64::new(1.0, 0.0);
            bed.solve(&mut col);
            for k in 0..ns {
                cap[(k, i)] += col[bed_m.sleeper_dof(k)];
            }
            cap[(i, i)] += pad_inv[i];
        }
        TrackAt {
            track,
            rail,
            bed,
            cap: cap.partial_piv_lu(),
        }
    }

    /// Track response to a force vector acting on the rail modes only
    /// (`rail_force[h]`, N), as a complex track vector.
    fn solve_rail_load(&self, rail_force: &[f64]) -> Vec<C64> {
        let t = self.track;
        let nc = t.n_modes();
        let ns = t.n_sleepers();
        let off = t.bed_offset();
        let mut x = vec![C64::new(0.0, 0.0); t.n_dofs()];
        for h in 0..nc {
            x[h] = C64::new(self.rail[h][0] * rail_force[h], 0.0);
            x[nc + h] = C64::new(self.rail[h][1] * rail_force[h], 0.0);
        }
        // t = Sᵀ z_W − z_s (z_s = 0: no bed load).
        let mut u = Mat::<C64>::zeros(ns, 1);
        for i in 0..ns {
            let s = t.shapes_at(i);
            let mut acc = C64::new(0.0, 0.0);
            for h in 0..nc {
                acc += x[h] * s[h];
            }
            u[(i, 0)] = acc;
        }
        self.cap.solve_in_place(u.as_mut());
        // x −= A₀⁻¹ [S u ; 0 ; −E u]
        for h in 0..nc {
            let mut su = C64::new(0.0, 0.0);
            for i in 0..ns {
                su += u[(i, 0)] * t.shapes_at(i)[h];
            }
            x[h] -= su * self.rail[h][0];
            x[nc + h] -= su * self.rail[h][1];
        }
        let mut b = vec![C64::new(0.0, 0.0); t.bed.n_dofs()];
        for i in 0..ns {
            b[t.bed.sleeper_dof(i)] = u[(i, 0)];
        }
        self.bed.solve(&mut b);
        for (xi, bi) in x[off..].iter_mut().zip(&b) {
            *xi += bi;
        }
        x
    }
}

/// Highest frequency a receptance is computed at (Hz).
pub const MAX_FREQUENCY_HZ: f64 = 1e6;

/// Log-spaced frequency grid (Hz).
pub fn log_grid(f_min: f64, f_max: f64, n: usize) -> Vec<f64> {
    let (a, b) = (f_min.ln(), f_max.ln());
    (0..n)
        .map(|k| (a + (b - a) * k as f64 / (n - 1).max(1) as f64).exp())
        .collect()
}

/// A response of the track alone to a unit vertical force on the rail.
#[derive(Debug, Clone, Serialize)]
pub struct TrackPoint {
    /// Name of the point (`above sleeper`, `midspan`, `sleeper`).
    pub name: String,
    /// Rail position of the force (m).
    pub force_at: f64,
    /// Rail position of the response (m), or a sleeper (0-based).
    pub response: Response,
}

#[derive(Debug, Clone, Copy, Serialize)]
/// Which response the receptance is read at.
pub enum Response {
    /// Rail deflection at this position along the track (m).
    Rail(f64),
    /// Sleeper of this index (0-based).
    Sleeper(usize),
}

/// Receptances (m/N) of the track alone at `freqs` (Hz): one vector per point.
pub fn track_receptance(track: &Track, points: &[TrackPoint], freqs: &[f64]) -> Vec<Vec<C64>> {
    let nc = track.n_modes();
    let shapes = ShapeMatrix::new(
        MatRef::from_column_major_slice(&track.shapes_at_sleepers, nc, track.n_sleepers()),
        &track.sleeper_positions,
        track.rail.length,
    );
    let per_freq: Vec<Vec<C64>> = freqs
        .par_iter()
        .map(|&f| {
            let op = TrackAt::new(track, &shapes, 2.0 * std::f64::consts::PI * f);
            let mut sh = vec![0.0; nc];
            points
                .iter()
                .map(|p| {
                    track.rail.deflection_shapes(p.force_at, &mut sh);
                    let x = op.solve_rail_load(&sh);
                    match p.response {
                        Response::Rail(xr) => {
                            let s = track.rail.shapes_at(xr);
                            (0..nc).map(|h| x[h] * s[h]).sum()
                        }
                        Response::Sleeper(i) => x[track.sleeper_index(i)],
                    }
                })
                .collect()
        })
        .collect();
    (0..points.len())
        .map(|k| per_freq.iter().map(|v| v[k]).collect())
        .collect()
}

/// Transfer receptances (m/N) of the track alone for a unit vertical force
/// on the rail at `force_at` (m) to the rail at each of `responses` (m), at
/// `freqs` (Hz): one vector over the frequencies per response.
pub fn track_transfer(
    track: &Track,
    force_at: f64,
    responses: &[f64],
    freqs: &[f64],
) -> Vec<Vec<C64>> {
    let nc = track.n_modes();
    let shapes = sleeper_shapes(track);
    let at_responses: Vec<Vec<f64>> = responses.iter().map(|&x| track.rail.shapes_at(x)).collect();
    let load = track.rail.shapes_at(force_at);
    let per_freq: Vec<Vec<C64>> = freqs
        .par_iter()
        .map(|&f| {
            let op = TrackAt::new(track, &shapes, 2.0 * std::f64::consts::PI * f);
            let x = op.solve_rail_load(&load);
            at_responses
                .iter()
                .map(|s| (0..nc).map(|h| x[h] * s[h]).sum())
                .collect()
        })
        .collect();
    (0..responses.len())
        .map(|k| per_freq.iter().map(|v| v[k]).collect())
        .collect()
}

/// The coupled wagon–track system at one frequency, in the form the wheel
/// receptance and the roughness response both need (the Hertz springs as a
/// rank-n_w term on the uncoupled vehicle and track `A₀`): the uncoupled
/// responses `A₀⁻¹ g_b` to each contact's relative-displacement vector
/// `g_b = e_{w_b} − s_b` and the contact capacitance
/// `K_c⁻¹ + Gᵀ A₀⁻¹ G` (n_w × n_w), factored.
pub(crate) struct CoupledAt<'a> {
    contacts: &'a [crate::model::linear::ContactSpring],
    nc: usize,
    vehicle: faer::linalg::solvers::PartialPivLu<C64>,
    nv: usize,
    /// `A₀⁻¹ g_b`: vehicle part and track part.
    cols_v: Vec<Vec<C64>>,
    cols_t: Vec<Vec<C64>>,
    cap: faer::linalg::solvers::PartialPivLu<C64>,
}

impl<'a> CoupledAt<'a> {
    pub(crate) fn new(
        sys: &System,
        contacts: &'a [crate::model::linear::ContactSpring],
        op: &TrackAt<'_>,
        omega: f64,
    ) -> Self {
        let veh = &sys.vehicle;
        let nv = veh.n_dofs();
        let nc = sys.track.n_modes();
        let av = Mat::<C64>::from_fn(nv, nv, |i, j| {
            let m = if i == j { veh.mass[i] } else { 0.0 };
            C64::new(
                veh.stiffness[(i, j)] - omega * omega * m,
                omega * veh.damping[(i, j)],
            )
        });
        let vehicle = av.partial_piv_lu();
        let mut at = CoupledAt {
            contacts,
            nc,
            vehicle,
            nv,
            cols_v: Vec::with_capacity(contacts.len()),
            cols_t: Vec::with_capacity(contacts.len()),
            cap: Mat::<C64>::identity(1, 1).partial_piv_lu(),
        };
        for c in contacts {
            let mut e = vec![C64::new(0.0, 0.0); nv];
            e[c.wheel_dof] = C64::new(1.0, 0.0);
            let v = at.vsolve(&e);
            at.cols_v.push(v);
            let neg: Vec<f64> = c.shapes.iter().map(|s| -s).collect();
            at.cols_t.push(op.solve_rail_load(&neg));
        }
        let nw = contacts.len();
        let cap = Mat::<C64>::from_fn(nw, nw, |a, b| {
            let g = at.gdot(a, &at.cols_v[b], &at.cols_t[b]);
            if a == b {
                g + C64::new(1.0 / contacts[a].stiffness, 0.0)
            } else {
                g
            }
        });
        at.cap = cap.partial_piv_lu();
        at
    }

    fn vsolve(&self, rhs: &[C64]) -> Vec<C64> {
        let mut m = Mat::<C64>::from_fn(self.nv, 1, |i, _| rhs[i]);
        self.vehicle.solve_in_place(m.as_mut());
        (0..self.nv).map(|i| m[(i, 0)]).collect()
    }

    /// `g_aᵀ x`: wheel a's displacement minus the rail's under it.
    fn gdot(&self, a: usize, xv: &[C64], xt: &[C64]) -> C64 {
        let c = &self.contacts[a];
        xv[c.wheel_dof] - self.rail_under(a, xt)
    }

    /// The rail deflection under wheel a of the track part `xt`.
    fn rail_under(&self, a: usize, xt: &[C64]) -> C64 {
        let s = &self.contacts[a].shapes;
        (0..self.nc).map(|h| xt[h] * s[h]).sum()
    }

    fn cap_solve(&self, rhs: &[C64]) -> Vec<C64> {
        let nw = rhs.len();
        let mut m = Mat::<C64>::from_fn(nw, 1, |i, _| rhs[i]);
        self.cap.solve_in_place(m.as_mut());
        (0..nw).map(|i| m[(i, 0)]).collect()
    }

    /// Wheel and rail displacement under wheel `j` for a unit vertical
    /// force on wheel `wheel`: `z = A₀⁻¹ f`, `y = cap⁻¹ Gᵀ z`,
    /// `x = z − A₀⁻¹ G y`.
    fn wheel_force_response(&self, wheel: usize, j: usize, track_dofs: usize) -> (C64, C64) {
        let mut fv = vec![C64::new(0.0, 0.0); self.nv];
        fv[self.contacts[wheel].wheel_dof] = C64::new(1.0, 0.0);
        let zv = self.vsolve(&fv);
        let zt = vec![C64::new(0.0, 0.0); track_dofs];
        let rhs: Vec<C64> = (0..self.contacts.len())
            .map(|a| self.gdot(a, &zv, &zt))
            .collect();
        let y = self.cap_solve(&rhs);
        let wd = self.contacts[j].wheel_dof;
        let mut wheel_x = zv[wd];
        let mut rail_x = C64::new(0.0, 0.0);
        for (b, yb) in y.iter().enumerate() {
            wheel_x -= self.cols_v[b][wd] * yb;
            rail_x -= self.rail_under(j, &self.cols_t[b]) * yb;
        }
        (wheel_x, rail_x)
    }

    /// The response to a prescribed irregularity `r_b` under each wheel
    /// (m, complex amplitudes): contact forces `P = −cap⁻¹ r` (N, from
    /// `P = K_c (Gᵀx − r)` and `A₀ x = −G P`), and per wheel the wheel and
    /// rail displacements `x = −A₀⁻¹ G P` (m).
    pub(crate) fn irregularity_response(&self, r: &[C64]) -> IrregularityResponse {
        let minus: Vec<C64> = r.iter().map(|v| -v).collect();
        let p = self.cap_solve(&minus);
        let nw = self.contacts.len();
        let mut wheel = vec![C64::new(0.0, 0.0); nw];
        let mut rail = vec![C64::new(0.0, 0.0); nw];
        for j in 0..nw {
            let wd = self.contacts[j].wheel_dof;
            for (b, pb) in p.iter().enumerate() {
                wheel[j] -= self.cols_v[b][wd] * pb;
                rail[j] -= self.rail_under(j, &self.cols_t[b]) * pb;
            }
        }
        IrregularityResponse {
            force: p,
            wheel,
            rail,
        }
    }
}

/// Complex amplitudes of the response to an irregularity (per wheel).
#[derive(Debug, Clone)]
pub(crate) struct IrregularityResponse {
    /// Contact force (N, compression positive).
    pub force: Vec<C64>,
    /// Wheel displacement (m, downward).
    pub wheel: Vec<C64>,
    /// Rail displacement under the wheel (m, downward).
    pub rail: Vec<C64>,
}

/// The track operator at angular frequency `omega` (rad/s), for the
/// roughness prediction.
pub(crate) fn track_at<'a>(track: &'a Track, shapes: &ShapeMatrix, omega: f64) -> TrackAt<'a> {
    TrackAt::new(track, shapes, omega)
}

/// The mode shapes at the sleepers of `track`, folded where they alias.
pub(crate) fn sleeper_shapes(track: &Track) -> ShapeMatrix {
    ShapeMatrix::new(
        MatRef::from_column_major_slice(
            &track.shapes_at_sleepers,
            track.n_modes(),
            track.n_sleepers(),
        ),
        &track.sleeper_positions,
        track.rail.length,
    )
}

/// Receptances of the coupled system for a unit vertical force on wheel
/// `wheel` (0-based): (wheel displacement, rail displacement under that
/// wheel), m/N, at `freqs` (Hz).
pub fn coupled_receptance(
    sys: &System,
    lin: &LinearSystem,
    wheel: usize,
    freqs: &[f64],
) -> (Vec<C64>, Vec<C64>) {
    let track = &sys.track;
    let shapes = sleeper_shapes(track);
    let res: Vec<(C64, C64)> = freqs
        .par_iter()
        .map(|&f| {
            let omega = 2.0 * std::f64::consts::PI * f;
            let op = TrackAt::new(track, &shapes, omega);
            CoupledAt::new(sys, &lin.contacts, &op, omega).wheel_force_response(
                wheel,
                wheel,
                track.n_dofs(),
            )
        })
        .collect();
    (
        res.iter().map(|r| r.0).collect(),
        res.iter().map(|r| r.1).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complex_band_solves_a_complex_symmetric_system() {
        let n = 12;
        let a = |i: usize, j: usize| -> C64 {
            match i.abs_diff(j) {
                0 => C64::new(4.0, 0.5 * i as f64),
                1 => C64::new(-1.0, 0.1),
                _ => C64::new(0.0, 0.0),
            }
        };
        let band = ComplexBand::new(n, 1, C64::new(1.0, 0.0), a);
        let b: Vec<C64> = (0..n).map(|i| C64::new(i as f64, 1.0)).collect();
        let mut x = b.clone();
        band.solve(&mut x);
        for i in 0..n {
            let ax: C64 = (0..n).map(|j| a(i, j) * x[j]).sum();
            assert!((ax - b[i]).norm() < 1e-12);
        }
    }
}
