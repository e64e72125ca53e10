//! Small numerical kernels shared by the model, the solvers and the analyses.

/// Dot product with eight independent partial sums (vectorisable and not
/// bound by the latency of one long addition chain).
#[inline(always)]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let ca = a.chunks_exact(8);
    let cb = b.chunks_exact(8);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[4]) + (acc[1] + acc[5]) + (acc[2] + acc[6]) + (acc[3] + acc[7]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// `out[k] = dot(a, b(k))` for `k < out.len()`: one [`dot`] each (measured:
/// a fused multi-partner loop is slower here, the compiler vectorising it
/// across the partners with shuffles instead of along the values).
#[inline(always)]
pub fn dot_many<'a>(a: &[f64], b: impl Fn(usize) -> &'a [f64], out: &mut [f64]) {
    for (k, o) in out.iter_mut().enumerate() {
        *o = dot(a, b(k));
    }
}

/// Run `f` with faer's global parallelism sequential, then restore it.
/// faer's parallel kernels (eigensolvers, factorisations) split their
/// reductions by the thread count, so their last bits depend on it; results
/// must be the same bytes on every thread count (measured: eigenfrequencies
/// differed by 5e-9 between 1 and 2 threads). Parallelism stays where
/// trackdyn splits the work itself (over frequencies).
pub fn sequential<R>(f: impl FnOnce() -> R) -> R {
    let old = faer::get_global_parallelism();
    faer::set_global_parallelism(faer::Par::Seq);
    let r = f();
    faer::set_global_parallelism(old);
    r
}

pub mod band;
pub mod sci;
pub use sci::{push_sci, sci};

/// A uniform in the open interval (0, 1) from 52 random bits:
/// `(k + ½)/2⁵²` is exact in an f64 (53 bits), so it is never 0 or 1.
pub fn open_unit(bits: u64) -> f64 {
    ((bits >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `dot_many` gives `dot`'s bits for every length around the chunk of
    /// eight and every partner count.
    #[test]
    fn many_dots_are_dot_bit_for_bit() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            open_unit(state) - 0.5
        };
        for n in [0usize, 1, 7, 8, 9, 15, 16, 17, 100, 301] {
            let a: Vec<f64> = (0..n).map(|_| next()).collect();
            let bs: Vec<Vec<f64>> = (0..7)
                .map(|_| (0..n).map(|_| next() * 1e3).collect())
                .collect();
            for m in 0..=bs.len() {
                let refs: Vec<&[f64]> = bs[..m].iter().map(|b| b.as_slice()).collect();
                let mut out = vec![f64::NAN; m];
                dot_many(&a, |k| refs[k], &mut out);
                for (o, b) in out.iter().zip(&refs) {
                    assert_eq!(o.to_bits(), dot(&a, b).to_bits(), "n {n}, {m} partners");
                }
            }
        }
    }
}
