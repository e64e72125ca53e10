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

/// Keep at most `max` points, preserving each bucket's min and max (so peaks
/// survive decimation).
pub fn decimate(x: &[f64], y: &[f64], max: usize) -> (Vec<f64>, Vec<f64>) {
    if x.len() <= max || max < 4 {
        return (x.to_vec(), y.to_vec());
    }
    let buckets = max / 2;
    let size = x.len().div_ceil(buckets);
    let (mut xo, mut yo) = (Vec::with_capacity(max), Vec::with_capacity(max));
    for c in (0..x.len()).step_by(size) {
        let e = (c + size).min(x.len());
        let (mut imin, mut imax) = (c, c);
        for i in c..e {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        for i in if imin <= imax {
            [imin, imax]
        } else {
            [imax, imin]
        } {
            xo.push(x[i]);
            yo.push(y[i]);
        }
    }
    (xo, yo)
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
        .caption(&chart.title, ("sans-serif", 26))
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
                    ctx.draw_series(LineSeries::new(pts, color.stroke_width(2)))
                        .map_err(draw_err)?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
                        });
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
        let (x, y) = decimate(&s.x, &s.y, 3000);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes() {
        let x: Vec<f64> = (0..10000).map(|i| i as f64).collect();
        let mut y = vec![0.0; 10000];
        y[4321] = 5.0;
        y[777] = -3.0;
        let (_, yd) = decimate(&x, &y, 200);
        assert!(yd.len() <= 202);
        assert_eq!(yd.iter().cloned().fold(f64::MIN, f64::max), 5.0);
        assert_eq!(yd.iter().cloned().fold(f64::MAX, f64::min), -3.0);
    }
}
