//! The track's M, C and K in solver coordinates: rail 2×2 blocks per mode,
//! one L×L bed block per class, the pad coupling, the end corrections.

use crate::error::{Error, Result};
use crate::model::rail::ModeStiffness;
use crate::model::track::Track;
use crate::numeric::dot;

use super::TrackBasis;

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
    #[inline(always)]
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
    /// holds at least 2 N_s + N_c values.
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
        for (e, row) in self.ends.iter().zip(&self.end_rows) {
            let (xb, vb) = (&x[off..], &v[off..]);
            let g = e.stiffness * dot(row, xb) + e.damping * dot(row, vb);
            for (o, r) in out[off..].iter_mut().zip(row) {
                *o -= g * r;
            }
        }
    }
}
