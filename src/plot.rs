//! Figures in PNG and SVG through plotters, with an embedded font (no system
//! libraries): line charts of time histories for publication.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::output::Files;

/// A drawing failure, as text (plotters' errors are generic over the backend).
type DrawResult = std::result::Result<(), String>;

fn draw_err<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/fonts/DejaVuSans.ttf"),
        );
    });
}

/// One curve (or a set of markers when `points`).
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub points: bool,
}

/// A chart: title, axis labels (with units), curves.
#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub log_x: bool,
    pub log_y: bool,
    /// Text placed at data coordinates.
    pub annotations: Vec<(f64, f64, String)>,
}

impl Chart {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_x: false,
            log_y: false,
            annotations: Vec::new(),
        }
    }
    pub fn with(mut self, label: &str, x: &[f64], y: &[f64]) -> Self {
        self.series.push(Series {
            label: label.into(),
            x: x.to_vec(),
            y: y.to_vec(),
            points: false,
        });
        self
    }
    pub fn with_points(mut self, label: &str, x: &[f64], y: &[f64]) -> Self {
        self.series.push(Series {
            label: label.into(),
            x: x.to_vec(),
            y: y.to_vec(),
            points: true,
        });
        self
    }
    pub fn log(mut self, x: bool, y: bool) -> Self {
        self.log_x = x;
        self.log_y = y;
        self
    }
    pub fn annotate(mut self, x: f64, y: f64, text: &str) -> Self {
        self.annotations.push((x, y, text.into()));
        self
    }
}

const COLORS: [RGBColor; 6] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 140, 70),
    RGBColor(120, 60, 160),
    RGBColor(230, 140, 0),
    RGBColor(80, 80, 80),
];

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
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut inside = true;
        for (p, q) in [(-dx, ax - x0), (dx, x1 - ax), (-dy, ay - y0), (dy, y1 - ay)] {
            if p == 0.0 {
                if q < 0.0 {
                    inside = false;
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
        if !inside || t0 > t1 {
            continue;
        }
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

fn range(vals: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (if log { 1.0 } else { 0.0 }, if log { 10.0 } else { 1.0 });
    }
    if log {
        return (lo / 1.2, hi * 1.2);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * hi.abs().max(1e-12)
    };
    (lo - pad, hi + pad)
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, chart: &Chart) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let (x0, x1) = range(
        chart.series.iter().flat_map(|s| s.x.iter().copied()),
        chart.log_x,
    );
    let (y0, y1) = range(
        chart.series.iter().flat_map(|s| s.y.iter().copied()),
        chart.log_y,
    );
    let mut builder = ChartBuilder::on(&root);
    builder
        // A long title shrinks to fit the width (about 0.55 em per character
        // of this sans-serif) rather than run off the figure.
        .caption(
            &chart.title,
            (
                "sans-serif",
                (1340.0 / (0.55 * chart.title.chars().count().max(1) as f64)).clamp(12.0, 26.0),
            ),
        )
        .margin(18)
        .x_label_area_size(56)
        .y_label_area_size(110);
    let fmt = |log: bool, span: f64| {
        move |v: &f64| -> String {
            if log {
                format!("{v:.0e}")
            } else {
                let a = v.abs();
                if a <= 1e-9 * span {
                    "0".to_string()
                } else if !(1e-3..1e5).contains(&a) {
                    format!("{v:.1e}")
                } else {
                    format!("{}", (v * 1e6).round() / 1e6)
                }
            }
        }
    };
    let (fx, fy) = (
        fmt(chart.log_x, (x1 - x0).abs()),
        fmt(chart.log_y, (y1 - y0).abs()),
    );
    macro_rules! body {
        ($ctx:expr) => {{
            let mut ctx = $ctx;
            ctx.configure_mesh()
                .x_desc(&chart.x_label)
                .y_desc(&chart.y_label)
                .x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .label_style(("sans-serif", 18))
                .axis_desc_style(("sans-serif", 20))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(draw_err)?;
            for (k, s) in chart.series.iter().enumerate() {
                let color = COLORS[k % COLORS.len()];
                let pts: Vec<(f64, f64)> =
                    s.x.iter()
                        .zip(&s.y)
                        .filter(|(x, y)| {
                            x.is_finite()
                                && y.is_finite()
                                && (!chart.log_x || **x > 0.0)
                                && (!chart.log_y || **y > 0.0)
                        })
                        .map(|(x, y)| (*x, *y))
                        .collect();
                if s.points {
                    ctx.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled())))
                        .map_err(draw_err)?
                        .label(&s.label)
                        .legend(move |(x, y)| Circle::new((x + 12, y), 4, color.filled()));
                } else {
                    // Segment by segment, clipped to the frame: a polyline's
                    // mitre joins (plotters has no mitre limit) drew spikes
                    // far outside the data at every sharp zig-zag.
                    let segs = clipped_segments(&pts, (x0, x1, y0, y1), chart.log_x, chart.log_y);
                    let style = color.stroke_width(2);
                    ctx.draw_series(
                        segs.iter()
                            .map(|(a, b)| PathElement::new(vec![*a, *b], style)),
                    )
                    .map_err(draw_err)?
                    .label(&s.label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
                    });
                    // Close the notches at the joints (round joins).
                    ctx.draw_series(
                        segs.windows(2)
                            .filter(|w| w[0].1 == w[1].0)
                            .map(|w| Circle::new(w[0].1, 1, color.filled())),
                    )
                    .map_err(draw_err)?;
                }
            }
            for (x, y, text) in &chart.annotations {
                ctx.draw_series(std::iter::once(Text::new(
                    text.clone(),
                    (*x, *y),
                    ("sans-serif", 16).into_font(),
                )))
                .map_err(draw_err)?;
            }
            if chart.series.len() > 1 || !chart.series.iter().all(|s| s.label.is_empty()) {
                ctx.configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(160, 160, 160))
                    .label_font(("sans-serif", 18))
                    .position(SeriesLabelPosition::UpperRight)
                    .draw()
                    .map_err(draw_err)?;
            }
        }};
    }
    match (chart.log_x, chart.log_y) {
        (false, false) => body!(builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?),
        (true, true) => body!(builder
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(draw_err)?),
        (true, false) => body!(builder
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(draw_err)?),
        (false, true) => body!(builder
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
            .map_err(draw_err)?),
    }
    root.present().map_err(draw_err)?;
    Ok(())
}

/// Render `chart` to `<stem>.png` (1400×900) and `<stem>.svg` in `dir`
/// (`stem` relative to the output directory).
pub fn render(chart: &Chart, stem: &str, dir: &mut dyn Files) -> Result<()> {
    register_font();
    let mut c = chart.clone();
    for s in c.series.iter_mut().filter(|s| !s.points) {
        let (x, y) = decimate(&s.x, &s.y, 3000, c.log_x);
        s.x = x;
        s.y = y;
    }
    let png_name = format!("{stem}.png");
    let png = dir.path_for(&png_name)?;
    {
        let root = BitMapBackend::new(&png, (1400, 900)).into_drawing_area();
        draw(root, &c).map_err(|e| Error::write(&dir.shown(&png_name), e))?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 640)).into_drawing_area();
        let name = format!("{stem}.svg");
        draw(root, &c).map_err(|e| Error::write(&dir.shown(&name), e))?;
    }
    dir.write(&format!("{stem}.svg"), svg.as_bytes())
}

/// A heat map: `z[i][j]` at `(x[i], y[j])` on a regular grid, one cell
/// per value (the edges halfway between neighbours), coloured on a
/// perceptually ordered blue–yellow scale with a colour bar.
#[derive(Debug, Clone)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub z_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<Vec<f64>>,
}

/// Cell edges of sorted centres.
fn edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        let h = c[0].abs().max(1.0) * 0.05;
        return vec![c[0] - h, c[0] + h];
    }
    let mut e = vec![c[0] - 0.5 * (c[1] - c[0])];
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[c.len() - 1] + 0.5 * (c[c.len() - 1] - c[c.len() - 2]));
    e
}

/// A colour of the scale at `t` in [0, 1] (dark blue → teal → yellow).
fn scale_colour(t: f64) -> RGBColor {
    let stops = [
        (0.0, (48, 18, 120)),
        (0.5, (33, 145, 140)),
        (1.0, (253, 231, 37)),
    ];
    let t = t.clamp(0.0, 1.0);
    let k = if t < 0.5 { 0 } else { 1 };
    let (t0, a) = stops[k];
    let (t1, b) = stops[k + 1];
    let u = (t - t0) / (t1 - t0);
    let mix = |p: u8, q: u8| (p as f64 + u * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw_heatmap<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, h: &HeatMap) -> DrawResult {
    root.fill(&WHITE).map_err(draw_err)?;
    let (main, bar) = root.split_horizontally((88).percent_width());
    let (ex, ey) = (edges(&h.x), edges(&h.y));
    let finite = h.z.iter().flatten().filter(|v| v.is_finite());
    let (z0, z1) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(*v), b.max(*v))
    });
    let span = if z1 > z0 { z1 - z0 } else { 1.0 };
    let mut chart = ChartBuilder::on(&main)
        .caption(
            &h.title,
            (
                "sans-serif",
                (1200.0 / (0.55 * h.title.chars().count().max(1) as f64)).clamp(12.0, 24.0),
            ),
        )
        .margin(18)
        .x_label_area_size(56)
        .y_label_area_size(110)
        .build_cartesian_2d(ex[0]..ex[ex.len() - 1], ey[0]..ey[ey.len() - 1])
        .map_err(draw_err)?;
    let tick = |v: &f64| {
        let a = v.abs();
        if a != 0.0 && !(1e-3..1e5).contains(&a) {
            format!("{v:.2e}")
        } else {
            format!("{}", (v * 1e6).round() / 1e6)
        }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .x_desc(&h.x_label)
        .y_desc(&h.y_label)
        .label_style(("sans-serif", 18))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(draw_err)?;
    let mut cells = Vec::new();
    for (i, row) in h.z.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            if v.is_finite() {
                let c = scale_colour((v - z0) / span);
                cells.push(Rectangle::new(
                    [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                    c.filled(),
                ));
            }
        }
    }
    chart.draw_series(cells).map_err(draw_err)?;
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(60)
        .margin_bottom(74)
        .margin_right(10)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, z0..z0 + span)
        .map_err(draw_err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&h.z_label)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(draw_err)?;
    cb.draw_series((0..100).map(|k| {
        let (a, b) = (
            z0 + span * k as f64 / 100.0,
            z0 + span * (k + 1) as f64 / 100.0,
        );
        Rectangle::new([(0.0, a), (1.0, b)], scale_colour(k as f64 / 99.0).filled())
    }))
    .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// Render a heat map to `<stem>.png` and `<stem>.svg` in `dir`.
pub fn render_heatmap(h: &HeatMap, stem: &str, dir: &mut dyn Files) -> Result<()> {
    register_font();
    let png_name = format!("{stem}.png");
    let png = dir.path_for(&png_name)?;
    {
        let root = BitMapBackend::new(&png, (1400, 900)).into_drawing_area();
        draw_heatmap(root, h).map_err(|e| Error::write(&dir.shown(&png_name), e))?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 640)).into_drawing_area();
        let name = format!("{stem}.svg");
        draw_heatmap(root, h).map_err(|e| Error::write(&dir.shown(&name), e))?;
    }
    dir.write(&format!("{stem}.svg"), svg.as_bytes())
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
