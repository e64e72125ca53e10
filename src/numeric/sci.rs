//! Scientific notation with a fixed number of digits, the bytes of Rust's
//! `format!("{v:.P$e}")`, about ten times faster.
//!
//! Most values take `scaled`: one multiplication by an exact power of ten
//! and a test that the result is not near a rounding midpoint. The others
//! take the Ryū path below.
//!
//! `history.csv` writes every value as `{:.9e}` (ten significant digits);
//! the standard formatter computes the exactly rounded digits of the binary
//! value with Grisu and falls back to Dragon4, about 150 ns a value, which
//! cost more than a time step at `record_every = 1` (issue 21). Here the
//! shortest round-trip digits `s` of `v` come from Ryū and are rounded to
//! `P + 1` digits. That equals rounding the exact value `x` unless a
//! rounding midpoint `b` (a number of `P + 2` digits ending in 5) lies
//! between `x` and `s`: both lie in the interval of reals that round to
//! `v`, less than one unit in the last place wide, and for `P + 2 ≤ 15`
//! digits (`P ≤ 13`) that interval holds at most one number of `P + 2` digits, so a
//! midpoint inside it would itself be the shortest representation: `s = b`.
//! That one case (`s` has exactly `P + 2` digits and ends in 5) is handed to
//! the standard formatter, as are non-finite and subnormal values (whose
//! interval is wider than one part in 2⁵²) and `P > 13` (from 16
//! digits on, the interval can hold two such numbers).

/// `v` as `format!("{v:.precision$e}")` would write it, appended to `out`
/// (ASCII bytes).
pub fn push_sci(out: &mut Vec<u8>, v: f64, precision: usize) {
    if !v.is_normal() && v != 0.0 || precision > 13 {
        return push_std(out, v, precision);
    }
    if v != 0.0 {
        if let Some((n, e)) = scaled(v.abs(), precision) {
            return push_digits(out, v < 0.0, n, e, precision);
        }
    }
    let mut buf = ryu::Buffer::new();
    let text = buf.format_finite(v);
    let (negative, text) = match text.strip_prefix('-') {
        Some(t) => (true, t),
        None => (false, text),
    };
    let (mantissa, exp) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (text, 0),
    };
    // The significant digits and the decimal exponent of the first one.
    let mut digits = [0u8; 24];
    let mut n = 0usize;
    let mut point: Option<usize> = None;
    let mut leading = true;
    let mut skipped = 0i32;
    for ch in mantissa.bytes() {
        if ch == b'.' {
            point = Some(n + skipped as usize);
            continue;
        }
        let d = ch - b'0';
        if leading && d == 0 {
            skipped += 1;
            continue;
        }
        leading = false;
        if n < digits.len() {
            digits[n] = d;
            n += 1;
        }
    }
    while n > 0 && digits[n - 1] == 0 {
        n -= 1;
    }
    if n == 0 {
        // Zero: Rust writes the sign of -0.0 as well.
        return push_digits(out, negative, 0, 0, precision);
    }
    let int_digits = point.unwrap_or(mantissa.len()) as i32;
    let mut exponent = int_digits - skipped - 1 + exp;
    let keep = precision + 1;
    if n == keep + 1 && digits[keep] == 5 {
        // A midpoint: only the exact binary value decides.
        return push_std(out, v, precision);
    }
    if n > keep {
        let up = digits[keep] >= 5;
        n = keep;
        if up {
            let mut k = keep;
            loop {
                if k == 0 {
                    // 9.99… rounded up to 10.0…
                    digits[0] = 1;
                    for d in digits.iter_mut().take(keep).skip(1) {
                        *d = 0;
                    }
                    exponent += 1;
                    break;
                }
                k -= 1;
                if digits[k] == 9 {
                    digits[k] = 0;
                } else {
                    digits[k] += 1;
                    break;
                }
            }
        }
    }
    let mut m = 0u64;
    for k in 0..keep {
        m = 10 * m + u64::from(if k < n { digits[k] } else { 0 });
    }
    push_digits(out, negative, m, exponent, precision);
}

/// Exact powers of ten in f64 (10²² is the last one).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The fast path: `a` (positive, normal) as `n · 10^(e − P)` with
/// `10^P ≤ n < 10^(P+1)` exactly rounded, or `None` when it cannot be
/// decided here. `q = a · 10^(P − e)` takes one correctly rounded
/// multiplication or division by an exact power of ten (|P − e| ≤ 22), so it
/// is within half a unit in its last place of the exact product; when its
/// fraction is farther than `q ε` (at least one such unit) from ½, the exact product rounds
/// to the same integer. The rest (about one value in 10⁵ near a midpoint,
/// and magnitudes beyond 10^±22 of the digits) goes to the Ryū path.
fn scaled(a: f64, precision: usize) -> Option<(u64, i32)> {
    // ⌊e₂ log₁₀ 2⌋ is ⌊log₁₀ a⌋ or one less; the loop corrects it.
    let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    // 78913 / 2¹⁸ = log₁₀ 2 to 6e-7; exact as a floor for |e₂| ≤ 1650
    // (the arithmetic shift rounds negative values down).
    let mut e = (e2 * 78913) >> 18;
    let (lo, hi) = (POW10[precision], POW10[precision + 1]);
    for _ in 0..3 {
        let k = precision as i32 - e;
        let q = match k {
            0..=22 => a * POW10[k as usize],
            -22..=-1 => a / POW10[(-k) as usize],
            _ => return None,
        };
        if q < lo {
            e -= 1;
            continue;
        }
        if q >= hi {
            e += 1;
            continue;
        }
        // q < 10¹⁴ < 2⁶³: the cast truncates, which is the floor here (no
        // libm call on the baseline x86-64 target).
        let whole = q as u64;
        let frac = q - whole as f64;
        // q·ε bounds the unit in the last place of q from above.
        if (frac - 0.5).abs() <= q * f64::EPSILON {
            return None;
        }
        let mut n = whole + u64::from(frac > 0.5);
        if n as f64 >= hi {
            // 9.99…95 and above rounds to 10.0…
            n /= 10;
            e += 1;
        }
        return Some((n, e));
    }
    None
}

/// Write `n` (P + 1 digits) as `d.ddd…e<e>`.
fn push_digits(out: &mut Vec<u8>, negative: bool, mut n: u64, e: i32, precision: usize) {
    // The P + 1 digits right-aligned in `digits`, two at a time.
    let mut digits = [b'0'; 16];
    let mut k = precision + 1;
    while n >= 100 {
        let pair = (n % 100) as usize * 2;
        n /= 100;
        digits[k - 2..k].copy_from_slice(&PAIRS[pair..pair + 2]);
        k -= 2;
    }
    if n >= 10 {
        let pair = n as usize * 2;
        digits[k - 2..k].copy_from_slice(&PAIRS[pair..pair + 2]);
    } else {
        digits[k - 1] = b'0' + n as u8;
    }
    let mut text = [0u8; 24];
    let mut len = 0usize;
    if negative {
        text[0] = b'-';
        len = 1;
    }
    text[len] = digits[0];
    len += 1;
    if precision > 0 {
        text[len] = b'.';
        text[len + 1..len + 1 + precision].copy_from_slice(&digits[1..=precision]);
        len += 1 + precision;
    }
    text[len] = b'e';
    len += 1;
    if e < 0 {
        text[len] = b'-';
        len += 1;
    }
    let u = e.unsigned_abs();
    if u >= 100 {
        text[len] = b'0' + (u / 100) as u8;
        len += 1;
    }
    if u >= 10 {
        text[len] = b'0' + (u / 10 % 10) as u8;
        len += 1;
    }
    text[len] = b'0' + (u % 10) as u8;
    len += 1;
    // A copy of fixed size (no memcpy call), then the length.
    let start = out.len();
    out.extend_from_slice(&text);
    out.truncate(start + len);
}

/// "00" to "99".
const PAIRS: [u8; 200] = {
    let mut t = [0u8; 200];
    let mut i = 0;
    while i < 100 {
        t[2 * i] = b'0' + (i / 10) as u8;
        t[2 * i + 1] = b'0' + (i % 10) as u8;
        i += 1;
    }
    t
};

/// `v` as `format!("{v:.precision$e}")`.
pub fn sci(v: f64, precision: usize) -> String {
    let mut s = Vec::with_capacity(precision + 8);
    push_sci(&mut s, v, precision);
    // Digits, '.', '-', 'e', or the standard formatter's own text.
    String::from_utf8(s).unwrap_or_default()
}

fn push_std(out: &mut Vec<u8>, v: f64, precision: usize) {
    use std::io::Write;
    let _ = write!(out, "{v:.precision$e}");
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn check(v: f64, p: usize) {
        assert_eq!(
            sci(v, p),
            format!("{v:.p$e}"),
            "value {v:e} bits {:#x} precision {p}",
            v.to_bits()
        );
    }

    #[test]
    fn special_values_match_the_standard_formatter() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            9.9999999995,
            9.99999999949,
            0.1,
            1e-5,
            123456.0,
            1e16,
            1e300,
            -1e-300,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::EPSILON,
            0.30000000000000004,
            1.0000000005,
            f64::from_bits(1.0000000005f64.to_bits() + 1),
            2.0000000015,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            for p in [0, 1, 3, 6, 9, 12, 14, 16] {
                check(v, p);
            }
        }
    }

    /// Powers of ten and the midpoints of ten digits, and their neighbours
    /// one and two units in the last place away: where the exponent guess
    /// and the midpoint test of the fast path decide.
    #[test]
    fn boundaries_match_the_standard_formatter() {
        let near = |v: f64| {
            let b = v.to_bits();
            [b - 2, b - 1, b, b + 1, b + 2].map(f64::from_bits)
        };
        for k in -40..40 {
            let p = 10f64.powi(k);
            for v in near(p)
                .into_iter()
                .chain(near(9.9999999995 * p))
                .chain(near(1.0000000005 * p))
                .chain(near(1.2345678905 * p))
            {
                for prec in [0, 5, 9, 13] {
                    check(v, prec);
                    check(-v, prec);
                }
            }
        }
    }

    /// Random bit patterns (every exponent), random values of the sizes a
    /// history holds, and numbers with few digits (the midpoints of ten
    /// digits among them), from a fixed seed.
    #[test]
    fn random_values_match_the_standard_formatter() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20261217);
        for _ in 0..200_000 {
            let v = f64::from_bits(rng.random::<u64>());
            check(v, 9);
            check(v, 6);
        }
        for _ in 0..200_000 {
            let v: f64 = rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-12..8));
            check(v, 9);
            check(v, 6);
        }
        for _ in 0..200_000 {
            let m: i64 = rng.random_range(-99_999_999_999..99_999_999_999);
            let v = m as f64 * 10f64.powi(rng.random_range(-20..10));
            let p = rng.random_range(0..12);
            check(v, p);
            check(v, 9);
        }
    }
}
