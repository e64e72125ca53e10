//! The fold of the rail modes onto the DST-II classes of the sleepers
//! (`sin(k_h x_i) = σ_h C[i, m(h)]`) and the orthonormal bed basis Ĉ.

/// The fold of the rail modes onto the DST classes and the bed basis.
#[derive(Debug, Clone)]
pub struct TrackBasis {
    /// Number of DST classes (mode folds).
    pub nc: usize,
    /// Number of sleepers.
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

/// The DST class `m(h)` and sign `σ_h` of each rail mode `h = 1..=nc` on
/// `ns` sleepers at `(i+½)d`: `sin(hπx_i/L) = σ_h sin((m+1)π x_i/L)`, the
/// modes repeating with period `2 ns` in h, mirrored in each half period
/// and changing sign every period; `σ = 0` where `h` is a multiple of
/// `2 ns` (the mode vanishes at every sleeper).
pub(crate) fn alias(nc: usize, ns: usize) -> (Vec<usize>, Vec<f64>) {
    (1..=nc)
        .map(|h| {
            let r = h % (2 * ns);
            let s = if (h / (2 * ns)).is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            match r {
                0 => (0, 0.0),
                r if r <= ns => (r - 1, s),
                r => (2 * ns - r - 1, s),
            }
        })
        .unzip()
}

impl TrackBasis {
    /// The basis of `nc` rail modes over `ns` sleepers at `(i+½)d`.
    pub fn new(nc: usize, ns: usize, layers: usize) -> Self {
        let (class, sign) = alias(nc, ns);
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
    #[inline(always)]
    pub fn fold(&self, src: &[f64], dst: &mut [f64]) {
        fold_into(&src[..self.nc], dst, self.ns);
    }

    /// `dst[h] = σ_h src[m(h)]` (the unfold), by contiguous chunks.
    #[inline(always)]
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
#[inline(always)]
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

/// `prod[h] = a[h] s[h]` and its fold into `dst` in one pass: the same
/// products, added in the same order as [`fold_into`] of `prod`.
#[inline(always)]
pub(crate) fn product_fold_into(
    a: &[f64],
    s: &[f64],
    prod: &mut [f64],
    dst: &mut [f64],
    ns: usize,
) {
    for (start, len, reversed, sign) in chunks(prod.len(), ns) {
        let range = start..start + len;
        let (part, a, s) = (&mut prod[range.clone()], &a[range.clone()], &s[range]);
        if !reversed {
            for (((o, d), a), s) in part.iter_mut().zip(dst[..len].iter_mut()).zip(a).zip(s) {
                *o = a * s;
                *d += sign * *o;
            }
        } else {
            let l = len.min(ns - 1);
            for (((o, d), a), s) in part[..l]
                .iter_mut()
                .zip(dst[ns - 1 - l..ns - 1].iter_mut().rev())
                .zip(a)
                .zip(s)
            {
                *o = a * s;
                *d += sign * *o;
            }
            for ((o, a), s) in part[l..].iter_mut().zip(&a[l..]).zip(&s[l..]) {
                *o = a * s;
            }
        }
    }
}

/// `dst[h] = σ_h src[m(h)]` (the unfold), by contiguous chunks.
#[inline(always)]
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
