//! The outputs of `modes`: `modes.csv`, `damped_modes.csv`, `modes.json`
//! and the figures (labelled frequencies, contact-energy shares, shapes).

use serde::Serialize;

use crate::analysis::modes::{
    contact_band, named_modes, ModalAnalysis, ModeFamily, NamedMode, KINETIC_GROUPS, STRAIN_GROUPS,
};
use crate::error::Result;
use crate::model::system::System;
use crate::numeric::dot;
use crate::plot::FigureFiles;
use crate::plot::{render, Chart};
use crate::report::Tables;

/// The numbers of `modes.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ModalSummary {
    /// Scenario title.
    pub title: String,
    /// Number of DOFs.
    pub dof_count: usize,
    /// Number of rail modes.
    pub rail_modes: usize,
    /// Number of sleepers.
    pub sleepers: usize,
    /// Number of modes listed.
    pub modes_listed: usize,
    /// Highest frequency listed (Hz).
    pub max_frequency_hz: f64,
    /// Every listed mode with its label.
    pub named_modes: Vec<NamedMode>,
    /// Band (Hz) holding the central 80 % of the contact-spring strain
    /// shares, and their share-weighted mean frequency.
    pub contact_band_hz: Option<(f64, f64)>,
    /// Mean frequency of the contact-dominated modes (Hz).
    pub contact_mean_frequency_hz: Option<f64>,
    /// Tangent contact stiffness per wheel at the static load (N/m).
    pub contact_tangent_stiffness_n_per_m: Vec<f64>,
    /// Number of damped roots computed.
    pub damped_roots: usize,
    /// How many of them are overdamped.
    pub overdamped_roots: usize,
}

impl ModalSummary {
    /// The summary of a modal analysis of `sys`.
    pub fn new(sys: &System, title: &str, res: &ModalAnalysis) -> Self {
        let band = contact_band(&res.info, 0.8);
        ModalSummary {
            title: title.to_string(),
            dof_count: res.dof_count,
            rail_modes: sys.track.n_modes(),
            sleepers: sys.track.n_sleepers(),
            modes_listed: res.info.len(),
            max_frequency_hz: res.max_frequency_hz,
            named_modes: res.named(),
            contact_band_hz: band.map(|b| (b.0, b.1)),
            contact_mean_frequency_hz: band.map(|b| b.2),
            contact_tangent_stiffness_n_per_m: res.contact_tangent_stiffness_n_per_m.clone(),
            damped_roots: res.damped.as_ref().map_or(0, |d| d.len()),
            overdamped_roots: res
                .damped
                .as_ref()
                .map_or(0, |d| d.iter().filter(|r| r.0.overdamped).count()),
        }
    }
}

/// Write modes.csv, damped_modes.csv, modes.json, timing.json and the figures.
pub fn write(
    sys: &System,
    title: &str,
    res: &ModalAnalysis,
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    let mut names: Vec<String> = ["mode", "frequency_hz", "damping_ratio"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    names.extend(KINETIC_GROUPS.iter().map(|g| format!("kinetic_{g}")));
    names.extend(STRAIN_GROUPS.iter().map(|g| format!("strain_{g}")));
    names.push("sleeper_node_ratio".into());
    let mut header = names.clone();
    header.insert(3, "label".into());
    let header: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut rows = Vec::new();
    for m in &res.info {
        let mut row = vec![
            m.mode.to_string(),
            format!("{:.6}", m.frequency_hz),
            format!("{:.6}", m.damping_ratio),
            m.label.clone(),
        ];
        row.extend(m.kinetic.iter().chain(&m.strain).map(|v| format!("{v:.5}")));
        row.push(format!("{:.5}", m.sleeper_node_ratio));
        rows.push(row);
    }
    dir.write_records("modes", &header, &rows)?;
    if let Some(d) = &res.damped {
        let mut h = vec![
            "root".to_string(),
            "frequency_hz".into(),
            "damping_ratio".into(),
            "damped_frequency_hz".into(),
            "overdamped".into(),
            "label".into(),
            // Joins modes.csv: the undamped mode of the nearest frequency.
            "nearest_undamped_mode".into(),
        ];
        h.extend(KINETIC_GROUPS.iter().map(|g| format!("kinetic_{g}")));
        let h: Vec<&str> = h.iter().map(|s| s.as_str()).collect();
        let mut rows = Vec::new();
        for (k, (r, l)) in d.iter().enumerate() {
            let mut row = vec![
                (k + 1).to_string(),
                format!("{:.6}", r.frequency_hz),
                format!("{:.6}", r.damping_ratio),
                format!("{:.6}", r.damped_frequency_hz),
                r.overdamped.to_string(),
                l.label(),
                res.info
                    .iter()
                    .min_by(|a, b| {
                        (a.frequency_hz - r.frequency_hz)
                            .abs()
                            .total_cmp(&(b.frequency_hz - r.frequency_hz).abs())
                    })
                    .map_or(String::new(), |m| m.mode.to_string()),
            ];
            row.extend(r.kinetic.iter().map(|v| format!("{v:.5}")));
            rows.push(row);
        }
        dir.write_records("damped_modes", &h, &rows)?;
    }
    write_shapes(sys, res, dir)?;
    dir.write_json("modes.json", &ModalSummary::new(sys, title, res))?;
    dir.write_json(
        "timing.json",
        &serde_json::json!({
            "undamped_time_s": res.undamped_time_s,
            "damped_time_s": res.damped_time_s,
        }),
    )?;
    for (name, chart) in charts(sys, title, res) {
        render(&chart, &name, dir)?;
    }
    Ok(())
}

/// The mode shapes as data, for numpy users: `mode_shapes.npy` (every
/// DOF × every listed mode, M-orthonormal columns, in mode order as
/// `modes.csv`), `mode_shapes_rail.npy` (the rail deflection at each
/// sleeper × mode, m per unit modal amplitude), and `dofs.csv` naming each
/// row of the first (vehicle DOFs; the rail's modal coordinates of
/// deflection and rotation; each bed layer at each sleeper, with its
/// position).
fn write_shapes(sys: &System, res: &ModalAnalysis, dir: &mut dyn FigureFiles) -> Result<()> {
    let shapes = &res.modes.shapes;
    let (n, m) = (shapes.nrows(), res.info.len().min(shapes.ncols()));
    let a = ndarray::Array2::from_shape_fn((n, m), |(i, k)| shapes[(i, k)]);
    let track = &sys.track;
    let veh = &sys.vehicle;
    let (nv, nc) = (veh.n_dofs(), track.n_modes());
    let rail = ndarray::Array2::from_shape_fn((track.n_sleepers(), m), |(i, k)| {
        (0..nc)
            .map(|j| track.shapes_at(i)[j] * shapes[(nv + j, k)])
            .sum::<f64>()
    });
    for (name, arr) in [("mode_shapes.npy", &a), ("mode_shapes_rail.npy", &rail)] {
        let bytes = crate::report::tables::npy_bytes(arr)
            .map_err(|e| crate::error::Error::write(&dir.shown(name), e))?;
        dir.write(name, &bytes)?;
    }
    let mut rows: Vec<Vec<String>> = Vec::with_capacity(n);
    let x0 = sys.start_position - sys.track_origin;
    for (i, name) in veh.dof_names.iter().enumerate() {
        let pos = veh
            .wheel_dofs
            .iter()
            .position(|&d| d == i)
            .map_or(String::new(), |w| {
                format!("{:.4}", x0 + veh.wheel_offsets[w])
            });
        rows.push(vec![i.to_string(), "vehicle".into(), name.to_string(), pos]);
    }
    for (kind, off) in [("rail_deflection_mode", 0), ("rail_rotation_mode", nc)] {
        for j in 0..nc {
            rows.push(vec![
                (nv + off + j).to_string(),
                kind.into(),
                (j + 1).to_string(),
                String::new(),
            ]);
        }
    }
    let mut bed: Vec<(usize, Vec<String>)> = Vec::new();
    for i in 0..track.n_sleepers() {
        for (l, layer) in crate::results::BedLayer::ALL
            .iter()
            .enumerate()
            .take(track.bed.layers)
        {
            bed.push((
                nv + track.sleeper_index(i) + l,
                vec![
                    layer.name().to_string(),
                    format!("sleeper {}", i + 1),
                    format!("{:.4}", track.sleeper_positions[i]),
                ],
            ));
        }
    }
    bed.sort_by_key(|b| b.0);
    for (k, mut r) in bed {
        r.insert(0, k.to_string());
        rows.push(r);
    }
    dir.write_records("dofs", &["dof", "kind", "name", "position_m"], &rows)
}

fn charts(sys: &System, title: &str, res: &ModalAnalysis) -> Vec<(String, Chart)> {
    let mut out = Vec::new();
    let mut chart = Chart::new(
        &format!("{title}: natural frequencies"),
        "Mode number",
        "Frequency (Hz)",
    )
    // Log in both: the wagon's few modes are not crowded into the corner
    // by hundreds of track modes.
    .log(true, true);
    for family in ModeFamily::ALL {
        let (x, y): (Vec<f64>, Vec<f64>) = res
            .info
            .iter()
            .filter(|m| m.kind.family() == family)
            .map(|m| (m.mode as f64, m.frequency_hz))
            .unzip();
        if !x.is_empty() {
            chart = chart.with_points(family.name(), &x, &y);
        }
    }
    // One label per kind (a train's vehicles each have their own named
    // modes, listed in modes.json; labelled all, the chart's low corner
    // would be text over text): the lowest, with its vehicles.
    let mut kinds = Vec::new();
    for m in named_modes(&res.info) {
        if kinds.contains(&m.kind) && m.label.split_once(", localised at ").is_none() {
            continue;
        }
        kinds.push(m.kind);
        chart = chart.annotate(
            m.mode as f64,
            m.frequency_hz,
            &format!("{} {:.1} Hz", short_label(&m.label), m.frequency_hz),
        );
    }
    out.push(("mode_frequencies".to_string(), chart));
    // Contact-spring share per mode.
    let (x, y): (Vec<f64>, Vec<f64>) = res
        .info
        .iter()
        .map(|m| (m.frequency_hz.max(1e-3), m.contact_share))
        .unzip();
    let mut share = Chart::new(
        "Share of modal strain energy in the wheel-rail contact springs",
        "Frequency (Hz)",
        "Contact-spring share (-)",
    )
    .log(true, false)
    .with_points("mode", &x, &y);
    if let Some((lo, hi, mean)) = contact_band(&res.info, 0.8) {
        share = share.band(
            lo,
            hi,
            &format!("80 % of the share: {lo:.0}–{hi:.0} Hz, mean {mean:.0}"),
        );
    }
    out.push(("mode_contact_share".to_string(), share));
    // Mode shapes: the six lowest and the named ones.
    let mut picks: Vec<usize> = (0..res.info.len().min(6)).collect();
    for m in named_modes(&res.info) {
        if !picks.contains(&(m.mode - 1)) {
            picks.push(m.mode - 1);
        }
    }
    for k in picks {
        out.push((format!("mode_{:04}", k + 1), shape_chart(sys, res, k)));
    }
    out
}

/// A named mode's label in the frequency chart: without a parenthesised
/// description (`pinned-pinned`), the P2 mode as `P2` (the chart's space
/// above the track modes is narrow: "P2: wheelset on track" found no
/// place clear of the markers in Example 2's), with a train's vehicles
/// (`car body bounce (v2)`: a loaded and an empty wagon's would read
/// alike).
fn short_label(label: &str) -> String {
    let label = match label.strip_prefix("P2: wheelset on track") {
        Some(rest) => format!("P2{rest}"),
        None => label.to_string(),
    };
    match label.split_once(" (") {
        Some((base, tag))
            if !(tag.starts_with('v') && tag[1..].starts_with(|c: char| c.is_ascii_digit())) =>
        {
            base.to_string()
        }
        _ => label,
    }
}

/// Mode shape along the track: rail deflection, bed layers at the sleepers,
/// and the wagon's rigid bodies and wheels at their positions (normalised to
/// the largest absolute value).
fn shape_chart(sys: &System, res: &ModalAnalysis, k: usize) -> Chart {
    let n = res.modes.shapes.nrows();
    let phi: Vec<f64> = (0..n).map(|i| res.modes.shapes[(i, k)]).collect();
    let track = &sys.track;
    let veh = &sys.vehicle;
    let nv = veh.n_dofs();
    let nc = track.n_modes();
    let len = track.rail.length;
    let npts = 2000;
    let mut sh = vec![0.0; nc];
    let xs: Vec<f64> = (0..=npts).map(|i| len * i as f64 / npts as f64).collect();
    let rail: Vec<f64> = xs
        .iter()
        .map(|&x| {
            track.rail.deflection_shapes(x, &mut sh);
            dot(&sh, &phi[nv..nv + nc])
        })
        .collect();
    let mut layers = Vec::new();
    for l in 0..track.bed.layers {
        let v: Vec<f64> = (0..track.n_sleepers())
            .map(|i| phi[nv + track.sleeper_index(i) + l])
            .collect();
        layers.push(v);
    }
    let mut wagon: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    let x0 = sys.start_position - sys.track_origin;
    if nv == 10 {
        // Offsets are [−L_c−L_w, −L_c+L_w, L_c−L_w, L_c+L_w] from the body centre.
        let o = &veh.wheel_offsets;
        let (lw, lc) = ((o[3] - o[2]) / 2.0, (o[2] + o[3]) / 2.0);
        let body: Vec<f64> = [-lc - lw, lc + lw].to_vec();
        wagon.push((
            "car body".into(),
            body.iter().map(|x| x0 + x).collect(),
            body.iter().map(|x| phi[0] - x * phi[1]).collect(),
        ));
        // Both bogies as one series (a NaN between them): seven series,
        // seven distinct colours.
        let (mut bx, mut by) = (Vec::new(), Vec::new());
        for (b, c) in [(2usize, -lc), (4, lc)] {
            if !bx.is_empty() {
                bx.push(f64::NAN);
                by.push(f64::NAN);
            }
            for x in [c - lw, c + lw] {
                bx.push(x0 + x);
                by.push(phi[b] - (x - c) * phi[b + 1]);
            }
        }
        wagon.push(("bogies".into(), bx, by));
    }
    let wx: Vec<f64> = veh.wheel_offsets.iter().map(|x| x0 + x).collect();
    let wy: Vec<f64> = veh.wheel_dofs.iter().map(|&d| phi[d]).collect();
    // Zoomed to the wagon and 3 m beyond it (the track may be 80 m long);
    // the bed layers as markers at the sleepers, so that the sleepers (and
    // the pinned-pinned nodes at them) can be seen.
    let ends = wagon
        .iter()
        .flat_map(|(_, x, _)| x.iter())
        .chain(&wx)
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    let (mut xa, mut xb) = if ends.0.is_finite() {
        ((ends.0 - 3.0).max(0.0), (ends.1 + 3.0).min(len))
    } else {
        (0.0, len)
    };
    // A rail mode localised beyond the wagon (the pinned-pinned modes of
    // a finite track gather where the wheels do not hold the rail) is
    // shown with its largest amplitude and two bays either side of it: it
    // was cut off at the window's edge at its largest amplitude.
    let bay = track
        .sleeper_positions
        .get(1)
        .map_or(0.6, |x1| x1 - track.sleeper_positions[0]);
    if let Some((xp, _)) = xs
        .iter()
        .zip(&rail)
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    {
        xa = xa.min((xp - 2.0 * bay).max(0.0));
        xb = xb.max((xp + 2.0 * bay).min(len));
    }
    // A mode localised at a hanging sleeper: that sleeper and three bays
    // either side of it.
    if let Some(i) = res.info[k]
        .label
        .split_once(", localised at hanging sleeper ")
        .and_then(|(_, n)| n.parse::<usize>().ok())
        .and_then(|n| track.sleeper_positions.get(n.wrapping_sub(1)))
    {
        xa = xa.min((i - 3.0 * bay).max(0.0));
        xb = xb.max((i + 3.0 * bay).min(len));
    }
    // Normalised to the largest value shown.
    let inside = |x: f64| x >= xa && x <= xb;
    let mut scale = xs
        .iter()
        .zip(&rail)
        .filter(|(x, _)| inside(**x))
        .map(|(_, v)| v.abs())
        .chain(layers.iter().flat_map(|l| {
            l.iter()
                .zip(&track.sleeper_positions)
                .filter(|(_, x)| inside(**x))
                .map(|(v, _)| v.abs())
        }))
        .chain(wy.iter().map(|v| v.abs()))
        .fold(0.0, f64::max);
    for (_, _, y) in &wagon {
        scale = y
            .iter()
            .filter(|v| v.is_finite())
            .map(|v| v.abs())
            .fold(scale, f64::max);
    }
    let s = 1.0 / scale.max(1e-300);
    let m = &res.info[k];
    let mut c = Chart::new(
        &format!("Mode {}: {:.2} Hz, {}", m.mode, m.frequency_hz, m.label),
        "Position along the track (m)",
        "Normalised displacement, down (-)",
    )
    .with("rail", &xs, &rail.iter().map(|v| v * s).collect::<Vec<_>>());
    c = c.x_range(xa, xb);
    // Sleepers within the window, clear of its ends by 1 % (a marker on
    // the frame's border line is half hidden by it).
    let clear = 0.01 * (xb - xa);
    let shown: Vec<usize> = (0..track.sleeper_positions.len())
        .filter(|&i| {
            let x = track.sleeper_positions[i];
            x > xa + clear && x < xb - clear
        })
        .collect();
    let sx: Vec<f64> = shown.iter().map(|&i| track.sleeper_positions[i]).collect();
    for (l, name) in layers.iter().zip(["sleepers", "ballast", "subballast"]) {
        c = c.with_points(
            name,
            &sx,
            &shown.iter().map(|&i| l[i] * s).collect::<Vec<_>>(),
        );
    }
    for (name, x, y) in wagon {
        c = c.with(&name, &x, &y.iter().map(|v| v * s).collect::<Vec<_>>());
    }
    c.with_points("wheels", &wx, &wy.iter().map(|v| v * s).collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::short_label;

    #[test]
    fn chart_labels_keep_vehicles_and_drop_descriptions() {
        assert_eq!(
            short_label("pinned-pinned (rail, nodes at sleepers)"),
            "pinned-pinned"
        );
        assert_eq!(short_label("car body bounce (v2)"), "car body bounce (v2)");
        assert_eq!(
            short_label("P2: wheelset on track (v1 + v2)"),
            "P2 (v1 + v2)"
        );
        assert_eq!(short_label("P2: wheelset on track"), "P2");
        assert_eq!(short_label("car body bounce"), "car body bounce");
    }
}
