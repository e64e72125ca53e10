//! `A⁻¹` of `A = c_m M + c_c C + c_k K` in solver coordinates: per class the
//! rail 2×2 blocks and the bed block with one Sherman–Morrison pad term,
//! then the end corrections by Woodbury; and the wheel-load solves the
//! contact needs.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::error::{Error, Result};
use crate::numeric::dot;

use super::{Combination, ModalTrack, TrackBasis};

/// `A⁻¹` of `A = c_m M + c_c C + c_k K` in solver coordinates.
#[derive(Debug, Clone)]
pub struct ModalOperator {
    /// Inverse 2×2 rail blocks `[[a, b], [b, d]]`, one vector per entry.
    ra: Vec<f64>,
    rb: Vec<f64>,
    rd: Vec<f64>,
    /// Inverse bed blocks per class, L×L row-major, concatenated.
    bed_inv: Vec<f64>,
    /// `1 / (1/κ + c_m Σ_{h→m} a_h + (B_m⁻¹)₀₀)` per class.
    denom_inv: Vec<f64>,
    /// End corrections: layer and sleeper of each, `Y = A_d⁻¹ V` (one
    /// vector per correction) and `H = (G⁻¹ − VᵀY)⁻¹` (r × r, row-major).
    ends: Vec<(usize, usize)>,
    h: Vec<f64>,
    /// Per correction: `Ĉ[i, m] (B_m⁻¹)_{l0}`, so that `Vᵀ A_d⁻¹ b = Σ_m ve_m u_m`.
    ve: Vec<Vec<f64>>,
    /// Per correction: the bed part of `Y_e` (bed layout) and `√c_m` × its
    /// pad amplitudes (per class).
    ye_bed: Vec<Vec<f64>>,
    ye_pad: Vec<Vec<f64>>,
    basis: TrackBasis,
    n: usize,
}

/// Scratch space of the solves (N_c and N_s long).
#[derive(Debug, Clone)]
pub struct Scratch {
    class: Vec<f64>,
    modes: Vec<f64>,
    unfolded: Vec<f64>,
}

impl Scratch {
    pub fn new(basis: &TrackBasis) -> Self {
        Scratch {
            class: vec![0.0; basis.ns],
            modes: vec![0.0; basis.nc],
            unfolded: vec![0.0; basis.nc],
        }
    }
}

/// Most end corrections (two ends × two sheared layers).
pub const MAX_CORRECTIONS: usize = 8;

impl ModalOperator {
    /// Factor `A` for the coefficients `c`.
    pub fn new(t: &ModalTrack, c: Combination) -> Result<Self> {
        let b = &t.basis;
        let (nc, ns, nl) = (b.nc, b.ns, b.layers);
        let (mut ra, mut rb, mut rd) = (
            Vec::with_capacity(nc),
            Vec::with_capacity(nc),
            Vec::with_capacity(nc),
        );
        for (h, s) in t.rail.iter().enumerate() {
            let a = c.mass * t.mass_w + c.stiffness * s.k_ww;
            let bb = c.stiffness * s.k_wu;
            let d = c.mass * t.mass_u + c.stiffness * s.k_uu;
            // a d − b², with the stiffness part k_ww k_uu − k_wu² exact.
            let det = c.mass * c.mass * t.mass_w * t.mass_u
                + c.mass * c.stiffness * (t.mass_w * s.k_uu + t.mass_u * s.k_ww)
                + c.stiffness * c.stiffness * s.det;
            if !(a > 0.0 && det > 0.0 && det.is_finite()) {
                return Err(Error::Factorisation {
                    matrix: "rail mode block (mass, shear and bending of one mode)".into(),
                    pivot: format!("rail mode {}", h + 1),
                });
            }
            ra.push(d / det);
            rb.push(-bb / det);
            rd.push(a / det);
        }
        let kappa = c.stiffness * t.pad_stiffness + c.damping * t.pad_damping;
        if !(kappa > 0.0 && kappa.is_finite()) {
            return Err(Error::Factorisation {
                matrix: "pad coupling".into(),
                pivot: "the pads: zero stiffness and damping".into(),
            });
        }
        let mut bed_inv = Vec::with_capacity(ns * nl * nl);
        for m in 0..ns {
            let a = Mat::<f64>::from_fn(nl, nl, |p, q| {
                let mass = if p == q { c.mass * t.bed_mass[p] } else { 0.0 };
                mass + c.damping * t.bed_c[m][p * nl + q] + c.stiffness * t.bed_k[m][p * nl + q]
            });
            let llt = a.llt(Side::Lower).map_err(|_| Error::Factorisation {
                matrix: "track bed block (sleepers, ballast, subballast, subgrade)".into(),
                pivot: format!("bed wavenumber class {}", m + 1),
            })?;
            let mut inv = Mat::<f64>::identity(nl, nl);
            llt.solve_in_place(inv.as_mut());
            bed_inv.extend((0..nl * nl).map(|k| inv[(k / nl, k % nl)]));
        }
        let mut sum_a = vec![0.0; ns];
        let abs_sign: Vec<f64> = b.sign.iter().map(|s| s.abs()).collect();
        let weighted: Vec<f64> = ra.iter().zip(&abs_sign).map(|(a, s)| a * s).collect();
        // Σ_{h→m} a_h over the modes that reach the sleepers (σ² = 1).
        for h in 0..nc {
            sum_a[b.class[h]] += weighted[h];
        }
        let denom_inv: Vec<f64> = (0..ns)
            .map(|m| {
                let cm = b.sqrt_c[m] * b.sqrt_c[m];
                1.0 / (1.0 / kappa + cm * sum_a[m] + bed_inv[m * nl * nl])
            })
            .collect();
        let mut op = ModalOperator {
            ra,
            rb,
            rd,
            bed_inv,
            denom_inv,
            ends: Vec::new(),
            h: Vec::new(),
            ve: Vec::new(),
            ye_bed: Vec::new(),
            ye_pad: Vec::new(),
            basis: b.clone(),
            n: t.n_dofs(),
        };
        // End corrections A = A_d − V G Vᵀ: Y = A_d⁻¹ V, H = (G⁻¹ − VᵀY)⁻¹.
        let corr: Vec<(usize, usize, f64)> = t
            .ends
            .iter()
            .map(|e| {
                (
                    e.layer,
                    e.sleeper,
                    c.stiffness * e.stiffness + c.damping * e.damping,
                )
            })
            .filter(|e| e.2 != 0.0)
            .collect();
        let r = corr.len();
        if r > MAX_CORRECTIONS {
            return Err(Error::Capacity {
                what: "track bed end corrections".into(),
                requested: r.to_string(),
                limit: MAX_CORRECTIONS.to_string(),
                hint: String::new(),
            });
        }
        if r > 0 {
            let n = op.n;
            let off = b.bed_offset();
            let mut scratch = Scratch::new(b);
            op.ends = corr.iter().map(|&(l, i, _)| (l, i)).collect();
            let mut y = Vec::with_capacity(r);
            for &(l, i, _) in &corr {
                let mut col = vec![0.0; n];
                for (m, cv) in b.row(i).iter().enumerate() {
                    col[off + m * nl + l] = *cv;
                }
                op.solve_diagonal(&mut col, &mut scratch);
                y.push(col);
            }
            let mut inner = Mat::<f64>::zeros(r, r);
            for (p, &(_, _, g)) in corr.iter().enumerate() {
                let vty = op.correction_weights(&y[p]);
                for q in 0..r {
                    inner[(q, p)] = -vty[q];
                }
                inner[(p, p)] += 1.0 / g;
            }
            let mut hinv = Mat::<f64>::identity(r, r);
            inner.partial_piv_lu().solve_in_place(hinv.as_mut());
            if (0..r * r).any(|k| !hinv[(k / r, k % r)].is_finite()) {
                return Err(Error::Factorisation {
                    matrix: "track bed end correction".into(),
                    pivot: "the free ends of the shear chain".into(),
                });
            }
            op.h = (0..r * r).map(|k| hinv[(k / r, k % r)]).collect();
            for (k, &(l, i)) in op.ends.iter().enumerate() {
                let row = b.row(i);
                let mut bed = vec![0.0; ns * nl];
                let mut pad = vec![0.0; ns];
                for m in 0..ns {
                    let inv = &op.bed_inv[m * nl * nl..(m + 1) * nl * nl];
                    let u = -inv[l] * op.denom_inv[m];
                    for p in 0..nl {
                        bed[m * nl + p] = row[m] * (inv[p * nl + l] + u * inv[p * nl]);
                    }
                    pad[m] = row[m] * u * b.sqrt_c[m];
                }
                // The same as Y_e from the full solve (kept for the check below).
                debug_assert!(y[k][off..]
                    .iter()
                    .zip(&bed)
                    .all(|(a, c)| (a - c).abs() <= 1e-9 * a.abs().max(1e-300)));
                op.ye_bed.push(bed);
                op.ye_pad.push(pad);
            }
            op.ve = op
                .ends
                .iter()
                .map(|&(l, i)| {
                    let row = b.row(i);
                    (0..ns)
                        .map(|m| row[m] * op.bed_inv[m * nl * nl + l * nl])
                        .collect()
                })
                .collect();
        }
        Ok(op)
    }

    /// Number of track DOFs.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Number of end-correction terms r.
    pub fn n_corrections(&self) -> usize {
        self.ends.len()
    }

    /// `x ← A_d⁻¹ x` (the bed with antisymmetric ends), in place.
    #[inline(always)]
    pub fn solve_diagonal(&self, x: &mut [f64], sc: &mut Scratch) {
        let b = &self.basis;
        let (nc, nl) = (b.nc, b.layers);
        let off = b.bed_offset();
        {
            let (w, rest) = x.split_at_mut(nc);
            let u = &mut rest[..nc];
            for ((w, u), ((a, bb), d)) in w
                .iter_mut()
                .zip(u.iter_mut())
                .zip(self.ra.iter().zip(&self.rb).zip(&self.rd))
            {
                let (wh, uh) = (*w, *u);
                *w = a * wh + bb * uh;
                *u = bb * wh + d * uh;
            }
        }
        let t = &mut sc.class;
        t.iter_mut().for_each(|v| *v = 0.0);
        b.fold(&x[..nc], t);
        match nl {
            1 => self.bed_classes::<1>(&mut x[off..], t),
            3 => self.bed_classes::<3>(&mut x[off..], t),
            _ => self.bed_classes_general(&mut x[off..], t),
        }
        // t now holds √c_m u_m; W_h −= σ_h √c_m u_m a_h, U_h likewise with b_h.
        let g = &mut sc.modes;
        b.unfold(t, g);
        self.subtract_pad_part(g, x);
    }

    /// `W_h −= g_h a_h`, `U_h −= g_h b_h` (the rail response to the pads).
    #[inline(always)]
    fn subtract_pad_part(&self, g: &[f64], x: &mut [f64]) {
        let nc = self.basis.nc;
        let (w, rest) = x.split_at_mut(nc);
        let u = &mut rest[..nc];
        for ((w, u), (g, (a, bb))) in w
            .iter_mut()
            .zip(u.iter_mut())
            .zip(g[..nc].iter().zip(self.ra.iter().zip(&self.rb)))
        {
            *w -= g * a;
            *u -= g * bb;
        }
    }

    /// The bed classes of [`Self::solve_diagonal`]: `y = B_m⁻¹ r`, the pad
    /// amplitude `u_m`, `x = y + u_m B_m⁻¹ e₀`; `t_m` (the folded rail
    /// solution) becomes `√c_m u_m`.
    #[inline(always)]
    fn bed_classes<const L: usize>(&self, bed: &mut [f64], t: &mut [f64]) {
        let b = &self.basis;
        for m in 0..b.ns {
            let inv: &[f64; 9] = &pad9(&self.bed_inv[m * L * L..(m + 1) * L * L]);
            let xb = &mut bed[m * L..(m + 1) * L];
            let mut y = [0.0f64; 3];
            for p in 0..L {
                let mut s = 0.0;
                for q in 0..L {
                    s += inv[p * L + q] * xb[q];
                }
                y[p] = s;
            }
            let u = (b.sqrt_c[m] * t[m] - y[0]) * self.denom_inv[m];
            for p in 0..L {
                xb[p] = y[p] + u * inv[p * L];
            }
            t[m] = u * b.sqrt_c[m];
        }
    }

    #[inline(always)]
    fn bed_classes_general(&self, bed: &mut [f64], t: &mut [f64]) {
        let b = &self.basis;
        let nl = b.layers;
        let mut y = vec![0.0; nl];
        for m in 0..b.ns {
            let inv = &self.bed_inv[m * nl * nl..(m + 1) * nl * nl];
            let xb = &mut bed[m * nl..(m + 1) * nl];
            for p in 0..nl {
                y[p] = (0..nl).map(|q| inv[p * nl + q] * xb[q]).sum();
            }
            let u = (b.sqrt_c[m] * t[m] - y[0]) * self.denom_inv[m];
            for p in 0..nl {
                xb[p] = y[p] + u * inv[p * nl];
            }
            t[m] = u * b.sqrt_c[m];
        }
    }

    /// `Vᵀ x`: the physical end-block values the corrections act on.
    #[inline(always)]
    pub fn correction_weights(&self, x: &[f64]) -> [f64; MAX_CORRECTIONS] {
        let b = &self.basis;
        let (ns, nl, off) = (b.ns, b.layers, b.bed_offset());
        let mut w = [0.0f64; MAX_CORRECTIONS];
        for (k, &(l, i)) in self.ends.iter().enumerate() {
            let row = b.row(i);
            let mut s = 0.0;
            for m in 0..ns {
                s += row[m] * x[off + m * nl + l];
            }
            w[k] = s;
        }
        w
    }

    /// `H w` (the correction amplitudes for weights `w = Vᵀ A_d⁻¹ r`).
    #[inline(always)]
    pub fn correction_amplitudes(&self, w: &[f64; MAX_CORRECTIONS]) -> [f64; MAX_CORRECTIONS] {
        let r = self.ends.len();
        let mut z = [0.0f64; MAX_CORRECTIONS];
        for p in 0..r {
            for q in 0..r {
                z[p] += self.h[p * r + q] * w[q];
            }
        }
        z
    }

    /// `x += Y z` for correction amplitudes `z`, without forming Y:
    /// `Y_e = Σ_m Ĉ[i_e,m] A_d⁻¹ e_{m,l_e}`, and the response to a unit bed
    /// load of layer l in class m is the bed column `B_m⁻¹ e_l` plus the pad
    /// amplitude `u = −(B_m⁻¹)_{0l} / denom_m` (bed `u B_m⁻¹ e₀`, rail
    /// `−σ_h √c_m u [a_h; b_h]`); the bed and pad parts of each `Y_e` are
    /// precomputed (`ye_bed`, `ye_pad`). O(r N_s + N_c).
    #[inline(always)]
    pub fn add_correction(&self, z: &[f64; MAX_CORRECTIONS], x: &mut [f64], sc: &mut Scratch) {
        if self.ends.is_empty() {
            return;
        }
        let off = self.basis.bed_offset();
        let ubar = &mut sc.class;
        ubar.iter_mut().for_each(|v| *v = 0.0);
        for (e, (bed, pad)) in self.ye_bed.iter().zip(&self.ye_pad).enumerate() {
            let ze = z[e];
            for (xi, yi) in x[off..].iter_mut().zip(bed) {
                *xi += ze * yi;
            }
            for (u, p) in ubar.iter_mut().zip(pad) {
                *u += ze * p;
            }
        }
        let g = &mut sc.modes;
        self.basis.unfold(ubar, g);
        self.subtract_pad_part(g, x);
    }

    /// `x ← A⁻¹ x`, in place.
    pub fn solve(&self, x: &mut [f64], sc: &mut Scratch) {
        self.solve_diagonal(x, sc);
        if !self.ends.is_empty() {
            let z = self.correction_amplitudes(&self.correction_weights(x));
            self.add_correction(&z, x, sc);
        }
    }

    /// `A_d⁻¹` of a load `s` on the rail modes only, summarised for the
    /// contact condensation (see [`WheelLoad`]).
    #[inline(always)]
    pub fn wheel_load(&self, s: &[f64], out: &mut WheelLoad) {
        let b = &self.basis;
        let (nc, ns) = (b.nc, b.ns);
        for ((o, a), sh) in out.as_.iter_mut().zip(&self.ra).zip(&s[..nc]) {
            *o = a * sh;
        }
        out.t.iter_mut().for_each(|v| *v = 0.0);
        b.fold(&out.as_, &mut out.t);
        for m in 0..ns {
            out.t[m] *= b.sqrt_c[m];
            out.u[m] = out.t[m] * self.denom_inv[m];
        }
        // Vᵀ A_d⁻¹ b: the bed part of A_d⁻¹ b is u_m B_m⁻¹ e₀.
        for (k, ve) in self.ve.iter().enumerate() {
            out.w[k] = dot(ve, &out.u);
        }
    }

    /// `bᵀ A⁻¹ b'` for the rail-mode loads `s` (of `a`) and that of `bl`.
    #[inline(always)]
    pub fn flexibility(&self, s: &[f64], a: &WheelLoad, bl: &WheelLoad) -> f64 {
        let direct = dot(&s[..self.basis.nc], &bl.as_);
        let pad = dot(&a.t, &bl.u);
        let r = self.ends.len();
        let mut corr = 0.0;
        for p in 0..r {
            for q in 0..r {
                corr += a.w[p] * self.h[p * r + q] * bl.w[q];
            }
        }
        direct - pad + corr
    }

    /// `s·(A⁻¹ r)_W` from `z_d = A_d⁻¹ r` and its amplitudes `zc = H Vᵀ z_d`:
    /// the correction enters through `Yᵀb = Vᵀ A_d⁻¹ b = w` of the load.
    #[inline(always)]
    pub fn rail_response(
        &self,
        s: &[f64],
        load: &WheelLoad,
        z_d: &[f64],
        zc: &[f64; MAX_CORRECTIONS],
    ) -> f64 {
        let mut v = dot(&s[..self.basis.nc], &z_d[..self.basis.nc]);
        for p in 0..self.ends.len() {
            v += load.w[p] * zc[p];
        }
        v
    }

    /// `out += A_d⁻¹ Σ_k p_k b_k` (the loads summarised in `loads`, mode
    /// shapes `shapes`); returns its correction weights `Σ_k p_k w_k`.
    #[inline(always)]
    pub fn rail_loads_response(
        &self,
        p: &[f64],
        shapes: &[Vec<f64>],
        loads: &[WheelLoad],
        out: &mut [f64],
        sc: &mut Scratch,
    ) -> [f64; MAX_CORRECTIONS] {
        let b = &self.basis;
        let (nc, ns, nl) = (b.nc, b.ns, b.layers);
        let off = b.bed_offset();
        let sum = &mut sc.modes;
        sum.iter_mut().for_each(|v| *v = 0.0);
        let cl = &mut sc.class;
        cl.iter_mut().for_each(|v| *v = 0.0);
        let mut w = [0.0f64; MAX_CORRECTIONS];
        for (k, pk) in p.iter().enumerate() {
            for (sv, sh) in sum.iter_mut().zip(&shapes[k]) {
                *sv += pk * sh;
            }
            for (c, u) in cl.iter_mut().zip(&loads[k].u) {
                *c += pk * u;
            }
            for (wq, lw) in w.iter_mut().zip(&loads[k].w) {
                *wq += pk * lw;
            }
        }
        // Bed: Σ p_k u_m(k) B_m⁻¹ e₀.
        for m in 0..ns {
            for l in 0..nl {
                out[off + m * nl + l] += cl[m] * self.bed_inv[m * nl * nl + l * nl];
            }
            cl[m] *= b.sqrt_c[m];
        }
        // Rail: W_h += a_h (S_h − σ_h √c_m U_m), U_h += b_h (...).
        let g = &mut sc.unfolded;
        b.unfold(cl, g);
        let (wpart, rest) = out.split_at_mut(nc);
        let upart = &mut rest[..nc];
        for ((wp, up), ((sv, gv), (a, bb))) in wpart.iter_mut().zip(upart.iter_mut()).zip(
            sum[..nc]
                .iter()
                .zip(&g[..nc])
                .zip(self.ra.iter().zip(&self.rb)),
        ) {
            let f = sv - gv;
            *wp += a * f;
            *up += bb * f;
        }
        w
    }

    /// `x ← A⁻¹ [s; 0; 0]` in full (a rail-mode load).
    pub fn solve_rail_load(&self, s: &[f64], x: &mut [f64], sc: &mut Scratch) {
        let nc = self.basis.nc;
        x.iter_mut().for_each(|v| *v = 0.0);
        x[..nc].copy_from_slice(&s[..nc]);
        self.solve(x, sc);
    }
}

/// The first `L²` entries of a bed block in a fixed-size array.
#[inline(always)]
fn pad9(v: &[f64]) -> [f64; 9] {
    let mut a = [0.0; 9];
    a[..v.len()].copy_from_slice(v);
    a
}

/// `A_d⁻¹ b` of a rail-mode load b = s, in the pieces the contact needs:
/// `a_h s_h`, the class sums `t_m = √c_m Σ_{h→m} σ_h a_h s_h`, the pad
/// amplitudes `u_m = t_m / denom_m`, and `w = Vᵀ A_d⁻¹ b` (end correction).
#[derive(Debug, Clone)]
pub struct WheelLoad {
    pub as_: Vec<f64>,
    pub t: Vec<f64>,
    pub u: Vec<f64>,
    pub w: [f64; MAX_CORRECTIONS],
}

impl WheelLoad {
    pub fn new(nc: usize, ns: usize) -> Self {
        WheelLoad {
            as_: vec![0.0; nc],
            t: vec![0.0; ns],
            u: vec![0.0; ns],
            w: [0.0; MAX_CORRECTIONS],
        }
    }
}
