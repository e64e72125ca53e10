//! The track's M, C and K in solver coordinates: rail 2×2 blocks per mode,
//! one L×L bed block per class, the pad coupling, the end corrections.

use crate::error::{Error, Result};
use crate::model::rail::ModeStiffness;
use crate::model::track::Track;
use crate::numeric::dot;

use super::TrackBasis;

/// A point of the track that a correction acts on (physical coordinates).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Local {
    /// The rail's deflection above sleeper i (`Σ_h sin(k_h x_i) W_h`).
    Rail(usize),
    /// Bed layer `layer` of sleeper `sleeper` (0 the sleeper).
    Bed {
        /// The sleeper (0-based).
        sleeper: usize,
        /// The layer (0 the sleeper).
        layer: usize,
    },
}

/// What a correction stands for (for messages and counts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CorrectionKind {
    /// The free end of a shear chain (`−2K_j`, `−2C_j` to ground at an end
    /// block): the difference between the model's ends and the
    /// antisymmetric mirror images the DST basis implies.
    End,
    /// A sleeper whose pad, bed element, mass or shear link differs from
    /// the reference (the uniform track the DST diagonalises).
    Variation,
}

/// A rank-one difference between the track and the reference of
/// [`ModalTrack`]: `(ΔM, ΔC, ΔK) = (m, c, k) u uᵀ` for the functional
/// `u = Σ coef × Local` (e.g. a pad: rail above sleeper i minus sleeper i).
/// Stiffness in N/m, damping in N·s/m, mass in kg.
#[derive(Debug, Clone, PartialEq)]
pub struct Correction {
    /// What the correction stands for.
    pub kind: CorrectionKind,
    /// The functional `u` as terms `(point, coefficient)`.
    pub terms: Vec<(Local, f64)>,
    /// Δk (N/m).
    pub stiffness: f64,
    /// Δc (N·s/m).
    pub damping: f64,
    /// Δm (kg).
    pub mass: f64,
}

/// The track's M, C, K in solver coordinates: a uniform reference (rail
/// blocks, one L×L bed block per class, the pads) plus [`Correction`]s.
///
/// **Non-uniform tracks.** The reference is the track whose every sleeper
/// has, element by element, the most common value along the track (the mean
/// where every sleeper differs, as in a random field): what the DST basis
/// diagonalises. Every difference of the actual track — a pad, a bed
/// element, a block mass, a shear link — is one rank-one correction
/// `δ u uᵀ` on the physical points it joins, and the free ends of the shear
/// chains are corrections of the same kind. A uniform track has the end
/// corrections only; `k` varied sleepers add a few corrections each, so the
/// cost of a solve grows linearly in `k` (see [`super::ModalOperator`]).
#[derive(Debug, Clone)]
pub struct ModalTrack {
    /// The DST basis.
    pub basis: TrackBasis,
    /// Modal mass of the deflection coordinates (kg).
    pub mass_w: f64,
    /// Modal mass of the rotation coordinates (kg·m²).
    pub mass_u: f64,
    /// Per-mode 2×2 rail stiffness blocks.
    pub rail: Vec<ModeStiffness>,
    /// The rail blocks' entries as vectors (for the internal force loop).
    kww: Vec<f64>,
    kwu: Vec<f64>,
    kuu: Vec<f64>,
    /// The reference pad.
    pub pad_stiffness: f64,
    /// The reference pad's damping (N·s/m).
    pub pad_damping: f64,
    /// Mass of each bed layer of the reference (kg).
    pub bed_mass: Vec<f64>,
    /// Per class m: bed stiffness and damping, L×L row-major (cell elements
    /// plus λ_m × the shear of each layer).
    pub bed_k: Vec<Vec<f64>>,
    /// Per class: bed damping, L×L row-major.
    pub bed_c: Vec<Vec<f64>>,
    /// The ends of the shear chains first, then the variations.
    pub corrections: Vec<Correction>,
    /// Each correction's bed terms laid out as a bed vector (zero off its
    /// points), and its rail terms as a class vector (`coef √c_m Ĉ[i,m]`).
    bed_rows: Vec<Vec<f64>>,
    rail_rows: Vec<Option<Vec<f64>>>,
    /// `bed_k[m]` then `bed_c[m]` for every class, one contiguous array
    /// (2 L² per class) for the internal force.
    bed_kc: Vec<f64>,
    /// Gravity load in solver coordinates.
    pub gravity: Vec<f64>,
}

fn layout_error(rule: &str) -> Error {
    Error::invalid("track layout", "as built", rule.to_string())
}

/// The reference value of one element along the track: the most common
/// (exactly equal) value, or the mean where no two agree.
fn reference(values: &[(f64, f64)]) -> (f64, f64) {
    let mut counts: std::collections::HashMap<(u64, u64), (usize, usize)> =
        std::collections::HashMap::new();
    for (i, v) in values.iter().enumerate() {
        counts
            .entry((v.0.to_bits(), v.1.to_bits()))
            .or_insert((0, i))
            .0 += 1;
    }
    // The most common; ties to the first met along the track.
    let (n, first) = counts
        .values()
        .copied()
        .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
        .unwrap_or((0, 0));
    if n >= 2 || values.len() < 2 {
        return values.get(first).copied().unwrap_or((0.0, 0.0));
    }
    let len = values.len() as f64;
    (
        values.iter().map(|v| v.0).sum::<f64>() / len,
        values.iter().map(|v| v.1).sum::<f64>() / len,
    )
}

impl ModalTrack {
    /// The modal form of `track`. Needs the layout the scenario builds:
    /// `N_s ≥ 2` sleepers at `(i+½)d` on `L = N_s d`, every sleeper's bed
    /// made of the same elements (their values may differ).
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
        // Bed: cell elements (within a sleeper's column, or to ground), keyed
        // by their layers in the order sleeper 0 has them, and shear elements
        // (same layer, neighbouring sleepers).
        let bed = &track.bed;
        let mut keys: Vec<(usize, Option<usize>)> = Vec::new();
        for e in &bed.elements {
            if e.a / nl == 0 {
                let key = match e.b {
                    None => (e.a % nl, None),
                    Some(b) if b / nl == 0 => (e.a % nl, Some(b % nl)),
                    Some(_) => continue,
                };
                if !keys.contains(&key) {
                    keys.push(key);
                }
            }
        }
        let mut cell = vec![vec![(0.0, 0.0); keys.len()]; ns];
        let mut shear = vec![vec![None::<(f64, f64)>; nl]; ns - 1];
        for e in &bed.elements {
            let (ia, la) = (e.a / nl, e.a % nl);
            let key = match e.b {
                None => (la, None),
                Some(b) if b / nl == ia => (la, Some(b % nl)),
                Some(b) => {
                    let (ib, lb) = (b / nl, b % nl);
                    if ib.abs_diff(ia) == 1 && la == lb {
                        let s = shear[ia.min(ib)][la].get_or_insert((0.0, 0.0));
                        s.0 += e.stiffness;
                        s.1 += e.damping;
                        continue;
                    }
                    return Err(layout_error(
                        "bed elements may join layers of one sleeper or one layer of neighbours only",
                    ));
                }
            };
            let Some(q) = keys.iter().position(|k| *k == key) else {
                return Err(layout_error(
                    "every sleeper's bed must be made of the same elements",
                ));
            };
            cell[ia][q].0 += e.stiffness;
            cell[ia][q].1 += e.damping;
        }
        let sheared: Vec<bool> = (0..nl)
            .map(|l| shear.iter().any(|s| s[l].is_some()))
            .collect();
        let column = |f: &dyn Fn(usize) -> (f64, f64), n: usize| -> Vec<(f64, f64)> {
            (0..n).map(f).collect()
        };
        let cell_ref: Vec<(f64, f64)> = (0..keys.len())
            .map(|q| reference(&column(&|i| cell[i][q], ns)))
            .collect();
        let shear_ref: Vec<(f64, f64)> = (0..nl)
            .map(|l| {
                if sheared[l] {
                    reference(&column(&|i| shear[i][l].unwrap_or((0.0, 0.0)), ns - 1))
                } else {
                    (0.0, 0.0)
                }
            })
            .collect();
        let mass_ref: Vec<f64> = (0..nl)
            .map(|l| reference(&column(&|i| (bed.mass[i * nl + l], 0.0), ns)).0)
            .collect();
        let (kp, cp) = reference(&column(
            &|i| (track.pad_stiffness[i], track.pad_damping[i]),
            ns,
        ));
        // The reference cell, accumulated in the order of sleeper 0's elements.
        let mut cell0 = vec![(0.0, 0.0); nl * nl];
        for (&(la, lb), &(k, c)) in keys.iter().zip(&cell_ref) {
            match lb {
                None => {
                    let e = &mut cell0[la * nl + la];
                    e.0 += k;
                    e.1 += c;
                }
                Some(lb) => {
                    for (p, q, sgn) in
                        [(la, la, 1.0), (lb, lb, 1.0), (la, lb, -1.0), (lb, la, -1.0)]
                    {
                        let e = &mut cell0[p * nl + q];
                        e.0 += sgn * k;
                        e.1 += sgn * c;
                    }
                }
            }
        }
        let mut bed_k = Vec::with_capacity(ns);
        let mut bed_c = Vec::with_capacity(ns);
        for m in 0..ns {
            let lam = 4.0
                * ((m + 1) as f64 * std::f64::consts::PI / (2.0 * ns as f64))
                    .sin()
                    .powi(2);
            let mut k: Vec<f64> = cell0.iter().map(|c| c.0).collect();
            let mut c: Vec<f64> = cell0.iter().map(|c| c.1).collect();
            for l in 0..nl {
                k[l * nl + l] += lam * shear_ref[l].0;
                c[l * nl + l] += lam * shear_ref[l].1;
            }
            bed_k.push(k);
            bed_c.push(c);
        }
        let bed_at = |sleeper: usize, layer: usize| Local::Bed { sleeper, layer };
        let mut corrections = Vec::new();
        for (l, &(ks, cs)) in shear_ref.iter().enumerate() {
            if ks != 0.0 || cs != 0.0 {
                for sleeper in [0, ns - 1] {
                    corrections.push(Correction {
                        kind: CorrectionKind::End,
                        terms: vec![(bed_at(sleeper, l), 1.0)],
                        stiffness: -(2.0 * ks),
                        damping: -(2.0 * cs),
                        mass: 0.0,
                    });
                }
            }
        }
        let mut vary = |terms: Vec<(Local, f64)>, (k, c): (f64, f64), m: f64| {
            if k != 0.0 || c != 0.0 || m != 0.0 {
                corrections.push(Correction {
                    kind: CorrectionKind::Variation,
                    terms,
                    stiffness: k,
                    damping: c,
                    mass: m,
                });
            }
        };
        for i in 0..ns {
            vary(
                vec![(Local::Rail(i), 1.0), (bed_at(i, 0), -1.0)],
                (track.pad_stiffness[i] - kp, track.pad_damping[i] - cp),
                0.0,
            );
            for (q, &(la, lb)) in keys.iter().enumerate() {
                let mut terms = vec![(bed_at(i, la), 1.0)];
                if let Some(lb) = lb {
                    terms.push((bed_at(i, lb), -1.0));
                }
                let delta = (cell[i][q].0 - cell_ref[q].0, cell[i][q].1 - cell_ref[q].1);
                vary(terms, delta, 0.0);
            }
            for l in 0..nl {
                vary(
                    vec![(bed_at(i, l), 1.0)],
                    (0.0, 0.0),
                    bed.mass[i * nl + l] - mass_ref[l],
                );
            }
            if i + 1 < ns {
                for l in (0..nl).filter(|&l| sheared[l]) {
                    let s = shear[i][l].unwrap_or((0.0, 0.0));
                    vary(
                        vec![(bed_at(i, l), 1.0), (bed_at(i + 1, l), -1.0)],
                        (s.0 - shear_ref[l].0, s.1 - shear_ref[l].1),
                        0.0,
                    );
                }
            }
        }
        let basis = TrackBasis::new(nc, ns, nl);
        let gravity = basis.to_solver(&track.gravity_load);
        let (bed_rows, rail_rows) = corrections
            .iter()
            .map(|c| functional_rows(&basis, &c.terms))
            .unzip();
        let bed_kc = bed_k
            .iter()
            .zip(&bed_c)
            .flat_map(|(k, c)| k.iter().chain(c).copied())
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
            bed_mass: mass_ref,
            bed_k,
            bed_c,
            corrections,
            bed_rows,
            rail_rows,
            bed_kc,
            gravity,
            basis,
        })
    }

    /// Number of corrections of a kind.
    pub fn n_corrections(&self, kind: CorrectionKind) -> usize {
        self.corrections.iter().filter(|c| c.kind == kind).count()
    }

    /// Whether every sleeper is the reference one (the shear chain's ends
    /// aside): the uniform track.
    pub fn is_uniform(&self) -> bool {
        self.n_corrections(CorrectionKind::Variation) == 0
    }

    /// Whether the mass matrix is the reference's (diagonal in solver
    /// coordinates): no block mass varies.
    pub fn has_uniform_mass(&self) -> bool {
        self.corrections.iter().all(|c| c.mass == 0.0)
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
    #[inline(always)]
    fn bed_force<const L: usize>(&self, x: &[f64], v: &[f64], out: &mut [f64]) {
        for (o, ((xm, vm), kc)) in out.chunks_exact_mut(L).zip(
            x.chunks_exact(L)
                .zip(v.chunks_exact(L))
                .zip(self.bed_kc.chunks_exact(2 * L * L)),
        ) {
            let (k, c) = kc.split_at(L * L);
            for p in 0..L {
                let mut f = 0.0;
                for q in 0..L {
                    f += k[p * L + q] * xm[q] + c[p * L + q] * vm[q];
                }
                o[p] = f;
            }
        }
    }

    #[inline(always)]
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
    #[inline(always)]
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
    /// holds at least 3 N_s + N_c values.
    #[inline(always)]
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
        if self.corrections.is_empty() {
            return;
        }
        // Corrections: out += u (k uᵀx + c uᵀv); the rail terms through the
        // folded rail coordinates (scratch: 3 N_s + N_c).
        let (fx, rest) = scratch.split_at_mut(ns);
        let (fv, rest) = rest.split_at_mut(ns);
        let (acc, g) = rest.split_at_mut(ns);
        let rail_terms = self.rail_rows.iter().any(|r| r.is_some());
        if rail_terms {
            for (f, src) in [(&mut *fx, x), (&mut *fv, v)] {
                f.iter_mut().for_each(|v| *v = 0.0);
                b.fold(&src[..nc], f);
            }
        }
        acc.iter_mut().for_each(|v| *v = 0.0);
        for ((c, row), rail) in self
            .corrections
            .iter()
            .zip(&self.bed_rows)
            .zip(&self.rail_rows)
        {
            let (xb, vb) = (&x[off..], &v[off..]);
            let (mut ux, mut uv) = (dot(row, xb), dot(row, vb));
            if let Some(r) = rail {
                ux += dot(r, fx);
                uv += dot(r, fv);
            }
            let gk = c.stiffness * ux + c.damping * uv;
            for (o, r) in out[off..].iter_mut().zip(row) {
                *o += gk * r;
            }
            if let Some(r) = rail {
                for (a, r) in acc.iter_mut().zip(r) {
                    *a += gk * r;
                }
            }
        }
        if rail_terms {
            b.unfold(acc, g);
            for (o, u) in out[..nc].iter_mut().zip(&g[..nc]) {
                *o += u;
            }
        }
    }
}

/// A functional `Σ coef × Local` as a bed vector (its bed terms) and, when
/// it has rail terms, a class vector `Σ coef √c_m Ĉ[i,m]` (the rail above
/// sleeper i is `Σ_m Ĉ[i,m] √c_m Ŵ_m`, `Ŵ = fold(W)`).
pub(super) fn functional_rows(
    b: &TrackBasis,
    terms: &[(Local, f64)],
) -> (Vec<f64>, Option<Vec<f64>>) {
    let nl = b.layers;
    let mut bed = vec![0.0; b.ns * nl];
    let mut rail: Option<Vec<f64>> = None;
    for &(t, coef) in terms {
        match t {
            Local::Bed { sleeper, layer } => {
                for (m, c) in b.row(sleeper).iter().enumerate() {
                    bed[m * nl + layer] += coef * c;
                }
            }
            Local::Rail(i) => {
                let r = rail.get_or_insert_with(|| vec![0.0; b.ns]);
                for (m, c) in b.row(i).iter().enumerate() {
                    r[m] += coef * b.sqrt_c[m] * c;
                }
            }
        }
    }
    (bed, rail)
}
