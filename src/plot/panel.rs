//! One panel of a line chart: its axes, data, bands and reference lines,
//! and (given a plan) its legend and annotations.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::layout::{self, Rect};
use super::style::{self, FigureStyle, Preset};
use super::{
    clipped_segments, draw_err, text_size, Chart, DrawResult, Mark, Series, COLORS, FAMILY, FRAME,
};

const GRID: RGBColor = RGBColor(225, 225, 225);
const SHADE: RGBColor = RGBColor(238, 238, 238);
const REFERENCE: RGBColor = RGBColor(110, 110, 110);
/// A leader line from an annotation to its point: its own grey, which the
/// figure check knows.
pub const LEADER: RGBColor = RGBColor(110, 110, 111);

pub(super) fn range(vals: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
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
    // A constant (or a spread below a millionth of the values, which tick
    // labels cannot tell apart: a one-step run's suspension forces drew
    // '1.75599' at every tick): ±50 % of it, or ±1 around zero.
    let pad = if hi - lo > 1e-6 * hi.abs().max(lo.abs()) {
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
pub(super) fn runs(s: &Series, log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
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
pub(super) struct Plan {
    /// Extra room above the data, as a fraction of the y span.
    pub(super) headroom: f64,
    /// The legend's box (device units).
    pub(super) legend: Option<Rect>,
    /// Each annotation's text box (device units), in order; None where it
    /// found no place clear of the legend and the other labels.
    pub(super) labels: Vec<Option<Rect>>,
    /// The y label area's least width (device units): the widest of the
    /// figure's panels, so that stacked frames line up.
    pub(super) y_area: f64,
}

/// What the measuring pass found for one panel.
#[derive(Debug, Clone)]
pub(super) struct Measured {
    pub(super) frame: Rect,
    /// Data points and points along the drawn lines (device units).
    pub(super) points: Vec<(f64, f64)>,
    /// The data markers' discs (device units): annotations keep off them.
    pub(super) markers: Vec<Rect>,
    /// Annotation anchors (device units, y down), in order: a point (an
    /// empty box), or a band.
    pub(super) anchors: Vec<Rect>,
    /// The y label area's width it needs (device units).
    pub(super) y_area: f64,
}

/// The leader line drawn from `anchor` to its label's box `r`: the one of
/// [`layout::leader`] when it is longer than 6 pt, else none (the label
/// sits beside its point).
pub(super) fn drawn_leader(anchor: &Rect, r: &Rect, st: &FigureStyle) -> Option<layout::Segment> {
    let (a, b) = layout::leader(anchor, r);
    (((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt() > st.px(6.0)).then_some((a, b))
}

/// An annotation's text and its anchor in data coordinates: a point
/// (`x`, `y`), or for a band's label the band itself, from `x` to `x_end`
/// and from `y` down to `y_end` (beside it anywhere is beside the band).
pub(super) struct Note {
    pub(super) x: f64,
    pub(super) x_end: f64,
    pub(super) y: f64,
    pub(super) y_end: f64,
    pub(super) text: String,
}

/// The chart's annotations, then the text labels of its bands and
/// reference lines (anchored on the band, at the line's left end).
/// `(x0, x1, y0, y1)`: the axes' ranges.
pub(super) fn extra_annotations(c: &Chart, (x0, x1, y0, y1): (f64, f64, f64, f64)) -> Vec<Note> {
    let point = |x: f64, y: f64, t: &str| Note {
        x,
        x_end: x,
        y,
        y_end: y,
        text: t.to_string(),
    };
    let mut a: Vec<Note> = c
        .annotations
        .iter()
        .map(|(x, y, t)| point(*x, *y, t))
        .collect();
    for (from, to, l) in c.bands.iter().filter(|b| !b.2.is_empty()) {
        a.push(Note {
            x: from.max(x0),
            x_end: to.min(x1),
            y: y1,
            y_end: y0,
            text: l.clone(),
        });
    }
    for (_, to, l) in c.y_bands.iter().filter(|b| !b.2.is_empty()) {
        a.push(point(x0, *to, l));
    }
    for (y, l) in c.hlines.iter().filter(|h| !h.1.is_empty()) {
        a.push(point(x0, *y, l));
    }
    a
}

/// One legend row: its text, and whether its sample is a line, a
/// marker, or both.
pub(super) struct LegendEntry {
    pub(super) text: String,
    pub(super) line: bool,
    pub(super) marker: bool,
    pub(super) color: RGBColor,
}

pub(super) struct Legend {
    pub(super) entries: Vec<LegendEntry>,
    pub(super) size: (f64, f64),
    pub(super) line_h: f64,
    pub(super) pad: f64,
    pub(super) sample: f64,
}

pub(super) fn legend(c: &Chart, st: &FigureStyle) -> Option<Legend> {
    let entries: Vec<LegendEntry> = c
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty())
        .map(|(k, s)| LegendEntry {
            text: s.label.clone(),
            line: s.mark.line(),
            marker: s.mark.markers(),
            color: COLORS[k % COLORS.len()],
        })
        .collect();
    if entries.is_empty() || (c.series.len() == 1 && c.series[0].mark == Mark::Line) {
        return None;
    }
    let size = st.font(st.tick_pt);
    let line_h = 1.25 * st.px(st.tick_pt);
    let (pad, sample) = (st.px(3.0), st.px(14.0));
    let w = entries
        .iter()
        .map(|e| text_size(&e.text, size).0)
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
/// The share of an automatic y range's span added at each end of a chart
/// with markers.
const MARKER_PAD: f64 = 0.03;

#[allow(clippy::too_many_arguments)]
pub(super) fn draw_panel<DB: DrawingBackend>(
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
        let floor = c.y_floor.unwrap_or(f64::NEG_INFINITY);
        let inside = |s: &Series| {
            s.x.iter()
                .zip(&s.y)
                .filter(|(x, _)| **x >= x0.min(x1) && **x <= x0.max(x1))
                .map(|(_, y)| y.max(floor))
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
    // Markers are discs, not points: an automatic y range keeps them clear
    // of the frame's top and bottom lines (3 % of the span each side beyond
    // the range's own padding; on a 12-decade PSD axis ×1.2 was 0.7 % of the
    // height and the loudest peak's marker sat on the top line).
    let markers = c.series.iter().any(|s| s.mark != Mark::Line);
    let (y0, y1) = if markers && c.y_range.is_none() {
        if c.log_y {
            let k = (y1 / y0).powf(MARKER_PAD);
            (y0 / k, y1 * k)
        } else {
            let d = MARKER_PAD * (y1 - y0);
            (y0 - d, y1 + d)
        }
    } else {
        (y0, y1)
    };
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
    let (fx, fy0) = (fmt(c.log_x, (x1 - x0).abs()), fmt(c.log_y, (y1 - y0).abs()));
    // The y label area holds the widest tick label and the rotated label.
    // The labels plotters asks for are recorded as they are formatted; the
    // measuring pass reports their width and the drawing pass uses it
    // (ticks depend on the range only, not on the area's size). Before
    // any measurement, the ends and the middle of the range stand in.
    let seen = std::cell::Cell::new(0.0f64);
    let fy = |v: &f64| -> String {
        let s = fy0(v);
        seen.set(seen.get().max(text_size(&s, tick).0));
        s
    };
    let widest = [y0, 0.5 * (y0 + y1), y1, -(y1 - y0).abs()]
        .iter()
        .map(|v| text_size(&fy0(v), tick).0)
        .fold(0.0, f64::max);
    // Room at the right for half the last x tick label.
    let right = [x0, x1]
        .iter()
        .map(|v| 0.5 * text_size(&fx(v), tick).0 + st.px(1.5))
        .fold(st.px(6.0), f64::max);
    let desc = st.px(st.label_pt) * 1.25 + st.px(6.0);
    let planned = plan.map_or(0.0, |p| p.y_area);
    let y_area = if planned > 0.0 {
        planned
    } else {
        widest + desc
    };
    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(st.px(4.0) as i32)
        .margin_right(right as i32)
        // The rotated y label's glyphs reach about 0.125 em left of its
        // anchor: a fifth of its size keeps their ink 0.5 mm off the edge.
        // (0.3 em for labels above 10 pt, as the slide preset's 18 pt.)
        .margin_left(st.px((1.0 + 0.2 * st.label_pt).max(0.3 * st.label_pt)) as i32)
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
            // Shaded bands of x, then of y, cut to the axes.
            let cut = |(a, b): (f64, f64), (lo, hi): (f64, f64)| {
                let (a, b) = (a.max(lo), b.min(hi));
                (a < b).then_some((a, b))
            };
            let shaded = c
                .bands
                .iter()
                .filter_map(|(a, b, _)| cut((*a, *b), (lo_x, hi_x)))
                .map(|(a, b)| [(a, lo_y), (b, hi_y)])
                .chain(
                    c.y_bands
                        .iter()
                        .filter_map(|(a, b, _)| cut((*a, *b), (lo_y, hi_y)))
                        .map(|(a, b)| [(lo_x, a), (hi_x, b)]),
                );
            ctx.draw_series(shaded.map(|r| Rectangle::new(r, SHADE.filled())))
                .map_err(draw_err)?;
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
            let mut markers = Vec::new();
            let dev = |ctx: &ChartContext<DB, _>, p: (f64, f64)| {
                let (u, v) = ctx.backend_coord(&p);
                (u as f64, v as f64)
            };
            for (k, s) in c.series.iter().enumerate() {
                let color = COLORS[k % COLORS.len()];
                if s.mark.markers() {
                    let r = st.px(1.5) as u32;
                    let pts: Vec<(f64, f64)> = runs(s, c.log_x, c.log_y)
                        .concat()
                        .into_iter()
                        .filter(|(x, y)| *x >= lo_x && *x <= hi_x && *y >= lo_y && *y <= hi_y)
                        .collect();
                    points.extend(pts.iter().map(|p| dev(&ctx, *p)));
                    // The disc and a quarter point of clearance (within the
                    // 2 pt gap a label keeps from its own anchor).
                    let half = r as f64 + st.px(0.25);
                    markers.extend(pts.iter().map(|p| {
                        let (u, v) = dev(&ctx, *p);
                        Rect::new(u - half, v - half, 2.0 * half, 2.0 * half)
                    }));
                    ctx.draw_series(pts.into_iter().map(|p| Circle::new(p, r, color.filled())))
                        .map_err(draw_err)?;
                }
                if !s.mark.line() {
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
            let anchors = extra_annotations(c, (lo_x, hi_x, lo_y, hi_y))
                .iter()
                .map(|n| {
                    let a = dev(&ctx, (n.x.clamp(lo_x, hi_x), n.y.clamp(lo_y, hi_y)));
                    let b = dev(&ctx, (n.x_end.clamp(lo_x, hi_x), n.y_end.clamp(lo_y, hi_y)));
                    Rect::spanning(a, b)
                })
                .collect();
            measured = Some(Measured {
                frame,
                points,
                markers,
                anchors,
                y_area: if seen.get() > 0.0 { seen.get() } else { widest } + desc,
            });
        }};
    }
    // A log axis with the ticks of `log_ticks`.
    let log_axis = |a: f64, b: f64| {
        (a..b)
            .log_scale()
            .with_key_points(super::style::log_ticks(a.min(b), a.max(b), n_ticks))
    };
    match (c.log_x, c.log_y) {
        (false, false) => body!(builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?),
        (true, true) => body!(builder
            .build_cartesian_2d(log_axis(x0, x1), log_axis(y0, y1))
            .map_err(draw_err)?),
        (true, false) => body!(builder
            .build_cartesian_2d(log_axis(x0, x1), y0..y1)
            .map_err(draw_err)?),
        (false, true) => body!(builder
            .build_cartesian_2d(x0..x1, log_axis(y0, y1))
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
            for (k, e) in l.entries.iter().enumerate() {
                let yc = r.y0 + l.pad + l.line_h * (k as f64 + 0.5);
                let xs = r.x0 + l.pad;
                if e.line {
                    // Thicker than a data line: the figure check tells
                    // them apart by width.
                    canvas
                        .draw(&PathElement::new(
                            vec![(xs as i32, yc as i32), ((xs + l.sample) as i32, yc as i32)],
                            e.color.stroke_width(line + 1),
                        ))
                        .map_err(draw_err)?;
                }
                if e.marker {
                    canvas
                        .draw(&Circle::new(
                            ((xs + 0.5 * l.sample) as i32, yc as i32),
                            st.px(1.5) as u32,
                            e.color.filled(),
                        ))
                        .map_err(draw_err)?;
                }
                canvas
                    .draw(&Text::new(
                        e.text.clone(),
                        ((xs + l.sample + st.px(4.0)) as i32, yc as i32),
                        (FAMILY, tick)
                            .into_font()
                            .color(&BLACK)
                            .pos(Pos::new(HPos::Left, VPos::Center)),
                    ))
                    .map_err(draw_err)?;
            }
        }
        for ((n, r), anchor) in extra_annotations(c, (x0, x1, y0, y1))
            .iter()
            .zip(&p.labels)
            .zip(&m.anchors)
        {
            let Some(r) = r else { continue };
            // A leader line to a label placed away from its anchor.
            if let Some((a, near)) = drawn_leader(anchor, r, st) {
                canvas
                    .draw(&PathElement::new(
                        vec![(a.0 as i32, a.1 as i32), (near.0 as i32, near.1 as i32)],
                        LEADER.stroke_width(grid),
                    ))
                    .map_err(draw_err)?;
            }
            canvas
                .draw(&Text::new(
                    fit_label(&n.text, tick, m.frame.width() - st.px(4.0)),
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
pub(super) fn fit_label(text: &str, size: f64, max_w: f64) -> String {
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
