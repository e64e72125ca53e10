//! Products with the matrix of rail mode shapes at the sleepers,
//! `S[h, i] = sin(k_h x_i)` (N_c × N_s).
//!
//! For sleepers at `x_i = (i + ½) d` on a span `L = N_s d` (the layout the
//! scenario builder produces) the sines alias exactly:
//! `sin((h + 2N_s)π(i+½)/N_s) = −sin(hπ(i+½)/N_s)` and
//! `sin((2N_s − h)π(i+½)/N_s) = sin(hπ(i+½)/N_s)`, so every mode equals ± one
//! of the first N_s modes at the sleepers (modes h ≡ 0 mod 2N_s vanish
//! there). Hence `S = Fᵀ Cᵀ` with `F` a signed fold (N_c → N_s) and
//! `C[i, m] = sin((m+1)π(i+½)/N_s)` (the DST-III matrix, N_s × N_s): a
//! product with S costs `N_s²` instead of `N_c N_s`. Any other layout uses the
//! dense matrix.

use faer::linalg::matmul::matmul;
use faer::reborrow::ReborrowMut;
use faer::{Accum, Mat, MatMut, MatRef, Par};

use super::modal::{fold_into, unfold_from};

/// The mode-shape matrix at the sleepers, folded when the layout allows.
#[derive(Debug, Clone)]
pub enum ShapeMatrix {
    /// Folded onto the DST classes: `nc` classes, one row per class and sleeper.
    Folded {
        /// Number of classes.
        nc: usize,
        /// Fold index (0..N_s) and sign (±1, or 0) of each mode.
        index: Vec<usize>,
        /// Sign of each mode.
        sign: Vec<f64>,
        /// `C[i, m] = sin((m+1)π(i+½)/N_s)`.
        c: Mat<f64>,
    },
    /// Dense `N_s × N_modes`.
    Dense(Mat<f64>),
}

impl ShapeMatrix {
    /// Build from the dense matrix and the sleeper layout.
    pub fn new(dense: MatRef<'_, f64>, positions: &[f64], length: f64) -> Self {
        let (nc, ns) = (dense.nrows(), dense.ncols());
        let d = length / ns as f64;
        let uniform = positions.len() == ns
            && positions
                .iter()
                .enumerate()
                .all(|(i, &x)| (x - (i as f64 + 0.5) * d).abs() <= 1e-12 * length);
        if !uniform {
            return ShapeMatrix::Dense(dense.to_owned());
        }
        let (index, sign) = super::modal::alias(nc, ns);
        let c = Mat::from_fn(ns, ns, |i, m| {
            ((m + 1) as f64 * std::f64::consts::PI * (i as f64 + 0.5) / ns as f64).sin()
        });
        ShapeMatrix::Folded { nc, index, sign, c }
    }

    /// Whether the matrix is folded.
    pub fn is_folded(&self) -> bool {
        matches!(self, ShapeMatrix::Folded { .. })
    }

    /// `out = Sᵀ z` for `z` (N_c × m); `scratch` must be N_s × m.
    pub fn t_mul(&self, z: MatRef<'_, f64>, out: MatMut<'_, f64>, scratch: &mut Mat<f64>) {
        match self {
            ShapeMatrix::Dense(s) => matmul(out, Accum::Replace, s.transpose(), z, 1.0, Par::Seq),
            ShapeMatrix::Folded { nc, c, .. } => {
                let m = z.ncols();
                let ns = c.nrows();
                for col in 0..m {
                    let dst = scratch
                        .as_mut()
                        .col_mut(col)
                        .try_as_col_major_mut()
                        .unwrap()
                        .as_slice_mut();
                    dst.iter_mut().for_each(|v| *v = 0.0);
                    let src = &z.col(col).try_as_col_major().unwrap().as_slice()[..*nc];
                    fold_into(src, dst, ns);
                }
                matmul(
                    out,
                    Accum::Replace,
                    c.as_ref(),
                    scratch.as_ref().subcols(0, m),
                    1.0,
                    Par::Seq,
                );
            }
        }
    }

    /// `out = S u` for `u` (N_s × m); `scratch` must be N_s × m.
    pub fn mul(&self, u: MatRef<'_, f64>, mut out: MatMut<'_, f64>, scratch: &mut Mat<f64>) {
        match self {
            ShapeMatrix::Dense(s) => matmul(out, Accum::Replace, s.as_ref(), u, 1.0, Par::Seq),
            ShapeMatrix::Folded { nc, c, .. } => {
                let m = u.ncols();
                let ns = c.nrows();
                matmul(
                    scratch.as_mut().subcols_mut(0, m),
                    Accum::Replace,
                    c.transpose(),
                    u,
                    1.0,
                    Par::Seq,
                );
                for col in 0..m {
                    let src = scratch
                        .as_ref()
                        .col(col)
                        .try_as_col_major()
                        .unwrap()
                        .as_slice();
                    let dst = &mut out
                        .rb_mut()
                        .col_mut(col)
                        .try_as_col_major_mut()
                        .unwrap()
                        .as_slice_mut()[..*nc];
                    unfold_from(&src[..ns], dst, ns);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(nc: usize, pos: &[f64], l: f64) -> Mat<f64> {
        Mat::from_fn(nc, pos.len(), |h, i| {
            ((h + 1) as f64 * std::f64::consts::PI * pos[i] / l).sin()
        })
    }

    #[test]
    fn folded_products_equal_dense_ones() {
        let ns = 37;
        let d = 0.6;
        let l = ns as f64 * d;
        let pos: Vec<f64> = (0..ns).map(|i| (i as f64 + 0.5) * d).collect();
        for nc in [20, 37, 74, 150, 301] {
            let s = dense(nc, &pos, l);
            let f = ShapeMatrix::new(s.as_ref(), &pos, l);
            assert!(f.is_folded());
            let z = Mat::from_fn(nc, 3, |h, c| ((h * 7 + c * 3) as f64).sin());
            let u = Mat::from_fn(ns, 3, |i, c| ((i * 5 + c) as f64).cos());
            let mut scratch = Mat::zeros(ns, 3);
            let mut a = Mat::zeros(ns, 3);
            f.t_mul(z.as_ref(), a.as_mut(), &mut scratch);
            let b = s.transpose() * &z;
            let mut y = Mat::zeros(nc, 3);
            f.mul(u.as_ref(), y.as_mut(), &mut scratch);
            let y2 = &s * &u;
            for i in 0..ns {
                for c in 0..3 {
                    assert!((a[(i, c)] - b[(i, c)]).abs() < 1e-10, "nc={nc}");
                }
            }
            for h in 0..nc {
                for c in 0..3 {
                    assert!((y[(h, c)] - y2[(h, c)]).abs() < 1e-10, "nc={nc} h={h}");
                }
            }
        }
    }

    #[test]
    fn irregular_layout_stays_dense() {
        let pos = [0.3, 1.0, 1.9];
        let s = dense(10, &pos, 3.0);
        assert!(!ShapeMatrix::new(s.as_ref(), &pos, 3.0).is_folded());
    }
}
