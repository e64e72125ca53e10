//! A figure check that needs no human: read an SVG written by
//! [`super::render_figure`] back and report what is drawn outside its
//! frame, data hidden under a legend, text boxes that overlap, leave the
//! canvas or touch its edge, titles of three lines or more, markers on a
//! frame's border line, and leader lines through a text or a legend.
//!
//! What is what, from the drawing's conventions: a frame is a closed
//! polyline in [`super::FRAME`]; data are lines and circles in one of
//! [`super::COLORS`]; a legend is a white box (opacity 0.9) drawn after
//! the data, and what lies inside it after it is its content. Text boxes
//! come from the font metrics of the embedded font (the same face the
//! figure names first), the anchor and `dy`, and the rotation.

use super::layout::Rect;

/// One finding, in words, with where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Defect(pub String);

impl std::fmt::Display for Defect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn hex(c: &plotters::style::RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

fn points(s: &str) -> Vec<(f64, f64)> {
    s.split_whitespace()
        .filter_map(|p| {
            let (a, b) = p.split_once(',')?;
            Some((a.parse().ok()?, b.parse().ok()?))
        })
        .collect()
}

fn num(n: &roxmltree::Node, a: &str) -> f64 {
    n.attribute(a)
        .and_then(|v| v.trim_end_matches("mm").parse().ok())
        .unwrap_or(0.0)
}

/// The box of a `<text>` element (device units).
fn text_box(n: &roxmltree::Node) -> Option<(Rect, String)> {
    let text: String = n.text()?.trim().to_string();
    if text.trim().is_empty() {
        return None;
    }
    let (x, y, em) = (num(n, "x"), num(n, "y"), num(n, "font-size"));
    let (w, h) = super::text_size(&text, 1.24 * em);
    let x0 = match n.attribute("text-anchor") {
        Some("end") => x - w,
        Some("middle") => x - 0.5 * w,
        _ => x,
    };
    let y0 = match n.attribute("dy") {
        Some("0.76em") => y,
        Some("0.5ex") => y - 0.5 * h,
        _ => y - h,
    };
    // Glyph boxes include side bearings and line gap: trim 6 % of the em.
    let t = 0.06 * em;
    let mut r = Rect {
        x0: x0 + t,
        y0: y0 + t,
        x1: x0 + w - t,
        y1: y0 + h - t,
    };
    if let Some(tr) = n.attribute("transform") {
        if tr.starts_with("rotate(90") || tr.starts_with("rotate(270") {
            // A quarter turn about (x, y).
            let (dx0, dx1, dy0, dy1) = (r.x0 - x, r.x1 - x, r.y0 - y, r.y1 - y);
            let (a, b) = if tr.starts_with("rotate(270") {
                ((dy0, -dx1), (dy1, -dx0))
            } else {
                ((-dy1, dx0), (-dy0, dx1))
            };
            r = Rect {
                x0: x + a.0,
                y0: y + a.1,
                x1: x + b.0,
                y1: y + b.1,
            };
        }
    }
    Some((r, text))
}

/// A drawn data element: its document index, what it is, its points and
/// the tolerance (half its width, its radius).
struct Drawn {
    index: usize,
    what: String,
    points: Vec<(f64, f64)>,
    tol: f64,
}

/// How close (mm) a text may come to the canvas's edge: a print's trim
/// or a slide's border takes what touches it (the y labels had ink in the
/// PNG's first pixel column).
pub const EDGE_MARGIN_MM: f64 = 0.3;

/// Title lines (texts above the top frame, centred) from which a title is
/// too long: a third line, often a lone word, means a shorter title.
pub const MAX_TITLE_LINES: usize = 2;

/// The SVG's `width` in mm, where it is given in mm.
fn width_mm(root: &roxmltree::Node) -> Option<f64> {
    root.attribute("width")?
        .strip_suffix("mm")?
        .parse::<f64>()
        .ok()
        .filter(|w| *w > 0.0)
}

/// Check an SVG written by this module; empty when clean.
pub fn check_svg(svg: &str) -> Vec<Defect> {
    let doc = match roxmltree::Document::parse(svg) {
        Ok(d) => d,
        Err(e) => return vec![Defect(format!("not a well-formed SVG: {e}"))],
    };
    let root = doc.root_element();
    let view: Vec<f64> = root
        .attribute("viewBox")
        .unwrap_or("")
        .split_whitespace()
        .filter_map(|v| v.parse().ok())
        .collect();
    let canvas = if view.len() == 4 {
        Rect::new(view[0], view[1], view[2], view[3])
    } else {
        Rect::new(0.0, 0.0, num(&root, "width"), num(&root, "height"))
    };
    // Device units per mm: the viewBox over the width in mm.
    let per_mm = width_mm(&root).map_or(600.0 / 25.4, |w| canvas.width() / w);
    let frame_colour = hex(&super::FRAME);
    let palette: Vec<String> = super::COLORS.iter().map(hex).collect();
    let mut frames: Vec<Rect> = Vec::new();
    // Each frame's border: the band its stroke covers.
    let mut borders: Vec<(Rect, f64)> = Vec::new();
    let mut legends: Vec<(usize, Rect)> = Vec::new();
    let mut data: Vec<Drawn> = Vec::new();
    let mut texts: Vec<(Rect, String)> = Vec::new();
    let mut centred: Vec<(Rect, String)> = Vec::new();
    let mut leaders: Vec<((f64, f64), (f64, f64))> = Vec::new();
    let leader_colour = hex(&super::panel::LEADER);
    let mut out = Vec::new();
    for (k, n) in root.descendants().filter(|n| n.is_element()).enumerate() {
        let stroke = n.attribute("stroke").unwrap_or("none").to_uppercase();
        let fill = n.attribute("fill").unwrap_or("none").to_uppercase();
        let width = num(&n, "stroke-width");
        match n.tag_name().name() {
            "polyline" | "line" => {
                let p = if n.tag_name().name() == "line" {
                    vec![
                        (num(&n, "x1"), num(&n, "y1")),
                        (num(&n, "x2"), num(&n, "y2")),
                    ]
                } else {
                    points(n.attribute("points").unwrap_or(""))
                };
                if stroke == leader_colour {
                    leaders.extend(p.windows(2).map(|w| (w[0], w[1])));
                } else if stroke == frame_colour && p.len() >= 5 {
                    let (mut r, mut first) = (Rect::new(0.0, 0.0, 0.0, 0.0), true);
                    for q in &p {
                        if first {
                            r = Rect::new(q.0, q.1, 0.0, 0.0);
                            first = false;
                        }
                        r.x0 = r.x0.min(q.0);
                        r.x1 = r.x1.max(q.0);
                        r.y0 = r.y0.min(q.1);
                        r.y1 = r.y1.max(q.1);
                    }
                    frames.push(r);
                    borders.push((r, 0.5 * width.max(1.0)));
                } else if palette.contains(&stroke) {
                    data.push(Drawn {
                        index: k,
                        what: format!("a {stroke} line"),
                        points: p,
                        tol: 0.5 * width + 1.0,
                    });
                }
            }
            "circle" if palette.contains(&fill) || palette.contains(&stroke) => {
                let r = num(&n, "r");
                let c = (num(&n, "cx"), num(&n, "cy"));
                data.push(Drawn {
                    index: k,
                    what: format!("a {fill} marker"),
                    points: vec![c],
                    tol: r + 1.0,
                });
            }
            "rect" if fill == "#FFFFFF" && n.attribute("opacity") == Some("0.9") => {
                legends.push((
                    k,
                    Rect::new(
                        num(&n, "x"),
                        num(&n, "y"),
                        num(&n, "width"),
                        num(&n, "height"),
                    ),
                ));
            }
            "text" => {
                if let Some(t) = text_box(&n) {
                    if n.attribute("text-anchor") == Some("middle")
                        && n.attribute("transform").is_none()
                    {
                        centred.push((t.0, t.1.clone()));
                    }
                    texts.push(t);
                }
            }
            _ => {}
        }
    }
    if frames.is_empty() {
        out.push(Defect("no frame found".into()));
    }
    for Drawn {
        index: k,
        what,
        points: pts,
        tol,
    } in &data
    {
        // Legend content: inside a legend drawn before it.
        let in_legend = legends
            .iter()
            .any(|(i, r)| i < k && pts.iter().all(|p| r.grown(*tol).contains(*p)));
        if in_legend {
            continue;
        }
        if let Some(p) = pts
            .iter()
            .find(|p| !frames.iter().any(|f| f.grown(*tol).contains(**p)))
        {
            out.push(Defect(format!(
                "{what} reaches ({:.0}, {:.0}), outside every frame",
                p.0, p.1
            )));
        }
        // Under a legend drawn after it: sample the segments.
        for (i, r) in legends.iter().filter(|(i, _)| i > k) {
            let hit = pts.windows(2).any(|w| {
                (0..=16).any(|s| {
                    let t = s as f64 / 16.0;
                    let q = (
                        w[0].0 + t * (w[1].0 - w[0].0),
                        w[0].1 + t * (w[1].1 - w[0].1),
                    );
                    r.grown(-tol).contains(q)
                })
            }) || (pts.len() == 1 && r.contains(pts[0]));
            if hit {
                out.push(Defect(format!(
                    "{what} is hidden under the legend (element {i})"
                )));
                break;
            }
        }
    }
    // A leader line runs from its point to the edge of its own label: it
    // may end on a text box but not pass through one, nor a legend.
    for (a, b) in &leaders {
        if let Some((_, t)) = texts
            .iter()
            .find(|(r, _)| super::layout::segment_crosses(*a, *b, &r.grown(-1.0)))
        {
            out.push(Defect(format!(
                "a leader line from ({:.0}, {:.0}) crosses the text '{t}'",
                a.0, a.1
            )));
        }
        if legends
            .iter()
            .any(|(_, r)| super::layout::segment_crosses(*a, *b, r))
        {
            out.push(Defect(format!(
                "a leader line from ({:.0}, {:.0}) crosses a legend",
                a.0, a.1
            )));
        }
    }
    // A marker on a frame's border line (a peak drawn on the top line).
    for d in data
        .iter()
        .filter(|d| d.points.len() == 1 && d.what.ends_with("marker"))
    {
        let p = d.points[0];
        let r = d.tol - 1.0;
        if borders
            .iter()
            .any(|(f, half)| f.grown(r + half).contains(p) && !f.grown(-(r + half)).contains(p))
        {
            out.push(Defect(format!(
                "{} at ({:.0}, {:.0}) sits on a frame's border",
                d.what, p.0, p.1
            )));
        }
    }
    // The title: the centred texts above the topmost frame, by line.
    if let Some(top) = frames.iter().map(|f| f.y0).min_by(f64::total_cmp) {
        let mut lines: Vec<(f64, &str)> = centred
            .iter()
            .filter(|(r, _)| r.y1 <= top)
            .map(|(r, t)| (r.y0, t.as_str()))
            .collect();
        lines.sort_by(|a, b| a.0.total_cmp(&b.0));
        lines.dedup_by(|a, b| (a.0 - b.0).abs() < 1.0);
        if lines.len() > MAX_TITLE_LINES {
            let words: Vec<&str> = lines.iter().map(|l| l.1).collect();
            out.push(Defect(format!(
                "the title takes {} lines ('{}')",
                lines.len(),
                words.join(" / ")
            )));
        }
    }
    // An annotation over a data marker: a text inside a frame (not a
    // legend's) whose box holds a marker's centre hides the point it may
    // be naming (the box is estimated from the font size: its edge
    // touching a disc's rim is not yet ink over it).
    for (a, ta) in &texts {
        let inside = frames.iter().any(|f| f.holds(a, 0.0));
        let in_legend = legends.iter().any(|(_, r)| r.holds(a, 0.0));
        if !inside || in_legend {
            continue;
        }
        if let Some(d) = data.iter().find(|d| {
            d.points.len() == 1 && d.what.ends_with("marker") && a.grown(-1.0).contains(d.points[0])
        }) {
            out.push(Defect(format!(
                "text '{ta}' covers {} at ({:.0}, {:.0})",
                d.what, d.points[0].0, d.points[0].1
            )));
        }
    }
    let edge = EDGE_MARGIN_MM * per_mm;
    for (i, (a, ta)) in texts.iter().enumerate() {
        if !canvas.holds(a, 1.0) {
            out.push(Defect(format!("text '{ta}' leaves the canvas")));
        } else if !canvas.grown(-edge).holds(a, 0.0) {
            out.push(Defect(format!(
                "text '{ta}' touches the canvas's edge (within {EDGE_MARGIN_MM} mm)"
            )));
        }
        // A text on a frame's border line: neither clear outside the
        // stroke nor clear inside it.
        if borders
            .iter()
            .any(|(f, half)| a.overlaps(&f.grown(*half)) && !f.grown(-*half).holds(a, 0.0))
        {
            out.push(Defect(format!("text '{ta}' lies on a frame's border")));
        }
        for (b, tb) in &texts[i + 1..] {
            if a.overlaps(b) {
                out.push(Defect(format!("texts '{ta}' and '{tb}' overlap")));
            }
        }
    }
    out
}

/// Read the PNG at `path` back and check it: it decodes, has the canvas's
/// size `(w, h)` px, and carries no ink (a pixel with a channel below 160
/// of 255) within [`EDGE_MARGIN_MM`] of its edges at `dpi`. A file that
/// does not decode is an error (nothing truncated is published), the rest
/// are defects.
pub fn check_png_edges(
    path: &std::path::Path,
    size: (u32, u32),
    dpi: f64,
) -> crate::Result<Vec<Defect>> {
    let img = image::open(path)
        .map_err(|e| crate::Error::write(path, format!("the PNG written does not read back: {e}")))?
        .to_rgb8();
    if img.dimensions() != size {
        return Err(crate::Error::write(
            path,
            format!("the PNG written is {:?} px, not {size:?}", img.dimensions()),
        ));
    }
    let (w, h) = size;
    let m = ((EDGE_MARGIN_MM * dpi / 25.4).ceil() as u32).clamp(1, w.min(h) / 2);
    let ink = |x: u32, y: u32| img.get_pixel(x, y).0.iter().any(|c| *c < 160);
    let mut out = Vec::new();
    let mut edge = |name: &str, hit: Option<u32>| {
        if let Some(k) = hit {
            out.push(Defect(format!(
                "ink at the canvas's {name} edge ({k} px in, within {EDGE_MARGIN_MM} mm)"
            )));
        }
    };
    edge("left", (0..m).find(|&x| (0..h).any(|y| ink(x, y))));
    edge("right", (0..m).find(|&x| (0..h).any(|y| ink(w - 1 - x, y))));
    edge("top", (0..m).find(|&y| (0..w).any(|x| ink(x, y))));
    edge(
        "bottom",
        (0..m).find(|&y| (0..w).any(|x| ink(x, h - 1 - y))),
    );
    Ok(out)
}

/// The images a Markdown text shows (`![caption](file)`, relative to
/// `folder`; web addresses left alone) that are not there: a report that
/// links a figure it did not write.
pub fn missing_images(markdown: &str, folder: &std::path::Path) -> Vec<Defect> {
    markdown
        .split("![")
        .skip(1)
        .filter_map(|s| s.split_once("](")?.1.split_once(')').map(|(t, _)| t))
        .filter(|t| !t.contains("://"))
        .filter(|t| !folder.join(t).is_file())
        .map(|t| Defect(format!("shows the image {t}, which is not there")))
        .collect()
}

/// Every figure file below `dir` checked: each SVG by [`check_svg`], each
/// PNG by [`check_png_edges`] at the resolution its SVG twin gives (its
/// width in mm; 600 dpi without one); and every Markdown file's images by
/// [`missing_images`]. Returns the number of figure files and each defect
/// with its file, in path order.
pub fn check_dir(
    dir: &std::path::Path,
) -> crate::Result<(usize, Vec<(std::path::PathBuf, Defect)>)> {
    let read_dir = |d: &std::path::Path| {
        std::fs::read_dir(d).map_err(|e| crate::Error::Read {
            path: d.display().to_string(),
            cause: e,
        })
    };
    let mut files = Vec::new();
    let mut reports = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in read_dir(&d)? {
            let p = e
                .map_err(|e| crate::Error::Read {
                    path: d.display().to_string(),
                    cause: e,
                })?
                .path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "svg" || x == "png") {
                files.push(p);
            } else if p.extension().is_some_and(|x| x == "md") {
                reports.push(p);
            }
        }
    }
    files.sort();
    reports.sort();
    let mut out = Vec::new();
    for p in &reports {
        let text = std::fs::read_to_string(p).map_err(|e| crate::Error::Read {
            path: p.display().to_string(),
            cause: e,
        })?;
        let folder = p.parent().unwrap_or(dir);
        out.extend(
            missing_images(&text, folder)
                .into_iter()
                .map(|d| (p.clone(), d)),
        );
    }
    for p in &files {
        let svg_of = |p: &std::path::Path| {
            std::fs::read_to_string(p).map_err(|e| crate::Error::Read {
                path: p.display().to_string(),
                cause: e,
            })
        };
        if p.extension().is_some_and(|x| x == "svg") {
            out.extend(check_svg(&svg_of(p)?).into_iter().map(|d| (p.clone(), d)));
            continue;
        }
        let img = image::image_dimensions(p)
            .map_err(|e| crate::Error::write(p, format!("not a readable PNG: {e}")))?;
        let twin = p.with_extension("svg");
        let dpi = svg_of(&twin)
            .ok()
            .and_then(|svg| width_mm(&roxmltree::Document::parse(&svg).ok()?.root_element()))
            .map_or(600.0, |w| img.0 as f64 / (w / 25.4));
        out.extend(
            check_png_edges(p, img, dpi)?
                .into_iter()
                .map(|d| (p.clone(), d)),
        );
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok((files.len(), out))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A report's image that is not in its folder is reported; one that
    /// is, and a web address, are not.
    #[test]
    fn finds_an_image_a_report_shows_but_lacks() {
        let dir = std::env::temp_dir().join(format!("trackdyn-md-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("here.png"), b"x").unwrap();
        let md = "# R\n\n![a](here.png)\n\ntext ![b](gone.png) and \
                  ![c](https://example.org/x.png)\n[not an image](gone2.png)\n";
        let d = missing_images(md, &dir);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].0, "shows the image gone.png, which is not there");
    }

    /// A line leaving the frame, a marker under the legend, a leader line
    /// through the legend, two texts on top of each other and a text on
    /// the frame's border line are each reported; the clean parts (a
    /// leader line ending at the edge of its label 'inside') are not.
    #[test]
    fn finds_planted_defects() {
        let svg = r##"<svg width="100mm" height="75mm" viewBox="0 0 400 300" xmlns="http://www.w3.org/2000/svg">
<polyline fill="none" stroke="#0072B2" stroke-width="4" points="60,60 120,80 "/>
<polyline fill="none" stroke="#0072B2" stroke-width="4" points="120,80 390,20 "/>
<circle cx="300" cy="60" r="5" fill="#D55E00" stroke="none"/>
<polyline fill="none" stroke="#000001" stroke-width="2" points="50,250 350,250 350,50 50,50 50,250 "/>
<rect x="280" y="52" width="60" height="30" opacity="0.9" fill="#FFFFFF" stroke="none"/>
<circle cx="290" cy="70" r="5" fill="#D55E00" stroke="none"/>
<text x="100" y="280" dy="0.76em" text-anchor="middle" font-size="12">Time (s)</text>
<text x="104" y="282" dy="0.76em" text-anchor="middle" font-size="12">Force</text>
<text x="300" y="262" dy="0.76em" text-anchor="middle" font-size="12">far</text>
<text x="52" y="150" dy="0.76em" text-anchor="middle" font-size="12">edge</text>
<text x="120" y="150" dy="0.76em" text-anchor="middle" font-size="12">inside</text>
<polyline fill="none" stroke="#6E6E6F" stroke-width="1" points="310,40 310,100 "/>
<polyline fill="none" stroke="#6E6E6F" stroke-width="1" points="100,130 110,150 "/>
</svg>"##;
        let d: Vec<String> = check_svg(svg).into_iter().map(|d| d.0).collect();
        assert_eq!(d.len(), 5, "{d:#?}");
        assert!(d[0].contains("outside every frame") && d[0].contains("390"));
        assert!(d[1].contains("hidden under the legend"));
        assert!(d[2].contains("leader line from (310, 40) crosses a legend"));
        assert!(d[3].contains("'Time (s)' and 'Force' overlap"));
        assert!(d[4].contains("'edge' lies on a frame's border"));
        // A label over a marker inside the frame; one beside it passes.
        let marker = r##"<circle cx="200" cy="150" r="5" fill="#D55E00" stroke="none"/>"##;
        for (x, defects) in [(200, 1), (260, 0)] {
            let planted = svg.replace(
                "</svg>",
                &format!(
                    "{marker}\n<text x=\"{x}\" y=\"145\" dy=\"0.76em\" text-anchor=\"middle\" font-size=\"12\">P2 34.2 Hz</text>\n</svg>"
                ),
            );
            let e: Vec<String> = check_svg(&planted).into_iter().map(|d| d.0).collect();
            let over: Vec<&String> = e.iter().filter(|d| d.contains("covers")).collect();
            assert_eq!(over.len(), defects, "{e:#?}");
            if defects > 0 {
                assert!(over[0].contains("'P2 34.2 Hz' covers a #D55E00 marker at (200, 150)"));
            }
        }
    }

    /// The new kinds: a marker on the frame's top line, a title of three
    /// lines, a text within 0.3 mm of the canvas's edge (a 400-unit wide
    /// canvas of 10 mm: 12 units); a clean marker inside and a two-line
    /// title are not reported.
    #[test]
    fn finds_markers_on_the_frame_long_titles_and_text_at_the_edge() {
        let svg = r##"<svg width="10mm" height="10mm" viewBox="0 0 400 300" xmlns="http://www.w3.org/2000/svg">
<text x="200" y="20" dy="0.76em" text-anchor="middle" font-size="10">one</text>
<text x="200" y="34" dy="0.76em" text-anchor="middle" font-size="10">two</text>
<text x="200" y="48" dy="0.76em" text-anchor="middle" font-size="10">three</text>
<polyline fill="none" stroke="#000001" stroke-width="2" points="50,250 350,250 350,80 50,80 50,250 "/>
<circle cx="200" cy="81" r="5" fill="#D55E00" stroke="none"/>
<circle cx="200" cy="150" r="5" fill="#D55E00" stroke="none"/>
<text x="4" y="150" dy="0.76em" font-size="12">edge</text>
</svg>"##;
        let d: Vec<String> = check_svg(svg).into_iter().map(|d| d.0).collect();
        assert_eq!(d.len(), 3, "{d:#?}");
        assert!(
            d[0].contains("marker at (200, 81) sits on a frame's border"),
            "{d:?}"
        );
        assert!(
            d[1].contains("the title takes 3 lines ('one / two / three')"),
            "{d:?}"
        );
        assert!(d[2].contains("'edge' touches the canvas's edge"), "{d:?}");
        let two = svg.replace(
            r#"<text x="200" y="48" dy="0.76em" text-anchor="middle" font-size="10">three</text>"#,
            "",
        );
        assert!(!check_svg(&two).iter().any(|d| d.0.contains("title")));
    }

    /// A PNG with a dark pixel in its first column, and one whose ink stays
    /// 0.5 mm inside (at 600 dpi, 12 px): only the first is reported; a
    /// truncated file is an error.
    #[test]
    fn png_edges_and_truncated_files() {
        let dir = std::env::temp_dir().join(format!("trackdyn-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut img = image::RgbImage::from_pixel(100, 80, image::Rgb([255, 255, 255]));
        img.put_pixel(20, 40, image::Rgb([0, 0, 0]));
        let clean = dir.join("clean.png");
        img.save(&clean).unwrap();
        img.put_pixel(0, 10, image::Rgb([0, 0, 0]));
        let edge = dir.join("edge.png");
        img.save(&edge).unwrap();
        assert!(check_png_edges(&clean, (100, 80), 600.0)
            .unwrap()
            .is_empty());
        let d = check_png_edges(&edge, (100, 80), 600.0).unwrap();
        assert_eq!(d.len(), 1);
        assert!(d[0].0.contains("left edge (0 px in"), "{d:?}");
        let bytes = std::fs::read(&edge).unwrap();
        let cut = dir.join("cut.png");
        std::fs::write(&cut, &bytes[..bytes.len() - 16]).unwrap();
        assert!(check_png_edges(&cut, (100, 80), 600.0).is_err());
        assert!(check_png_edges(&clean, (90, 80), 600.0).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
