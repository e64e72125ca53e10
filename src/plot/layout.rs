//! Placement in device space (y down): the legend where it covers the
//! fewest data points, annotations clear of each other, of the legend and
//! inside the frame.

/// An axis-aligned box (device units, y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl Rect {
    /// A box from its top-left corner, width and height.
    pub fn new(x0: f64, y0: f64, w: f64, h: f64) -> Self {
        Rect {
            x0,
            y0,
            x1: x0 + w,
            y1: y0 + h,
        }
    }
    /// The smallest box holding the points `a` and `b`.
    pub fn spanning(a: (f64, f64), b: (f64, f64)) -> Self {
        Rect {
            x0: a.0.min(b.0),
            y0: a.1.min(b.1),
            x1: a.0.max(b.0),
            y1: a.1.max(b.1),
        }
    }
    /// Whether the boxes overlap (touching edges do not).
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    /// Whether the point lies inside.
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
    /// Width.
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    /// Height.
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
    /// The box grown by `d` on every side.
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

/// The legend's box of size `(w, h)` inside `frame` (inset by `pad`): of
/// the corners, the top and bottom centre, then positions along the top
/// and bottom edges and down the sides (a twelfth of the free travel
/// apart), the one that covers the fewest of `points` and `avoid` boxes,
/// the first on a tie. Returns the box and how many points it covers.
pub fn place_legend(
    frame: &Rect,
    size: (f64, f64),
    pad: f64,
    points: &[(f64, f64)],
    avoid: &[Rect],
) -> (Rect, usize) {
    let (w, h) = size;
    let (left, right) = (frame.x0 + pad, frame.x1 - pad - w);
    let (top, bottom) = (frame.y0 + pad, frame.y1 - pad - h);
    let mut candidates = vec![
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (0.5 * (left + right), top),
        (0.5 * (left + right), bottom),
    ];
    const STEPS: usize = 12;
    for k in 1..STEPS {
        let f = k as f64 / STEPS as f64;
        let x = right + f * (left - right);
        candidates.extend([(x, top), (x, bottom)]);
    }
    for k in 1..STEPS {
        let y = top + k as f64 / STEPS as f64 * (bottom - top);
        candidates.extend([(right, y), (left, y)]);
    }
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
        .expect("candidates")
}

/// Whether the segment `a`–`b` passes through the inside of `r`: the
/// middle of its part in the closed box lies strictly inside (a box is
/// convex, so only a part along an edge has its middle on the edge).
pub fn segment_crosses(a: (f64, f64), b: (f64, f64), r: &Rect) -> bool {
    super::geometry::clip_parameters(a, b, (r.x0, r.x1, r.y0, r.y1)).is_some_and(|(t0, t1)| {
        let t = 0.5 * (t0 + t1);
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        t0 < t1 && r.x0 < x && x < r.x1 && r.y0 < y && y < r.y1
    })
}

/// The leader line from `anchor` (a point as an empty box, or a band's
/// box) to the box `r`: the anchor's point nearest to the box's centre and
/// the box's point nearest to that.
pub fn leader(anchor: &Rect, r: &Rect) -> ((f64, f64), (f64, f64)) {
    let x = (0.5 * (r.x0 + r.x1)).clamp(anchor.x0, anchor.x1);
    let y = (0.5 * (r.y0 + r.y1)).clamp(anchor.y0, anchor.y1);
    ((x, y), (x.clamp(r.x0, r.x1), y.clamp(r.y0, r.y1)))
}

/// The text box of an annotation of size `(w, h)` for `anchor` (a point
/// as an empty box, or a band's box): the first of eight offsets
/// (right-above, right-below, left-above, left-below, above, below,
/// right, left) from the anchor's point (for a band, from each point down
/// its left edge, then its right edge, a row apart) that lies inside
/// `frame` and overlaps none of
/// `taken` and is crossed by none of the leader `lines`, preferring those
/// that cover none of `points`. Failing that, the free position inside the
/// frame nearest to the anchor whose leader line crosses none of `taken`.
/// The boxes of `avoid` (the data markers' discs) are kept clear as
/// `taken` is, but leader lines may cross them: text over a marker hides
/// the point, a thin line across it does not.
#[allow(clippy::too_many_arguments)]
pub fn place_label(
    anchor: Rect,
    size: (f64, f64),
    gap: f64,
    frame: &Rect,
    taken: &[Rect],
    avoid: &[Rect],
    lines: &[Segment],
    points: &[(f64, f64)],
) -> Rect {
    let (w, h) = size;
    let p = (anchor.x0, anchor.y0);
    // Another label's box, a marker, or another label's leader line
    // through it.
    let clashes = |r: &Rect| {
        taken.iter().filter(|t| t.overlaps(r)).count()
            + avoid.iter().filter(|t| t.overlaps(r)).count()
            + lines
                .iter()
                .filter(|(a, b)| segment_crosses(*a, *b, &r.grown(-1.0)))
                .count()
    };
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
    // Points down a band's edges, a row apart.
    let rows = (anchor.height() / (h + gap)).floor() as usize;
    let edges = if anchor.width() > 0.0 {
        vec![anchor.x0, anchor.x1]
    } else {
        vec![anchor.x0]
    };
    let starts = edges
        .iter()
        .flat_map(|&x| (0..=rows).map(move |k| (x, anchor.y0 + k as f64 * (h + gap))));
    let mut best: Option<(Rect, usize)> = None;
    for q in starts {
        for (dx, dy) in offsets {
            let r = Rect::new(q.0 + dx, q.1 + dy, w, h);
            if !frame.holds(&r, 0.0) {
                continue;
            }
            let clash = clashes(&r);
            let covered = points.iter().filter(|q| r.contains(**q)).count();
            let score = 10_000 * clash + covered;
            if score == 0 {
                return r;
            }
            if best.is_none_or(|(_, s)| score < s) {
                best = Some((r, score));
            }
        }
    }
    // Further away: the free position inside the frame nearest to the
    // anchor (rows of one label height up and down; centred, then right
    // and left of it in steps of a quarter of the label's width), fewest
    // covered points first among equals, whose leader line crosses no
    // other box. The caller draws the leader line when the box
    // ends up far from the anchor.
    let mut far: Option<(Rect, f64)> = None;
    for k in 0..=24i32 {
        for sign in [-1.0, 1.0] {
            let dy = sign * k as f64 * (h + 0.5 * gap);
            let sideways = (0..=8).flat_map(|j| {
                let shift = 0.25 * j as f64 * w;
                [gap + shift, -gap - w - shift]
            });
            for dx in std::iter::once(-0.5 * w).chain(sideways) {
                let r = clamp(Rect::new(p.0 + dx, p.1 - 0.5 * h + dy, w, h));
                if !frame.holds(&r, 0.5) || clashes(&r) > 0 {
                    continue;
                }
                let (a, b) = leader(&anchor, &r);
                if taken.iter().any(|t| segment_crosses(a, b, t)) {
                    continue;
                }
                let covered = points.iter().filter(|q| r.contains(**q)).count() as f64;
                let d = ((r.x0 + 0.5 * w - a.0).powi(2) + (r.y0 + 0.5 * h - a.1).powi(2)).sqrt();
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
        let a = place_label(
            Rect::new(98.0, 2.0, 0.0, 0.0),
            (20.0, 6.0),
            1.0,
            &frame,
            &[],
            &[],
            &[],
            &[],
        );
        assert!(frame.holds(&a, 0.0));
        let b = place_label(
            Rect::new(98.0, 2.0, 0.0, 0.0),
            (20.0, 6.0),
            1.0,
            &frame,
            &[a],
            &[],
            &[],
            &[],
        );
        assert!(frame.holds(&b, 0.0) && !a.overlaps(&b), "{a:?} {b:?}");
    }

    /// A label whose first choices would cover a data marker goes where
    /// it covers none, though a thin line may cross the marker.
    #[test]
    fn labels_keep_off_markers() {
        let frame = Rect::new(0.0, 0.0, 100.0, 100.0);
        let anchor = Rect::new(50.0, 50.0, 0.0, 0.0);
        // Markers right-above, right-below, left-above and left-below.
        let markers: Vec<Rect> = [(60.0, 46.0), (60.0, 54.0), (40.0, 46.0), (40.0, 54.0)]
            .iter()
            .map(|&(x, y)| Rect::new(x - 1.5, y - 1.5, 3.0, 3.0))
            .collect();
        let free = place_label(anchor, (20.0, 6.0), 1.0, &frame, &[], &[], &[], &[]);
        assert!(markers.iter().any(|m| m.overlaps(&free)), "{free:?}");
        let r = place_label(anchor, (20.0, 6.0), 1.0, &frame, &[], &markers, &[], &[]);
        assert!(frame.holds(&r, 0.0), "{r:?}");
        assert!(!markers.iter().any(|m| m.overlaps(&r)), "{r:?}");
    }

    /// Through the box, along its edge, and short of it.
    #[test]
    fn segments_and_boxes() {
        let r = Rect::new(10.0, 10.0, 10.0, 10.0);
        assert!(segment_crosses((0.0, 0.0), (30.0, 30.0), &r));
        assert!(segment_crosses((15.0, 0.0), (15.0, 12.0), &r));
        assert!(!segment_crosses((0.0, 10.0), (30.0, 10.0), &r));
        assert!(!segment_crosses((0.0, 0.0), (9.0, 30.0), &r));
        assert!(!segment_crosses((15.0, 0.0), (15.0, 10.0), &r));
    }

    /// A band's label whose top is taken goes beside the band further
    /// down, without a leader line; a point's label does not cross an
    /// earlier leader line.
    #[test]
    fn band_labels_slide_down_the_band() {
        let frame = Rect::new(0.0, 0.0, 100.0, 100.0);
        let legend = Rect::new(40.0, 0.0, 60.0, 30.0);
        let band = Rect::new(50.0, 0.0, 0.0, 100.0);
        let r = place_label(band, (20.0, 6.0), 1.0, &frame, &[legend], &[], &[], &[]);
        assert!(!r.overlaps(&legend) && r.y0 >= 30.0, "{r:?}");
        let (a, b) = leader(&band, &r);
        assert!(((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt() <= 1.0 + 1e-9);
        let line = ((0.0, 50.0), (100.0, 50.0));
        let q = place_label(
            Rect::new(60.0, 50.0, 0.0, 0.0),
            (20.0, 6.0),
            1.0,
            &frame,
            &[],
            &[],
            &[line],
            &[],
        );
        assert!(!segment_crosses(line.0, line.1, &q.grown(-1.0)), "{q:?}");
    }
}
