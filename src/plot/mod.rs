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
mod panel;
pub mod style;

pub use geometry::{clipped_segments, decimate};
pub use heatmap::{render_heatmap, HeatMap};
pub use style::{FigureStyle, Preset, TickFormat};

use panel::{draw_panel, drawn_leader, extra_annotations, fit_label, legend, Measured, Plan};

/// A drawing failure, as text (plotters' errors are generic over the backend).
type DrawResult<T = ()> = std::result::Result<T, String>;

/// A drawing error in words ("Drawing backend error: No space left on
/// device (os error 28)"): the debug form printed
/// `BackendError(DrawingError(Os { code: 28, ... }))`.
fn draw_err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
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
    /// Legend entry.
    pub label: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values.
    pub y: Vec<f64>,
    /// How it is drawn.
    pub mark: Mark,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mark {
    /// A line through the points.
    #[default]
    Line,
    /// Markers only (a scatter).
    Points,
    /// A line with a marker at each point (a sweep's grid points).
    LineAndMarkers,
}

impl Mark {
    /// Whether a line is drawn.
    pub fn line(self) -> bool {
        self != Mark::Points
    }
    /// Whether markers are drawn.
    pub fn markers(self) -> bool {
        self != Mark::Line
    }
}

/// A chart (one panel): title, axis labels (with units), curves, and what
/// is drawn behind and on top of them.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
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
    /// y-axis limits; from the data when `None`.
    pub y_range: Option<(f64, f64)>,
    /// The lowest the data's y range may start (with `y_range` unset): a
    /// PSD's noise floor left out, the top still found from the data.
    pub y_floor: Option<f64>,
}

impl Chart {
    /// An empty chart with a title and axis labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
        }
    }
    fn push_series(mut self, label: &str, x: &[f64], y: &[f64], mark: Mark) -> Self {
        self.series.push(Series {
            label: label.into(),
            x: x.to_vec(),
            y: y.to_vec(),
            mark,
        });
        self
    }
    /// Adds a line.
    pub fn with(self, label: &str, x: &[f64], y: &[f64]) -> Self {
        self.push_series(label, x, y, Mark::Line)
    }
    /// A line with a marker at each of its points.
    pub fn with_markers(self, label: &str, x: &[f64], y: &[f64]) -> Self {
        self.push_series(label, x, y, Mark::LineAndMarkers)
    }
    /// Adds points without a line.
    pub fn with_points(self, label: &str, x: &[f64], y: &[f64]) -> Self {
        self.push_series(label, x, y, Mark::Points)
    }
    /// Sets logarithmic axes.
    pub fn log(mut self, x: bool, y: bool) -> Self {
        self.log_x = x;
        self.log_y = y;
        self
    }
    /// Adds text at data coordinates.
    pub fn annotate(mut self, x: f64, y: f64, text: &str) -> Self {
        self.annotations.push((x, y, text.trim().into()));
        self
    }
    /// Adds a shaded x interval with a label.
    pub fn band(mut self, from: f64, to: f64, label: &str) -> Self {
        self.bands.push((from.min(to), from.max(to), label.into()));
        self
    }
    /// Adds a shaded y interval with a label.
    pub fn y_band(mut self, from: f64, to: f64, label: &str) -> Self {
        self.y_bands
            .push((from.min(to), from.max(to), label.into()));
        self
    }
    /// Adds a dashed horizontal line with a label.
    pub fn hline(mut self, y: f64, label: &str) -> Self {
        self.hlines.push((y, label.into()));
        self
    }
    /// Sets the x-axis limits.
    pub fn x_range(mut self, from: f64, to: f64) -> Self {
        self.x_range = Some((from, to));
        self
    }
    /// Sets the y-axis limits.
    pub fn y_range(mut self, from: f64, to: f64) -> Self {
        self.y_range = Some((from, to));
        self
    }
    /// Sets the lowest value the y axis may start at.
    pub fn y_floor(mut self, floor: f64) -> Self {
        self.y_floor = Some(floor);
        self
    }
}

/// Panels stacked over a shared x axis, under one title. Each panel's own
/// title is ignored; the x label is drawn under the last panel.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Figure title.
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Chart>,
}

impl Figure {
    /// A figure of panels.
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

/// Whether panel `k` of `fig` draws its x label: the last panel does, and
/// so does any panel whose x axis is not the next one's (the sleeper-load
/// figure's positions above a histogram of force ranges); stacked panels
/// over one axis share the bottom label.
fn shows_x_label(fig: &Figure, k: usize) -> bool {
    match fig.panels.get(k + 1) {
        None => true,
        Some(next) => next.x_label != fig.panels[k].x_label,
    }
}

/// Split the canvas: the title's lines on top, then the panels (each that
/// draws its x label, [`shows_x_label`], taller by it).
fn split<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    st: &FigureStyle,
) -> DrawResult<Vec<DrawingArea<DB, Shift>>>
where
    DB::ErrorType: 'static,
{
    let (w, h) = root.dim_in_pixel();
    let body = if st.titles && !fig.title.is_empty() {
        let (lines, size) = title_lines(&fig.title, w as f64 - st.px(8.0), st);
        let lh = 1.2 * size / 1.24;
        // The glyphs reach about 0.15 em above the text's top anchor: 3 pt
        // is enough up to 10 pt titles, larger ones (the slide preset's 20
        // pt) need 0.3 em.
        let top = st.px(3.0f64.max(0.3 * st.title_pt));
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
        root.split_vertically(used.min(h / 3)).1
    } else {
        // No title above the top panel: room for half its top tick label
        // (which is centred on the frame's top edge) plus a margin, so that
        // no ink reaches the canvas's edge (`--no-titles` drew "150" of
        // an impact chart 0.3 mm from the top).
        root.split_vertically((0.5 * st.px(st.tick_pt)) as u32).1
    };
    let n = fig.panels.len().max(1);
    let (_, bh) = body.dim_in_pixel();
    let extra = st.px(st.label_pt) * 1.5;
    let labelled = (0..n).filter(|&k| shows_x_label(fig, k)).count().max(1);
    let unit = (bh as f64 - labelled as f64 * extra) / n as f64;
    let mut areas = Vec::new();
    let mut rest = body;
    for k in 0..n {
        if k + 1 == n {
            areas.push(rest.clone());
        } else {
            // The same pixels as before for panels sharing the bottom
            // label (`unit` truncated); a labelled one gains `extra`.
            let height = if shows_x_label(fig, k) {
                (unit + extra) as u32
            } else {
                unit as u32
            };
            let (a, b) = rest.split_vertically(height);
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
    for attempt in 0..5 {
        let mut scratch = String::new();
        let measured: Vec<Measured> = {
            let root = SVGBackend::with_string(&mut scratch, size).into_drawing_area();
            let areas = split(&root, fig, st)?;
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
                    draw_panel(&root, a, c, st, Some(&probe), shows_x_label(fig, k), true)
                })
                .collect::<DrawResult<_>>()?
        };
        let y_area = measured.iter().map(|m| m.y_area).fold(0.0, f64::max);
        let mut area_changed = false;
        for p in plans.iter_mut() {
            if (p.y_area - y_area).abs() > 0.5 {
                p.y_area = y_area;
                area_changed = true;
            }
        }
        let mut again = area_changed;
        for ((c, m), p) in fig.panels.iter().zip(&measured).zip(plans.iter_mut()) {
            let pad = st.px(3.0);
            let mut taken = Vec::new();
            let mut lines = Vec::new();
            p.legend = None;
            if let Some(l) = legend(c, st) {
                let (r, hidden) = layout::place_legend(&m.frame, l.size, pad, &m.points, &[]);
                // Headroom only once the frame's width is settled: a
                // legend that fits beside the data in the final frame
                // needs none.
                if hidden > 0 && !area_changed && attempt < 4 && c.y_range.is_none() {
                    // No free corner: make room above the data for it.
                    p.headroom += 1.15 * (l.size.1 + pad) / m.frame.height().max(1.0);
                    again = true;
                }
                p.legend = Some(r);
                taken.push(r);
            }
            let size = st.font(st.tick_pt);
            p.labels = extra_annotations(c, (0.0, 0.0, 0.0, 0.0))
                .iter()
                .zip(&m.anchors)
                .map(|(n, a)| {
                    let text = &fit_label(&n.text, size, m.frame.width() - st.px(4.0));
                    // Labels keep clear of the frame line, as of each other.
                    let r = layout::place_label(
                        *a,
                        text_size(text, size),
                        st.px(2.0),
                        &m.frame.grown(-st.px(2.0)),
                        &taken,
                        &m.markers,
                        &lines,
                        &m.points,
                    );
                    // No place clear of the legend, the other labels and
                    // the markers: the label is left out (fewer labels rather than
                    // text over text; the numbers are in the tables).
                    if taken.iter().chain(&m.markers).any(|t| t.overlaps(&r)) {
                        return None;
                    }
                    taken.push(r);
                    lines.extend(drawn_leader(a, &r, st));
                    Some(r)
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
    for (k, ((c, a), p)) in fig.panels.iter().zip(&areas).zip(plans).enumerate() {
        draw_panel(&root, a, c, st, Some(p), shows_x_label(fig, k), vector)?;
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

/// Where figures go: files, and the style they are drawn in. The style is
/// the report's, not the output directory's (which only stores and
/// publishes files): [`Styled`] pairs the two.
pub trait FigureFiles: Files {
    /// How the figures written here are drawn.
    fn figure_style(&self) -> FigureStyle;
}

/// Files with a figure style: what the report writers and [`render`] take.
#[derive(Debug)]
pub struct Styled<F> {
    /// Where the files go (an [`OutputDir`](crate::output::OutputDir), one
    /// of its [`SubDir`](crate::output::SubDir)s, or a test's sink).
    pub files: F,
    /// How the figures are drawn.
    pub style: FigureStyle,
}

impl<F: Files> Styled<F> {
    /// `files` with figures drawn in `style`.
    pub fn new(files: F, style: FigureStyle) -> Self {
        Styled { files, style }
    }
}

impl Styled<crate::output::OutputDir> {
    /// The files below `prefix`, in the same style.
    pub fn subdir(&mut self, prefix: &str) -> Styled<crate::output::SubDir<'_>> {
        Styled::new(self.files.subdir(prefix), self.style)
    }
}

/// The files' own methods (an [`OutputDir`](crate::output::OutputDir)'s
/// `file_count`, `figure_defects`, `publish` …) through the pair.
impl<F> std::ops::Deref for Styled<F> {
    type Target = F;
    fn deref(&self) -> &F {
        &self.files
    }
}

impl<F> std::ops::DerefMut for Styled<F> {
    fn deref_mut(&mut self) -> &mut F {
        &mut self.files
    }
}

impl<F: Files> Files for Styled<F> {
    fn path_for(&mut self, rel: &str) -> Result<std::path::PathBuf> {
        self.files.path_for(rel)
    }
    fn shown(&self, rel: &str) -> std::path::PathBuf {
        self.files.shown(rel)
    }
    fn figure_defect(&mut self, rel: &str, defect: String) {
        self.files.figure_defect(rel, defect)
    }
}

impl<F: Files> FigureFiles for Styled<F> {
    fn figure_style(&self) -> FigureStyle {
        self.style
    }
}

/// A drawing rasterised in memory and encoded as PNG, so that the file is
/// written through [`Files::write`] (every error reported, the size checked).
/// Plotters' own file target saved through a `BufWriter` whose final flush
/// on drop dropped its error: a full disk published a truncated PNG. The
/// encoder is the one that target used (image's `PngEncoder`, default
/// settings), so the bytes are the same.
pub(crate) fn png_bytes(
    (w, h): (u32, u32),
    draw: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult<()>,
) -> std::result::Result<Vec<u8>, String> {
    use image::ImageEncoder as _;
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw(root).map_err(|e| e.to_string())?;
    }
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| e.to_string())?;
    Ok(out)
}

/// The figure as PNG bytes path and SVG text, written as `<stem>.png` and
/// `<stem>.svg` in `dir` with `dir`'s figure style.
pub fn render_figure(fig: &Figure, stem: &str, dir: &mut dyn FigureFiles) -> Result<()> {
    register_font();
    let st = dir.figure_style().for_panels(fig.panels.len());
    let mut f = fig.clone();
    for c in f.panels.iter_mut() {
        let log_x = c.log_x;
        for s in c.series.iter_mut().filter(|s| s.mark == Mark::Line) {
            let (x, y) = decimate(&s.x, &s.y, 3000, log_x);
            s.x = x;
            s.y = y;
        }
    }
    let png_name = format!("{stem}.png");
    let plans = plan(&f, &st).map_err(|e| Error::write(&dir.shown(&png_name), e))?;
    let bytes = png_bytes(st.canvas(), |root| {
        draw_figure(root, &f, &st, &plans, false)
    })
    .map_err(|e| Error::write(&dir.shown(&png_name), e))?;
    dir.write(&png_name, &bytes)?;
    let png = dir.path_for(&png_name)?;
    let svg_name = format!("{stem}.svg");
    let svg =
        render_svg_with(&f, &st, &plans).map_err(|e| Error::write(&dir.shown(&svg_name), e))?;
    dir.write(&svg_name, svg.as_bytes())?;
    // The figure check on every figure written: the drawing's geometry from
    // the SVG, the ink at the edges from the PNG as written (read back).
    for d in check::check_svg(&svg) {
        dir.figure_defect(&svg_name, d.0);
    }
    for d in check::check_png_edges(&png, st.canvas(), st.dpi)? {
        dir.figure_defect(&png_name, d.0);
    }
    Ok(())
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
pub fn render(chart: &Chart, stem: &str, dir: &mut dyn FigureFiles) -> Result<()> {
    render_figure(&Figure::new(&chart.title, vec![chart.clone()]), stem, dir)
}
