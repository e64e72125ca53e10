//! Figures in PNG and SVG through plotters, with an embedded font (no system
//! libraries), drawn at their size on the page ([`style`]): line charts of
//! one or more panels sharing the x axis, and heat maps.
//!
//! Every chart is laid out in two passes: a measuring pass on a throw-away
//! SVG canvas gives the frame and where the data fall, then the legend goes
//! where it covers no data (adding headroom above the data if no corner
//! is free), and annotations go inside the frame clear of each other and
//! of the legend ([`layout`]). [`check`] reads a written SVG back and
//! reports anything drawn outside its frame or text that overlaps.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Error, Result};
use crate::output::Files;

pub mod check;
pub mod geometry;
mod heatmap;
pub mod layout;
pub mod style;

pub use geometry::{clipped_segments, decimate};
pub use heatmap::{render_heatmap, HeatMap};
pub use style::{FigureStyle, Preset, TickFormat};

use layout::Rect;

/// A drawing failure, as text (plotters' errors are generic over the backend).
type DrawResult<T = ()> = std::result::Result<T, String>;

fn draw_err<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

static FONT: Once = Once::new();

/// The family name figures are drawn with (the embedded DejaVu Sans).
pub const FAMILY: &str = "sans-serif";

/// The family list written into SVG text: the embedded font's own name
/// first, then the sans-serif faces a journal's toolchain has.
pub const SVG_FONT_STACK: &str = "'DejaVu Sans', Arial, Helvetica, 'Liberation Sans', sans-serif";

pub(crate) fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            FAMILY,
            FontStyle::Normal,
            include_bytes!("../../assets/fonts/DejaVuSans.ttf"),
        );
    });
}

/// The box `text` takes at `size` (plotters' font size, device units).
pub(crate) fn text_size(text: &str, size: f64) -> (f64, f64) {
    register_font();
    (FAMILY, size)
        .into_font()
        .box_size(text)
        .map(|(w, h)| (w as f64, h as f64))
        .unwrap_or((0.6 * size * text.chars().count() as f64, size))
}

/// One curve (or a set of markers when `points`).
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub points: bool,
}

/// A chart (one panel): title, axis labels (with units), curves, and what
/// is drawn behind and on top of them.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub log_x: bool,
    pub log_y: bool,
    /// Text at data coordinates, placed beside the point.
    pub annotations: Vec<(f64, f64, String)>,
    /// Shaded x intervals with a label (e.g. a contact loss).
    pub bands: Vec<(f64, f64, String)>,
    /// Shaded y intervals with a label (e.g. a band of modes).
    pub y_bands: Vec<(f64, f64, String)>,
    /// Dashed horizontal reference lines with a label.
    pub hlines: Vec<(f64, String)>,
    /// Axis limits; the data's range (with a 5 % margin) when `None`.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
}

impl Chart {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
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
        self.annotations.push((x, y, text.trim().into()));
        self
    }
    pub fn band(mut self, from: f64, to: f64, label: &str) -> Self {
        self.bands.push((from.min(to), from.max(to), label.into()));
        self
    }
    pub fn y_band(mut self, from: f64, to: f64, label: &str) -> Self {
        self.y_bands
            .push((from.min(to), from.max(to), label.into()));
        self
    }
    pub fn hline(mut self, y: f64, label: &str) -> Self {
        self.hlines.push((y, label.into()));
        self
    }
    pub fn x_range(mut self, from: f64, to: f64) -> Self {
        self.x_range = Some((from, to));
        self
    }
    pub fn y_range(mut self, from: f64, to: f64) -> Self {
        self.y_range = Some((from, to));
        self
    }
}

/// Panels stacked over a shared x axis, under one title. Each panel's own
/// title is ignored; the x label is drawn under the last panel.
#[derive(Debug, Clone)]
pub struct Figure {
    pub title: String,
    pub panels: Vec<Chart>,
}

impl Figure {
    pub fn new(title: &str, panels: Vec<Chart>) -> Self {
        Figure {
            title: title.into(),
            panels,
        }
    }
}

/// Okabe & Ito's colour-blind-safe palette (yellow left out: too light on
/// white), then dark grey (black is the axes').
pub const COLORS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(68, 68, 68),
];
/// The frame (and nothing else) is drawn in this colour.
pub const FRAME: RGBColor = RGBColor(0, 0, 1);
const GRID: RGBColor = RGBColor(225, 225, 225);
const SHADE: RGBColor = RGBColor(238, 238, 238);
const REFERENCE: RGBColor = RGBColor(110, 110, 110);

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
    // A constant: ±50 % of it, or ±1 around zero.
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else if hi == 0.0 {
        1.0
    } else {
        0.5 * hi.abs()
    };
    (lo - pad, hi + pad)
}

/// The finite points of a series as runs broken at every non-finite value
/// (a NaN is a deliberate gap, e.g. at a phase wrap).
fn runs(s: &Series, log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (x, y) in s.x.iter().zip(&s.y) {
        let ok = x.is_finite() && y.is_finite() && (!log_x || *x > 0.0) && (!log_y || *y > 0.0);
        if ok {
            out.last_mut().expect("non-empty").push((*x, *y));
        } else if !out.last().expect("non-empty").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// Decisions of the measuring pass for one panel.
#[derive(Debug, Clone, Default)]
struct Plan {
    /// Extra room above the data, as a fraction of the y span.
    headroom: f64,
    /// The legend's box (device units).
    legend: Option<Rect>,
    /// Each annotation's text box (device units), in order.
    labels: Vec<Rect>,
    /// The y label area's least width (device units): the widest of the
    /// figure's panels, so that stacked frames line up.
    y_area: f64,
}

/// What the measuring pass found for one panel.
#[derive(Debug, Clone)]
struct Measured {
    frame: Rect,
    /// Data points and points along the drawn lines (device units).
    points: Vec<(f64, f64)>,
    /// Annotation anchors (device units), in order.
    anchors: Vec<(f64, f64)>,
    /// The y label area's width it needs (device units).
    y_area: f64,
}

/// Text labels of the chart's bands and reference lines, as annotations
/// (anchored at the band's top left, the line's left end).
fn extra_annotations(c: &Chart, x0: f64, y1: f64) -> Vec<(f64, f64, String)> {
    let mut a = c.annotations.clone();
    for (from, _, l) in c.bands.iter().filter(|b| !b.2.is_empty()) {
        a.push((from.max(x0), y1, l.clone()));
    }
    for (_, to, l) in c.y_bands.iter().filter(|b| !b.2.is_empty()) {
        a.push((x0, *to, l.clone()));
    }
    for (y, l) in c.hlines.iter().filter(|h| !h.1.is_empty()) {
        a.push((x0, *y, l.clone()));
    }
    a
}

struct Legend {
    entries: Vec<(String, bool, RGBColor)>,
    size: (f64, f64),
    line_h: f64,
    pad: f64,
    sample: f64,
}

fn legend(c: &Chart, st: &FigureStyle) -> Option<Legend> {
    let entries: Vec<(String, bool, RGBColor)> = c
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty())
        .map(|(k, s)| (s.label.clone(), s.points, COLORS[k % COLORS.len()]))
        .collect();
    if entries.is_empty() || (c.series.len() == 1 && !c.series[0].points) {
        return None;
    }
    let size = st.font(st.tick_pt);
    let line_h = 1.25 * st.px(st.tick_pt);
    let (pad, sample) = (st.px(3.0), st.px(14.0));
    let w = entries
        .iter()
        .map(|e| text_size(&e.0, size).0)
        .fold(0.0, f64::max);
    Some(Legend {
        size: (
            2.0 * pad + sample + st.px(4.0) + w,
            2.0 * pad + line_h * entries.len() as f64,
        ),
        entries,
        line_h,
        pad,
        sample,
    })
}

/// Draw one panel into `area`; overlays (legend, annotations) on `canvas`
/// in device coordinates. `vector`: the SVG pass (unclipped runs drawn as
/// one polyline, which the SVG gives round joins).
#[allow(clippy::too_many_arguments)]
fn draw_panel<DB: DrawingBackend>(
    canvas: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    c: &Chart,
    st: &FigureStyle,
    plan: Option<&Plan>,
    x_label: bool,
    vector: bool,
) -> DrawResult<Measured>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = c
        .x_range
        .unwrap_or_else(|| range(c.series.iter().flat_map(|s| s.x.iter().copied()), c.log_x));
    let (y0, y1) = c.y_range.unwrap_or_else(|| {
        let inside = |s: &Series| {
            s.x.iter()
                .zip(&s.y)
                .filter(|(x, _)| **x >= x0.min(x1) && **x <= x0.max(x1))
                .map(|(_, y)| *y)
                .collect::<Vec<_>>()
        };
        range(
            c.series
                .iter()
                .flat_map(inside)
                .chain(c.hlines.iter().map(|h| h.0))
                .chain(c.y_bands.iter().flat_map(|b| [b.0, b.1])),
            c.log_y,
        )
    });
    let head = plan.map_or(0.0, |p| p.headroom);
    let y1 = if c.log_y {
        y1 * (y1 / y0).powf(head)
    } else {
        y1 + head * (y1 - y0)
    };
    let tick = st.font(st.tick_pt);
    let label = st.font(st.label_pt);
    let fmt = |log: bool, span: f64| {
        let f = st.ticks;
        move |v: &f64| -> String { style::tick_label(*v, if log { 0.0 } else { span }, f) }
    };
    let (fx, fy) = (fmt(c.log_x, (x1 - x0).abs()), fmt(c.log_y, (y1 - y0).abs()));
    // The y label area holds the widest tick label and the rotated label.
    let samples = [y0, 0.5 * (y0 + y1), y1, -(y1 - y0).abs()];
    let widest = samples
        .iter()
        .map(|v| text_size(&fy(v), tick).0)
        .fold(0.0, f64::max);
    // Room at the right for half the last x tick label.
    let right = [x0, x1]
        .iter()
        .map(|v| 0.5 * text_size(&fx(v), tick).0 + st.px(1.5))
        .fold(st.px(6.0), f64::max);
    let y_area_needed = widest + st.px(st.label_pt) * 1.25 + st.px(6.0);
    let y_area = y_area_needed.max(plan.map_or(0.0, |p| p.y_area));
    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(st.px(4.0) as i32)
        .margin_right(right as i32)
        .margin_left(st.px(1.0) as i32)
        .margin_bottom(st.px(1.0) as i32)
        .x_label_area_size(
            (st.px(st.tick_pt) * 1.6
                + if x_label {
                    st.px(st.label_pt) * 1.5
                } else {
                    0.0
                }) as i32,
        )
        .y_label_area_size(y_area as i32);
    let n_ticks = match st.preset {
        Preset::Single => 5,
        Preset::Double => 7,
        Preset::Slide => 6,
    };
    let line = st.px(st.line_pt).round().max(1.0) as u32;
    let axis = st.px(st.axis_pt).round().max(1.0) as u32;
    let grid = st.px(0.3).round().max(1.0) as u32;
    let measured: Option<Measured>;
    macro_rules! body {
        ($ctx:expr) => {{
            let mut ctx = $ctx;
            let mut mesh = ctx.configure_mesh();
            mesh.x_labels(n_ticks)
                .y_labels(n_ticks)
                .x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .label_style((FAMILY, tick))
                .axis_desc_style((FAMILY, label))
                .axis_style(BLACK.stroke_width(axis))
                .bold_line_style(GRID.stroke_width(grid))
                .light_line_style(TRANSPARENT)
                .max_light_lines(0)
                .set_all_tick_mark_size(st.px(2.5) as i32)
                .y_desc(&c.y_label);
            if x_label {
                mesh.x_desc(&c.x_label);
            }
            mesh.draw().map_err(draw_err)?;
            let (lo_x, hi_x) = (x0.min(x1), x0.max(x1));
            let (lo_y, hi_y) = (y0.min(y1), y0.max(y1));
            for (a, b, _) in &c.bands {
                let (a, b) = (a.max(lo_x), b.min(hi_x));
                if a < b {
                    ctx.draw_series(std::iter::once(Rectangle::new(
                        [(a, lo_y), (b, hi_y)],
                        SHADE.filled(),
                    )))
                    .map_err(draw_err)?;
                }
            }
            for (a, b, _) in &c.y_bands {
                let (a, b) = (a.max(lo_y), b.min(hi_y));
                if a < b {
                    ctx.draw_series(std::iter::once(Rectangle::new(
                        [(lo_x, a), (hi_x, b)],
                        SHADE.filled(),
                    )))
                    .map_err(draw_err)?;
                }
            }
            for (y, _) in c.hlines.iter().filter(|h| h.0 >= lo_y && h.0 <= hi_y) {
                ctx.draw_series(std::iter::once(plotters::element::DashedPathElement::new(
                    vec![(lo_x, *y), (hi_x, *y)],
                    st.px(3.0) as u32,
                    st.px(2.0) as u32,
                    REFERENCE.stroke_width(axis),
                )))
                .map_err(draw_err)?;
            }
            let mut points = Vec::new();
            let dev = |ctx: &ChartContext<DB, _>, p: (f64, f64)| {
                let (u, v) = ctx.backend_coord(&p);
                (u as f64, v as f64)
            };
            for (k, s) in c.series.iter().enumerate() {
                let color = COLORS[k % COLORS.len()];
                if s.points {
                    let r = st.px(1.5) as u32;
                    let pts: Vec<(f64, f64)> = runs(s, c.log_x, c.log_y)
                        .concat()
                        .into_iter()
                        .filter(|(x, y)| *x >= lo_x && *x <= hi_x && *y >= lo_y && *y <= hi_y)
                        .collect();
                    points.extend(pts.iter().map(|p| dev(&ctx, *p)));
                    ctx.draw_series(pts.into_iter().map(|p| Circle::new(p, r, color.filled())))
                        .map_err(draw_err)?;
                    continue;
                }
                for run in runs(s, c.log_x, c.log_y) {
                    // Clipped to the frame in data space: plotters draws
                    // coordinates outside the frame into the margins.
                    let segs = clipped_segments(&run, (x0, x1, y0, y1), c.log_x, c.log_y);
                    let dsegs: Vec<_> = segs
                        .iter()
                        .map(|(a, b)| (dev(&ctx, *a), dev(&ctx, *b)))
                        .collect();
                    points.extend(layout::sample_segments(&dsegs, st.px(2.0)));
                    let style = color.stroke_width(line);
                    if vector {
                        // Consecutive segments sharing ends as one polyline.
                        let mut paths: Vec<Vec<(f64, f64)>> = Vec::new();
                        for (a, b) in &segs {
                            match paths.last_mut() {
                                Some(p) if p.last() == Some(a) => p.push(*b),
                                _ => paths.push(vec![*a, *b]),
                            }
                        }
                        ctx.draw_series(paths.into_iter().map(|p| PathElement::new(p, style)))
                            .map_err(draw_err)?;
                    } else {
                        // Segment by segment with round joints: plotters'
                        // raster polyline has mitre joins without a limit
                        // and drew spikes far outside the data.
                        ctx.draw_series(
                            segs.iter()
                                .map(|(a, b)| PathElement::new(vec![*a, *b], style)),
                        )
                        .map_err(draw_err)?;
                        ctx.draw_series(
                            segs.windows(2)
                                .filter(|w| w[0].1 == w[1].0)
                                .map(|w| Circle::new(w[0].1, line / 2, color.filled())),
                        )
                        .map_err(draw_err)?;
                    }
                }
            }
            // The frame, drawn last over the data's ends.
            ctx.draw_series(std::iter::once(PathElement::new(
                vec![
                    (lo_x, lo_y),
                    (hi_x, lo_y),
                    (hi_x, hi_y),
                    (lo_x, hi_y),
                    (lo_x, lo_y),
                ],
                FRAME.stroke_width(axis),
            )))
            .map_err(draw_err)?;
            let (px, py) = ctx.plotting_area().get_pixel_range();
            let frame = Rect {
                x0: px.start as f64,
                y0: py.start as f64,
                x1: px.end as f64,
                y1: py.end as f64,
            };
            let anchors = extra_annotations(c, lo_x, hi_y)
                .iter()
                .map(|(x, y, _)| dev(&ctx, (x.clamp(lo_x, hi_x), y.clamp(lo_y, hi_y))))
                .collect();
            measured = Some(Measured {
                frame,
                points,
                anchors,
                y_area: y_area_needed,
            });
        }};
    }
    match (c.log_x, c.log_y) {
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
    let m = measured.expect("drawn");
    if let Some(p) = plan {
        if let (Some(r), Some(l)) = (p.legend, legend(c, st)) {
            canvas
                .draw(&Rectangle::new(
                    [(r.x0 as i32, r.y0 as i32), (r.x1 as i32, r.y1 as i32)],
                    WHITE.mix(0.9).filled(),
                ))
                .map_err(draw_err)?;
            canvas
                .draw(&PathElement::new(
                    vec![
                        (r.x0 as i32, r.y0 as i32),
                        (r.x1 as i32, r.y0 as i32),
                        (r.x1 as i32, r.y1 as i32),
                        (r.x0 as i32, r.y1 as i32),
                        (r.x0 as i32, r.y0 as i32),
                    ],
                    RGBColor(150, 150, 150).stroke_width(axis),
                ))
                .map_err(draw_err)?;
            for (k, (text, pts, color)) in l.entries.iter().enumerate() {
                let yc = r.y0 + l.pad + l.line_h * (k as f64 + 0.5);
                let xs = r.x0 + l.pad;
                if *pts {
                    canvas
                        .draw(&Circle::new(
                            ((xs + 0.5 * l.sample) as i32, yc as i32),
                            st.px(1.5) as u32,
                            color.filled(),
                        ))
                        .map_err(draw_err)?;
                } else {
                    // Thicker than a data line: the figure check tells
                    // them apart by width.
                    canvas
                        .draw(&PathElement::new(
                            vec![(xs as i32, yc as i32), ((xs + l.sample) as i32, yc as i32)],
                            color.stroke_width(line + 1),
                        ))
                        .map_err(draw_err)?;
                }
                canvas
                    .draw(&Text::new(
                        text.clone(),
                        ((xs + l.sample + st.px(4.0)) as i32, yc as i32),
                        (FAMILY, tick)
                            .into_font()
                            .color(&BLACK)
                            .pos(Pos::new(HPos::Left, VPos::Center)),
                    ))
                    .map_err(draw_err)?;
            }
        }
        for (((_, _, text), r), a) in extra_annotations(c, x0, y1)
            .iter()
            .zip(&p.labels)
            .zip(&m.anchors)
        {
            // A leader line to a label placed away from its point.
            let near = (a.0.clamp(r.x0, r.x1), a.1.clamp(r.y0, r.y1));
            if ((near.0 - a.0).powi(2) + (near.1 - a.1).powi(2)).sqrt() > st.px(6.0) {
                canvas
                    .draw(&PathElement::new(
                        vec![(a.0 as i32, a.1 as i32), (near.0 as i32, near.1 as i32)],
                        REFERENCE.stroke_width(grid),
                    ))
                    .map_err(draw_err)?;
            }
            canvas
                .draw(&Text::new(
                    fit_label(text, tick, m.frame.width() - st.px(4.0)),
                    (r.x0 as i32, r.y0 as i32),
                    (FAMILY, tick)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Left, VPos::Top)),
                ))
                .map_err(draw_err)?;
        }
    }
    Ok(m)
}

/// `text` cut at a word (with an ellipsis) to at most `max_w` wide at
/// `size`: a label wider than its frame cannot be placed inside it.
fn fit_label(text: &str, size: f64, max_w: f64) -> String {
    if text_size(text, size).0 <= max_w {
        return text.to_string();
    }
    let words: Vec<&str> = text.split_whitespace().collect();
    for n in (1..words.len()).rev() {
        let t = format!("{}…", words[..n].join(" "));
        if text_size(&t, size).0 <= max_w {
            return t;
        }
    }
    "…".into()
}

/// The title's lines and size: wrapped at word boundaries into at most
/// two lines that fit `width`, shrunk (down to 6 pt) if they still do not.
fn title_lines(title: &str, width: f64, st: &FigureStyle) -> (Vec<String>, f64) {
    let mut pt = st.title_pt;
    loop {
        let size = st.font(pt);
        let mut lines = vec![String::new()];
        for w in title.split_whitespace() {
            let cur = lines.last_mut().expect("non-empty");
            let next = if cur.is_empty() {
                w.to_string()
            } else {
                format!("{cur} {w}")
            };
            if text_size(&next, size).0 > width && !cur.is_empty() {
                lines.push(w.to_string());
            } else {
                *cur = next;
            }
        }
        let fits = lines.iter().all(|l| text_size(l, size).0 <= width);
        if (lines.len() <= 2 && fits) || pt <= 6.0 {
            return (lines, size);
        }
        pt -= 0.5;
    }
}

/// Split the canvas: the title's lines on top, then the panels (the last
/// taller by its x label).
fn split<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    st: &FigureStyle,
) -> DrawResult<Vec<DrawingArea<DB, Shift>>>
where
    DB::ErrorType: 'static,
{
    let (w, h) = root.dim_in_pixel();
    let mut body = root.clone();
    if st.titles && !fig.title.is_empty() {
        let (lines, size) = title_lines(&fig.title, w as f64 - st.px(8.0), st);
        let lh = 1.2 * size / 1.24;
        let top = st.px(3.0);
        for (k, l) in lines.iter().enumerate() {
            root.draw(&Text::new(
                l.clone(),
                ((w / 2) as i32, (top + lh * k as f64) as i32),
                (FAMILY, size)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            ))
            .map_err(draw_err)?;
        }
        let used = (top + lh * lines.len() as f64 + st.px(1.0)) as u32;
        body = root.split_vertically(used.min(h / 3)).1;
    }
    let n = fig.panels.len().max(1);
    let (_, bh) = body.dim_in_pixel();
    let extra = st.px(st.label_pt) * 1.5;
    let unit = (bh as f64 - extra) / n as f64;
    let mut areas = Vec::new();
    let mut rest = body;
    for k in 0..n {
        if k + 1 == n {
            areas.push(rest.clone());
        } else {
            let (a, b) = rest.split_vertically(unit as u32);
            areas.push(a);
            rest = b;
        }
    }
    Ok(areas)
}

/// Measure the figure on a throw-away canvas and decide each panel's
/// legend, headroom and annotation boxes.
fn plan(fig: &Figure, st: &FigureStyle) -> DrawResult<Vec<Plan>> {
    let size = st.canvas();
    let mut plans: Vec<Plan> = vec![Plan::default(); fig.panels.len()];
    for attempt in 0..4 {
        let mut scratch = String::new();
        let measured: Vec<Measured> = {
            let root = SVGBackend::with_string(&mut scratch, size).into_drawing_area();
            let areas = split(&root, fig, st)?;
            let n = fig.panels.len();
            fig.panels
                .iter()
                .zip(&areas)
                .zip(&plans)
                .enumerate()
                .map(|(k, ((c, a), p))| {
                    let probe = Plan {
                        headroom: p.headroom,
                        y_area: p.y_area,
                        ..Plan::default()
                    };
                    draw_panel(&root, a, c, st, Some(&probe), k + 1 == n, true)
                })
                .collect::<DrawResult<_>>()?
        };
        let y_area = measured.iter().map(|m| m.y_area).fold(0.0, f64::max);
        let mut again = false;
        for p in plans.iter_mut() {
            if p.y_area < y_area {
                p.y_area = y_area;
                again = true;
            }
        }
        for ((c, m), p) in fig.panels.iter().zip(&measured).zip(plans.iter_mut()) {
            let pad = st.px(3.0);
            let mut taken = Vec::new();
            p.legend = None;
            if let Some(l) = legend(c, st) {
                let (r, hidden) = layout::place_legend(&m.frame, l.size, pad, &m.points, &[]);
                if hidden > 0 && attempt < 3 && c.y_range.is_none() {
                    // No free corner: make room above the data for it.
                    p.headroom += 1.15 * (l.size.1 + pad) / m.frame.height().max(1.0);
                    again = true;
                }
                p.legend = Some(r);
                taken.push(r);
            }
            let size = st.font(st.tick_pt);
            p.labels = extra_annotations(c, 0.0, 0.0)
                .iter()
                .zip(&m.anchors)
                .map(|((_, _, text), a)| {
                    let text = &fit_label(text, size, m.frame.width() - st.px(4.0));
                    let r = layout::place_label(
                        *a,
                        text_size(text, size),
                        st.px(2.0),
                        &m.frame,
                        &taken,
                        &m.points,
                    );
                    taken.push(r);
                    r
                })
                .collect();
        }
        if !again {
            break;
        }
    }
    Ok(plans)
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    st: &FigureStyle,
    plans: &[Plan],
    vector: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let areas = split(&root, fig, st)?;
    let n = fig.panels.len();
    for (k, ((c, a), p)) in fig.panels.iter().zip(&areas).zip(plans).enumerate() {
        draw_panel(&root, a, c, st, Some(p), k + 1 == n, vector)?;
    }
    root.present().map_err(draw_err)?;
    Ok(())
}

/// An SVG of plotters' device grid given its size on the page: `width`
/// and `height` in mm over a `viewBox` of the device units, round line
/// caps and joins, and the font stack.
pub(crate) fn physical_svg(svg: &str, st: &FigureStyle) -> String {
    let (w, h) = st.canvas();
    let head_end = svg.find('>').map_or(0, |i| i + 1);
    let head = format!(
        r#"<svg width="{:.2}mm" height="{:.2}mm" viewBox="0 0 {w} {h}" xmlns="http://www.w3.org/2000/svg">"#,
        st.width_mm, st.height_mm
    );
    let body = svg[head_end..]
        .replace(
            "<polyline fill=\"none\"",
            "<polyline fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\"",
        )
        .replace(
            &format!("font-family=\"{FAMILY}\""),
            &format!("font-family=\"{SVG_FONT_STACK}\""),
        );
    format!("{head}{body}")
}

/// The figure as PNG bytes path and SVG text, written as `<stem>.png` and
/// `<stem>.svg` in `dir` with `dir`'s figure style.
pub fn render_figure(fig: &Figure, stem: &str, dir: &mut dyn Files) -> Result<()> {
    register_font();
    let st = dir.figure_style().for_panels(fig.panels.len());
    let mut f = fig.clone();
    for c in f.panels.iter_mut() {
        let log_x = c.log_x;
        for s in c.series.iter_mut().filter(|s| !s.points) {
            let (x, y) = decimate(&s.x, &s.y, 3000, log_x);
            s.x = x;
            s.y = y;
        }
    }
    let png_name = format!("{stem}.png");
    let plans = plan(&f, &st).map_err(|e| Error::write(&dir.shown(&png_name), e))?;
    let png = dir.path_for(&png_name)?;
    {
        let root = BitMapBackend::new(&png, st.canvas()).into_drawing_area();
        draw_figure(root, &f, &st, &plans, false)
            .map_err(|e| Error::write(&dir.shown(&png_name), e))?;
    }
    let svg = render_svg_with(&f, &st, &plans)
        .map_err(|e| Error::write(&dir.shown(&format!("{stem}.svg")), e))?;
    dir.write(&format!("{stem}.svg"), svg.as_bytes())
}

fn render_svg_with(fig: &Figure, st: &FigureStyle, plans: &[Plan]) -> DrawResult<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, st.canvas()).into_drawing_area();
        draw_figure(root, fig, st, plans, true)?;
    }
    Ok(physical_svg(&svg, st))
}

/// The SVG of `fig` in style `st` (for checks and embedding).
pub fn figure_svg(fig: &Figure, st: &FigureStyle) -> Result<String> {
    register_font();
    let st = st.for_panels(fig.panels.len());
    let plans = plan(fig, &st).map_err(|e| Error::write(std::path::Path::new("<svg>"), e))?;
    render_svg_with(fig, &st, &plans).map_err(|e| Error::write(std::path::Path::new("<svg>"), e))
}

/// Render a one-panel `chart` (its title the figure's) to `<stem>.png`
/// and `<stem>.svg` in `dir`.
pub fn render(chart: &Chart, stem: &str, dir: &mut dyn Files) -> Result<()> {
    render_figure(&Figure::new(&chart.title, vec![chart.clone()]), stem, dir)
}
