//! Solves `A x = r − U q` for the track, `A = c_m M + c_c C + c_k K`, without
//! ever forming A.
//!
//! Structure: the rail modes are coupled to each other only through the pads,
//! and the pads are the only link between rail and bed. Split
//! `A = A₀ + U P Uᵀ` where `A₀` is the rail's 2×2 blocks per mode plus the
//! banded bed, `P = diag(c_k k_p,i + c_c c_p,i)` and column i of U maps a pad
//! force to the track DOFs (`+sin(k_h x_i)` on W_h, `−1` on sleeper i). Then by
//! Woodbury
//!
//! ```text
//! A⁻¹ (r − U q) = z − A₀⁻¹ U u,   z = A₀⁻¹ r,   u = Cap⁻¹ (Uᵀ z + P⁻¹ q),
//! Cap = P⁻¹ + Uᵀ A₀⁻¹ U   (N_s × N_s, SPD, factored once)
//! ```
//!
//! Per right-hand side the cost is two products with the fixed `N_c × N_s`
//! mode-shape matrix, one `N_s × N_s` triangular pair and O(n) band work;
//! several right-hand sides are done together as matrix products.

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::{Llt, Solve};
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

use super::banded::BandedCholesky;
use super::shapes::ShapeMatrix;
use crate::error::{Error, Result};
use crate::model::track::Track;

/// Coefficients of `A = c_m M + c_c C + c_k K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Combination {
    pub mass: f64,
    pub damping: f64,
    pub stiffness: f64,
}

impl Combination {
    pub const STIFFNESS: Combination = Combination {
        mass: 0.0,
        damping: 0.0,
        stiffness: 1.0,
    };
}

/// Factored track operator.
#[derive(Debug)]
pub struct TrackOperator {
    nc: usize,
    ns: usize,
    nb: usize,
    /// Inverse of each rail mode's 2×2 block: `[a, b, d]` for `[[a, b], [b, d]]`.
    rail_inv: Vec<[f64; 3]>,
    bed: BandedCholesky,
    sleeper_dof: Vec<usize>,
    pad_inv: Vec<f64>,
    cap: Llt<f64>,
    /// Explicit `Cap⁻¹` (small, well conditioned: `Cap ≈ P⁻¹ + …`), for
    /// matrix–matrix application in the time step.
    cap_inv: Mat<f64>,
    shapes: ShapeMatrix,
}

/// Scratch buffers for [`TrackOperator::solve`], sized for `m` columns.
#[derive(Debug)]
pub struct Workspace {
    t: Mat<f64>,
    yw: Mat<f64>,
    fold: Mat<f64>,
    bed: Vec<f64>,
}

impl TrackOperator {
    pub fn new(track: &Track, c: Combination) -> Result<Self> {
        let nc = track.n_modes();
        let ns = track.n_sleepers();
        let nb = track.bed.n_dofs();
        let rail = &track.rail;
        let mut rail_inv = Vec::with_capacity(nc);
        for h in 0..nc {
            let s = rail.mode_stiffness(h);
            let a = c.mass * rail.mass_w + c.stiffness * s.k_ww;
            let b = c.stiffness * s.k_wu;
            let d = c.mass * rail.mass_u + c.stiffness * s.k_uu;
            // a d − b², with the stiffness part k_ww k_uu − k_wu² exact.
            let det = c.mass * c.mass * rail.mass_w * rail.mass_u
                + c.mass * c.stiffness * (rail.mass_w * s.k_uu + rail.mass_u * s.k_ww)
                + c.stiffness * c.stiffness * s.det;
            if !(a > 0.0 && det > 0.0) {
                return Err(Error::Factorisation {
                    matrix: "rail mode block (mass, shear and bending of one mode)".into(),
                    pivot: format!("rail mode {}", h + 1),
                });
            }
            rail_inv.push([d / det, -b / det, a / det]);
        }
        // Banded bed matrix from masses and elements.
        let p = track.bed.layers;
        let band = track.bed.band(
            |m| c.mass * m,
            |e| c.stiffness * e.stiffness + c.damping * e.damping,
        );
        let idx = |i: usize, j: usize| i * (p + 1) + (j + p - i);
        let bed = BandedCholesky::new(nb, p, |i, j| band[idx(i, j)]).map_err(|d| {
            Error::Factorisation {
                matrix: "track bed matrix (sleepers, ballast, subballast, subgrade)".into(),
                pivot: format!("bed DOF {d} (sleeper {}, layer {})", d / p + 1, d % p + 1),
            }
        })?;
        let sleeper_dof: Vec<usize> = (0..ns).map(|i| track.bed.sleeper_dof(i)).collect();
        let mut pad_inv = Vec::with_capacity(ns);
        for i in 0..ns {
            let v = c.stiffness * track.pad_stiffness[i] + c.damping * track.pad_damping[i];
            if v <= 0.0 {
                return Err(Error::Factorisation {
                    matrix: "pad coupling".into(),
                    pivot: format!("pad {}: zero stiffness and damping", i + 1),
                });
            }
            pad_inv.push(1.0 / v);
        }
        let shapes = MatRef::from_column_major_slice(&track.shapes_at_sleepers, nc, ns).to_owned();
        // Cap = P⁻¹ + Sᵀ diag(a_h) S + Eᵀ A_bed⁻¹ E (dense, once).
        let scaled = Mat::from_fn(nc, ns, |h, i| rail_inv[h][0] * shapes[(h, i)]);
        let mut cap = Mat::<f64>::zeros(ns, ns);
        matmul(
            cap.as_mut(),
            Accum::Replace,
            shapes.transpose(),
            scaled.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut col = vec![0.0; nb];
        for i in 0..ns {
            col.iter_mut().for_each(|v| *v = 0.0);
            col[sleeper_dof[i]] = 1.0;
            bed.solve_in_place(&mut col);
            for k in 0..ns {
                cap[(k, i)] += col[sleeper_dof[k]];
            }
            cap[(i, i)] += pad_inv[i];
        }
        let cap = Llt::new(cap.as_ref(), Side::Lower).map_err(|e| Error::Factorisation {
            matrix: "pad coupling (capacitance) matrix".into(),
            pivot: format!("{e:?}"),
        })?;
        let mut cap_inv = Mat::<f64>::identity(ns, ns);
        cap.solve_in_place(cap_inv.as_mut());
        let shapes = ShapeMatrix::new(shapes.as_ref(), &track.sleeper_positions, track.rail.length);
        Ok(TrackOperator {
            nc,
            ns,
            nb,
            rail_inv,
            bed,
            sleeper_dof,
            pad_inv,
            cap,
            cap_inv,
            shapes,
        })
    }

    pub fn workspace(&self, m: usize) -> Workspace {
        Workspace {
            t: Mat::zeros(self.ns, m),
            yw: Mat::zeros(self.nc, m),
            fold: Mat::zeros(self.ns, m),
            bed: vec![0.0; self.nb],
        }
    }

    /// Overwrite each column of `r` (track-sized) with `A⁻¹ (r − U q)`;
    /// `q` (N_s × m) are pad forces moved to the right-hand side, if any.
    pub fn solve(&self, mut r: MatMut<'_, f64>, q: Option<MatRef<'_, f64>>, ws: &mut Workspace) {
        let (nc, ns) = (self.nc, self.ns);
        let m = r.ncols();
        let off = 2 * nc;
        // z = A₀⁻¹ r
        for c in 0..m {
            let col = r
                .rb_mut()
                .col_mut(c)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
            self.apply_rail_inverse(col);
            self.bed.solve_in_place(&mut col[off..]);
        }
        // t = Uᵀ z + P⁻¹ q
        let mut t = ws.t.as_mut().subcols_mut(0, m);
        self.shapes
            .t_mul(r.rb().subrows(0, nc), t.rb_mut(), &mut ws.fold);
        for c in 0..m {
            for i in 0..ns {
                let mut v = t[(i, c)] - r[(off + self.sleeper_dof[i], c)];
                if let Some(q) = q {
                    v += self.pad_inv[i] * q[(i, c)];
                }
                t[(i, c)] = v;
            }
        }
        // u = Cap⁻¹ t
        self.cap.solve_in_place(t.rb_mut());
        // x = z − A₀⁻¹ [S u ; 0 ; −E u]
        let mut yw = ws.yw.as_mut().subcols_mut(0, m);
        self.shapes.mul(t.rb(), yw.rb_mut(), &mut ws.fold);
        for c in 0..m {
            let col = r
                .rb_mut()
                .col_mut(c)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
            for h in 0..nc {
                let y = yw[(h, c)];
                let [a, b, _] = self.rail_inv[h];
                col[h] -= a * y;
                col[nc + h] -= b * y;
            }
            ws.bed.iter_mut().for_each(|v| *v = 0.0);
            for i in 0..ns {
                ws.bed[self.sleeper_dof[i]] = -t[(i, c)];
            }
            self.bed.solve_in_place(&mut ws.bed);
            for (x, y) in col[off..].iter_mut().zip(&ws.bed) {
                *x -= y;
            }
        }
    }

    /// Solve one column given as a slice.
    pub fn solve_vec(&self, r: &mut [f64]) {
        let n = r.len();
        let mut ws = self.workspace(1);
        self.solve(MatMut::from_column_major_slice_mut(r, n, 1), None, &mut ws);
    }

    /// Inverse 2×2 rail blocks `[a, b, d]` per mode.
    pub fn rail_inverse(&self) -> &[[f64; 3]] {
        &self.rail_inv
    }
    /// `1 / (c_k k_p,i + c_c c_p,i)` per pad.
    pub fn pad_inverse(&self) -> &[f64] {
        &self.pad_inv
    }
    /// Mode shapes at the sleepers, `N_c × N_s`.
    pub fn shapes(&self) -> &ShapeMatrix {
        &self.shapes
    }
    /// `out = Cap⁻¹ rhs` by the explicit inverse.
    pub fn capacitance_apply(&self, rhs: MatRef<'_, f64>, out: MatMut<'_, f64>) {
        matmul(
            out,
            Accum::Replace,
            self.cap_inv.as_ref(),
            rhs,
            1.0,
            Par::Seq,
        );
    }
    /// Bed DOF (within the bed block) of each sleeper.
    pub fn sleeper_dofs(&self) -> &[usize] {
        &self.sleeper_dof
    }
    /// Solve the bed block `A_bed x = b` in place.
    pub fn bed_solve(&self, b: &mut [f64]) {
        self.bed.solve_in_place(b);
    }
    /// `z = A₀⁻¹ r` for one track column in place (rail blocks and bed).
    pub fn apply_a0_inverse(&self, col: &mut [f64]) {
        self.apply_rail_inverse(col);
        self.bed.solve_in_place(&mut col[2 * self.nc..]);
    }

    fn apply_rail_inverse(&self, col: &mut [f64]) {
        let nc = self.nc;
        for h in 0..nc {
            let [a, b, d] = self.rail_inv[h];
            let (w, u) = (col[h], col[nc + h]);
            col[h] = a * w + b * u;
            col[nc + h] = b * w + d * u;
        }
    }
}
