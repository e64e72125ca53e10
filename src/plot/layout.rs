//! Placement in device space (y down): the legend where it covers the
//! fewest data points, annotations clear of each other, of the legend and
//! inside the frame.

/// An axis-aligned box (device units, y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub fn new(x0: f64, y0: f64, w: f64, h: f64) -> Self {
        Rect {
            x0,
            y0,
            x1: x0 + w,
            y1: y0 + h,
        }
    }
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    pub fn contains(&self, p: (f64, f64)) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
    /// Whether `o` lies inside `self` (within `tol`).
    pub fn holds(&self, o: &Rect, tol: f64) -> bool {
        o.x0 >= self.x0 - tol
            && o.x1 <= self.x1 + tol
            && o.y0 >= self.y0 - tol
            && o.y1 <= self.y1 + tol
    }
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
    pub fn grown(&self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }
}

/// A segment between two points (device units).
pub type Segment = ((f64, f64), (f64, f64));

/// Points along the drawn segments, at most `step` apart, for counting
/// what a box would cover.
pub fn sample_segments(segs: &[Segment], step: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for (a, b) in segs {
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let n = (len / step).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
        }
    }
    out
}

/// The legend's box of size `(w, h)` inside `frame` (inset by `pad`): the
/// one of the six positions (corners, then top and bottom centre) that
/// covers the fewest of `points` and `avoid` boxes, the first on a tie.
/// Returns the box and how many points it covers.
pub fn place_legend(
    frame: &Rect,
    size: (f64, f64),
    pad: f64,
    points: &[(f64, f64)],
    avoid: &[Rect],
) -> (Rect, usize) {
    let (w, h) = size;
    let xs = [
        frame.x1 - pad - w,
        frame.x0 + pad,
        0.5 * (frame.x0 + frame.x1 - w),
    ];
    let ys = [frame.y0 + pad, frame.y1 - pad - h];
    let candidates = [
        (xs[0], ys[0]),
        (xs[1], ys[0]),
        (xs[0], ys[1]),
        (xs[1], ys[1]),
        (xs[2], ys[0]),
        (xs[2], ys[1]),
    ];
    candidates
        .iter()
        .map(|&(x, y)| {
            let r = Rect::new(x, y, w, h);
            let hidden = points
                .iter()
                .filter(|p| r.grown(0.5 * pad).contains(**p))
                .count()
                + 1000 * avoid.iter().filter(|a| a.overlaps(&r)).count();
            (r, hidden)
        })
        .min_by_key(|(_, n)| *n)
        .expect("six candidates")
}

/// The text box of an annotation of size `(w, h)` for the marker at `p`:
/// the first of eight offsets (right-above, right-below, left-above,
/// left-below, above, below, right, left) that lies inside `frame` and
/// overlaps none of `taken`, preferring those that cover none of
/// `points`. Failing that, the candidate inside the frame covering the
/// fewest, clamped into the frame.
pub fn place_label(
    p: (f64, f64),
    size: (f64, f64),
    gap: f64,
    frame: &Rect,
    taken: &[Rect],
    points: &[(f64, f64)],
) -> Rect {
    let (w, h) = size;
    let offsets = [
        (gap, -gap - h),
        (gap, gap),
        (-gap - w, -gap - h),
        (-gap - w, gap),
        (-0.5 * w, -2.0 * gap - h),
        (-0.5 * w, 2.0 * gap),
        (2.0 * gap, -0.5 * h),
        (-2.0 * gap - w, -0.5 * h),
    ];
    let clamp = |r: Rect| {
        let dx = (frame.x0 - r.x0).max(0.0) - (r.x1 - frame.x1).max(0.0);
        let dy = (frame.y0 - r.y0).max(0.0) - (r.y1 - frame.y1).max(0.0);
        Rect::new(r.x0 + dx, r.y0 + dy, w, h)
    };
    let mut best: Option<(Rect, usize)> = None;
    for (dx, dy) in offsets {
        let r = Rect::new(p.0 + dx, p.1 + dy, w, h);
        if !frame.holds(&r, 0.0) {
            continue;
        }
        let clash = taken.iter().filter(|t| t.overlaps(&r)).count();
        let covered = points.iter().filter(|q| r.contains(**q)).count();
        let score = 10_000 * clash + covered;
        if score == 0 {
            return r;
        }
        if best.is_none_or(|(_, s)| score < s) {
            best = Some((r, score));
        }
    }
    if let Some((r, sc)) = best.filter(|(_, sc)| *sc < 10_000) {
        if sc == 0 {
            return r;
        }
    }
    // Further away: the free position inside the frame nearest to the
    // point (rows of one label height up and down, at the right, left and
    // centre), fewest covered points first among equals. The caller draws
    // a leader line when the box ends up far from the point.
    let mut far: Option<(Rect, f64)> = None;
    for k in 0..=24i32 {
        for sign in [-1.0, 1.0] {
            let dy = sign * k as f64 * (h + 0.5 * gap);
            for dx in [gap, -gap - w, -0.5 * w] {
                let r = clamp(Rect::new(p.0 + dx, p.1 - 0.5 * h + dy, w, h));
                if !frame.holds(&r, 0.5) || taken.iter().any(|t| t.overlaps(&r)) {
                    continue;
                }
                let covered = points.iter().filter(|q| r.contains(**q)).count() as f64;
                let d = ((r.x0 + 0.5 * w - p.0).powi(2) + (r.y0 + 0.5 * h - p.1).powi(2)).sqrt();
                let score = d + 4.0 * h * covered;
                if far.is_none_or(|(_, s)| score < s) {
                    far = Some((r, score));
                }
            }
        }
    }
    // A near box that covers a few points against a free one further off.
    let near = best
        .filter(|(_, sc)| *sc < 10_000)
        .map(|(r, sc)| (r, h + 4.0 * h * sc as f64));
    match (near, far) {
        (Some(n), Some(f)) => {
            if n.1 <= f.1 {
                n.0
            } else {
                f.0
            }
        }
        (Some(n), None) => n.0,
        (None, Some(f)) => f.0,
        (None, None) => clamp(Rect::new(p.0 + gap, p.1 - gap - h, w, h)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Data in the upper right: the legend goes to the upper left.
    #[test]
    fn legend_avoids_the_data() {
        let frame = Rect::new(0.0, 0.0, 100.0, 100.0);
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| (60.0 + 0.8 * i as f64, 5.0 + 0.5 * i as f64))
            .collect();
        let (r, n) = place_legend(&frame, (30.0, 15.0), 2.0, &pts, &[]);
        assert_eq!(n, 0);
        assert_eq!((r.x0, r.y0), (2.0, 2.0));
    }

    /// Two annotations at one point do not overlap, and stay in the frame
    /// at its edge.
    #[test]
    fn labels_stay_apart_and_inside() {
        let frame = Rect::new(0.0, 0.0, 100.0, 100.0);
        let a = place_label((98.0, 2.0), (20.0, 6.0), 1.0, &frame, &[], &[]);
        assert!(frame.holds(&a, 0.0));
        let b = place_label((98.0, 2.0), (20.0, 6.0), 1.0, &frame, &[a], &[]);
        assert!(frame.holds(&b, 0.0) && !a.overlaps(&b), "{a:?} {b:?}");
    }
}
