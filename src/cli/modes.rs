//! `trackdyn modes`: natural frequencies, damping, labelled mode shapes.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;

use trackdyn::analysis::modes::{
    contact_band, damped_roots, describe, label, named_modes, undamped_modes, DampedRoot, ModeInfo,
    UndampedModes, KINETIC_GROUPS, STRAIN_GROUPS,
};
use trackdyn::model::linear::LinearSystem;
use trackdyn::model::system::{dot, System};
use trackdyn::output::Staged;
use trackdyn::plot::{render, Chart};
use trackdyn::scenario::Scenario;

/// Everything `modes` computes.
pub struct ModalResult {
    pub modes: UndampedModes,
    pub info: Vec<ModeInfo>,
    pub damped: Option<Vec<(DampedRoot, String)>>,
    pub summary: ModalSummary,
}

#[derive(Debug, Clone, Serialize)]
pub struct NamedMode {
    pub label: String,
    pub mode: usize,
    pub frequency_hz: f64,
    pub damping_ratio: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ModalSummary {
    pub title: String,
    pub dof_count: usize,
    pub rail_modes: usize,
    pub sleepers: usize,
    pub modes_listed: usize,
    pub max_frequency_hz: f64,
    pub named_modes: Vec<NamedMode>,
    /// Band (Hz) holding the central 80 % of the contact-spring strain
    /// shares, and their share-weighted mean frequency.
    pub contact_band_hz: Option<(f64, f64)>,
    pub contact_mean_frequency_hz: Option<f64>,
    pub contact_tangent_stiffness_n_per_m: Vec<f64>,
    pub undamped_time_s: f64,
    pub damped_time_s: Option<f64>,
    pub damped_roots: usize,
    pub overdamped_roots: usize,
}

pub fn compute(
    sys: &System,
    title: &str,
    max_hz: f64,
    damped: bool,
) -> Result<(LinearSystem, ModalResult)> {
    let t0 = Instant::now();
    let lin = sys.linearise(0.0);
    let modes = undamped_modes(&lin).context("undamped eigenanalysis")?;
    let info = describe(sys, &lin, &modes, max_hz);
    let undamped_time = t0.elapsed().as_secs_f64();
    let (droots, damped_time) = if damped {
        let t1 = Instant::now();
        let r = damped_roots(sys, &lin, true).context("damped eigenanalysis")?;
        let labelled: Vec<(DampedRoot, String)> = r
            .into_iter()
            .filter(|r| r.frequency_hz <= max_hz)
            .map(|r| {
                let l = if r.overdamped {
                    "overdamped".to_string()
                } else {
                    label(&r.kinetic, &[0.0; STRAIN_GROUPS.len()], 1.0)
                };
                (r, l)
            })
            .collect();
        (Some(labelled), Some(t1.elapsed().as_secs_f64()))
    } else {
        (None, None)
    };
    let band = contact_band(&info, 0.8);
    let summary = ModalSummary {
        title: title.to_string(),
        dof_count: lin.n_dofs(),
        rail_modes: sys.track.n_modes(),
        sleepers: sys.track.n_sleepers(),
        modes_listed: info.len(),
        max_frequency_hz: max_hz,
        named_modes: named_modes(&info)
            .into_iter()
            .map(|m| NamedMode {
                label: m.label.clone(),
                mode: m.mode,
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
            })
            .collect(),
        contact_band_hz: band.map(|b| (b.0, b.1)),
        contact_mean_frequency_hz: band.map(|b| b.2),
        contact_tangent_stiffness_n_per_m: lin.contacts.iter().map(|c| c.stiffness).collect(),
        undamped_time_s: undamped_time,
        damped_time_s: damped_time,
        damped_roots: droots.as_ref().map_or(0, |d| d.len()),
        overdamped_roots: droots
            .as_ref()
            .map_or(0, |d| d.iter().filter(|r| r.0.overdamped).count()),
    };
    Ok((
        lin,
        ModalResult {
            modes,
            info,
            damped: droots,
            summary,
        },
    ))
}

/// Stage modes.csv, damped_modes.csv, modes.json and the figures.
pub fn stage(sys: &System, res: &ModalResult, dir: &Path, staged: &mut Staged) -> Result<()> {
    let mut names: Vec<String> = ["mode", "frequency_hz", "damping_ratio"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    names.extend(KINETIC_GROUPS.iter().map(|g| format!("kinetic_{g}")));
    names.extend(STRAIN_GROUPS.iter().map(|g| format!("strain_{g}")));
    names.push("sleeper_node_ratio".into());
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = names.clone();
    header.insert(3, "label".into());
    w.write_record(&header)?;
    for m in &res.info {
        let mut row = vec![
            m.mode.to_string(),
            format!("{:.6}", m.frequency_hz),
            format!("{:.6}", m.damping_ratio),
            m.label.clone(),
        ];
        row.extend(m.kinetic.iter().chain(&m.strain).map(|v| format!("{v:.5}")));
        row.push(format!("{:.5}", m.sleeper_node_ratio));
        w.write_record(&row)?;
    }
    staged.write(
        &dir.join("modes.csv"),
        &w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?;
    if let Some(d) = &res.damped {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut h = vec![
            "root".to_string(),
            "frequency_hz".into(),
            "damping_ratio".into(),
            "damped_frequency_hz".into(),
            "overdamped".into(),
            "label".into(),
        ];
        h.extend(KINETIC_GROUPS.iter().map(|g| format!("kinetic_{g}")));
        w.write_record(&h)?;
        for (k, (r, l)) in d.iter().enumerate() {
            let mut row = vec![
                (k + 1).to_string(),
                format!("{:.6}", r.frequency_hz),
                format!("{:.6}", r.damping_ratio),
                format!("{:.6}", r.damped_frequency_hz),
                r.overdamped.to_string(),
                l.clone(),
            ];
            row.extend(r.kinetic.iter().map(|v| format!("{v:.5}")));
            w.write_record(&row)?;
        }
        staged.write(
            &dir.join("damped_modes.csv"),
            &w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
        )?;
    }
    staged.write(
        &dir.join("modes.json"),
        serde_json::to_string_pretty(&res.summary)?.as_bytes(),
    )?;
    for (name, chart) in charts(sys, res) {
        render(&chart, &dir.join(name), staged)?;
    }
    Ok(())
}

fn category(label: &str) -> usize {
    if label.starts_with("car body") || label.starts_with("bogie") {
        0
    } else if label.contains("wheelset") {
        1
    } else if label.contains("rail") || label.contains("pinned") {
        2
    } else {
        3
    }
}

fn charts(sys: &System, res: &ModalResult) -> Vec<(String, Chart)> {
    let mut out = Vec::new();
    let cats = [
        "wagon body and bogies",
        "wheelsets on track",
        "rail",
        "track bed",
    ];
    let mut chart = Chart::new(
        &format!("{}: natural frequencies", res.summary.title),
        "Mode number",
        "Frequency (Hz)",
    )
    .log(false, true);
    for (c, name) in cats.iter().enumerate() {
        let (x, y): (Vec<f64>, Vec<f64>) = res
            .info
            .iter()
            .filter(|m| category(&m.label) == c)
            .map(|m| (m.mode as f64, m.frequency_hz))
            .unzip();
        if !x.is_empty() {
            chart = chart.with_points(name, &x, &y);
        }
    }
    for m in named_modes(&res.info) {
        chart = chart.annotate(
            m.mode as f64 + 8.0,
            m.frequency_hz,
            &format!("{} {:.1} Hz", m.label, m.frequency_hz),
        );
    }
    out.push(("mode_frequencies".to_string(), chart));
    // Contact-spring share per mode.
    let (x, y): (Vec<f64>, Vec<f64>) = res
        .info
        .iter()
        .map(|m| (m.frequency_hz.max(1e-3), m.contact_share))
        .unzip();
    out.push((
        "mode_contact_share".to_string(),
        Chart::new(
            "Share of modal strain energy in the wheel-rail contact springs",
            "Frequency (Hz)",
            "Contact-spring share (-)",
        )
        .log(true, false)
        .with_points("mode", &x, &y),
    ));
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

/// Mode shape along the track: rail deflection, bed layers at the sleepers,
/// and the wagon's rigid bodies and wheels at their positions (normalised to
/// the largest absolute value).
fn shape_chart(sys: &System, res: &ModalResult, k: usize) -> Chart {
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
    let x0 = sys.start_position;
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
        for (b, c) in [(2usize, -lc), (4, lc)] {
            let xb = [c - lw, c + lw];
            wagon.push((
                format!("bogie {}", b / 2),
                xb.iter().map(|x| x0 + x).collect(),
                xb.iter().map(|x| phi[b] - (x - c) * phi[b + 1]).collect(),
            ));
        }
    }
    let wx: Vec<f64> = veh.wheel_offsets.iter().map(|x| x0 + x).collect();
    let wy: Vec<f64> = veh.wheel_dofs.iter().map(|&d| phi[d]).collect();
    let mut scale = rail
        .iter()
        .chain(layers.iter().flatten())
        .chain(&wy)
        .map(|v| v.abs())
        .fold(0.0, f64::max);
    for (_, _, y) in &wagon {
        scale = y.iter().map(|v| v.abs()).fold(scale, f64::max);
    }
    let s = 1.0 / scale.max(1e-300);
    let m = &res.info[k];
    let mut c = Chart::new(
        &format!("Mode {}: {:.2} Hz, {}", m.mode, m.frequency_hz, m.label),
        "Position along the track (m)",
        "Normalised displacement, downward (-)",
    )
    .with("rail", &xs, &rail.iter().map(|v| v * s).collect::<Vec<_>>());
    for (l, name) in layers.iter().zip(["sleepers", "ballast", "subballast"]) {
        c = c.with(
            name,
            &track.sleeper_positions,
            &l.iter().map(|v| v * s).collect::<Vec<_>>(),
        );
    }
    for (name, x, y) in wagon {
        c = c.with(&name, &x, &y.iter().map(|v| v * s).collect::<Vec<_>>());
    }
    c.with_points("wheels", &wx, &wy.iter().map(|v| v * s).collect::<Vec<_>>())
}

pub fn main(
    scenario: &Path,
    out: Option<PathBuf>,
    set: &[String],
    max_hz: f64,
    damped: bool,
    quiet: bool,
) -> Result<()> {
    let sc = Scenario::load(scenario, set)?;
    let model = sc.build()?;
    let sys = &model.system;
    if !quiet {
        eprintln!(
            "eigenanalysis of {} DOF{}...",
            sys.n_dofs(),
            if damped {
                " (undamped and state-space)"
            } else {
                ""
            }
        );
    }
    let (_, res) = compute(sys, &sc.title, max_hz, damped)?;
    let dir = out.unwrap_or_else(|| super::run::default_out(scenario));
    let mut staged = Staged::new();
    stage(sys, &res, &dir, &mut staged)?;
    let files = staged.commit()?;
    if !quiet {
        println!("{}", sc.title);
        println!(
            "  {} DOF, {} modes below {max_hz} Hz (undamped: {:.2} s{})",
            res.summary.dof_count,
            res.info.len(),
            res.summary.undamped_time_s,
            res.summary
                .damped_time_s
                .map(|t| format!(", state space: {t:.2} s"))
                .unwrap_or_default()
        );
        for m in &res.summary.named_modes {
            println!(
                "  {:>9.2} Hz  ζ = {:.3}  {} (mode {})",
                m.frequency_hz, m.damping_ratio, m.label, m.mode
            );
        }
        if let (Some((a, b)), Some(f)) = (
            res.summary.contact_band_hz,
            res.summary.contact_mean_frequency_hz,
        ) {
            println!("  contact-spring energy: 80 % in {a:.0}–{b:.0} Hz (mean {f:.0} Hz)");
        }
        println!("  wrote {} files to {}", files.len(), dir.display());
    }
    Ok(())
}
