//! Order statistics: the one percentile convention of every result.

/// Percentile `p` (%, 0 to 100) of `sorted` (ascending; NaN if empty): linear
/// between order statistics, `x_(i) + f (x_(i+1) − x_(i))` at
/// `i + f = (n − 1) p/100` (Hyndman & Fan's type 7, numpy's and R's
/// default), so a number trackdyn reports is the one `numpy.percentile`
/// gives for the same samples.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    if n == 1 {
        return sorted[0];
    }
    let h = (n - 1) as f64 * p / 100.0;
    let (i, f) = (h.floor() as usize, h - h.floor());
    if i + 1 >= n {
        sorted[n - 1]
    } else {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    }
}

/// [`percentile`] of unsorted `x` (sorted into a copy; NaN last).
pub fn percentile_of(x: &[f64], p: f64) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    percentile(&s, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against `numpy.percentile` (numpy 2, default method) of eleven
    /// unsorted values, computed once.
    #[test]
    fn percentiles_are_numpys() {
        let x = [3.5, -1.25, 7.0, 0.5, 2.0, 11.0, -4.0, 6.5, 0.0, 9.75, 1.5];
        let numpy = [
            (0.0, -4.0),
            (1.0, -3.725),
            (5.0, -2.625),
            (25.0, 0.25),
            (50.0, 2.0),
            (90.0, 9.75),
            (95.0, 10.375),
            (99.0, 10.875),
            (99.9, 10.987500000000002),
            (100.0, 11.0),
        ];
        for (p, want) in numpy {
            let got = percentile_of(&x, p);
            assert!(
                (got - want).abs() < 1e-12,
                "p{p}: {got} against numpy's {want}"
            );
        }
        assert_eq!(percentile(&[5.0], 99.0), 5.0);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
