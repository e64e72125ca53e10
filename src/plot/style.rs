//! Figure styles in physical units: the size on the page (mm), type sizes
//! and line widths (pt, 1 pt = 1/72 in), the PNG resolution (dpi).
//!
//! Presets for the usual destinations. Single and double column follow
//! the common journal rules (Elsevier, Springer, ASCE: 85–90 mm and
//! 170–180 mm wide, 7–9 pt text after scaling, lines at least 0.5 pt).
//! Slide is a 16:9 frame read from a distance. A figure is drawn at its final size: the
//! PNG at `dpi` (600 for print), the SVG on the same grid with its `width`
//! and `height` in mm, so coordinates are in steps of 1/`dpi` inch (0.042
//! mm at 600 dpi, a sixth of a 96-dpi pixel).

use serde::{Deserialize, Serialize};

/// Where a figure goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// One journal column: 85 × 62 mm, 7 pt ticks, 8 pt labels, 0.85 pt lines, 600 dpi.
    #[default]
    Single,
    /// The full text width: 175 × 95 mm, 8/9 pt, 1 pt lines, 600 dpi.
    Double,
    /// A 16:9 slide: 254 × 143 mm, 16/18 pt, 2 pt lines, 200 dpi.
    Slide,
}

/// How tick labels outside 10⁻³…10⁵ are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TickFormat {
    /// `2.5×10⁻⁸`, and `10⁻⁸` for a power of ten.
    #[default]
    Power,
    /// The exponent a multiple of three: `25×10⁻⁹`.
    Engineering,
}

/// A resolved figure style.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FigureStyle {
    /// The preset it started from.
    pub preset: Preset,
    /// Size of the whole figure on the page (mm).
    pub width_mm: f64,
    /// Height of the whole figure (mm).
    pub height_mm: f64,
    /// Tick labels and annotations (pt).
    pub tick_pt: f64,
    /// Axis labels and the legend (pt).
    pub label_pt: f64,
    /// The title (pt).
    pub title_pt: f64,
    /// Data lines (pt).
    pub line_pt: f64,
    /// The frame and the axes (pt).
    pub axis_pt: f64,
    /// PNG resolution (dots per inch).
    pub dpi: f64,
    /// Draw the title (captions usually go in the paper instead).
    pub titles: bool,
    /// Tick label format.
    pub ticks: TickFormat,
}

impl Default for FigureStyle {
    fn default() -> Self {
        FigureStyle::preset(Preset::Single)
    }
}

impl FigureStyle {
    /// The style of a preset.
    pub fn preset(p: Preset) -> Self {
        let (w, h, tick, label, title, line, dpi) = match p {
            Preset::Single => (85.0, 62.0, 7.0, 8.0, 8.5, 0.85, 600.0),
            Preset::Double => (175.0, 95.0, 8.0, 9.0, 9.5, 1.0, 600.0),
            Preset::Slide => (254.0, 143.0, 16.0, 18.0, 20.0, 2.0, 200.0),
        };
        FigureStyle {
            preset: p,
            width_mm: w,
            height_mm: h,
            tick_pt: tick,
            label_pt: label,
            title_pt: title,
            line_pt: line,
            axis_pt: 0.6 * line,
            dpi,
            titles: true,
            ticks: TickFormat::Power,
        }
    }

    /// Device units (PNG pixels, SVG user units) per point.
    pub fn px_per_pt(&self) -> f64 {
        self.dpi / 72.0
    }

    /// `pt` in device units.
    pub fn px(&self, pt: f64) -> f64 {
        pt * self.px_per_pt()
    }

    /// The canvas (device units).
    pub fn canvas(&self) -> (u32, u32) {
        let px = |mm: f64| (mm / 25.4 * self.dpi).round() as u32;
        (px(self.width_mm), px(self.height_mm))
    }

    /// The size plotters is given for a font of `pt` points: its SVG text
    /// carries `font-size = size/1.24`, so `size = 1.24 em`.
    pub fn font(&self, pt: f64) -> f64 {
        1.24 * self.px(pt)
    }

    /// Memory of rendering its largest figure (bytes): a two-panel canvas
    /// as an RGB bitmap, twice (the bitmap and the PNG encoder's copy).
    pub fn render_bytes(&self) -> f64 {
        let (w, h) = self.for_panels(2).canvas();
        2.0 * 3.0 * w as f64 * h as f64
    }

    /// This style with `height_mm` scaled for `panels` stacked panels
    /// (each 60 % of a single panel's height beyond the first).
    pub fn for_panels(&self, panels: usize) -> Self {
        let mut s = *self;
        if panels > 1 {
            s.height_mm *= 1.0 + 0.6 * (panels - 1) as f64;
        }
        s
    }
}

impl std::str::FromStr for Preset {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "single" => Ok(Preset::Single),
            "double" => Ok(Preset::Double),
            "slide" => Ok(Preset::Slide),
            _ => Err(format!(
                "'{s}' is not a figure preset (single, double, slide)"
            )),
        }
    }
}

impl std::str::FromStr for TickFormat {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "power" => Ok(TickFormat::Power),
            "engineering" => Ok(TickFormat::Engineering),
            _ => Err(format!("'{s}' is not a tick format (power, engineering)")),
        }
    }
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

fn superscript(n: i32) -> String {
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        s.push(SUPERSCRIPT[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// `v` with at most `digits` significant digits, trailing zeros dropped,
/// and a typographic minus.
fn plain(v: f64, digits: usize) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    let mut s = format!("{:.*}", decimals, v);
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s == "-0" {
        s = "0".into();
    }
    s.replace('-', "\u{2212}")
}

/// A tick label. Values within 10⁻³…10⁵ (or zero, or below 10⁻⁹ of the
/// axis span) are written plainly with at most 6 significant digits; others as
/// `m×10ⁿ` (`10ⁿ` when `m` = 1). `n` is free for [`TickFormat::Power`] and a
/// multiple of 3 for [`TickFormat::Engineering`].
pub fn tick_label(v: f64, span: f64, format: TickFormat) -> String {
    let a = v.abs();
    if a <= 1e-9 * span.abs() || a == 0.0 {
        return "0".into();
    }
    if (1e-3..1e5).contains(&a) {
        return plain(v, 6);
    }
    let mut n = a.log10().floor() as i32;
    // Round first so that 9.9999e-9 reads 10⁻⁸.
    if (a / 10f64.powi(n) * 1e6).round() / 1e6 >= 10.0 {
        n += 1;
    }
    if format == TickFormat::Engineering {
        n = n.div_euclid(3) * 3;
    }
    let m = v / 10f64.powi(n);
    let ms = plain(m, 4);
    if format == TickFormat::Power && (ms == "1" || ms == "\u{2212}1") {
        let sign = if m < 0.0 { "\u{2212}" } else { "" };
        return format!("{sign}10{}", superscript(n));
    }
    format!("{ms}×10{}", superscript(n))
}

/// Ticks of a log axis over `[lo, hi]` (`0 < lo < hi`): the finest of
/// 1…9 × 10ⁿ (under one decade), 1, 2, 5 × 10ⁿ (under three decades) and
/// the decades that gives at most `max` ticks; decades thinned to every
/// k-th beyond that. Written here because plotters' log axis puts one or
/// no labelled tick on a range of less than two decades (a step time of
/// 4–40 µs read "10" alone).
pub fn log_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let (n0, n1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let decades = hi.log10() - lo.log10();
    let inside = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    let with = |mantissas: &[f64]| -> Vec<f64> {
        (n0..=n1)
            .flat_map(|n| mantissas.iter().map(move |m| m * 10f64.powi(n)))
            .filter(inside)
            .collect()
    };
    let max = max.max(2);
    let mut sets: Vec<&[f64]> = Vec::new();
    if decades < 1.0 {
        sets.push(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0]);
    }
    if decades < 3.0 {
        sets.push(&[1.0, 2.0, 5.0]);
    }
    for m in sets {
        let t = with(m);
        if t.len() <= max {
            return t;
        }
    }
    let t = with(&[1.0]);
    let k = t.len().div_ceil(max);
    t.into_iter().step_by(k.max(1)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axis_ticks() {
        let close = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x / y - 1.0).abs() < 1e-12)
        };
        let t = log_ticks(4.0, 40.0, 5);
        assert!(close(&t, &[5.0, 10.0, 20.0]), "{t:?}");
        let t = log_ticks(300.0, 5000.0, 5);
        assert!(close(&t, &[500.0, 1000.0, 2000.0, 5000.0]), "{t:?}");
        let t = log_ticks(1.0, 1e8, 5);
        assert!(close(&t, &[1.0, 1e2, 1e4, 1e6, 1e8]), "{t:?}");
        let t = log_ticks(1.2, 3.5, 5);
        assert!(close(&t, &[2.0, 3.0]), "{t:?}");
        assert!(log_ticks(0.0, 1.0, 5).is_empty());
    }

    #[test]
    fn tick_labels() {
        let p = TickFormat::Power;
        assert_eq!(tick_label(1e-8, 1.0, p), "10⁻⁸");
        assert_eq!(tick_label(2.5e-8, 1e-7, p), "2.5×10⁻⁸");
        assert_eq!(tick_label(-3e-6, 1e-5, p), "\u{2212}3×10⁻⁶");
        assert_eq!(tick_label(9.99999999e-9, 1e-7, p), "10⁻⁸");
        assert_eq!(tick_label(2e6, 1e7, p), "2×10⁶");
        assert_eq!(tick_label(0.25, 1.0, p), "0.25");
        assert_eq!(tick_label(-1.5, 1.0, p), "\u{2212}1.5");
        assert_eq!(tick_label(1e-17, 1.0, p), "0");
        assert_eq!(tick_label(120000.0, 1e5, p), "1.2×10⁵");
        let e = TickFormat::Engineering;
        assert_eq!(tick_label(2.5e-8, 1e-7, e), "25×10⁻⁹");
        assert_eq!(tick_label(1e-8, 1e-7, e), "10×10⁻⁹");
        assert_eq!(tick_label(4.7e6, 1e7, e), "4.7×10⁶");
    }

    /// 85 mm at 600 dpi is 2008 device units; 8 pt is 66.7 of them.
    #[test]
    fn physical_units() {
        let s = FigureStyle::preset(Preset::Single);
        assert_eq!(s.canvas().0, 2008);
        assert!((s.px(8.0) - 66.667).abs() < 1e-3);
        for p in [Preset::Single, Preset::Double] {
            let s = FigureStyle::preset(p);
            assert!((7.0..=9.0).contains(&s.tick_pt) && (7.0..=9.0).contains(&s.label_pt));
            assert!((0.75..=1.0).contains(&s.line_pt));
            assert_eq!(s.dpi, 600.0);
        }
    }
}
