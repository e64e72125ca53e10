//! What `sweep` writes: `sweep.csv` (one row per point, units in the
//! names), `sweep.json` (the grid and the analysis) and figures of the
//! results against the first varied value (one curve per value of the
//! second).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::analysis::modes::tracking::FAMILIES;
use crate::batch::tracked::{families_of_response, family_list};
use crate::batch::{Analysis, Point, Sweep};
use crate::plot::FigureFiles;
use crate::plot::{render, render_figure, Chart, Figure};
use crate::report::Tables;
use crate::scenario::annotate::{axis_label_in, display_unit, key_words};
use crate::Result;

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.6e}"))
}

#[derive(Serialize)]
struct SweepJson<'a> {
    title: &'a str,
    analysis: Analysis,
    vary: &'a [crate::batch::Vary],
    set: &'a [String],
    points: usize,
    /// How the modes were tracked, and what the receptance peaks' frequencies
    /// resolve (modes and receptance sweeps).
    #[serde(skip_serializing_if = "Option::is_none")]
    tracking: Option<TrackingJson>,
    warnings: &'a [String],
    results: Vec<Point>,
}

#[derive(Serialize)]
struct TrackingJson {
    method: &'static str,
    mac_min: f64,
    frequency_ratio_max: f64,
    families: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_resolution_relative: Option<f64>,
}

/// Write the sweep's tables and figures. `points` are tracked
/// ([`crate::batch::tracked::track`]); `plotted` names the mode families
/// drawn (empty: those that change by more than
/// [`CHANGING`] over the sweep); `warnings` go to `sweep.json`.
pub fn write(
    sweep: &Sweep,
    points: &[Point],
    title: &str,
    plotted: &[String],
    warnings: &[String],
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    let keys: Vec<String> = sweep.vary.iter().map(|v| v.key.clone()).collect();
    let mut header: Vec<String> = keys.clone();
    let mut rows: Vec<Vec<String>> = Vec::new();
    let responses = crate::batch::tracked::responses(points);
    let list = family_list(points);
    let names: Vec<String> = list.iter().map(|f| f.name()).collect();
    match sweep.analysis {
        Analysis::Run => header.extend(
            [
                "p1_max_n",
                "p2_max_n",
                "jenkins_p2_n",
                "max_contact_force_n",
                "min_contact_force_n",
                "contact_loss_max_s",
                "secondary_force_max_n",
                "primary_force_max_n",
                "support_force_max_n",
                "gap_force_max_n",
            ]
            .map(String::from),
        ),
        Analysis::Modes => {
            for f in &names {
                for c in ["hz", "damping_ratio", "mac", "criterion"] {
                    header.push(format!("{f}_{c}"));
                }
            }
        }
        Analysis::Receptance => {
            for f in &names {
                header.push(format!("{f}_mode_hz"));
            }
            for r in &responses {
                for f in families_of_response(r, &list) {
                    header.push(format!("{r}_{f}_hz"));
                    header.push(format!("{r}_{f}_m_per_n"));
                }
            }
        }
    }
    for p in points {
        let mut row: Vec<String> = p.values.iter().map(|v| format!("{v}")).collect();
        if let Some(r) = &p.run {
            row.extend([
                opt(r.p1_max_n),
                opt(r.p2_max_n),
                opt(r.jenkins_p2_n),
                format!("{:.6e}", r.max_contact_force_n),
                format!("{:.6e}", r.min_contact_force_n),
                format!("{:.6e}", r.contact_loss_max_s),
                opt(r.secondary_force_max_n),
                opt(r.primary_force_max_n),
                opt(r.support_force_max_n),
                opt(r.gap_force_max_n),
            ]);
        }
        let member = |f: &str| p.modes.iter().find(|m| m.family == f);
        match sweep.analysis {
            Analysis::Run => {}
            Analysis::Modes => {
                for f in &names {
                    let m = member(f);
                    row.push(opt(m.map(|m| m.frequency_hz)));
                    row.push(opt(m.map(|m| m.damping_ratio)));
                    row.push(opt(m.and_then(|m| m.mac)));
                    row.push(m.map_or(String::new(), |m| (m.criterion_holds as u8).to_string()));
                }
            }
            Analysis::Receptance => {
                for f in &names {
                    row.push(opt(member(f).map(|m| m.frequency_hz)));
                }
                for r in &responses {
                    for f in families_of_response(r, &list) {
                        let k = p.peaks.iter().find(|k| &k.response == r && k.label == f);
                        row.push(opt(k.map(|k| k.frequency_hz)));
                        row.push(opt(k.map(|k| k.magnitude_m_per_n)));
                    }
                }
            }
        }
        rows.push(row);
    }
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    dir.write_records("sweep", &h, &rows)?;
    dir.write_json(
        "sweep.json",
        &SweepJson {
            title,
            analysis: sweep.analysis,
            vary: &sweep.vary,
            set: &sweep.set,
            points: points.len(),
            tracking: (sweep.analysis != Analysis::Run).then(|| TrackingJson {
                method: "greedy MAC matching (mass-weighted, common DOFs) between neighbouring grid points, each key ascending",
                mac_min: crate::analysis::modes::tracking::MAC_MIN,
                frequency_ratio_max: crate::analysis::modes::tracking::FREQUENCY_RATIO,
                families: names.clone(),
                peak_resolution_relative: (sweep.analysis == Analysis::Receptance)
                    .then_some(crate::analysis::receptance::PEAK_RESOLUTION),
            }),
            warnings,
            results: points.iter().map(Point::light).collect(),
        },
    )?;
    // Figures against the first varied value; one curve per second value.
    let mut groups: BTreeMap<String, Vec<&Point>> = BTreeMap::new();
    for p in points {
        // The second key is named once, in the title: a curve is labelled
        // by its value only.
        let g = match (keys.get(1), p.values.get(1)) {
            (Some(k), Some(v)) => {
                let (scale, unit) = display_unit(k, &sweep.vary[1].values);
                format!(
                    ", {}{}",
                    crate::plot::style::tick_label(*v * scale, 0.0, crate::plot::TickFormat::Power),
                    unit.map_or(String::new(), |u| format!(" {u}"))
                )
            }
            _ => String::new(),
        };
        groups.entry(g).or_default().push(p);
    }
    // Axes in words and units ("Speed (km/h)"); the keys themselves are
    // the columns of sweep.csv.
    let (x_scale, x_label) = axis_label_in(&keys[0], &sweep.vary[0].values);
    match sweep.analysis {
        Analysis::Run => {
            let several = groups.len() > 1;
            let heading = match keys.get(1) {
                // The unit is in the legend.
                Some(k) if several => {
                    format!("{title}: impact forces (curves by {})", key_words(k))
                }
                _ => format!("{title}: impact forces"),
            };
            let mut forces = Chart::new(&heading, &x_label, "Force (kN)");
            for (g, ps) in &groups {
                let x: Vec<f64> = ps.iter().map(|p| p.values[0] * x_scale).collect();
                let col = |f: &dyn Fn(&crate::batch::RunRow) -> Option<f64>| -> Vec<f64> {
                    ps.iter()
                        .map(|p| p.run.as_ref().and_then(f).map_or(f64::NAN, |v| v / 1e3))
                        .collect()
                };
                // The largest force is drawn apart from P1 only where it
                // differs (elsewhere the two lines would lie on each other
                // and hide P1).
                let (p1, max) = (col(&|r| r.p1_max_n), col(&|r| Some(r.max_contact_force_n)));
                let p1_is_max = p1
                    .iter()
                    .zip(&max)
                    .all(|(a, b)| (a - b).abs() <= 1e-3 * b.abs());
                let p1_name = if p1_is_max && !several {
                    format!("P1 (the largest force){g}")
                } else {
                    format!("P1{g}")
                };
                forces = forces.with_markers(&p1_name, &x, &p1).with_markers(
                    &format!("P2{g}"),
                    &x,
                    &col(&|r| r.p2_max_n),
                );
                // With curves by a second key, P1 and P2 only (the heat map
                // holds the largest force): fewer curves than colours.
                if several {
                    continue;
                }
                if ps
                    .iter()
                    .any(|p| p.run.as_ref().is_some_and(|r| r.jenkins_p2_n.is_some()))
                {
                    forces = forces.with_markers(
                        &format!("Jenkins P2{g}"),
                        &x,
                        &col(&|r| r.jenkins_p2_n),
                    );
                }
                if !p1_is_max {
                    forces = forces.with_markers(&format!("largest force{g}"), &x, &max);
                }
                // Over gaps under sleepers: the sleeper–ballast impact.
                if ps
                    .iter()
                    .any(|p| p.run.as_ref().is_some_and(|r| r.gap_force_max_n.is_some()))
                {
                    forces = forces.with_markers(
                        &format!("sleeper–ballast (gap){g}"),
                        &x,
                        &col(&|r| r.gap_force_max_n),
                    );
                }
            }
            render(&forces, "sweep_forces", dir)?;
            // Two keys (each given in increasing order): the largest contact
            // force over the grid.
            let increasing = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
            if sweep.vary.len() == 2 && sweep.vary.iter().all(|v| increasing(&v.values)) {
                let (xs, ys) = (&sweep.vary[0].values, &sweep.vary[1].values);
                let z: Vec<Vec<f64>> = (0..xs.len())
                    .map(|i| {
                        (0..ys.len())
                            .map(|j| {
                                points
                                    .get(i * ys.len() + j)
                                    .and_then(|p| p.run.as_ref())
                                    .map_or(f64::NAN, |r| r.max_contact_force_n / 1e3)
                            })
                            .collect()
                    })
                    .collect();
                let (sx, x_label) = axis_label_in(&keys[0], xs);
                let (sy, y_label) = axis_label_in(&keys[1], ys);
                let map = crate::plot::HeatMap {
                    title: format!("{title}: largest contact force"),
                    x_label,
                    y_label,
                    z_label: "Largest contact force (kN)".into(),
                    x: xs.iter().map(|v| v * sx).collect(),
                    y: ys.iter().map(|v| v * sy).collect(),
                    z,
                    overlays: Vec::new(),
                };
                crate::plot::render_heatmap(&map, "sweep_heatmap", dir)?;
            }
        }
        Analysis::Modes | Analysis::Receptance => {
            let fams = plotted_families(points, plotted)?;
            frequency_panels(sweep, points, title, &fams, &groups, dir)?;
            if sweep.analysis == Analysis::Receptance && sweep.vary.len() == 1 {
                for r in &responses {
                    receptance_map(sweep, points, title, r, &fams, dir)?;
                }
            }
        }
    }
    Ok(())
}

/// Relative change over a sweep ((max − min) / min of its tracked
/// frequency) above which a family is drawn by default.
pub const CHANGING: f64 = 0.01;

/// Most panels drawn by default.
pub const DEFAULT_PANELS: usize = 4;

/// The relative change of each tracked family's frequency over the points.
fn changes(points: &[Point]) -> Vec<(String, f64)> {
    family_list(points)
        .iter()
        .filter_map(|f| {
            let name = f.name();
            let v: Vec<f64> = points
                .iter()
                .filter_map(|p| p.modes.iter().find(|m| m.family == name))
                .map(|m| m.frequency_hz)
                .collect();
            if v.is_empty() {
                return None;
            }
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
            Some((name, (hi - lo) / lo))
        })
        .collect()
}

/// The families to draw: those named (each must be a family tracked at
/// some point), or by default up to [`DEFAULT_PANELS`] of those that
/// change by more than [`CHANGING`], the largest changes first, in
/// the order of the sweep's families (the two that change most when none does).
pub fn plotted_families(points: &[Point], named: &[String]) -> Result<Vec<String>> {
    let ch = changes(points);
    let all: Vec<String> = family_list(points).iter().map(|f| f.name()).collect();
    if !named.is_empty() {
        return named
            .iter()
            .map(|n| {
                if !all.contains(n) {
                    Err(crate::Error::invalid(
                        "--modes",
                        n,
                        format!("is not a mode family; the families are {}", all.join(", ")),
                    ))
                } else if !ch.iter().any(|c| &c.0 == n) {
                    Err(crate::Error::invalid(
                        "--modes",
                        n,
                        "is tracked at no point of this sweep (no mode meets its label criterion)",
                    ))
                } else {
                    Ok(n.clone())
                }
            })
            .collect();
    }
    let mut by: Vec<(String, f64)> = ch.clone();
    by.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut keep: Vec<&str> = by
        .iter()
        .filter(|c| c.1 > CHANGING)
        .take(DEFAULT_PANELS)
        .map(|c| c.0.as_str())
        .collect();
    if keep.is_empty() {
        keep = by.iter().take(2).map(|c| c.0.as_str()).collect();
    }
    Ok(all
        .iter()
        .filter(|n| keep.contains(&n.as_str()))
        .cloned()
        .collect())
}

/// A family's name in words for titles and legends; a train's class
/// family with its vehicles (`car_body_bounce_v2_v3`: car body bounce
/// (v2 + v3)).
pub fn family_words(name: &str) -> String {
    let base = FAMILIES
        .iter()
        .map(|f| f.name)
        .chain(["track_on_ballast"])
        .filter(|b| name.starts_with(b))
        .max_by_key(|b| b.len());
    let words = |b: &str| match b {
        "car_body_bounce" => "car body bounce",
        "car_body_pitch" => "car body pitch",
        "bogie_bounce" => "bogie bounce",
        "bogie_pitch" => "bogie pitch",
        "p2" => "P2",
        "rail_on_pads" => "rail on pads",
        "pinned_pinned" => "pinned-pinned",
        "track_on_ballast" => "track on ballast",
        _ => "mode",
    };
    match base {
        None => "mode".into(),
        Some(b) if b.len() == name.len() => words(b).into(),
        Some(b) => {
            let vehicles: Vec<&str> = name[b.len()..].trim_start_matches('_').split('_').collect();
            format!("{} ({})", words(b), vehicles.join(" + "))
        }
    }
}

/// `sweep_frequencies`: one panel per family, its tracked frequency
/// against the first key on linear axes in display units (one curve per
/// value of the second key); points where the family's label criterion
/// fails are drawn as open points; a receptance sweep adds the refined
/// peak of the coupled wheel response.
fn frequency_panels(
    sweep: &Sweep,
    points: &[Point],
    title: &str,
    fams: &[String],
    groups: &BTreeMap<String, Vec<&Point>>,
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    let key = &sweep.vary[0].key;
    let (scale, x_label) = axis_label_in(key, &sweep.vary[0].values);
    let ch = changes(points);
    let wheel = crate::batch::tracked::responses(points)
        .into_iter()
        .find(|r| r.starts_with("wheel"));
    let mut panels = Vec::new();
    for f in fams {
        let change = ch.iter().find(|c| c.0 == *f).map_or(0.0, |c| c.1);
        let words = family_words(f);
        let mut chart = Chart::new(
            "",
            &x_label,
            &format!("{}{} (Hz)", words[..1].to_uppercase(), &words[1..]),
        );
        for (g, ps) in groups {
            let x: Vec<f64> = ps.iter().map(|p| p.values[0] * scale).collect();
            let at = |p: &Point, holds: bool| {
                p.modes
                    .iter()
                    .find(|m| m.family == *f && m.criterion_holds == holds)
                    .map_or(f64::NAN, |m| m.frequency_hz)
            };
            let y: Vec<f64> = ps
                .iter()
                .map(|p| {
                    p.modes
                        .iter()
                        .find(|m| m.family == *f)
                        .map_or(f64::NAN, |m| m.frequency_hz)
                })
                .collect();
            let name = if groups.len() > 1 {
                g.trim_start_matches(", ").to_string()
            } else {
                format!("tracked mode ({:.1} % change)", 100.0 * change)
            };
            chart = chart.with_markers(&name, &x, &y);
            let fails: Vec<f64> = ps.iter().map(|p| at(p, false)).collect();
            if fails.iter().any(|v| v.is_finite()) && groups.len() == 1 {
                chart = chart.with_points("label criterion fails", &x, &fails);
            }
            if let (Some(w), 1) = (&wheel, groups.len()) {
                let peak: Vec<f64> = ps
                    .iter()
                    .map(|p| {
                        p.peaks
                            .iter()
                            .find(|k| &k.response == w && k.label == *f)
                            .map_or(f64::NAN, |k| k.frequency_hz)
                    })
                    .collect();
                if peak.iter().any(|v| v.is_finite()) {
                    chart = chart.with_points(&format!("{w} receptance peak"), &x, &peak);
                }
            }
        }
        // The rigid-pin limit at each point's sleeper spacing.
        if *f == "pinned_pinned" && groups.len() == 1 {
            let mut ps: Vec<&Point> = points.iter().collect();
            ps.sort_by(|a, b| a.values[0].total_cmp(&b.values[0]));
            let fpp: Vec<f64> = ps
                .iter()
                .map(|p| {
                    p.mode_set
                        .as_ref()
                        .map_or(f64::NAN, |s| s.pinned_pinned_formula_hz)
                })
                .collect();
            if fpp.iter().all(|v| *v > 0.0) {
                let x: Vec<f64> = ps.iter().map(|p| p.values[0] * scale).collect();
                chart = chart.with("Timoshenko, rigid pins", &x, &fpp);
            }
        }
        panels.push(chart);
    }
    let heading = match sweep.vary.get(1) {
        Some(v) => format!(
            "{title}: tracked natural frequencies (curves by {})",
            key_words(&v.key)
        ),
        None => format!("{title}: tracked natural frequencies"),
    };
    render_figure(&Figure::new(&heading, panels), "sweep_frequencies", dir)
}

/// Rows of a receptance heat map over frequency.
const MAP_ROWS: usize = 300;

/// `sweep_receptance_<response>`: |H| in dB re 1 m/N over the swept value
/// and frequency (linear, up to 1.2 × the highest drawn family's
/// frequency, interpolated in log |H| on the point's log grid), with the
/// tracked families' refined peaks drawn on it.
fn receptance_map(
    sweep: &Sweep,
    points: &[Point],
    title: &str,
    response: &str,
    fams: &[String],
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    let key = &sweep.vary[0].key;
    let (scale, x_label) = axis_label_in(key, &sweep.vary[0].values);
    let mut idx: Vec<usize> = (0..points.len()).collect();
    idx.sort_by(|&a, &b| points[a].values[0].total_cmp(&points[b].values[0]));
    let top = points
        .iter()
        .flat_map(|p| p.modes.iter().filter(|m| fams.contains(&m.family)))
        .map(|m| m.frequency_hz)
        .fold(0.0, f64::max)
        * 1.2;
    let Some(c0) = points.iter().find_map(|p| p.receptance.as_ref()) else {
        return Ok(());
    };
    let lo = c0.frequencies_hz[0];
    let top = if top > lo {
        top
    } else {
        *c0.frequencies_hz.last().unwrap_or(&1.0)
    };
    let freqs: Vec<f64> = (0..MAP_ROWS)
        .map(|k| lo + (top - lo) * k as f64 / (MAP_ROWS - 1) as f64)
        .collect();
    let z: Vec<Vec<f64>> = idx
        .iter()
        .map(|&i| {
            let Some(c) = points[i].receptance.as_ref() else {
                return vec![f64::NAN; MAP_ROWS];
            };
            let Some((_, h)) = c.responses.iter().find(|r| r.0 == response) else {
                return vec![f64::NAN; MAP_ROWS];
            };
            freqs
                .iter()
                .map(|&f| 20.0 * interp_log(&c.frequencies_hz, h, f).log10())
                .collect()
        })
        .collect();
    // The coupled responses' drawn families; the track alone's own peaks.
    let list = family_list(points);
    let own = families_of_response(response, &list);
    let drawn: Vec<String> = if own.iter().all(|f| list.iter().any(|g| g.name() == *f)) {
        fams.iter().filter(|f| own.contains(f)).cloned().collect()
    } else {
        own
    };
    let overlays = drawn
        .iter()
        .map(|f| {
            let pts: Vec<(f64, f64)> = idx
                .iter()
                .filter_map(|&i| {
                    points[i]
                        .peaks
                        .iter()
                        .find(|k| k.response == response && k.label == *f)
                        .map(|k| (points[i].values[0] * scale, k.frequency_hz))
                })
                .collect();
            (family_words(f), pts)
        })
        .filter(|o| !o.1.is_empty())
        .collect();
    let map = crate::plot::HeatMap {
        title: format!("{title}: {} receptance", response.replace('_', " ")),
        x_label,
        y_label: "Frequency (Hz)".into(),
        z_label: "|H| (dB re 1 m/N)".into(),
        x: idx.iter().map(|&i| points[i].values[0] * scale).collect(),
        y: freqs,
        z,
        overlays,
    };
    crate::plot::render_heatmap(&map, &format!("sweep_receptance_{response}"), dir)
}

/// |H| at `f` from a log-spaced grid, linear in (log f, log |H|).
fn interp_log(freqs: &[f64], h: &[f64], f: f64) -> f64 {
    let k = freqs.partition_point(|&x| x < f);
    if k == 0 {
        return h[0];
    }
    if k >= freqs.len() {
        return h[h.len() - 1];
    }
    let t = (f.ln() - freqs[k - 1].ln()) / (freqs[k].ln() - freqs[k - 1].ln());
    (h[k - 1].ln() + t * (h[k].ln() - h[k - 1].ln())).exp()
}
