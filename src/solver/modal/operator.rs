//! `A⁻¹` of `A = c_m M + c_c C + c_k K` in solver coordinates: per class the
//! rail 2×2 blocks and the bed block with one Sherman–Morrison pad term (the
//! reference track, `A_d`), then the corrections (the shear chains' free
//! ends and every varied sleeper) by Woodbury; and the wheel-load solves the
//! contact needs.
//!
//! **Woodbury.** With the corrections `A = A_d + V D Vᵀ` (`V` the r
//! functionals of [`super::Correction`], `D = diag(c_m m + c_c c + c_k k)`,
//! terms with `D = 0` left out for these coefficients):
//!
//! ```text
//! A⁻¹ = A_d⁻¹ + Y H Yᵀ,   Y = A_d⁻¹ V,   H = (−D⁻¹ − Vᵀ Y)⁻¹   (r × r),
//! ```
//!
//! factored once per operator. A solve is the diagonal solve, the r weights
//! `Vᵀ A_d⁻¹ b` (O(r N_s)), `H w` (O(r²)) and `Y z` (O(r N_s + N_c), from
//! the bed and pad parts of each `Y_e`, precomputed). A uniform track has
//! r ≤ 4 (two ends of two sheared layers); `k` varied sleepers add at most
//! (layers + 2) × k + shear links, so the cost grows linearly in k while
//! r is small against N_s, and quadratically (the `H w` product) beyond.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::error::{Error, Result};
use crate::model::rail::ModeStiffness;
use crate::numeric::{dot, dot_many};

use super::{Combination, Local, ModalTrack, TrackBasis};

/// The inverse rail blocks `[[a, b], [b, d]]` of `c_m M + c_k K` per mode
/// (the rail is undamped), as three vectors `[a, b, d]`.
pub(super) fn rail_blocks(
    mass_w: f64,
    mass_u: f64,
    rail: &[ModeStiffness],
    c: Combination,
) -> Result<[Vec<f64>; 3]> {
    let nc = rail.len();
    let (mut ra, mut rb, mut rd) = (
        Vec::with_capacity(nc),
        Vec::with_capacity(nc),
        Vec::with_capacity(nc),
    );
    for (h, s) in rail.iter().enumerate() {
        let a = c.mass * mass_w + c.stiffness * s.k_ww;
        let bb = c.stiffness * s.k_wu;
        let d = c.mass * mass_u + c.stiffness * s.k_uu;
        // a d − b², with the stiffness part k_ww k_uu − k_wu² exact.
        let det = c.mass * c.mass * mass_w * mass_u
            + c.mass * c.stiffness * (mass_w * s.k_uu + mass_u * s.k_ww)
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
    Ok([ra, rb, rd])
}

/// `[W; U] ← [[a, b], [b, d]] [W; U]` mode by mode: the rail blocks of
/// [`rail_blocks`] applied.
#[inline(always)]
pub(super) fn rail_solve(ra: &[f64], rb: &[f64], rd: &[f64], w: &mut [f64], u: &mut [f64]) {
    for ((w, u), ((a, bb), d)) in w
        .iter_mut()
        .zip(u.iter_mut())
        .zip(ra.iter().zip(rb).zip(rd))
    {
        let (wh, uh) = (*w, *u);
        *w = a * wh + bb * uh;
        *u = bb * wh + d * uh;
    }
}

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
    /// The corrections in use (`D ≠ 0`): each functional, and
    /// `H = (−D⁻¹ − VᵀY)⁻¹` (r × r, row-major).
    terms: Vec<Vec<(Local, f64)>>,
    rail_terms: bool,
    h: Vec<f64>,
    /// Per correction, so that `Vᵀ A_d⁻¹ b = Σ_m ve_m u_m` for a rail load
    /// b (e.g. `Ĉ[i, m] (B_m⁻¹)_{l0}` for bed layer l of sleeper i).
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
    folded: Vec<f64>,
    modes: Vec<f64>,
    unfolded: Vec<f64>,
}

impl Scratch {
    /// Scratch sized for `basis`.
    pub fn new(basis: &TrackBasis) -> Self {
        Scratch {
            class: vec![0.0; basis.ns],
            folded: vec![0.0; basis.ns],
            modes: vec![0.0; basis.nc],
            unfolded: vec![0.0; basis.nc],
        }
    }
}

/// Most corrections of one operator (H is r × r): about 400 varied
/// sleepers with every property varied, or 2 000 with one.
pub const MAX_CORRECTIONS: usize = 4_000;

/// Up to this many corrections the contact's `aᵀ H b` is summed directly;
/// beyond, `H b` is formed once per wheel.
const FEW_CORRECTIONS: usize = 8;

impl ModalOperator {
    /// Factor `A` for the coefficients `c`.
    pub fn new(t: &ModalTrack, c: Combination) -> Result<Self> {
        let b = &t.basis;
        let (nc, ns, nl) = (b.nc, b.ns, b.layers);
        let [ra, rb, rd] = rail_blocks(t.mass_w, t.mass_u, &t.rail, c)?;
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
            terms: Vec::new(),
            rail_terms: false,
            h: Vec::new(),
            ve: Vec::new(),
            ye_bed: Vec::new(),
            ye_pad: Vec::new(),
            basis: b.clone(),
            n: t.n_dofs(),
        };
        // Corrections A = A_d + V D Vᵀ: Y = A_d⁻¹ V, H = (−D⁻¹ − VᵀY)⁻¹.
        let corr: Vec<(&[(Local, f64)], f64)> = t
            .corrections
            .iter()
            .map(|e| {
                (
                    e.terms.as_slice(),
                    c.stiffness * e.stiffness + c.damping * e.damping + c.mass * e.mass,
                )
            })
            .filter(|e| e.1 != 0.0)
            .collect();
        let r = corr.len();
        if r > MAX_CORRECTIONS {
            return Err(Error::Capacity {
                what: "track corrections (varied sleeper properties and shear-chain ends)".into(),
                requested: r.to_string(),
                limit: MAX_CORRECTIONS.to_string(),
                hint: "vary fewer sleepers or fewer properties, or model a shorter track".into(),
            });
        }
        if r > 0 {
            let n = op.n;
            let off = b.bed_offset();
            let mut scratch = Scratch::new(b);
            op.terms = corr.iter().map(|&(t, _)| t.to_vec()).collect();
            op.rail_terms = op
                .terms
                .iter()
                .any(|t| t.iter().any(|(l, _)| matches!(l, Local::Rail(_))));
            for terms in &op.terms {
                let (bed, pad, ve) = op.parts(terms, &sum_a, kappa);
                op.ye_bed.push(bed);
                op.ye_pad.push(pad);
                op.ve.push(ve);
            }
            let mut inner = Mat::<f64>::zeros(r, r);
            let mut vty = vec![0.0; r];
            let mut col = vec![0.0; n];
            for (p, &(terms, g)) in corr.iter().enumerate() {
                col.iter_mut().for_each(|v| *v = 0.0);
                let (bed, rail) = super::track::functional_rows(b, terms);
                col[off..].copy_from_slice(&bed);
                if let Some(rail) = rail {
                    b.unfold(&rail, &mut col[..nc]);
                }
                op.solve_diagonal(&mut col, &mut scratch);
                // The precomputed bed part of Y_p against the full solve.
                debug_assert!(col[off..]
                    .iter()
                    .zip(&op.ye_bed[p])
                    .all(|(a, c)| (a - c).abs() <= 1e-9 * a.abs().max(1e-300)));
                op.correction_weights(&col, &mut vty, &mut scratch);
                for q in 0..r {
                    inner[(q, p)] = -vty[q];
                }
                inner[(p, p)] += -1.0 / g;
            }
            let mut hinv = Mat::<f64>::identity(r, r);
            inner.partial_piv_lu().solve_in_place(hinv.as_mut());
            if (0..r * r).any(|k| !hinv[(k / r, k % r)].is_finite()) {
                return Err(Error::Factorisation {
                    matrix: "track correction (shear-chain ends and varied sleepers)".into(),
                    pivot: "a support that leaves part of the track unsupported".into(),
                });
            }
            op.h = (0..r * r).map(|k| hinv[(k / r, k % r)]).collect();
        }
        Ok(op)
    }

    /// The precomputed parts of `Y_e = A_d⁻¹ V_e` for the functional
    /// `terms`: the bed part (bed layout), `√c_m ×` the pad amplitudes (per
    /// class; the rail part is `−[a_h; b_h] σ_h` of it), and `ve` (see the
    /// field). A unit load on bed layer l of sleeper i is `Ĉ[i,m] e_l` in
    /// class m: bed `Ĉ[i,m] B_m⁻¹ (e_l + u e₀)`, `u = −(B_m⁻¹)_{0l}/denom_m`.
    /// The rail above sleeper i is the rail load `s_h = σ_h √c_m Ĉ[i,m]`:
    /// pad amplitude `u = c_m Ĉ[i,m] Σ_{h→m} a_h / denom_m`, bed `u B_m⁻¹ e₀`,
    /// rail `a_h s_h − a_h σ_h √c_m u`; `ve = Ĉ[i,m] (1/κ + (B_m⁻¹)₀₀)`.
    fn parts(
        &self,
        terms: &[(Local, f64)],
        sum_a: &[f64],
        kappa: f64,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let b = &self.basis;
        let (ns, nl) = (b.ns, b.layers);
        let mut bed = vec![0.0; ns * nl];
        let mut pad = vec![0.0; ns];
        let mut ve = vec![0.0; ns];
        for &(t, coef) in terms {
            match t {
                Local::Bed { sleeper, layer: l } => {
                    let row = b.row(sleeper);
                    for m in 0..ns {
                        let inv = &self.bed_inv[m * nl * nl..(m + 1) * nl * nl];
                        let u = -inv[l] * self.denom_inv[m];
                        for p in 0..nl {
                            bed[m * nl + p] +=
                                coef * (row[m] * (inv[p * nl + l] + u * inv[p * nl]));
                        }
                        pad[m] += coef * (row[m] * u * b.sqrt_c[m]);
                        ve[m] += coef * (row[m] * inv[l * nl]);
                    }
                }
                Local::Rail(i) => {
                    let row = b.row(i);
                    for m in 0..ns {
                        let inv = &self.bed_inv[m * nl * nl..(m + 1) * nl * nl];
                        let cm = b.sqrt_c[m] * b.sqrt_c[m];
                        let u = cm * row[m] * sum_a[m] * self.denom_inv[m];
                        for p in 0..nl {
                            bed[m * nl + p] += coef * (u * inv[p * nl]);
                        }
                        pad[m] += coef * (b.sqrt_c[m] * (u - row[m]));
                        ve[m] += coef * (row[m] * (1.0 / kappa + inv[0]));
                    }
                }
            }
        }
        (bed, pad, ve)
    }

    /// Number of track DOFs.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Number of correction terms r.
    pub fn n_corrections(&self) -> usize {
        self.terms.len()
    }

    /// `x ← A_d⁻¹ x` (the bed with antisymmetric ends), in place.
    #[inline(always)]
    pub fn solve_diagonal(&self, x: &mut [f64], sc: &mut Scratch) {
        let b = &self.basis;
        let (nc, nl) = (b.nc, b.layers);
        let off = b.bed_offset();
        {
            let (w, rest) = x.split_at_mut(nc);
            rail_solve(&self.ra, &self.rb, &self.rd, w, &mut rest[..nc]);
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

    /// `w = Vᵀ x`: the values of the corrections' functionals (`w` holds
    /// r values; the rail terms fold `x`'s rail part into `sc`).
    #[inline(always)]
    pub fn correction_weights(&self, x: &[f64], w: &mut [f64], sc: &mut Scratch) {
        let b = &self.basis;
        let (ns, nl, off) = (b.ns, b.layers, b.bed_offset());
        let folded = &mut sc.folded;
        if self.rail_terms {
            folded.iter_mut().for_each(|v| *v = 0.0);
            b.fold(&x[..b.nc], folded);
        }
        for (k, terms) in self.terms.iter().enumerate() {
            let mut total = 0.0;
            for (j, &(t, coef)) in terms.iter().enumerate() {
                let mut s = 0.0;
                match t {
                    Local::Bed { sleeper, layer } => {
                        let bed = x[off + layer..].iter().step_by(nl);
                        for (r, xb) in b.row(sleeper).iter().zip(bed).take(ns) {
                            s += r * xb;
                        }
                    }
                    Local::Rail(i) => {
                        let rail = b.sqrt_c.iter().zip(folded.iter());
                        for (r, (c, f)) in b.row(i).iter().zip(rail).take(ns) {
                            s += r * (c * f);
                        }
                    }
                }
                total = if j == 0 { coef * s } else { total + coef * s };
            }
            w[k] = total;
        }
    }

    /// `z = H w` (the correction amplitudes for weights `w = Vᵀ A_d⁻¹ r`).
    #[inline(always)]
    pub fn correction_amplitudes(&self, w: &[f64], z: &mut [f64]) {
        let r = self.terms.len();
        for p in 0..r {
            let mut s = 0.0;
            for q in 0..r {
                s += self.h[p * r + q] * w[q];
            }
            z[p] = s;
        }
    }

    /// `x += Y z` for correction amplitudes `z`, without forming Y:
    /// `Y_e = Σ_m Ĉ[i_e,m] A_d⁻¹ e_{m,l_e}`, and the response to a unit bed
    /// load of layer l in class m is the bed column `B_m⁻¹ e_l` plus the pad
    /// amplitude `u = −(B_m⁻¹)_{0l} / denom_m` (bed `u B_m⁻¹ e₀`, rail
    /// `−σ_h √c_m u [a_h; b_h]`); the bed and pad parts of each `Y_e` are
    /// precomputed (`ye_bed`, `ye_pad`). O(r N_s + N_c).
    #[inline(always)]
    pub fn add_correction(&self, z: &[f64], x: &mut [f64], sc: &mut Scratch) {
        if self.terms.is_empty() {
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
        let r = self.terms.len();
        if r > 0 {
            let (mut w, mut z) = (vec![0.0; r], vec![0.0; r]);
            self.correction_weights(x, &mut w, sc);
            self.correction_amplitudes(&w, &mut z);
            self.add_correction(&z, x, sc);
        }
    }

    /// `A_d⁻¹` of a load `s` on the rail modes only, summarised for the
    /// contact condensation (see [`WheelLoad`]).
    #[inline(always)]
    pub fn wheel_load(&self, s: &[f64], out: &mut WheelLoad) {
        let b = &self.basis;
        let (nc, ns) = (b.nc, b.ns);
        out.t.iter_mut().for_each(|v| *v = 0.0);
        super::basis::product_fold_into(&self.ra, &s[..nc], &mut out.as_, &mut out.t, ns);
        for m in 0..ns {
            out.t[m] *= b.sqrt_c[m];
            out.u[m] = out.t[m] * self.denom_inv[m];
        }
        // Vᵀ A_d⁻¹ b: the bed part of A_d⁻¹ b is u_m B_m⁻¹ e₀.
        let r = self.terms.len();
        if out.w.len() != r {
            out.w.resize(r, 0.0);
        }
        let u = &out.u;
        dot_many(u, |k| &self.ve[k], &mut out.w);
        if r > FEW_CORRECTIONS {
            out.hw.resize(r, 0.0);
            self.correction_amplitudes(&out.w, &mut out.hw);
        }
    }

    /// `bᵀ A⁻¹ b'` for the rail-mode loads `s` (of `a`) and that of `bl`.
    #[inline(always)]
    pub fn flexibility(&self, s: &[f64], a: &WheelLoad, bl: &WheelLoad) -> f64 {
        let direct = dot(&s[..self.basis.nc], &bl.as_);
        self.pair_flexibility(direct, dot(&a.t, &bl.u), a, bl)
    }

    /// [`Self::flexibility`] of `a` with each load of `rest` into `out`,
    /// from the direct parts `direct[k] = s·(a∘s')` (computed beside other
    /// products of `s` in one pass): the same bits.
    #[inline(always)]
    pub fn flexibility_row(
        &self,
        direct: &[f64],
        a: &WheelLoad,
        rest: &[WheelLoad],
        out: &mut [f64],
    ) {
        dot_many(&a.t, |k| &rest[k].u, out);
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.pair_flexibility(direct[k], *o, a, &rest[k]);
        }
    }

    /// `bᵀ A⁻¹ b'` from its direct part `s·(a∘s')` and pad part `t·u'`.
    #[inline(always)]
    fn pair_flexibility(&self, direct: f64, pad: f64, a: &WheelLoad, bl: &WheelLoad) -> f64 {
        let r = self.terms.len();
        let mut corr = 0.0;
        if r > FEW_CORRECTIONS {
            corr = dot(&a.w, &bl.hw);
        } else {
            for p in 0..r {
                for q in 0..r {
                    corr += a.w[p] * self.h[p * r + q] * bl.w[q];
                }
            }
        }
        direct - pad + corr
    }

    /// `s·(A⁻¹ r)_W` from `z_d = A_d⁻¹ r` and its amplitudes `zc = H Vᵀ z_d`:
    /// the correction enters through `Yᵀb = Vᵀ A_d⁻¹ b = w` of the load.
    #[inline(always)]
    pub fn rail_response(&self, s: &[f64], load: &WheelLoad, z_d: &[f64], zc: &[f64]) -> f64 {
        let direct = dot(&s[..self.basis.nc], &z_d[..self.basis.nc]);
        self.rail_response_from(direct, load, zc)
    }

    /// [`Self::rail_response`] from its direct part `s·z_d` (rail part).
    #[inline(always)]
    pub fn rail_response_from(&self, direct: f64, load: &WheelLoad, zc: &[f64]) -> f64 {
        let mut v = direct;
        for p in 0..self.terms.len() {
            v += load.w[p] * zc[p];
        }
        v
    }

    /// `out += A_d⁻¹ Σ_k p_k b_k` (the loads summarised in `loads`, mode
    /// shapes `shapes`); its correction weights `Σ_k p_k w_k` into `w`.
    #[inline(always)]
    pub fn rail_loads_response(
        &self,
        p: &[f64],
        shapes: &[Vec<f64>],
        loads: &[WheelLoad],
        out: &mut [f64],
        w: &mut [f64],
        sc: &mut Scratch,
    ) {
        let b = &self.basis;
        let (nc, ns, nl) = (b.nc, b.ns, b.layers);
        let off = b.bed_offset();
        let cl = &mut sc.class;
        cl.iter_mut().for_each(|v| *v = 0.0);
        w.iter_mut().for_each(|v| *v = 0.0);
        for (k, pk) in p.iter().enumerate() {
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
        // Rail: W_h += a_h (S_h − σ_h √c_m U_m), U_h += b_h (...), with
        // S_h = Σ_k p_k s_kh summed block by block in registers (wheel by
        // wheel from zero, as a running sum would: the same bits).
        let g = &mut sc.unfolded;
        b.unfold(cl, g);
        let (wpart, rest) = out.split_at_mut(nc);
        let upart = &mut rest[..nc];
        const B: usize = 16;
        let mut start = 0;
        while start < nc {
            let len = B.min(nc - start);
            let mut sv = [0.0f64; B];
            for (k, pk) in p.iter().enumerate() {
                let sh = &shapes[k][start..start + len];
                for (v, s) in sv[..len].iter_mut().zip(sh) {
                    *v += pk * s;
                }
            }
            let range = start..start + len;
            for ((wp, up), ((sv, gv), (a, bb))) in wpart[range.clone()]
                .iter_mut()
                .zip(upart[range.clone()].iter_mut())
                .zip(
                    sv[..len]
                        .iter()
                        .zip(&g[range.clone()])
                        .zip(self.ra[range.clone()].iter().zip(&self.rb[range])),
                )
            {
                let f = sv - gv;
                *wp += a * f;
                *up += bb * f;
            }
            start += len;
        }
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
/// amplitudes `u_m = t_m / denom_m`, `w = Vᵀ A_d⁻¹ b` (the corrections) and,
/// with many corrections, `H w`.
#[derive(Debug, Clone)]
pub struct WheelLoad {
    /// `a_h s_h` per rail mode.
    pub as_: Vec<f64>,
    /// Class sums `t_m`.
    pub t: Vec<f64>,
    /// Pad amplitudes `u_m`.
    pub u: Vec<f64>,
    /// `w = Vᵀ A_d⁻¹ b` (one per correction).
    pub w: Vec<f64>,
    /// `H w`, with many corrections.
    pub hw: Vec<f64>,
}

impl WheelLoad {
    /// Zeroed buffers for `nc` classes and `ns` sleepers.
    pub fn new(nc: usize, ns: usize) -> Self {
        WheelLoad {
            as_: vec![0.0; nc],
            t: vec![0.0; ns],
            u: vec![0.0; ns],
            w: Vec::new(),
            hw: Vec::new(),
        }
    }
}
