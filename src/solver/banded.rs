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
        Ok(BandedCholesky { n, p, l, inv_diag })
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
            3 => self.solve_fixed::<3>(b),
            _ => self.solve_general(b),
        }
    }

    /// Substitutions for a compile-time half-bandwidth: fixed-length inner
    /// loops, and the term in the previous unknown subtracted last so the
    /// others run off the dependency chain.
    fn solve_fixed<const P: usize>(&self, b: &mut [f64]) {
        let n = self.n;
        let w = P + 1;
        let l = &self.l[..n * w];
        let inv = &self.inv_diag[..n];
        let head = n.min(P);
        self.forward_rows(b, 0, head);
        for i in head..n {
            let row = &l[i * w..i * w + w];
            let mut s = b[i];
            for k in 0..P - 1 {
                s -= row[k] * b[i - P + k];
            }
            s -= row[P - 1] * b[i - 1];
            b[i] = s * inv[i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            if i + P < n {
                for k in (2..=P).rev() {
                    s -= l[(i + k) * w + (P - k)] * b[i + k];
                }
                s -= l[(i + 1) * w + (P - 1)] * b[i + 1];
            } else {
                for k in (i + 1)..n {
                    s -= l[k * w + (i + P - k)] * b[k];
                }
            }
            b[i] = s * inv[i];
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
