//! Data-space geometry of line charts: decimation that keeps the extremes,
//! and clipping of segments to the frame.

/// Keep at most about `max` points, preserving each bucket's min and max
/// (so peaks survive decimation). Buckets are equal in x, or in log x when
/// `log_x` (and every x is positive): on a log axis equal-index buckets of
/// a PSD would put the whole first decade into one bucket.
pub fn decimate(x: &[f64], y: &[f64], max: usize, log_x: bool) -> (Vec<f64>, Vec<f64>) {
    if x.len() <= max || max < 4 {
        return (x.to_vec(), y.to_vec());
    }
    let buckets = max / 2;
    let log = log_x && x.iter().all(|v| *v > 0.0);
    let key = |v: f64| if log { v.ln() } else { v };
    let (k0, k1) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(key(*v)), b.max(key(*v)))
        });
    let width = (k1 - k0) / buckets as f64;
    let bucket = |v: f64| {
        if width > 0.0 {
            (((key(v) - k0) / width) as usize).min(buckets - 1)
        } else {
            0
        }
    };
    let (mut xo, mut yo) = (Vec::with_capacity(max + 2), Vec::with_capacity(max + 2));
    let mut c = 0;
    while c < x.len() {
        // A run of consecutive points in one bucket (x is sorted).
        let b = bucket(x[c]);
        let mut e = c + 1;
        while e < x.len() && bucket(x[e]) == b {
            e += 1;
        }
        let (mut imin, mut imax) = (c, c);
        for i in c..e {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let keep: &[usize] = if imin == imax {
            &[imin][..]
        } else if imin < imax {
            &[imin, imax][..]
        } else {
            &[imax, imin][..]
        };
        for &i in keep {
            xo.push(x[i]);
            yo.push(y[i]);
        }
        c = e;
    }
    (xo, yo)
}

/// The part of the segment `a`–`b` inside the closed box
/// `(x0, x1, y0, y1)` (`x0 ≤ x1`, `y0 ≤ y1`) as the parameters `t0 ≤ t1`
/// of `a + t (b − a)`, `None` when it misses the box (Liang–Barsky).
pub fn clip_parameters(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// The segments of the polyline `pts` inside the frame `(x0, x1, y0, y1)`,
/// clipped where they cross it (Liang–Barsky, in axis space: log10 on a log
/// axis, so a clipped segment keeps its drawn direction). Written here
/// because plotters draws coordinates outside the frame into the margins.
pub fn clipped_segments(
    pts: &[(f64, f64)],
    frame: (f64, f64, f64, f64),
    log_x: bool,
    log_y: bool,
) -> Vec<((f64, f64), (f64, f64))> {
    let to = |v: f64, log: bool| if log { v.log10() } else { v };
    let from = |v: f64, log: bool| if log { 10f64.powf(v) } else { v };
    let (x0, x1) = (
        to(frame.0.min(frame.1), log_x),
        to(frame.0.max(frame.1), log_x),
    );
    let (y0, y1) = (
        to(frame.2.min(frame.3), log_y),
        to(frame.2.max(frame.3), log_y),
    );
    let mut out = Vec::with_capacity(pts.len());
    for w in pts.windows(2) {
        let (ax, ay) = (to(w[0].0, log_x), to(w[0].1, log_y));
        let (bx, by) = (to(w[1].0, log_x), to(w[1].1, log_y));
        let (dx, dy) = (bx - ax, by - ay);
        let Some((t0, t1)) = clip_parameters((ax, ay), (bx, by), (x0, x1, y0, y1)) else {
            continue;
        };
        let at = |t: f64| {
            if t == 0.0 {
                w[0]
            } else if t == 1.0 {
                w[1]
            } else {
                (from(ax + t * dx, log_x), from(ay + t * dy, log_y))
            }
        };
        out.push((at(t0), at(t1)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes() {
        let x: Vec<f64> = (0..10000).map(|i| i as f64).collect();
        let mut y = vec![0.0; 10000];
        y[4321] = 5.0;
        y[777] = -3.0;
        let (_, yd) = decimate(&x, &y, 200, false);
        assert!(yd.len() <= 202);
        assert_eq!(yd.iter().cloned().fold(f64::MIN, f64::max), 5.0);
        assert_eq!(yd.iter().cloned().fold(f64::MAX, f64::min), -3.0);
    }

    /// Segments inside the frame are kept whole, crossing ones cut at the
    /// frame, outside ones dropped (log y: cut where the straight line in
    /// log space meets the frame).
    #[test]
    fn segments_are_clipped_to_the_frame() {
        let frame = (0.0, 10.0, 0.0, 1.0);
        let s = clipped_segments(
            &[(1.0, 0.5), (2.0, 0.5), (3.0, 1.5), (4.0, 2.0)],
            frame,
            false,
            false,
        );
        assert_eq!(s.len(), 2);
        assert_eq!(s[0], ((1.0, 0.5), (2.0, 0.5)));
        assert!((s[1].1 .0 - 2.5).abs() < 1e-12 && (s[1].1 .1 - 1.0).abs() < 1e-12);
        let s = clipped_segments(
            &[(1.0, 1e-2), (1.0, 1e-6)],
            (0.5, 2.0, 1e-4, 1.0),
            true,
            true,
        );
        assert!((s[0].1 .1 - 1e-4).abs() < 1e-16, "{:?}", s);
    }

    /// On a log axis every decade keeps its share of the points: a PSD of
    /// 10 000 bins from 0.2 Hz keeps every bin of its first decade.
    #[test]
    fn log_decimation_keeps_the_low_decades() {
        let x: Vec<f64> = (1..=10000).map(|i| 0.2 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|f| 1.0 / f).collect();
        let (xd, _) = decimate(&x, &y, 3000, true);
        let first = xd.iter().filter(|f| **f <= 2.0).count();
        assert_eq!(first, 10);
        assert!(xd.len() <= 3000, "{}", xd.len());
        let (xl, _) = decimate(&x, &y, 3000, false);
        assert!(xl.iter().filter(|f| **f <= 2.0).count() <= 4);
    }
}
