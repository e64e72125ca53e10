//! Banded symmetric positive-definite Cholesky factorisation for the track
//! bed (sleeper, ballast and subballast layers couple only neighbours).

/// `A = L Lᵀ` with L lower-banded of half-bandwidth `p`; storage row-wise,
/// `l[i * (p + 1) + (j + p − i)]` for `i − p ≤ j ≤ i`.
#[derive(Debug, Clone)]
pub struct BandedCholesky {
    n: usize,
    p: usize,
    l: Vec<f64>,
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
        Ok(BandedCholesky { n, p, l })
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Solve `A x = b` in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (n, p, w) = (self.n, self.p, self.p + 1);
        assert_eq!(b.len(), n);
        let l = &self.l[..n * w];
        // Forward: L y = b. Row i holds L[i, i-p..=i] at l[i*w .. i*w + w].
        for i in 0..n {
            let row = &l[i * w..i * w + w];
            let k0 = i.saturating_sub(p);
            let mut s = b[i];
            let off = k0 + p - i;
            for (lk, bk) in row[off..p].iter().zip(&b[k0..i]) {
                s -= lk * bk;
            }
            b[i] = s / row[p];
        }
        // Backward: Lᵀ x = y.
        for i in (0..n).rev() {
            let mut s = b[i];
            let kmax = n.min(i + p + 1);
            for k in (i + 1)..kmax {
                s -= l[k * w + (i + p - k)] * b[k];
            }
            b[i] = s / l[i * w + p];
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
    }
}
