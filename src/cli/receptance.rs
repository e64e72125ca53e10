//! `trackdyn receptance`: frequency response of the track and of the
//! coupled system at a wheel, with labelled resonance peaks.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use num_complex::Complex64;
use serde::Serialize;

use trackdyn::analysis::modes::{describe, undamped_modes};
use trackdyn::analysis::receptance::{
    coupled_receptance, log_grid, peaks, track_receptance, Peak, Response, TrackPoint,
};
use trackdyn::model::rail::pinned_pinned_frequency_hz;
use trackdyn::output::{csv_table, Staged};
use trackdyn::plot::{render, Chart};
use trackdyn::scenario::Scenario;

#[derive(Debug, Serialize)]
pub struct ReceptanceSummary {
    title: String,
    frequencies: usize,
    f_min_hz: f64,
    f_max_hz: f64,
    pinned_pinned_estimate_hz: f64,
    track_time_s: f64,
    coupled_time_s: f64,
    peaks: Vec<(String, Vec<Peak>)>,
}

pub fn main(
    scenario: &Path,
    out: Option<PathBuf>,
    set: &[String],
    grid: (f64, f64, usize),
    quiet: bool,
) -> Result<()> {
    let sc = Scenario::load(scenario, set)?;
    let model = sc.build()?;
    let dir = out.unwrap_or_else(|| super::run::default_out(scenario));
    let mut staged = Staged::new();
    let summary = stage(&model.system, &sc.title, grid, &dir, &mut staged)?;
    let files = staged.commit()?;
    if !quiet {
        println!("{}", sc.title);
        println!(
            "  {} frequencies {:.0}–{:.0} Hz: track {:.2} s, coupled {:.2} s",
            summary.frequencies,
            summary.f_min_hz,
            summary.f_max_hz,
            summary.track_time_s,
            summary.coupled_time_s
        );
        for (name, ps) in &summary.peaks {
            for p in ps {
                println!(
                    "  {name:>22}: {:8.1} Hz  {:.3e} m/N  {}",
                    p.frequency_hz, p.magnitude_m_per_n, p.label
                );
            }
        }
        println!("  wrote {} files to {}", files.len(), dir.display());
    }
    Ok(())
}

/// Log-log magnitude and semi-log phase charts of several responses, the
/// magnitude annotated at the given peaks (with their labels if `labels`).
fn magnitude_phase(
    title: &str,
    phase_title: &str,
    series: &[(String, Vec<Complex64>)],
    freqs: &[f64],
    peaks: &[&Peak],
    labels: bool,
) -> (Chart, Chart) {
    let mut m = Chart::new(title, "Frequency (Hz)", "Receptance (m/N)").log(true, true);
    let mut p = Chart::new(phase_title, "Frequency (Hz)", "Phase (deg)").log(true, false);
    for (name, hs) in series {
        let label = name.replace('_', " ");
        m = m.with(
            &label,
            freqs,
            &hs.iter().map(|v| v.norm()).collect::<Vec<_>>(),
        );
        p = p.with(
            &label,
            freqs,
            &hs.iter().map(|v| v.arg().to_degrees()).collect::<Vec<_>>(),
        );
    }
    for pk in peaks {
        let text = if labels {
            format!("{:.0} Hz {}", pk.frequency_hz, pk.label)
        } else {
            format!("{:.1} Hz", pk.frequency_hz)
        };
        m = m.annotate(pk.frequency_hz * 1.05, pk.magnitude_m_per_n * 1.1, &text);
    }
    (m, p)
}

pub fn stage(
    sys: &trackdyn::model::system::System,
    title: &str,
    grid: (f64, f64, usize),
    dir: &Path,
    staged: &mut Staged,
) -> Result<ReceptanceSummary> {
    let (f0, f1, n) = grid;
    anyhow::ensure!(
        f0 > 0.0 && f1 > f0 && n >= 2,
        "need 0 < --f-min-hz < --f-max-hz and --points >= 2 (got {f0}, {f1}, {n})"
    );
    let track = &sys.track;
    let freqs = log_grid(f0, f1, n);
    let d = track.sleeper_positions[1] - track.sleeper_positions[0];
    let i_mid = track.n_sleepers() / 2;
    let above = track.sleeper_positions[i_mid];
    let mid = above - d / 2.0;
    let points = vec![
        TrackPoint {
            name: "rail_midspan".into(),
            force_at: mid,
            response: Response::Rail(mid),
        },
        TrackPoint {
            name: "rail_above_sleeper".into(),
            force_at: above,
            response: Response::Rail(above),
        },
        TrackPoint {
            name: "sleeper_transfer".into(),
            force_at: above,
            response: Response::Sleeper(i_mid),
        },
    ];
    let t0 = Instant::now();
    let h = track_receptance(track, &points, &freqs);
    let track_time = t0.elapsed().as_secs_f64();
    let lin = sys.linearise(0.0);
    let lead = sys.n_wheels() - 1;
    let t1 = Instant::now();
    let (hw, hr) = coupled_receptance(sys, &lin, lead, &freqs);
    let coupled_time = t1.elapsed().as_secs_f64();
    let modes = undamped_modes(&lin)?;
    let info = describe(sys, &lin, &modes, f1 * 1.2);
    let fpp = pinned_pinned_frequency_hz(track.rail.section, d);

    let mut series: Vec<(String, Vec<Complex64>)> =
        points.iter().map(|p| p.name.clone()).zip(h).collect();
    series.push((format!("wheel{}", lead + 1), hw));
    series.push((format!("rail_under_wheel{}", lead + 1), hr));
    // Peaks and their labels.
    let mut all_peaks = Vec::new();
    for (name, hs) in &series {
        if name == "sleeper_transfer" {
            continue;
        }
        let ps: Vec<Peak> = peaks(&freqs, hs, 1.05)
            .into_iter()
            .map(|(k, f)| {
                let label = if name.starts_with("rail_midspan") || name.starts_with("rail_above") {
                    let ratio_pp = series[0].1[k].norm() / series[1].1[k].norm();
                    let transfer = series[2].1[k].norm() / series[1].1[k].norm();
                    if (f / fpp - 1.0).abs() < 0.05 && ratio_pp > 2.0 {
                        "pinned-pinned (mid-span only)".to_string()
                    } else if transfer > 0.5 {
                        "track on ballast (rail and sleepers in phase)".to_string()
                    } else if f < fpp {
                        "rail on pads (rail against sleepers)".to_string()
                    } else {
                        "rail bending (above pinned-pinned)".to_string()
                    }
                } else {
                    info.iter()
                        .min_by(|a, b| {
                            (a.frequency_hz - f)
                                .abs()
                                .total_cmp(&(b.frequency_hz - f).abs())
                        })
                        .map(|m| format!("{} (mode {}, {:.1} Hz)", m.label, m.mode, m.frequency_hz))
                        .unwrap_or_default()
                };
                Peak {
                    frequency_hz: f,
                    magnitude_m_per_n: hs[k].norm(),
                    label,
                }
            })
            .collect();
        all_peaks.push((name.clone(), ps));
    }
    // Tables.
    let mut names = vec!["frequency_hz".to_string()];
    for (name, _) in &series {
        names.push(format!("{name}_magnitude_m_per_n"));
        names.push(format!("{name}_phase_deg"));
    }
    let rows = (0..n).map(|k| {
        let mut r = vec![freqs[k]];
        for (_, hs) in &series {
            r.push(hs[k].norm());
            r.push(hs[k].arg().to_degrees());
        }
        r
    });
    staged.write(&dir.join("receptance.csv"), &csv_table(&names, rows)?)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["response", "frequency_hz", "magnitude_m_per_n", "label"])?;
    for (name, ps) in &all_peaks {
        for p in ps {
            w.write_record([
                name.clone(),
                format!("{:.4}", p.frequency_hz),
                format!("{:.6e}", p.magnitude_m_per_n),
                p.label.clone(),
            ])?;
        }
    }
    staged.write(
        &dir.join("receptance_peaks.csv"),
        &w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?;
    // Figures.
    let track_peaks: Vec<&Peak> = all_peaks
        .iter()
        .filter(|(n, _)| n.starts_with("rail_midspan"))
        .flat_map(|(_, ps)| ps)
        .collect();
    let (tm, tp) = magnitude_phase(
        &format!("{title}: track receptance"),
        "Track receptance: phase",
        &series[..3],
        &freqs,
        &track_peaks,
        true,
    );
    let wheel_peaks: Vec<&Peak> = all_peaks
        .iter()
        .filter(|(n, _)| n.starts_with("wheel"))
        .flat_map(|(_, ps)| ps)
        .take(8)
        .collect();
    let (cm, cp) = magnitude_phase(
        &format!("{title}: coupled receptance at wheel {}", lead + 1),
        &format!("Coupled receptance at wheel {}: phase", lead + 1),
        &series[3..],
        &freqs,
        &wheel_peaks,
        false,
    );
    render(&tm, &dir.join("receptance_track"), staged)?;
    render(&tp, &dir.join("receptance_track_phase"), staged)?;
    render(&cm, &dir.join("receptance_coupled"), staged)?;
    render(&cp, &dir.join("receptance_coupled_phase"), staged)?;
    let summary = ReceptanceSummary {
        title: title.to_string(),
        frequencies: n,
        f_min_hz: f0,
        f_max_hz: f1,
        pinned_pinned_estimate_hz: fpp,
        track_time_s: track_time,
        coupled_time_s: coupled_time,
        peaks: all_peaks,
    };
    staged.write(
        &dir.join("receptance.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    Ok(summary)
}
