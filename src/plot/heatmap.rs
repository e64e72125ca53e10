//! Heat maps: one cell per value of a regular grid, a perceptually ordered
//! colour scale and its bar.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{draw_err, register_font, DrawResult, FigureStyle, FAMILY};
use crate::error::{Error, Result};

/// A heat map: `z[i][j]` at `(x[i], y[j])` on a regular grid, one cell
/// per value (the edges halfway between neighbours), coloured on a
/// perceptually ordered blue–yellow scale with a colour bar.
#[derive(Debug, Clone)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Colour bar label with unit.
    pub z_label: String,
    /// x of each column, ascending.
    pub x: Vec<f64>,
    /// y of each row, ascending.
    pub y: Vec<f64>,
    /// `z[row][column]`; non-finite cells left blank.
    pub z: Vec<Vec<f64>>,
    /// Point series drawn over the map, each with its legend entry (a
    /// legend box in the upper left corner of the plot).
    pub overlays: Vec<(String, Vec<(f64, f64)>)>,
}

/// Round tick values covering `[lo, hi]`: steps of 1, 2 or 5 × 10ⁿ, about
/// five of them.
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 4.0;
    if raw.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return vec![lo];
    }
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Cell edges of sorted centres; a first edge below 0 of non-negative
/// centres is 0 (a stiffness or speed axis has no negative values).
fn edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        let h = c[0].abs().max(1.0) * 0.05;
        return vec![c[0] - h, c[0] + h];
    }
    let first = c[0] - 0.5 * (c[1] - c[0]);
    let mut e = vec![if c[0] >= 0.0 { first.max(0.0) } else { first }];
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

fn draw_heatmap<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    h: &HeatMap,
    st: &FigureStyle,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let fig = super::Figure::new(&h.title, vec![]);
    let areas = super::split(&root, &fig, st)?;
    let body = &areas[0];
    let (tick, label) = (st.font(st.tick_pt), st.font(st.label_pt));
    let finite_z = h.z.iter().flatten().filter(|v| v.is_finite());
    let (zlo, zhi) = finite_z.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(*v), b.max(*v))
    });
    let zspan = if zhi > zlo { zhi - zlo } else { 1.0 };
    let zticks = nice_ticks(zlo, zlo + zspan);
    let zfmt = |v: &f64| super::style::tick_label(*v, zspan, st.ticks);
    let zw = zticks
        .iter()
        .map(|v| super::text_size(&zfmt(v), tick).0)
        .fold(0.0, f64::max);
    // The colour bar's strip: gap, bar, tick, labels, gap, rotated label.
    let (gap, bar_w) = (st.px(5.0), st.px(5.0));
    let reserve = gap + bar_w + st.px(2.0) + zw + st.px(3.0) + label * 1.5 + st.px(2.0);
    let (bw, _) = body.dim_in_pixel();
    let (main, _) = body.split_horizontally((bw as f64 - reserve).max(bw as f64 * 0.5) as u32);
    let (ex, ey) = (edges(&h.x), edges(&h.y));
    let fmt = |v: &f64| super::style::tick_label(*v, 0.0, st.ticks);
    let widest = [ey[0], ey[ey.len() - 1]]
        .iter()
        .map(|v| super::text_size(&fmt(v), tick).0)
        .fold(0.0, f64::max);
    let axis = st.px(st.axis_pt).round().max(1.0) as u32;
    let mut chart = ChartBuilder::on(&main)
        .margin_top(st.px(4.0) as i32)
        .margin_right(st.px(2.0) as i32)
        // The rotated y label's glyphs reach about 0.125 em left of its
        // anchor: a fifth of its size keeps their ink 0.5 mm off the edge.
        .margin_left(st.px(1.0 + 0.2 * st.label_pt) as i32)
        .margin_bottom(st.px(1.0) as i32)
        .x_label_area_size((st.px(st.tick_pt) * 1.6 + st.px(st.label_pt) * 1.5) as i32)
        .y_label_area_size((widest + st.px(st.label_pt) * 1.25 + st.px(6.0)) as i32)
        .build_cartesian_2d(ex[0]..ex[ex.len() - 1], ey[0]..ey[ey.len() - 1])
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(5)
        .y_labels(5)
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .x_desc(&h.x_label)
        .y_desc(&h.y_label)
        .label_style((FAMILY, tick))
        .axis_desc_style((FAMILY, label))
        .axis_style(BLACK.stroke_width(axis))
        .set_all_tick_mark_size(st.px(2.5) as i32)
        .draw()
        .map_err(draw_err)?;
    let mut cells = Vec::new();
    for (i, row) in h.z.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            if v.is_finite() {
                let c = scale_colour((v - zlo) / zspan);
                cells.push(Rectangle::new(
                    [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                    c.filled(),
                ));
            }
        }
    }
    chart.draw_series(cells).map_err(draw_err)?;
    let r = st.px(1.4).max(2.0) as i32;
    for (c, (_, pts)) in h.overlays.iter().enumerate() {
        let colour = super::COLORS[c % super::COLORS.len()];
        chart
            .draw_series(pts.iter().map(|&(x, y)| {
                EmptyElement::at((x, y))
                    + Circle::new((0, 0), r + 1, WHITE.filled())
                    + Circle::new((0, 0), r, colour.filled())
            }))
            .map_err(draw_err)?;
    }
    if !h.overlays.is_empty() {
        let (px, py) = chart.plotting_area().get_pixel_range();
        let line = super::text_size("Xg", tick).1 * 1.3;
        let wide = h
            .overlays
            .iter()
            .map(|o| super::text_size(&o.0, tick).0)
            .fold(0.0, f64::max);
        let pad = st.px(1.5);
        let (w, hgt) = (
            pad * 3.0 + 2.0 * r as f64 + wide,
            pad * 2.0 + line * h.overlays.len() as f64,
        );
        // The place whose box covers the fewest overlay points: the four
        // corners first (upper left, upper right, lower left, lower right),
        // then the edges' middles and inner places (in the upper left it
        // hid the pinned-pinned peaks of a receptance map).
        let pts: Vec<(i32, i32)> = h
            .overlays
            .iter()
            .flat_map(|o| o.1.iter())
            .map(|&p| chart.backend_coord(&p))
            .collect();
        let m = st.px(2.0);
        let (xl, xr) = (px.start as f64 + m, px.end as f64 - m - w);
        let (yt, yb) = (py.start as f64 + m, py.end as f64 - m - hgt);
        let mut places = vec![(xl, yt), (xr, yt), (xl, yb), (xr, yb)];
        for fy in [0.0, 0.25, 0.5, 0.75, 1.0] {
            for fx in [0.0, 0.5, 1.0] {
                places.push((xl + fx * (xr - xl), yt + fy * (yb - yt)));
            }
        }
        let covered = |c: &(f64, f64)| {
            let g = r as f64 + 1.0;
            pts.iter()
                .filter(|p| {
                    let (x, y) = (p.0 as f64, p.1 as f64);
                    x >= c.0 - g && x <= c.0 + w + g && y >= c.1 - g && y <= c.1 + hgt + g
                })
                .count()
        };
        let (x0, y0) = places
            .iter()
            .copied()
            .min_by_key(covered)
            .unwrap_or(places[0]);
        root.draw(&Rectangle::new(
            [(x0 as i32, y0 as i32), ((x0 + w) as i32, (y0 + hgt) as i32)],
            WHITE.filled(),
        ))
        .map_err(draw_err)?;
        root.draw(&Rectangle::new(
            [(x0 as i32, y0 as i32), ((x0 + w) as i32, (y0 + hgt) as i32)],
            BLACK.stroke_width(1),
        ))
        .map_err(draw_err)?;
        for (c, (name, _)) in h.overlays.iter().enumerate() {
            let colour = super::COLORS[c % super::COLORS.len()];
            let yc = y0 + pad + line * (c as f64 + 0.5);
            root.draw(&Circle::new(
                ((x0 + pad + r as f64) as i32, yc as i32),
                r,
                colour.filled(),
            ))
            .map_err(draw_err)?;
            root.draw(&Text::new(
                name.clone(),
                ((x0 + 2.0 * pad + 2.0 * r as f64) as i32, yc as i32),
                (FAMILY, tick)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(draw_err)?;
        }
    }
    let (fx0, fx1, fy0, fy1) = (ex[0], ex[ex.len() - 1], ey[0], ey[ey.len() - 1]);
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(fx0, fy0), (fx1, fy0), (fx1, fy1), (fx0, fy1), (fx0, fy0)],
            super::FRAME.stroke_width(axis),
        )))
        .map_err(draw_err)?;
    // The colour bar, drawn in device units beside the frame.
    let (px, py) = chart.plotting_area().get_pixel_range();
    let (bx0, bx1) = (px.end as f64 + gap, px.end as f64 + gap + bar_w);
    let (by0, by1) = (py.start as f64, py.end as f64);
    let steps = 100;
    for k in 0..steps {
        let (a, b) = (
            by1 - (by1 - by0) * k as f64 / steps as f64,
            by1 - (by1 - by0) * (k + 1) as f64 / steps as f64,
        );
        root.draw(&Rectangle::new(
            [
                (bx0 as i32, b.floor() as i32),
                (bx1 as i32, a.ceil() as i32),
            ],
            scale_colour((k as f64 + 0.5) / steps as f64).filled(),
        ))
        .map_err(draw_err)?;
    }
    root.draw(&PathElement::new(
        vec![
            (bx0 as i32, by0 as i32),
            (bx1 as i32, by0 as i32),
            (bx1 as i32, by1 as i32),
            (bx0 as i32, by1 as i32),
            (bx0 as i32, by0 as i32),
        ],
        BLACK.stroke_width(axis),
    ))
    .map_err(draw_err)?;
    for v in &zticks {
        let y = by1 - (by1 - by0) * (v - zlo) / zspan;
        root.draw(&PathElement::new(
            vec![
                (bx1 as i32, y as i32),
                ((bx1 + st.px(2.0)) as i32, y as i32),
            ],
            BLACK.stroke_width(axis),
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(
            zfmt(v),
            ((bx1 + st.px(3.0)) as i32, y as i32),
            (FAMILY, tick)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(draw_err)?;
    }
    root.draw(&Text::new(
        h.z_label.clone(),
        // Rotated, the glyphs' ascenders start about a third of an em
        // left of the anchor: the anchor lies that far right of the tick
        // labels' 2 pt gap (they touched the labels before).
        (
            (bx1 + st.px(3.0) + zw + st.px(2.0) + 0.35 * label) as i32,
            (0.5 * (by0 + by1)) as i32,
        ),
        (FAMILY, label)
            .into_font()
            .transform(FontTransform::Rotate270)
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// Render a heat map to `<stem>.png` and `<stem>.svg` in `dir`, in its
/// figure style.
pub fn render_heatmap(h: &HeatMap, stem: &str, dir: &mut dyn super::FigureFiles) -> Result<()> {
    register_font();
    let st = dir.figure_style();
    let png_name = format!("{stem}.png");
    let bytes = super::png_bytes(st.canvas(), |root| draw_heatmap(root, h, &st))
        .map_err(|e| Error::write(&dir.shown(&png_name), e))?;
    dir.write(&png_name, &bytes)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, st.canvas()).into_drawing_area();
        let name = format!("{stem}.svg");
        draw_heatmap(root, h, &st).map_err(|e| Error::write(&dir.shown(&name), e))?;
    }
    dir.write(
        &format!("{stem}.svg"),
        super::physical_svg(&svg, &st).as_bytes(),
    )
}
