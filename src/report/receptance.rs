//! The outputs of `receptance`: `receptance.csv`, `receptance_peaks.csv`,
//! `receptance.json` and log-log magnitude and phase plots.

use num_complex::Complex64;
use serde::Serialize;

use crate::analysis::decay::TrackDecay;
use crate::analysis::receptance::{Peak, ReceptanceAnalysis};
use crate::error::Result;
use crate::plot::FigureFiles;
use crate::plot::{render, Chart};
use crate::report::Tables;

/// The numbers of `receptance.json`.
#[derive(Debug, Serialize)]
pub struct ReceptanceSummary {
    /// Scenario title.
    pub title: String,
    /// Number of frequencies.
    pub frequencies: usize,
    /// Lowest frequency (Hz).
    pub f_min_hz: f64,
    /// Highest frequency (Hz).
    pub f_max_hz: f64,
    /// Pinned-pinned frequency from the Timoshenko formula (Hz).
    pub pinned_pinned_estimate_hz: f64,
    /// Where the track's responses are (`rail_midspan`, `rail_above_sleeper`
    /// and `sleeper_transfer`): the sleeper (1-based) and the two points (m).
    pub sleeper: usize,
    /// Position of the above-sleeper point (m).
    pub above_sleeper_m: f64,
    /// Position of the mid-span point (m).
    pub midspan_m: f64,
    /// Named peaks of each receptance.
    pub peaks: Vec<(String, Vec<Peak>)>,
    /// The EN 15461 track decay rate per one-third-octave band, when the
    /// modelled track holds its grid (see [`TrackDecay`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decay_rate: Option<TrackDecay>,
    /// What the command warned of (a grid beyond the resolved frequency).
    pub warnings: Vec<String>,
}

/// A column name as a legend entry: words apart, a trailing wheel number
/// apart ("rail_under_wheel4" → "rail under wheel 4"; a train's
/// "wheel_v1a4" → "wheel v1a4").
fn legend_name(name: &str) -> String {
    let words = name.replace('_', " ");
    let digits = words.len() - words.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if digits > 0 && words[..words.len() - digits].ends_with("wheel") {
        let (a, b) = words.split_at(words.len() - digits);
        format!("{a} {b}")
    } else {
        words
    }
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
        let label = legend_name(name);
        m = m.with(
            &label,
            freqs,
            &hs.iter().map(|v| v.norm()).collect::<Vec<_>>(),
        );
        // A wrap (a jump past ±180°) is a gap in the line, not a
        // vertical stroke across the chart.
        let deg: Vec<f64> = hs.iter().map(|v| v.arg().to_degrees()).collect();
        let mut broken = Vec::with_capacity(deg.len());
        let mut fr = Vec::with_capacity(deg.len());
        for (k, d) in deg.iter().enumerate() {
            if k > 0 && (d - deg[k - 1]).abs() > 180.0 {
                broken.push(f64::NAN);
                fr.push(f64::NAN);
            }
            broken.push(*d);
            fr.push(freqs[k]);
        }
        p = p.with(&label, &fr, &broken);
    }
    for pk in peaks {
        let text = if labels {
            // The label without its parenthesis (in receptance.csv whole).
            let short = pk.label.split(" (").next().unwrap_or(&pk.label);
            format!("{:.0} Hz {short}", pk.frequency_hz)
        } else {
            format!("{:.1} Hz", pk.frequency_hz)
        };
        m = m.annotate(pk.frequency_hz, pk.magnitude_m_per_n, &text);
    }
    (m, p)
}

/// Write the tables and figures of `res` (and of the decay rate `decay`:
/// `decay_rate.csv`/`.npy` and the `decay_rate` figure) into `dir`;
/// `warnings` go into `receptance.json`.
pub fn write(
    title: &str,
    res: &ReceptanceAnalysis,
    decay: Option<&TrackDecay>,
    warnings: &[String],
    dir: &mut dyn FigureFiles,
) -> Result<ReceptanceSummary> {
    let freqs = &res.freqs;
    let n = freqs.len();
    let series = &res.series;
    let all_peaks = &res.peaks;
    let lead = res.wheel;
    let mut names = vec!["frequency_hz".to_string()];
    for (name, _) in series {
        names.push(format!("{name}_magnitude_m_per_n"));
        names.push(format!("{name}_phase_deg"));
    }
    let mut rows = (0..n).map(|k| {
        let mut r = vec![freqs[k]];
        for (_, hs) in series {
            r.push(hs[k].norm());
            r.push(hs[k].arg().to_degrees());
        }
        r
    });
    dir.write_table("receptance", &names, &mut rows)?;
    let mut rows = Vec::new();
    for (name, ps) in all_peaks {
        for p in ps {
            rows.push(vec![
                name.clone(),
                format!("{:.4}", p.frequency_hz),
                format!("{:.6e}", p.magnitude_m_per_n),
                p.label.clone(),
            ]);
        }
    }
    dir.write_records(
        "receptance_peaks",
        &["response", "frequency_hz", "magnitude_m_per_n", "label"],
        &rows,
    )?;
    let track_peaks: Vec<&Peak> = all_peaks
        .iter()
        .filter(|(n, _)| n.starts_with("rail_midspan"))
        .flat_map(|(_, ps)| ps)
        .collect();
    let (tm, tp) = magnitude_phase(
        &format!("{title}: track receptance"),
        "Track receptance: phase",
        &series[..3],
        freqs,
        &track_peaks,
        true,
    );
    let wheel_peaks: Vec<&Peak> = all_peaks
        .iter()
        .filter(|(n, _)| n.starts_with("wheel"))
        .flat_map(|(_, ps)| ps)
        .take(8)
        .collect();
    // The wheel as its series names it: 4 for one vehicle, v1a4 in a train.
    let wheel = series
        .get(3)
        .map(|s| {
            s.0.trim_start_matches("wheel")
                .trim_start_matches('_')
                .to_string()
        })
        .unwrap_or_else(|| (lead + 1).to_string());
    let (cm, cp) = magnitude_phase(
        &format!("{title}: coupled receptance at wheel {wheel}"),
        &format!("Coupled receptance at wheel {wheel}: phase"),
        &series[3..],
        freqs,
        &wheel_peaks,
        false,
    );
    render(&tm, "receptance_track", dir)?;
    render(&tp, "receptance_track_phase", dir)?;
    render(&cm, "receptance_coupled", dir)?;
    render(&cp, "receptance_coupled_phase", dir)?;
    if let Some(d) = decay {
        write_decay(title, d, res.pinned_pinned_estimate_hz, dir)?;
    }
    let summary = ReceptanceSummary {
        title: title.to_string(),
        frequencies: n,
        f_min_hz: res.grid.0,
        f_max_hz: res.grid.1,
        pinned_pinned_estimate_hz: res.pinned_pinned_estimate_hz,
        sleeper: res.sleeper,
        above_sleeper_m: res.above_sleeper_m,
        midspan_m: res.midspan_m,
        peaks: all_peaks.clone(),
        decay_rate: decay.cloned(),
        warnings: warnings.to_vec(),
    };
    dir.write_json("receptance.json", &summary)?;
    dir.write_json(
        "timing.json",
        &serde_json::json!({
            "track_time_s": res.track_time_s,
            "coupled_time_s": res.coupled_time_s,
        }),
    )?;
    Ok(summary)
}

/// `decay_rate.csv` (nominal band, exact centre, dB/m) and its figure, the
/// band of the pinned-pinned frequency `fpp` (Hz) marked.
fn write_decay(title: &str, d: &TrackDecay, fpp: f64, dir: &mut dyn FigureFiles) -> Result<()> {
    let names = ["band_hz", "centre_hz", "decay_rate_db_per_m"].map(String::from);
    let mut rows = (0..d.bands_hz.len())
        .map(|k| vec![d.nominal_bands_hz[k], d.bands_hz[k], d.decay_db_per_m[k]]);
    dir.write_table("decay_rate", &names, &mut rows)?;
    let reach = d.positions_spans.last().copied().unwrap_or(0.0);
    let mut chart = Chart::new(
        &format!(
            "{title}: track decay rate (EN 15461, {} points to {reach} spans)",
            d.positions_m.len()
        ),
        "One-third-octave band (Hz)",
        "Decay rate (dB/m)",
    )
    .log(true, true)
    .with(
        &format!("excited at {:.3} m", d.excitation_m),
        &d.nominal_bands_hz,
        &d.decay_db_per_m,
    );
    let band = d
        .bands_hz
        .iter()
        .position(|&f| (f / fpp).log10().abs() <= 0.05);
    if let Some(k) = band {
        chart = chart.annotate(
            d.nominal_bands_hz[k],
            d.decay_db_per_m[k],
            &format!("pinned-pinned ({fpp:.0} Hz)"),
        );
    }
    render(&chart, "decay_rate", dir)
}

#[cfg(test)]
mod tests {
    #[test]
    fn legend_names() {
        assert_eq!(
            super::legend_name("rail_under_wheel4"),
            "rail under wheel 4"
        );
        assert_eq!(super::legend_name("wheel12"), "wheel 12");
        assert_eq!(super::legend_name("rail_midspan"), "rail midspan");
        assert_eq!(
            super::legend_name("rail_under_wheel_v1a4"),
            "rail under wheel v1a4"
        );
    }
}
