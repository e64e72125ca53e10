//! Banded symmetric positive-definite Cholesky factorisation for the track
//! bed (sleeper, ballast and subballast layers couple only neighbours).

/// `A = L Lᵀ` with L lower-banded of half-bandwidth `p`; storage row-wise,
/// `l[i * (p + 1) + (j + p − i)]` for `i − p ≤ j ≤ i`.
#[derive(Debug, Clone)]
pub struct BandedCholesky {
    n: usize,
    p: usize,
    l: Vec<f64>,
    /// Reciprocals of the diagonal of L (multiplication instead of division
    /// in the substitution chains).
    inv_diag: Vec<f64>,
    /// Forward band scaled by the row's diagonal reciprocal:
    /// `fwd[i * p + k] = L[i, i − p + k] / L[i, i]` (rows i ≥ p).
    fwd: Vec<f64>,
    /// Backward band, contiguous and scaled:
    /// `bwd[i * p + (k − 1)] = L[i + k, i] / L[i, i]` (zero past the end).
    bwd: Vec<f64>,
}

impl BandedCholesky {
    /// Factor the symmetric matrix given by `entry(i, j)` for `j ≤ i`,
    /// `i − j ≤ p`. Fails with the pivot index if A is not positive definite.
    pub fn new(n: usize, p: usize, entry: impl Fn(usize, usize) -> f64) -> Result<Self, usize> {
        let w = p + 1;
        let mut l = vec![0.0; n * w];
        for i in 0..n {
            let j0 = i.saturating_sub(p);
            for j in j0..=i {
                let mut s = entry(i, j);
                let k0 = j0.max(j.saturating_sub(p));
                for k in k0..j {
                    s -= l[i * w + (k + p - i)] * l[j * w + (k + p - j)];
                }
                if j == i {
                    if s <= 0.0 || !s.is_finite() {
                        return Err(i);
                    }
                    l[i * w + p] = s.sqrt();
                } else {
                    l[i * w + (j + p - i)] = s / l[j * w + p];
                }
            }
        }
        let inv_diag = (0..n).map(|i| 1.0 / l[i * w + p]).collect();
        let mut fwd = vec![0.0; n * p.max(1)];
        let mut bwd = vec![0.0; n * p.max(1)];
        for i in 0..n {
            let inv: f64 = inv_diag_of(&l, i, w, p);
            for k in 0..p {
                if i >= p {
                    fwd[i * p + k] = l[i * w + k] * inv;
                }
                if i + k + 1 < n {
                    bwd[i * p + k] = l[(i + k + 1) * w + (p - k - 1)] * inv;
                }
            }
        }
        Ok(BandedCholesky {
            n,
            p,
            l,
            inv_diag,
            fwd,
            bwd,
        })
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Solve `A x = b` in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        assert_eq!(b.len(), self.n);
        match self.p {
            1 => self.solve_fixed::<1>(b),
            2 => self.solve_fixed::<2>(b),
            3 if self.n > 3 => self.solve_p3(b),
            3 => self.solve_fixed::<3>(b),
            _ => self.solve_general(b),
        }
    }

    /// Half-bandwidth 3 (the four-layer bed) with the three previous unknowns
    /// in scalar registers: the chain per row is one multiply and one
    /// subtraction.
    fn solve_p3(&self, b: &mut [f64]) {
        let n = self.n;
        let (fwd, bwd, inv) = (&self.fwd[..3 * n], &self.bwd[..3 * n], &self.inv_diag[..n]);
        self.forward_rows(b, 0, 3);
        let (mut p0, mut p1, mut p2) = (b[0], b[1], b[2]);
        for ((bi, a), d) in b[3..]
            .iter_mut()
            .zip(fwd[9..].chunks_exact(3))
            .zip(&inv[3..])
        {
            let x = (*bi * d - a[0] * p0 - a[1] * p1) - a[2] * p2;
            *bi = x;
            p0 = p1;
            p1 = p2;
            p2 = x;
        }
        for i in (n - 3..n).rev() {
            let mut x = b[i] * inv[i];
            for k in 1..n - i {
                x -= bwd[i * 3 + (k - 1)] * b[i + k];
            }
            b[i] = x;
        }
        let (mut q0, mut q1, mut q2) = (b[n - 3], b[n - 2], b[n - 1]);
        for i in (0..n - 3).rev() {
            let a = &bwd[i * 3..i * 3 + 3];
            let x = (b[i] * inv[i] - a[2] * q2 - a[1] * q1) - a[0] * q0;
            b[i] = x;
            q2 = q1;
            q1 = q0;
            q0 = x;
        }
    }

    /// Substitutions for a compile-time half-bandwidth. The bands are
    /// pre-scaled by the diagonal reciprocals and the last P unknowns are
    /// carried in registers, so the dependency chain per row is one multiply
    /// and one subtraction.
    fn solve_fixed<const P: usize>(&self, b: &mut [f64]) {
        let n = self.n;
        if n <= P {
            return self.solve_general(b);
        }
        self.forward_rows(b, 0, P);
        let mut prev: [f64; P] = b[..P].try_into().unwrap();
        for i in P..n {
            let a: &[f64; P] = self.fwd[i * P..i * P + P].try_into().unwrap();
            let mut x = b[i] * self.inv_diag[i];
            for k in 0..P {
                x -= a[k] * prev[k];
            }
            b[i] = x;
            for k in 0..P - 1 {
                prev[k] = prev[k + 1];
            }
            prev[P - 1] = x;
        }
        // Backward: the last P unknowns first, then the steady band.
        for i in (n - P..n).rev() {
            let mut x = b[i] * self.inv_diag[i];
            for k in 1..n - i {
                x -= self.bwd[i * P + (k - 1)] * b[i + k];
            }
            b[i] = x;
        }
        let mut next: [f64; P] = b[n - P..n].try_into().unwrap();
        for i in (0..n - P).rev() {
            let a: &[f64; P] = self.bwd[i * P..i * P + P].try_into().unwrap();
            let mut x = b[i] * self.inv_diag[i];
            for k in (0..P).rev() {
                x -= a[k] * next[k];
            }
            b[i] = x;
            for k in (1..P).rev() {
                next[k] = next[k - 1];
            }
            next[0] = x;
        }
    }

    fn forward_rows(&self, b: &mut [f64], from: usize, to: usize) {
        let (p, w) = (self.p, self.p + 1);
        for i in from..to {
            let k0 = i.saturating_sub(p);
            let mut s = b[i];
            for k in k0..i {
                s -= self.l[i * w + (k + p - i)] * b[k];
            }
            b[i] = s * self.inv_diag[i];
        }
    }

    fn solve_general(&self, b: &mut [f64]) {
        let (n, p, w) = (self.n, self.p, self.p + 1);
        self.forward_rows(b, 0, n);
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in (i + 1)..n.min(i + p + 1) {
                s -= self.l[k * w + (i + p - k)] * b[k];
            }
            b[i] = s * self.inv_diag[i];
        }
    }
}

fn inv_diag_of(l: &[f64], i: usize, w: usize, p: usize) -> f64 {
    1.0 / l[i * w + p]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_banded_spd_system() {
        // Pentadiagonal SPD matrix; check A x = b by multiplication.
        let n = 40;
        let a = |i: usize, j: usize| -> f64 {
            let d = i.abs_diff(j);
            match d {
                0 => 6.0 + i as f64 * 0.1,
                1 => -1.5,
                2 => -0.5,
                _ => 0.0,
            }
        };
        let f = BandedCholesky::new(n, 2, a).unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = b.clone();
        f.solve_in_place(&mut x);
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| a(i, j) * x[j]).sum();
            assert!((ax - b[i]).abs() < 1e-13, "row {i}");
        }
        assert_eq!(BandedCholesky::new(2, 1, |_, _| 1.0).err(), Some(1));
        // Every specialised bandwidth and the general path agree with A x = b.
        for p in 1..=5 {
            let a = |i: usize, j: usize| -> f64 {
                let d = i.abs_diff(j);
                if d == 0 {
                    4.0 + p as f64
                } else if d <= p {
                    -1.0 / d as f64
                } else {
                    0.0
                }
            };
            let f = BandedCholesky::new(n, p, a).unwrap();
            let mut x = b.clone();
            f.solve_in_place(&mut x);
            for i in 0..n {
                let ax: f64 = (0..n).map(|j| a(i, j) * x[j]).sum();
                assert!((ax - b[i]).abs() < 1e-12, "p={p} row {i}");
            }
        }
    }
}
