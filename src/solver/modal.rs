//! The track in modal coordinates, where the step operator is block
//! diagonal: the solver's core.
//!
//! **Coordinates.** The rail keeps its modal coordinates `W_h`, `U_h`
//! (Eq. 2). The bed, numbered sleeper `i` by layer `l` in the physical
//! state, is written per layer in the orthonormal DST-II basis
//!
//! ```text
//! b_{i,l} = Σ_m Ĉ[i,m] β_{m,l},   Ĉ[i,m] = sin((m+1)π(i+½)/N) / √c_m,
//! c_m = N/2 (m < N−1),  c_{N−1} = N,          i, m = 0..N−1,  N = N_s,
//! ```
//!
//! an orthogonal change of basis (`ĈᵀĈ = I`): kinetic and strain energies are
//! unchanged and Newmark, being linear and DOF-wise, commutes with it.
//!
//! **Why it diagonalises.** With the sleepers at `x_i = (i+½)d` on
//! `L = N d`, the rail mode shapes at the sleepers alias exactly
//! (`sin(hπx_i/L) = σ_h C[i,m(h)]`, σ = ±1 or 0; see [`TrackBasis`]), so the
//! pad compression at sleeper i is `(Ĉ q)_i` with `q_m = √c_m Ŵ_m − β_{m,0}`,
//! `Ŵ_m = Σ_{h→m} σ_h W_h`: the pads couple only the rail modes of one class
//! m with the bed coordinates of the same m. The bed cells are identical, so
//! every element inside a cell stays the same element for each m; the shear
//! springs between neighbouring blocks form a chain Laplacian which the
//! DST-II diagonalises (`λ_m = 4 sin²((m+1)π/2N)`) when the end blocks are
//! tied to antisymmetric mirror images (the odd extension that the rail's
//! sine modes imply). The model's end blocks have real neighbours only, so
//! the difference — a spring `2K_j` (and damper `2C_j`) to ground at the two
//! end blocks of each sheared layer — is subtracted as a rank-r correction
//! (r ≤ 4), exactly.
//!
//! **Solving.** For `A = c_m M + c_c C + c_k K`: per class m, the rail 2×2
//! blocks and the bed's L×L block plus one rank-one pad term (Sherman–Morrison,
//! scalar per m); then the end correction by Woodbury with an r×r matrix. A
//! solve costs O(N_c + N_s), no dense N_s × N_s work, no transform per step.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::error::{Error, Result};
use crate::model::rail::ModeStiffness;
use crate::model::track::Track;
use crate::numeric::dot;

/// Coefficients of `A = c_m M + c_c C + c_k K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Combination {
    pub mass: f64,
    pub damping: f64,
    pub stiffness: f64,
}

impl Combination {
    /// K alone (statics).
    pub const STIFFNESS: Combination = Combination {
        mass: 0.0,
        damping: 0.0,
        stiffness: 1.0,
    };
}

/// The fold of the rail modes onto the DST classes and the bed basis.
#[derive(Debug, Clone)]
pub struct TrackBasis {
    pub nc: usize,
    pub ns: usize,
    /// Bed DOFs per sleeper (3 four-layer, 1 two-layer).
    pub layers: usize,
    /// Class m(h) of each rail mode.
    pub class: Vec<usize>,
    /// σ_h: `sin(k_h x_i) = σ_h C[i, m(h)]`; 0 for modes vanishing at every sleeper.
    pub sign: Vec<f64>,
    /// √c_m.
    pub sqrt_c: Vec<f64>,
    /// Ĉ row-major (`chat[i * N + m]`).
    pub chat: Vec<f64>,
}

impl TrackBasis {
    /// The basis of `nc` rail modes over `ns` sleepers at `(i+½)d`.
    pub fn new(nc: usize, ns: usize, layers: usize) -> Self {
        let mut class = Vec::with_capacity(nc);
        let mut sign = Vec::with_capacity(nc);
        for h in 1..=nc {
            let r = h % (2 * ns);
            let s = if (h / (2 * ns)).is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            if r == 0 {
                class.push(0);
                sign.push(0.0);
            } else if r <= ns {
                class.push(r - 1);
                sign.push(s);
            } else {
                class.push(2 * ns - r - 1);
                sign.push(s);
            }
        }
        let c = |m: usize| {
            if m + 1 == ns {
                ns as f64
            } else {
                ns as f64 / 2.0
            }
        };
        let sqrt_c: Vec<f64> = (0..ns).map(|m| c(m).sqrt()).collect();
        let mut chat = vec![0.0; ns * ns];
        for i in 0..ns {
            for m in 0..ns {
                let arg = (m + 1) as f64 * std::f64::consts::PI * (i as f64 + 0.5) / ns as f64;
                chat[i * ns + m] = arg.sin() / sqrt_c[m];
            }
        }
        TrackBasis {
            nc,
            ns,
            layers,
            class,
            sign,
            sqrt_c,
            chat,
        }
    }

    /// `dst[m] += Σ_{h→m} σ_h src[h]` (the fold), by contiguous chunks.
    pub fn fold(&self, src: &[f64], dst: &mut [f64]) {
        fold_into(&src[..self.nc], dst, self.ns);
    }

    /// `dst[h] = σ_h src[m(h)]` (the unfold), by contiguous chunks.
    pub fn unfold(&self, src: &[f64], dst: &mut [f64]) {
        unfold_from(src, &mut dst[..self.nc], self.ns);
    }

    /// Row i of Ĉ: the physical value at sleeper i of each bed coordinate.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.chat[i * self.ns..(i + 1) * self.ns]
    }

    /// Offset of the bed coordinates in a track vector.
    pub fn bed_offset(&self) -> usize {
        2 * self.nc
    }

    /// Physical bed value of sleeper i, layer l, from a solver track vector.
    pub fn bed_at(&self, xt: &[f64], i: usize, l: usize) -> f64 {
        let off = self.bed_offset();
        let row = self.row(i);
        let mut s = 0.0;
        for (m, c) in row.iter().enumerate() {
            s += c * xt[off + m * self.layers + l];
        }
        s
    }

    /// Physical → solver coordinates of a track vector (bed: β = Ĉᵀ b).
    pub fn to_solver(&self, phys: &[f64]) -> Vec<f64> {
        self.transform(phys, true)
    }

    /// Solver → physical coordinates of a track vector (bed: b = Ĉ β).
    pub fn to_physical(&self, solver: &[f64]) -> Vec<f64> {
        self.transform(solver, false)
    }

    fn transform(&self, v: &[f64], forward: bool) -> Vec<f64> {
        let (ns, nl, off) = (self.ns, self.layers, self.bed_offset());
        let mut out = v.to_vec();
        for l in 0..nl {
            for a in 0..ns {
                let mut s = 0.0;
                for b in 0..ns {
                    // forward: β_a = Σ_i Ĉ[i,a] b_i; back: b_a = Σ_m Ĉ[a,m] β_m.
                    let c = if forward {
                        self.chat[b * ns + a]
                    } else {
                        self.chat[a * ns + b]
                    };
                    s += c * v[off + b * nl + l];
                }
                out[off + a * nl + l] = s;
            }
        }
        out
    }
}

/// A shear spring-damper of the free chain end, subtracted from the
/// antisymmetric-end (diagonal) bed: `2K_j` and `2C_j` to ground at `sleeper`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndCorrection {
    pub layer: usize,
    pub sleeper: usize,
    pub stiffness: f64,
    pub damping: f64,
}

/// The track's M, C, K in solver coordinates.
#[derive(Debug, Clone)]
pub struct ModalTrack {
    pub basis: TrackBasis,
    pub mass_w: f64,
    pub mass_u: f64,
    pub rail: Vec<ModeStiffness>,
    /// The rail blocks' entries as vectors (for the internal force loop).
    kww: Vec<f64>,
    kwu: Vec<f64>,
    kuu: Vec<f64>,
    pub pad_stiffness: f64,
    pub pad_damping: f64,
    /// Mass of each bed layer (kg).
    pub bed_mass: Vec<f64>,
    /// Per class m: bed stiffness and damping, L×L row-major (cell elements
    /// plus λ_m × the shear of each layer).
    pub bed_k: Vec<Vec<f64>>,
    pub bed_c: Vec<Vec<f64>>,
    pub ends: Vec<EndCorrection>,
    /// Each end's row of Ĉ laid out as a bed vector (zero off its layer).
    end_rows: Vec<Vec<f64>>,
    /// Gravity load in solver coordinates.
    pub gravity: Vec<f64>,
}

fn layout_error(rule: &str) -> Error {
    Error::invalid("track layout", "as built", rule.to_string())
}

impl ModalTrack {
    /// The modal form of `track`. Needs the layout the scenario builds:
    /// `N_s ≥ 2` sleepers at `(i+½)d` on `L = N_s d`, equal pads, identical
    /// bed cells.
    pub fn new(track: &Track) -> Result<Self> {
        let ns = track.n_sleepers();
        let nc = track.n_modes();
        let nl = track.bed.layers;
        if ns < 2 || nl == 0 {
            return Err(layout_error("needs at least 2 sleepers and one bed layer"));
        }
        let len = track.rail.length;
        let d = len / ns as f64;
        if track
            .sleeper_positions
            .iter()
            .enumerate()
            .any(|(i, &x)| (x - (i as f64 + 0.5) * d).abs() > 1e-9 * len)
        {
            return Err(layout_error(
                "the sleepers must sit at (i + 1/2) d on L = N_s d",
            ));
        }
        let (kp, cp) = (track.pad_stiffness[0], track.pad_damping[0]);
        if track
            .pad_stiffness
            .iter()
            .zip(&track.pad_damping)
            .any(|(&k, &c)| k != kp || c != cp)
        {
            return Err(layout_error("every pad must be the same"));
        }
        // Bed: cell elements (within a sleeper's column, or to ground) and
        // shear elements (same layer, neighbouring sleepers).
        let bed = &track.bed;
        let mut cell = vec![vec![(0.0, 0.0); nl * nl]; ns];
        let mut shear = vec![vec![None::<(f64, f64)>; nl]; ns.saturating_sub(1)];
        for e in &bed.elements {
            let (ia, la) = (e.a / nl, e.a % nl);
            match e.b {
                None => {
                    let c = &mut cell[ia][la * nl + la];
                    c.0 += e.stiffness;
                    c.1 += e.damping;
                }
                Some(b) => {
                    let (ib, lb) = (b / nl, b % nl);
                    if ib == ia {
                        for (p, q, sgn) in
                            [(la, la, 1.0), (lb, lb, 1.0), (la, lb, -1.0), (lb, la, -1.0)]
                        {
                            let c = &mut cell[ia][p * nl + q];
                            c.0 += sgn * e.stiffness;
                            c.1 += sgn * e.damping;
                        }
                    } else if ib.abs_diff(ia) == 1 && la == lb {
                        let i = ia.min(ib);
                        match &mut shear[i][la] {
                            Some(s) => {
                                s.0 += e.stiffness;
                                s.1 += e.damping;
                            }
                            s => *s = Some((e.stiffness, e.damping)),
                        }
                    } else {
                        return Err(layout_error(
                            "bed elements may join layers of one sleeper or one layer of neighbours only",
                        ));
                    }
                }
            }
        }
        if cell.iter().any(|c| *c != cell[0]) || shear.iter().any(|s| *s != shear[0]) {
            return Err(layout_error("every bed cell must be the same"));
        }
        if (0..ns).any(|i| (0..nl).any(|l| bed.mass[i * nl + l] != bed.mass[l])) {
            return Err(layout_error("every bed cell must have the same masses"));
        }
        let shear0: Vec<(f64, f64)> = shear[0].iter().map(|s| s.unwrap_or((0.0, 0.0))).collect();
        let mut bed_k = Vec::with_capacity(ns);
        let mut bed_c = Vec::with_capacity(ns);
        for m in 0..ns {
            let lam = 4.0
                * ((m + 1) as f64 * std::f64::consts::PI / (2.0 * ns as f64))
                    .sin()
                    .powi(2);
            let mut k: Vec<f64> = cell[0].iter().map(|c| c.0).collect();
            let mut c: Vec<f64> = cell[0].iter().map(|c| c.1).collect();
            for l in 0..nl {
                k[l * nl + l] += lam * shear0[l].0;
                c[l * nl + l] += lam * shear0[l].1;
            }
            bed_k.push(k);
            bed_c.push(c);
        }
        let mut ends = Vec::new();
        for (l, &(ks, cs)) in shear0.iter().enumerate() {
            if ks != 0.0 || cs != 0.0 {
                for sleeper in [0, ns - 1] {
                    ends.push(EndCorrection {
                        layer: l,
                        sleeper,
                        stiffness: 2.0 * ks,
                        damping: 2.0 * cs,
                    });
                }
            }
        }
        let basis = TrackBasis::new(nc, ns, nl);
        let gravity = basis.to_solver(&track.gravity_load);
        let end_rows = ends
            .iter()
            .map(|e| {
                let mut r = vec![0.0; ns * nl];
                for (m, c) in basis.row(e.sleeper).iter().enumerate() {
                    r[m * nl + e.layer] = *c;
                }
                r
            })
            .collect();
        Ok(ModalTrack {
            mass_w: track.rail.mass_w,
            mass_u: track.rail.mass_u,
            rail: track.rail.stiffness.clone(),
            kww: track.rail.stiffness.iter().map(|s| s.k_ww).collect(),
            kwu: track.rail.stiffness.iter().map(|s| s.k_wu).collect(),
            kuu: track.rail.stiffness.iter().map(|s| s.k_uu).collect(),
            pad_stiffness: kp,
            pad_damping: cp,
            bed_mass: bed.mass[..nl].to_vec(),
            bed_k,
            bed_c,
            ends,
            end_rows,
            gravity,
            basis,
        })
    }

    /// Number of track DOFs.
    pub fn n_dofs(&self) -> usize {
        2 * self.basis.nc + self.basis.ns * self.basis.layers
    }

    /// Diagonal of the mass matrix in solver coordinates.
    pub fn mass_diagonal(&self) -> Vec<f64> {
        let b = &self.basis;
        let mut m = vec![self.mass_w; b.nc];
        m.extend(std::iter::repeat_n(self.mass_u, b.nc));
        for _ in 0..b.ns {
            m.extend_from_slice(&self.bed_mass);
        }
        m
    }

    /// Bed blocks of the internal force, L fixed.
    fn bed_force<const L: usize>(&self, x: &[f64], v: &[f64], out: &mut [f64]) {
        for (m, (o, (xm, vm))) in out
            .chunks_exact_mut(L)
            .zip(x.chunks_exact(L).zip(v.chunks_exact(L)))
            .enumerate()
        {
            let (k, c) = (&self.bed_k[m], &self.bed_c[m]);
            for p in 0..L {
                let mut f = 0.0;
                for q in 0..L {
                    f += k[p * L + q] * xm[q] + c[p * L + q] * vm[q];
                }
                o[p] = f;
            }
        }
    }

    fn bed_force_general(&self, x: &[f64], v: &[f64], out: &mut [f64]) {
        let nl = self.basis.layers;
        for m in 0..self.basis.ns {
            let (k, c) = (&self.bed_k[m], &self.bed_c[m]);
            let o = m * nl;
            for p in 0..nl {
                let mut f = 0.0;
                for q in 0..nl {
                    f += k[p * nl + q] * x[o + q] + c[p * nl + q] * v[o + q];
                }
                out[o + p] = f;
            }
        }
    }

    /// Pad compressions `q_m = √c_m Ŵ_m − β_{m,0}` of a track vector.
    fn pad_coordinates(&self, xt: &[f64], q: &mut [f64]) {
        let b = &self.basis;
        q.iter_mut().for_each(|v| *v = 0.0);
        b.fold(&xt[..b.nc], q);
        let off = b.bed_offset();
        for m in 0..b.ns {
            q[m] = b.sqrt_c[m] * q[m] - xt[off + m * b.layers];
        }
    }

    /// `out = K x + C v` (N, generalised) in solver coordinates; `scratch`
    /// holds at least 2 N_s + N_c values.
    pub fn internal_force(&self, x: &[f64], v: &[f64], out: &mut [f64], scratch: &mut [f64]) {
        let b = &self.basis;
        let (nc, ns, nl) = (b.nc, b.ns, b.layers);
        let off = b.bed_offset();
        {
            let (xw, xu) = x[..2 * nc].split_at(nc);
            let (ow, ou) = out[..2 * nc].split_at_mut(nc);
            for ((((ow, ou), (w, u)), kww), (kwu, kuu)) in ow
                .iter_mut()
                .zip(ou.iter_mut())
                .zip(xw.iter().zip(xu))
                .zip(&self.kww)
                .zip(self.kwu.iter().zip(&self.kuu))
            {
                *ow = kww * w + kwu * u;
                *ou = kwu * w + kuu * u;
            }
        }
        match nl {
            1 => self.bed_force::<1>(&x[off..], &v[off..], &mut out[off..]),
            3 => self.bed_force::<3>(&x[off..], &v[off..], &mut out[off..]),
            _ => self.bed_force_general(&x[off..], &v[off..], &mut out[off..]),
        }
        let (qx, rest) = scratch.split_at_mut(ns);
        let (qv, g) = rest.split_at_mut(ns);
        self.pad_coordinates(x, qx);
        self.pad_coordinates(v, qv);
        for m in 0..ns {
            qx[m] = self.pad_stiffness * qx[m] + self.pad_damping * qv[m];
            out[off + m * nl] -= qx[m];
            qx[m] *= b.sqrt_c[m];
        }
        b.unfold(qx, g);
        for (o, gh) in out[..nc].iter_mut().zip(g[..nc].iter()) {
            *o += gh;
        }
        for (e, row) in self.ends.iter().zip(&self.end_rows) {
            let (xb, vb) = (&x[off..], &v[off..]);
            let g = e.stiffness * dot(row, xb) + e.damping * dot(row, vb);
            for (o, r) in out[off..].iter_mut().zip(row) {
                *o -= g * r;
            }
        }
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
fn pad9(v: &[f64]) -> [f64; 9] {
    let mut a = [0.0; 9];
    a[..v.len()].copy_from_slice(v);
    a
}

/// Modes come in chunks of N_s: chunk 2k holds modes `2kN_s + 1 ..= 2kN_s + N_s`,
/// equal at the sleepers to `(−1)^k` × modes `1..=N_s` in order; chunk 2k+1
/// holds `(2k+1)N_s + 1 ..= (2k+2)N_s`, equal to `(−1)^k` × modes `N_s−1 ..= 1`
/// (reversed), its last one vanishing at every sleeper.
fn chunks(nc: usize, ns: usize) -> impl Iterator<Item = (usize, usize, bool, f64)> {
    (0..nc.div_ceil(ns)).map(move |ch| {
        let start = ch * ns;
        let len = (nc - start).min(ns);
        let sign = if (ch / 2) % 2 == 0 { 1.0 } else { -1.0 };
        (start, len, ch % 2 == 1, sign)
    })
}

/// `dst[m] += Σ_{h → m} σ_h src[h]` (the fold), by contiguous chunks.
pub(crate) fn fold_into(src: &[f64], dst: &mut [f64], ns: usize) {
    for (start, len, reversed, sign) in chunks(src.len(), ns) {
        let part = &src[start..start + len];
        if !reversed {
            for (d, v) in dst[..len].iter_mut().zip(part) {
                *d += sign * v;
            }
        } else {
            // Position p maps to index ns − 2 − p; p = ns − 1 vanishes.
            let l = len.min(ns - 1);
            for (d, v) in dst[ns - 1 - l..ns - 1].iter_mut().rev().zip(&part[..l]) {
                *d += sign * v;
            }
        }
    }
}

/// `dst[h] = σ_h src[m(h)]` (the unfold), by contiguous chunks.
pub(crate) fn unfold_from(src: &[f64], dst: &mut [f64], ns: usize) {
    for (start, len, reversed, sign) in chunks(dst.len(), ns) {
        let part = &mut dst[start..start + len];
        if !reversed {
            for (d, v) in part.iter_mut().zip(&src[..len]) {
                *d = sign * v;
            }
        } else {
            let l = len.min(ns - 1);
            for (d, v) in part[..l]
                .iter_mut()
                .zip(src[ns - 1 - l..ns - 1].iter().rev())
            {
                *d = sign * v;
            }
            if len == ns {
                part[ns - 1] = 0.0;
            }
        }
    }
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::foundation::{LayerProperties, SupportProperties, TrackBed};
    use crate::model::rail::{ModalRail, RailSection};

    pub(crate) fn track(ns: usize, nc: usize, four: bool) -> Track {
        let section = RailSection {
            mass_per_length: 56.0,
            area: 7.17e-3,
            youngs_modulus: 2.07e11,
            shear_modulus: 8.1e10,
            second_moment: 2.35e-5,
            shear_coefficient: 0.34,
        };
        let d = 0.6;
        let rail = ModalRail::new(section, ns as f64 * d, nc);
        let layers = if four {
            LayerProperties::Four {
                sleeper_stiffness: 79e6,
                sleeper_damping: 50e3,
                ballast_mass: 44.8,
                ballast_stiffness: 29e6,
                ballast_damping: 28.9e3,
                subballast_mass: 74.7,
                subballast_stiffness: 312e6,
                subballast_damping: 122e3,
                subgrade_stiffness: 23.4e6,
                subgrade_damping: 31e3,
                shear_factor: 0.3,
                subballast_shear_factor: 0.3,
            }
        } else {
            LayerProperties::Two {
                stiffness: 31.6e6,
                damping: 21.8e3,
            }
        };
        let sp = SupportProperties {
            pad_stiffness: 201e6,
            pad_damping: 70.4e3,
            sleeper_mass: 50.0,
            layers,
        };
        let bed = TrackBed::new(ns, &sp);
        let pos = (0..ns).map(|i| (i as f64 + 0.5) * d).collect();
        Track::new(rail, bed, pos, sp.pad_stiffness, sp.pad_damping, 9.81)
    }

    /// Dense physical matrix of `Track::internal_force` (columns of unit
    /// displacements or velocities).
    fn dense(t: &Track, velocity: bool) -> Vec<Vec<f64>> {
        let n = t.n_dofs();
        let zero = vec![0.0; n];
        (0..n)
            .map(|j| {
                let mut e = vec![0.0; n];
                e[j] = 1.0;
                let mut col = vec![0.0; n];
                if velocity {
                    t.internal_force(&zero, &e, &mut col);
                } else {
                    t.internal_force(&e, &zero, &mut col);
                }
                col
            })
            .collect()
    }

    fn test_vec(n: usize, seed: f64) -> Vec<f64> {
        (0..n).map(|i| ((i as f64 + 1.0) * seed).sin()).collect()
    }

    #[test]
    fn modal_forces_equal_the_physical_ones_for_odd_and_even_n() {
        for (ns, nc, four) in [(7, 30, true), (8, 33, true), (12, 48, false), (5, 21, true)] {
            let t = track(ns, nc, four);
            let mt = ModalTrack::new(&t).unwrap();
            let n = t.n_dofs();
            let (x, v) = (test_vec(n, 0.37), test_vec(n, 1.91));
            let mut fp = vec![0.0; n];
            t.internal_force(&x, &v, &mut fp);
            let b = &mt.basis;
            let mut fs = vec![0.0; n];
            let mut scratch = vec![0.0; 2 * ns + nc];
            mt.internal_force(&b.to_solver(&x), &b.to_solver(&v), &mut fs, &mut scratch);
            let back = b.to_physical(&fs);
            let scale = fp.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for i in 0..n {
                assert!(
                    (back[i] - fp[i]).abs() < 1e-12 * scale,
                    "ns={ns} DOF {i}: {} vs {}",
                    back[i],
                    fp[i]
                );
            }
            // Transform round trip and mass diagonal.
            let rt = b.to_physical(&b.to_solver(&x));
            assert!(rt.iter().zip(&x).all(|(a, c)| (a - c).abs() < 1e-13));
            assert_eq!(mt.mass_diagonal().len(), n);
        }
    }

    #[test]
    fn modal_solve_inverts_the_physical_operator() {
        for (ns, nc, four) in [(7, 30, true), (8, 33, true), (12, 48, false)] {
            let t = track(ns, nc, four);
            let mt = ModalTrack::new(&t).unwrap();
            let (kd, cd) = (dense(&t, false), dense(&t, true));
            let mass = t.mass_diagonal();
            for c in [
                Combination::STIFFNESS,
                Combination {
                    mass: 1.0,
                    damping: 0.5e-5,
                    stiffness: 0.25e-10,
                },
            ] {
                let op = ModalOperator::new(&mt, c).unwrap();
                let n = t.n_dofs();
                let rhs = test_vec(n, 0.73);
                let mut sc = Scratch::new(&mt.basis);
                let mut x = mt.basis.to_solver(&rhs);
                op.solve(&mut x, &mut sc);
                let x = mt.basis.to_physical(&x);
                // A x = rhs, with A from the physical routines.
                let mut worst = 0.0f64;
                for i in 0..n {
                    let mut ax = c.mass * mass[i] * x[i];
                    for j in 0..n {
                        ax += (c.stiffness * kd[j][i] + c.damping * cd[j][i]) * x[j];
                    }
                    worst = worst.max((ax - rhs[i]).abs());
                }
                assert!(worst < 1e-9, "ns={ns} {c:?}: residual {worst:e}");
                // Flexibility of two rail loads = bᵀ A⁻¹ b' by a full solve.
                let s1 = test_vec(nc, 0.21);
                let s2 = test_vec(nc, 0.55);
                let mut w1 = WheelLoad::new(nc, ns);
                let mut w2 = WheelLoad::new(nc, ns);
                op.wheel_load(&s1, &mut w1);
                op.wheel_load(&s2, &mut w2);
                let mut full = vec![0.0; n];
                op.solve_rail_load(&s2, &mut full, &mut sc);
                let direct: f64 = s1.iter().zip(&full[..nc]).map(|(a, b)| a * b).sum();
                let f12 = op.flexibility(&s1, &w1, &w2);
                let f21 = op.flexibility(&s2, &w2, &w1);
                assert!(
                    (f12 - direct).abs() < 1e-12 * direct.abs().max(1e-30) + 1e-22,
                    "{f12} {direct}"
                );
                assert!((f12 - f21).abs() <= 1e-12 * f12.abs());
                // The step's pieces: A⁻¹(r + p₁b₁ + p₂b₂) assembled from the
                // diagonal solve, the load summaries and one correction
                // equals the full solve; s·(A⁻¹r)_W from the summaries too.
                let p = [0.3, 0.7];
                let shapes = vec![s1.clone(), s2.clone()];
                let loads = vec![w1.clone(), w2.clone()];
                let r = test_vec(n, 1.3);
                let mut zd = r.clone();
                op.solve_diagonal(&mut zd, &mut sc);
                let wz = op.correction_weights(&zd);
                let zc = op.correction_amplitudes(&wz);
                let mut total = zd.clone();
                let wp = op.rail_loads_response(&p, &shapes, &loads, &mut total, &mut sc);
                let mut wt = [0.0; MAX_CORRECTIONS];
                for q in 0..MAX_CORRECTIONS {
                    wt[q] = wz[q] + wp[q];
                }
                op.add_correction(&op.correction_amplitudes(&wt), &mut total, &mut sc);
                let mut full = r.clone();
                for h in 0..nc {
                    full[h] += p[0] * s1[h] + p[1] * s2[h];
                }
                op.solve(&mut full, &mut sc);
                let scale = full.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for i in 0..n {
                    assert!((total[i] - full[i]).abs() < 1e-11 * scale, "DOF {i}");
                }
                let mut zfull = r.clone();
                op.solve(&mut zfull, &mut sc);
                let exact: f64 = s1.iter().zip(&zfull[..nc]).map(|(a, b)| a * b).sum();
                let got = op.rail_response(&s1, &w1, &zd, &zc);
                assert!((got - exact).abs() < 1e-11 * exact.abs().max(1e-30));
            }
        }
    }

    #[test]
    fn chunked_fold_and_unfold_match_the_class_map() {
        for (ns, nc) in [(7usize, 40usize), (8, 50), (5, 10), (9, 9)] {
            let b = TrackBasis::new(nc, ns, 1);
            let src = test_vec(nc, 0.9);
            let mut fast = vec![0.0; ns];
            b.fold(&src, &mut fast);
            let mut slow = vec![0.0; ns];
            for h in 0..nc {
                slow[b.class[h]] += b.sign[h] * src[h];
            }
            assert!(fast.iter().zip(&slow).all(|(a, c)| (a - c).abs() < 1e-14));
            let cls = test_vec(ns, 0.4);
            let mut out = vec![9.0; nc];
            b.unfold(&cls, &mut out);
            for h in 0..nc {
                assert_eq!(out[h], b.sign[h] * cls[b.class[h]], "ns={ns} h={h}");
            }
        }
    }

    #[test]
    fn the_fold_reproduces_the_mode_shapes_at_the_sleepers() {
        for ns in [7usize, 8] {
            let nc = 5 * ns + 3;
            let b = TrackBasis::new(nc, ns, 1);
            for h in 0..nc {
                for i in 0..ns {
                    let exact = ((h + 1) as f64 * std::f64::consts::PI * (i as f64 + 0.5)
                        / ns as f64)
                        .sin();
                    let m = b.class[h];
                    let folded = b.sign[h] * b.row(i)[m] * b.sqrt_c[m];
                    assert!((exact - folded).abs() < 1e-12, "ns={ns} h={h} i={i}");
                }
            }
        }
    }
}
