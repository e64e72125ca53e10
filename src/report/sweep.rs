//! What `sweep` writes: `sweep.csv` (one row per point, units in the
//! names), `sweep.json` (the grid and the analysis) and figures of the
//! results against the first varied value (one curve per value of the
//! second).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::batch::{Analysis, Point, Sweep};
use crate::output::Files;
use crate::plot::{render, Chart};
use crate::scenario::annotate::{axis_label, key_words, unit_of};
use crate::Result;

/// A column name from a mode label ("P2: wheelset on track" → "p2_wheelset_on_track").
fn slug(label: &str) -> String {
    let mut s: String = label
        .to_lowercase()
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    while s.contains("__") {
        s = s.replace("__", "_");
    }
    s.trim_matches('_').to_string()
}

/// `(label, frequency, second value)` of a point's modes (damping ratio)
/// or receptance peaks (`"<response>: <label>"`, magnitude); the first of
/// a repeated label.
fn labelled(p: &Point) -> Vec<(String, f64, f64)> {
    let mut out: Vec<(String, f64, f64)> = Vec::new();
    let items = p
        .modes
        .iter()
        .map(|m| (m.label.clone(), m.frequency_hz, m.damping_ratio))
        .chain(p.peaks.iter().map(|k| {
            (
                format!("{}: {}", k.response, k.label),
                k.frequency_hz,
                k.magnitude_m_per_n,
            )
        }));
    for it in items {
        if !out.iter().any(|o| o.0 == it.0) {
            out.push(it);
        }
    }
    out
}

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
    results: &'a [Point],
}

/// Write the sweep's tables and figures.
pub fn write(sweep: &Sweep, points: &[Point], title: &str, dir: &mut dyn Files) -> Result<()> {
    let keys: Vec<String> = sweep.vary.iter().map(|v| v.key.clone()).collect();
    let mut header: Vec<String> = keys.clone();
    let mut rows: Vec<Vec<String>> = Vec::new();
    // Labelled frequencies (modes, or receptance peaks by response), in
    // order of first appearance.
    let mut labels: Vec<String> = Vec::new();
    for p in points {
        for (l, _, _) in labelled(p) {
            if !labels.contains(&l) {
                labels.push(l);
            }
        }
    }
    let second = match sweep.analysis {
        Analysis::Receptance => "magnitude_m_per_n",
        _ => "damping_ratio",
    };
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
            ]
            .map(String::from),
        ),
        Analysis::Modes | Analysis::Receptance => {
            for l in &labels {
                header.push(format!("{}_hz", slug(l)));
                header.push(format!("{}_{second}", slug(l)));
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
            ]);
        }
        if sweep.analysis != Analysis::Run {
            let items = labelled(p);
            for l in &labels {
                let m = items.iter().find(|m| &m.0 == l);
                row.push(opt(m.map(|m| m.1)));
                row.push(opt(m.map(|m| m.2)));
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
            results: points,
        },
    )?;
    // Figures against the first varied value; one curve per second value.
    let mut groups: BTreeMap<String, Vec<&Point>> = BTreeMap::new();
    for p in points {
        // The second key is named once, in the title: a curve is labelled
        // by its value only.
        let g = match (keys.get(1), p.values.get(1)) {
            (Some(k), Some(v)) => format!(
                ", {}{}",
                crate::plot::style::tick_label(*v, 0.0, crate::plot::TickFormat::Power),
                unit_of(k).map_or(String::new(), |u| format!(" {u}"))
            ),
            _ => String::new(),
        };
        groups.entry(g).or_default().push(p);
    }
    // Axes in words and units ("Speed (km/h)"); the keys themselves are
    // the columns of sweep.csv.
    let x_label = axis_label(&keys[0]);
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
                let x: Vec<f64> = ps.iter().map(|p| p.values[0]).collect();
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
                let map = crate::plot::HeatMap {
                    title: format!("{title}: largest contact force"),
                    x_label: axis_label(&keys[0]),
                    y_label: axis_label(&keys[1]),
                    z_label: "Largest contact force (kN)".into(),
                    x: xs.clone(),
                    y: ys.clone(),
                    z,
                };
                crate::plot::render_heatmap(&map, "sweep_heatmap", dir)?;
            }
        }
        Analysis::Modes | Analysis::Receptance => {
            let mut chart = Chart::new(
                &format!("{title}: natural frequencies"),
                &x_label,
                "Frequency (Hz)",
            )
            .log(false, true);
            for (g, ps) in &groups {
                let x: Vec<f64> = ps.iter().map(|p| p.values[0]).collect();
                for l in &labels {
                    let y: Vec<f64> = ps
                        .iter()
                        .map(|p| {
                            labelled(p)
                                .into_iter()
                                .find(|m| &m.0 == l)
                                .map_or(f64::NAN, |m| m.1)
                        })
                        .collect();
                    chart = chart.with_markers(&format!("{l}{g}"), &x, &y);
                }
            }
            render(&chart, "sweep_frequencies", dir)?;
        }
    }
    Ok(())
}
