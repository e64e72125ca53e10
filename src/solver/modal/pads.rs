//! `A⁻¹` of a track varied at many sleepers: the bed in physical
//! coordinates (banded), the rail in its modes, and the pads as the only
//! coupling, by Woodbury with one term per sleeper.
//!
//! **Why.** [`super::ModalOperator`] writes a non-uniform track as the
//! uniform reference plus r rank-one corrections: `O(r²)` per solve, good
//! for a few varied sleepers and slow when every sleeper differs (a random
//! field: r ≈ N_s per varied key). Here nothing is a reference: with
//!
//! ```text
//! A = A₀ + U K_p Uᵀ,   A₀ = diag(A_r, B),   U_i = s(x_i) on W − e_{i,0} on the bed,
//! ```
//!
//! `A_r` the rail's 2×2 mode blocks (diagonal), `B = c_m M + c_c C + c_k K`
//! of the bed alone (banded, half-bandwidth L, every sleeper its own values)
//! and `K_p = diag(c_k k_i + c_c c_i)` the pads, Woodbury gives
//!
//! ```text
//! A⁻¹ = A₀⁻¹ + Y H Yᵀ,   Y = A₀⁻¹ U,   H = −(K_p⁻¹ + Uᵀ A₀⁻¹ U)⁻¹   (N_s × N_s),
//! Uᵀ A₀⁻¹ U = F_rail + G_bed,   F_rail = Ĉ diag(c_m Σ_{h→m} a_h) Ĉᵀ,   G_bed = (B⁻¹)_{i0, j0},
//! ```
//!
//! the rail part diagonal in the DST basis (the rail is uniform), the bed
//! part from N_s banded solves. A solve costs `O(N_c + L³ N_s + N_s²)`
//! whatever varies: the rail at the sleepers is `Ĉ (√c ⊙ fold W)` and the
//! pad loads on the rail `unfold(√c ⊙ Ĉᵀ f)`, each an N_s × N_s product.
//! The bed is in physical coordinates (sleeper by sleeper, as
//! [`crate::model::track::Track`] numbers it); the rail in its modes.
//! `B` needs every bed DOF held by a mass or a spring, so a static operator
//! (`c_m = 0`) over a hanging sleeper is refused (the caller then uses the
//! reference form).

use faer::linalg::solvers::Solve;
use faer::Mat;

use crate::error::{Error, Result};
use crate::model::track::Track;
use crate::numeric::{dot, dot_many};

use super::{Combination, TrackBasis, WheelLoad};

/// The bed's `L D Lᵀ` (positive definite: no pivoting).
type Band = crate::numeric::band::SymmetricBand<f64>;

/// `A⁻¹` of `A = c_m M + c_c C + c_k K` with the pads as the coupling (see
/// the module). Track vectors: `[W | U | bed, physical]`.
#[derive(Debug, Clone)]
pub struct PadOperator {
    ra: Vec<f64>,
    rb: Vec<f64>,
    rd: Vec<f64>,
    bed: Band,
    /// `H` (N_s × N_s, row-major).
    h: Vec<f64>,
    basis: TrackBasis,
    /// `√c_m Ĉ[i,m]`, row i (the rail above sleeper i from folded modes).
    rows: Vec<f64>,
    n: usize,
}

/// Scratch of [`PadOperator`]'s solves.
#[derive(Debug, Clone)]
pub struct PadScratch {
    class: Vec<f64>,
    fx: Vec<f64>,
    fv: Vec<f64>,
    modes: Vec<f64>,
    bed: Vec<f64>,
}

impl PadScratch {
    /// Scratch sized for `basis`.
    pub fn new(basis: &TrackBasis) -> Self {
        PadScratch {
            class: vec![0.0; basis.ns],
            fx: vec![0.0; basis.ns],
            fv: vec![0.0; basis.ns],
            modes: vec![0.0; basis.nc],
            bed: vec![0.0; basis.ns * basis.layers],
        }
    }
}

impl PadOperator {
    /// Factor `A` of `track` for the coefficients `c`.
    pub fn new(track: &Track, c: Combination) -> Result<Self> {
        let ns = track.n_sleepers();
        let nc = track.n_modes();
        let nl = track.bed.layers;
        let basis = TrackBasis::new(nc, ns, nl);
        let [ra, rb, rd] = super::operator::rail_blocks(
            track.rail.mass_w,
            track.rail.mass_u,
            &track.rail.stiffness,
            c,
        )?;
        let nb = track.bed.n_dofs();
        let band = track.bed.band(
            |m| c.mass * m,
            |e| c.stiffness * e.stiffness + c.damping * e.damping,
        );
        let w = nl + 1;
        let bed = Band::new(nb, nl, 1.0, |i, j| band[i * w + (j + nl - i)]);
        if !bed.pivots().iter().all(|d| *d > 0.0 && d.is_finite()) {
            return Err(Error::Factorisation {
                matrix: "track bed alone (sleepers, ballast, subballast, subgrade)".into(),
                pivot:
                    "a bed DOF held by neither a mass nor a spring (a hanging sleeper in statics)"
                        .into(),
            });
        }
        let mut rows = vec![0.0; ns * ns];
        for i in 0..ns {
            for (m, ch) in basis.row(i).iter().enumerate() {
                rows[i * ns + m] = basis.sqrt_c[m] * ch;
            }
        }
        let mut op = PadOperator {
            ra,
            rb,
            rd,
            bed,
            h: Vec::new(),
            basis,
            rows,
            n: track.n_dofs(),
        };
        // Capacitance K_p⁻¹ + F_rail + G_bed.
        let b = &op.basis;
        let mut sum_a = vec![0.0; ns];
        for h in 0..nc {
            if b.sign[h] != 0.0 {
                sum_a[b.class[h]] += op.ra[h];
            }
        }
        let mut cap = Mat::<f64>::zeros(ns, ns);
        for i in 0..ns {
            for j in 0..=i {
                let (ri, rj) = (
                    &op.rows[i * ns..(i + 1) * ns],
                    &op.rows[j * ns..(j + 1) * ns],
                );
                let mut f = 0.0;
                for m in 0..ns {
                    f += ri[m] * sum_a[m] * rj[m];
                }
                cap[(i, j)] = f;
                cap[(j, i)] = f;
            }
        }
        let mut col = vec![0.0; nb];
        for j in 0..ns {
            col.iter_mut().for_each(|v| *v = 0.0);
            col[j * nl] = 1.0;
            op.bed.solve(&mut col);
            for i in 0..ns {
                cap[(i, j)] += col[i * nl];
            }
        }
        for i in 0..ns {
            let kappa = c.stiffness * track.pad_stiffness[i] + c.damping * track.pad_damping[i];
            if !(kappa > 0.0 && kappa.is_finite()) {
                return Err(Error::Factorisation {
                    matrix: "pad coupling".into(),
                    pivot: format!("the pad of sleeper {}: zero stiffness and damping", i + 1),
                });
            }
            cap[(i, i)] += 1.0 / kappa;
        }
        let mut inv = Mat::<f64>::identity(ns, ns);
        cap.partial_piv_lu().solve_in_place(inv.as_mut());
        if (0..ns * ns).any(|k| !inv[(k / ns, k % ns)].is_finite()) {
            return Err(Error::Factorisation {
                matrix: "pad capacitance (rail and bed flexibility at the sleepers)".into(),
                pivot: "a singular pivot".into(),
            });
        }
        op.h = (0..ns * ns).map(|k| -inv[(k / ns, k % ns)]).collect();
        Ok(op)
    }

    /// Number of track DOFs.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Number of correction terms (one per sleeper).
    pub fn n_corrections(&self) -> usize {
        self.basis.ns
    }

    /// The rail above every sleeper from rail-mode values `w`: `out_i =
    /// Σ_m √c_m Ĉ[i,m] (fold w)_m`.
    #[inline(always)]
    fn rail_at_sleepers(&self, w: &[f64], out: &mut [f64], class: &mut [f64]) {
        let ns = self.basis.ns;
        class.iter_mut().for_each(|v| *v = 0.0);
        self.basis.fold(w, class);
        for (i, o) in out.iter_mut().enumerate() {
            *o = dot(&self.rows[i * ns..(i + 1) * ns], class);
        }
    }

    /// `g_h = Σ_i f_i sin(k_h x_i)`: loads `f` at the sleepers on the rail
    /// modes (`unfold(Σ_i f_i √c Ĉ[i,·])`), into `modes`.
    #[inline(always)]
    fn sleeper_loads(&self, f: &[f64], modes: &mut [f64], class: &mut [f64]) {
        let ns = self.basis.ns;
        class.iter_mut().for_each(|v| *v = 0.0);
        for (i, fi) in f.iter().enumerate() {
            for (c, r) in class.iter_mut().zip(&self.rows[i * ns..(i + 1) * ns]) {
                *c += fi * r;
            }
        }
        self.basis.unfold(class, modes);
    }

    /// `x ← A₀⁻¹ x`.
    #[inline(always)]
    pub fn solve_diagonal(&self, x: &mut [f64], _sc: &mut PadScratch) {
        let nc = self.basis.nc;
        let (w, rest) = x.split_at_mut(nc);
        let (u, bed) = rest.split_at_mut(nc);
        super::operator::rail_solve(&self.ra, &self.rb, &self.rd, w, u);
        self.bed.solve(bed);
    }

    /// `w = Uᵀ x`: each pad's compression.
    #[inline(always)]
    pub fn correction_weights(&self, x: &[f64], w: &mut [f64], sc: &mut PadScratch) {
        let (nc, nl) = (self.basis.nc, self.basis.layers);
        self.rail_at_sleepers(&x[..nc], w, &mut sc.class);
        let bed = &x[2 * nc..];
        for (i, wi) in w.iter_mut().enumerate() {
            *wi -= bed[i * nl];
        }
    }

    /// `z = H w`.
    #[inline(always)]
    pub fn correction_amplitudes(&self, w: &[f64], z: &mut [f64]) {
        let ns = self.basis.ns;
        for (p, zp) in z.iter_mut().enumerate() {
            *zp = dot(&self.h[p * ns..(p + 1) * ns], w);
        }
    }

    /// `x += Y z = A₀⁻¹ U z`.
    #[inline(always)]
    pub fn add_correction(&self, z: &[f64], x: &mut [f64], sc: &mut PadScratch) {
        let (nc, nl) = (self.basis.nc, self.basis.layers);
        self.sleeper_loads(z, &mut sc.modes, &mut sc.class);
        let (w, rest) = x.split_at_mut(nc);
        let (u, bed) = rest.split_at_mut(nc);
        for ((w, u), (g, (a, bb))) in w
            .iter_mut()
            .zip(u.iter_mut())
            .zip(sc.modes.iter().zip(self.ra.iter().zip(&self.rb)))
        {
            *w += a * g;
            *u += bb * g;
        }
        let y = &mut sc.bed;
        y.iter_mut().for_each(|v| *v = 0.0);
        for (i, zi) in z.iter().enumerate() {
            y[i * nl] = -zi;
        }
        self.bed.solve(y);
        for (b, v) in bed.iter_mut().zip(y.iter()) {
            *b += v;
        }
    }

    /// `x ← A⁻¹ x`.
    pub fn solve(&self, x: &mut [f64], sc: &mut PadScratch) {
        let ns = self.basis.ns;
        self.solve_diagonal(x, sc);
        let (mut w, mut z) = (vec![0.0; ns], vec![0.0; ns]);
        self.correction_weights(x, &mut w, sc);
        self.correction_amplitudes(&w, &mut z);
        self.add_correction(&z, x, sc);
    }

    /// `A₀⁻¹` of a rail-mode load `s`, summarised: `a_h s_h`, `w = Uᵀ A₀⁻¹ b`
    /// (the rail above each sleeper) and `H w`.
    #[inline(always)]
    pub fn wheel_load(&self, s: &[f64], out: &mut WheelLoad, sc: &mut PadScratch) {
        let ns = self.basis.ns;
        for ((o, a), sh) in out.as_.iter_mut().zip(&self.ra).zip(&s[..self.basis.nc]) {
            *o = a * sh;
        }
        if out.w.len() != ns {
            out.w.resize(ns, 0.0);
            out.hw.resize(ns, 0.0);
        }
        self.rail_at_sleepers(&out.as_, &mut out.w, &mut sc.class);
        self.correction_amplitudes(&out.w, &mut out.hw);
    }

    /// `bᵀ A⁻¹ b'` for the rail-mode loads `s` (of `a`) and that of `bl`.
    #[inline(always)]
    pub fn flexibility(&self, s: &[f64], a: &WheelLoad, bl: &WheelLoad) -> f64 {
        dot(&s[..self.basis.nc], &bl.as_) + dot(&a.w, &bl.hw)
    }

    /// [`Self::flexibility`] of `a` with each load of `rest` into `out`,
    /// from the direct parts `direct[k] = s·(a∘s')`: the same bits.
    #[inline(always)]
    pub fn flexibility_row(
        &self,
        direct: &[f64],
        a: &WheelLoad,
        rest: &[WheelLoad],
        out: &mut [f64],
    ) {
        dot_many(&a.w, |k| &rest[k].hw, out);
        for (o, d) in out.iter_mut().zip(direct) {
            *o += d; // d + o: addition commutes bit for bit
        }
    }

    /// `s·(A⁻¹ r)_W` from `z_d = A₀⁻¹ r` and its amplitudes `zc`.
    #[inline(always)]
    pub fn rail_response(&self, s: &[f64], load: &WheelLoad, z_d: &[f64], zc: &[f64]) -> f64 {
        let direct = dot(&s[..self.basis.nc], &z_d[..self.basis.nc]);
        self.rail_response_from(direct, load, zc)
    }

    /// [`Self::rail_response`] from its direct part `s·z_d` (rail part).
    #[inline(always)]
    pub fn rail_response_from(&self, direct: f64, load: &WheelLoad, zc: &[f64]) -> f64 {
        direct + dot(&load.w, zc)
    }

    /// `out += A₀⁻¹ Σ_k p_k b_k`; its weights `Σ_k p_k w_k` into `w`.
    #[inline(always)]
    pub fn rail_loads_response(
        &self,
        p: &[f64],
        shapes: &[Vec<f64>],
        loads: &[WheelLoad],
        out: &mut [f64],
        w: &mut [f64],
        sc: &mut PadScratch,
    ) {
        let nc = self.basis.nc;
        let sum = &mut sc.modes;
        sum.iter_mut().for_each(|v| *v = 0.0);
        w.iter_mut().for_each(|v| *v = 0.0);
        for (k, pk) in p.iter().enumerate() {
            for (sv, sh) in sum.iter_mut().zip(&shapes[k]) {
                *sv += pk * sh;
            }
            for (wq, lw) in w.iter_mut().zip(&loads[k].w) {
                *wq += pk * lw;
            }
        }
        let (wp, rest) = out.split_at_mut(nc);
        for ((wp, up), (sv, (a, bb))) in wp
            .iter_mut()
            .zip(rest[..nc].iter_mut())
            .zip(sum.iter().zip(self.ra.iter().zip(&self.rb)))
        {
            *wp += a * sv;
            *up += bb * sv;
        }
    }

    /// `out = K x + C v` of `track` in these coordinates (rail modes,
    /// physical bed): the rail blocks, the bed elements, and the pads
    /// through the rail at the sleepers.
    pub fn internal_force(
        &self,
        track: &Track,
        x: &[f64],
        v: &[f64],
        out: &mut [f64],
        sc: &mut PadScratch,
    ) {
        let (nc, nl, ns) = (self.basis.nc, self.basis.layers, self.basis.ns);
        out.iter_mut().for_each(|o| *o = 0.0);
        track.internal_force_without_pads(x, v, out);
        let (fx, fv) = (&mut sc.fx, &mut sc.fv);
        self.rail_at_sleepers(&x[..nc], fx, &mut sc.class);
        self.rail_at_sleepers(&v[..nc], fv, &mut sc.class);
        let off = 2 * nc;
        for i in 0..ns {
            let f = track.pad_stiffness[i] * (fx[i] - x[off + i * nl])
                + track.pad_damping[i] * (fv[i] - v[off + i * nl]);
            fx[i] = f;
            out[off + i * nl] -= f;
        }
        self.sleeper_loads(fx, &mut sc.modes, &mut sc.class);
        for (o, g) in out[..nc].iter_mut().zip(&sc.modes) {
            *o += g;
        }
    }
}
