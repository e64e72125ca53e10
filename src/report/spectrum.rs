//! What `trackdyn spectrum` writes: `spectrum.csv` (PSD of every signal),
//! `bands.csv` (one-third-octave levels), `peaks.json` (named peaks),
//! `spectrum.json` (settings, references, rms, the comparison),
//! `prediction.csv` and `comparison.csv` with a prediction, figures (each
//! PSD with its named peaks, time domain over prediction, band levels) and
//! `report.md` tying them together.

use std::fmt::Write as _;

use serde::Serialize;

use crate::analysis::peak_names::Reference;
use crate::analysis::response_spectra::{predicted_for, ResponseSpectra, SignalComparison};
use crate::error::Result;
use crate::plot::FigureFiles;
use crate::plot::{render, render_figure, Chart, Figure};
use crate::report::Tables;
use crate::results::channel::Channel;

/// The numbers of `spectrum.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SpectrumSummary<'a> {
    /// Scenario title.
    pub title: &'a str,
    /// Resolved operating values in words.
    pub subtitle: &'a str,
    /// The spectral settings.
    pub settings: &'a crate::analysis::response_spectra::SpectralSettings,
    /// Sampling rate of the history (Hz).
    pub sampling_rate_hz: f64,
    /// Frequency resolution (Hz).
    pub frequency_resolution_hz: f64,
    /// Number of Welch segments averaged.
    pub segments_averaged: usize,
    /// The natural frequencies the peaks are named from.
    pub references: &'a [Reference],
    /// Per signal: RMS and levels.
    pub signals: Vec<SignalNumbers>,
    /// Time domain against the prediction.
    pub comparisons: &'a [SignalComparison],
    /// Wheel positions within a bay the prediction averages over.
    pub prediction_positions: Option<usize>,
    /// The scenario's warnings (as `summary.json` of a run has them).
    pub warnings: &'a [String],
}

/// Per signal: its rms over the analysis range and its unit.
#[derive(Debug, Clone, Serialize)]
pub struct SignalNumbers {
    /// Name of the signal.
    pub signal: String,
    /// Its unit.
    pub unit: String,
    /// RMS over the settled part (signal units).
    pub rms: f64,
    /// rms from 0 to the Nyquist frequency, and above the analysis range.
    pub rms_total: f64,
    /// RMS above the reported frequency range (signal units).
    pub rms_above_range: f64,
    /// The largest Welch segment rms over the smallest (`null`: a silent
    /// segment), and whether that makes it a steady state.
    pub segment_rms_ratio: Option<f64>,
    /// Whether the signal passed the stationarity check.
    pub stationary: bool,
    /// The dB reference of its band levels.
    pub band_level_reference: String,
}

fn short(name: &str) -> String {
    name.replace("_m_per_s2", "")
        .replace("_n", "")
        .replace("_m", "")
}

/// PSD charts show at most 12 decades below the largest value (an
/// amplitude ratio of 10⁶): the rough-track study's rail displacement
/// spans 24, and the 15 decades of its floor squeezed the roughness band
/// into the top quarter. The data keep their full range in `spectrum.csv`.
const PSD_DECADES: f64 = 12.0;

/// Most peaks labelled on a PSD chart, by prominence.
const PSD_LABELS: usize = 6;

/// The lowest y of a PSD chart of `ys` (positive values), `None` when they
/// span less than [`PSD_DECADES`].
fn psd_floor(ys: &[f64]) -> Option<f64> {
    let pos = ys.iter().copied().filter(|v| v.is_finite() && *v > 0.0);
    let (lo, hi) = pos.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let floor = hi * 10f64.powf(-PSD_DECADES);
    (hi > 0.0 && lo < floor).then_some(floor)
}

/// A signal's name in words for a figure title: the unit suffix dropped,
/// a trailing `_w<N>` or a train's `_v<K>a<N>` read as the wheel
/// (`wheel_acceleration_m_per_s2_w4`
/// → "wheel acceleration at wheel 4", `sleeper_acceleration_m_per_s2` →
/// "sleeper acceleration").
fn words(name: &str) -> String {
    let digits = |n: &str| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit());
    // `_w4` (one vehicle) or `_v2a4` (a train's vehicle 2, axle 4).
    let (stem, wheel) = match name.rsplit_once('_') {
        Some((a, n)) if n.strip_prefix('w').is_some_and(digits) => {
            (a, Some(format!("wheel {}", &n[1..])))
        }
        Some((a, n))
            if n.strip_prefix('v')
                .and_then(|r| r.split_once('a'))
                .is_some_and(|(v, x)| digits(v) && digits(x)) =>
        {
            (a, Some(n.to_string()))
        }
        _ => (name, None),
    };
    let text = crate::scenario::annotate::key_words(stem);
    match wheel {
        Some(n) => format!("{text} at {n}"),
        None => text,
    }
}

/// Write every output of a spectral analysis into `dir`; `heading` titles
/// the figures and the report; `warnings` (the scenario's) and the
/// analysis's own ([`ResponseSpectra::warnings`]) go into `spectrum.json`
/// and `report.md`.
pub fn write(
    spectra: &ResponseSpectra,
    title: &str,
    subtitle: &str,
    warnings: &[String],
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    let heading = super::heading(title, subtitle);
    let warnings: Vec<String> = warnings.iter().chain(&spectra.warnings).cloned().collect();
    let warnings = &warnings[..];
    let s = &spectra.signals;
    let Some(first) = s.first() else {
        return Ok(());
    };
    let (f0, f1) = (spectra.settings.f_min_hz, spectra.settings.f_max_hz);
    // spectrum.csv: the bins in the analysis range.
    let f = &first.psd.frequency_hz;
    let ks: Vec<usize> = (0..f.len()).filter(|&k| f[k] >= f0 && f[k] <= f1).collect();
    let mut names = vec!["frequency_hz".to_string()];
    names.extend(s.iter().map(|x| x.psd_name.clone()));
    dir.write_table(
        "spectrum",
        &names,
        &mut ks.iter().map(|&k| {
            let mut row = vec![f[k]];
            row.extend(s.iter().map(|x| x.psd.psd[k]));
            row
        }),
    )?;
    // bands.csv: one row per band, one level column per signal.
    let mut bnames = vec![
        "nominal_hz".to_string(),
        "centre_hz".into(),
        "lower_hz".into(),
        "upper_hz".into(),
    ];
    bnames.extend(s.iter().map(|x| {
        format!(
            "{}_level_db_re_{}",
            x.signal,
            x.reference_words
                .replace(' ', "_")
                .replace('µ', "u")
                .replace("/s²", "_per_s2")
        )
    }));
    dir.write_table(
        "bands",
        &bnames,
        &mut first.bands.iter().enumerate().map(|(i, b)| {
            let mut row = vec![b.nominal_hz, b.centre_hz, b.lower_hz, b.upper_hz];
            row.extend(s.iter().map(|x| x.bands[i].level_db));
            row
        }),
    )?;
    #[derive(Serialize)]
    struct PeaksOf<'a> {
        signal: &'a str,
        psd_unit: &'a str,
        level_reference: &'a str,
        peaks: &'a [crate::analysis::response_spectra::NamedPeak],
    }
    let peaks: Vec<PeaksOf> = s
        .iter()
        .map(|x| PeaksOf {
            signal: &x.signal,
            psd_unit: &x.psd_unit,
            level_reference: &x.reference_words,
            peaks: &x.peaks,
        })
        .collect();
    dir.write_json("peaks.json", &peaks)?;
    let summary = SpectrumSummary {
        title,
        subtitle,
        settings: &spectra.settings,
        sampling_rate_hz: first.psd.fs,
        frequency_resolution_hz: first.psd.df(),
        segments_averaged: first.psd.segments,
        references: &spectra.references,
        signals: s
            .iter()
            .map(|x| SignalNumbers {
                signal: x.signal.clone(),
                unit: x.unit.clone(),
                rms: x.rms,
                rms_total: x.rms_total,
                rms_above_range: x.rms_above_range,
                segment_rms_ratio: x.segment_rms_ratio,
                stationary: x.stationary,
                band_level_reference: x.reference_words.clone(),
            })
            .collect(),
        comparisons: &spectra.comparisons,
        prediction_positions: spectra.prediction.as_ref().map(|p| p.positions),
        warnings,
    };
    dir.write_json("spectrum.json", &summary)?;

    // Figures: each PSD with its named peaks; band levels.
    for x in s {
        let y: Vec<f64> = ks.iter().map(|&k| x.psd.psd[k]).collect();
        let xs: Vec<f64> = ks.iter().map(|&k| f[k]).collect();
        let mut chart = Chart::new(
            &format!("{heading}: PSD of the {}", words(&x.signal)),
            "Frequency (Hz)",
            &format!("PSD ({})", x.psd_unit),
        )
        .log(true, true)
        .with("time domain (Welch)", &xs, &y);
        let floor = psd_floor(&y);
        if let Some(floor) = floor {
            chart = chart.y_floor(floor);
        }
        // Peaks below the drawn floor (a factor 10 above it: a marker's
        // own size) would sit on the frame: marked and named in peaks.json
        // only.
        let shown = |p: &&crate::analysis::response_spectra::NamedPeak| {
            floor.is_none_or(|fl| p.psd > 10.0 * fl)
        };
        let (pf, pv): (Vec<f64>, Vec<f64>) = x
            .peaks
            .iter()
            .filter(shown)
            .map(|p| (p.frequency_hz, p.psd))
            .unzip();
        if !pf.is_empty() {
            chart = chart.with_points("peaks", &pf, &pv);
        }
        // At most PSD_LABELS named peaks labelled (all are marked, and
        // named in peaks.json): eleven labels with their leaders hid the
        // rail acceleration's spectrum. Resonances and the first three
        // harmonics first, then by prominence.
        let high_harmonic = |name: &str| {
            name.split_once(" × ")
                .and_then(|(k, _)| k.parse::<usize>().ok())
                .is_some_and(|k| k > 3)
        };
        let mut named: Vec<_> = x
            .peaks
            .iter()
            .filter(|p| p.name.is_some())
            .filter(shown)
            .collect();
        named.sort_by(|a, b| {
            let rank = |p: &&crate::analysis::response_spectra::NamedPeak| {
                high_harmonic(p.name.as_deref().unwrap_or(""))
            };
            rank(a)
                .cmp(&rank(b))
                .then(b.prominence_db.total_cmp(&a.prominence_db))
        });
        for p in named.into_iter().take(PSD_LABELS) {
            let label = p.name.as_deref().unwrap_or("");
            let label = label.split(" (").next().unwrap_or(label);
            chart = chart.annotate(p.frequency_hz, p.psd, label);
        }
        render(&chart, &format!("psd_{}", short(&x.signal)), dir)?;
        let (bx, by): (Vec<f64>, Vec<f64>) = x
            .bands
            .iter()
            .flat_map(|b| [(b.lower_hz, b.level_db), (b.upper_hz, b.level_db)])
            .unzip();
        let title = format!(
            "{heading}: one-third-octave bands of the {}",
            words(&x.signal)
        );
        let mut bands = Chart::new(
            &title,
            "Frequency (Hz)",
            &format!("Band level (dB re {})", x.reference_words),
        )
        .log(true, false)
        .with("time domain", &bx, &by);
        let stem = format!("bands_{}", short(&x.signal));
        match spectra.comparisons.iter().find(|c| c.signal == x.signal) {
            // With a prediction: its band levels over the time domain's,
            // and below them the ratio in dB (all bins; off the
            // sleeper-passing lines), the harmonics' bands marked.
            Some(c) => {
                let mut px = Vec::new();
                let mut py = Vec::new();
                let (mut rx, mut ry, mut ox, mut oy, mut hx, mut hy) =
                    (vec![], vec![], vec![], vec![], vec![], vec![]);
                for b in &c.bands {
                    let Some(own) = x.bands.iter().find(|o| o.nominal_hz == b.nominal_hz) else {
                        continue;
                    };
                    // The level's reference: level = 10 log10(power / ref²).
                    let ref2 = own.power / 10f64.powf(own.level_db / 10.0);
                    if b.predicted > 0.0 && ref2 > 0.0 {
                        let l = 10.0 * (b.predicted / ref2).log10();
                        px.extend([own.lower_hz, own.upper_hz]);
                        py.extend([l, l]);
                    }
                    if b.ratio > 0.0 && b.ratio.is_finite() {
                        rx.push(own.centre_hz);
                        ry.push(10.0 * b.ratio.log10());
                        if b.sleeper_passing_harmonic {
                            hx.push(own.centre_hz);
                            hy.push(10.0 * b.ratio.log10());
                        }
                    }
                    if let Some(r) = b.ratio_off_lines.filter(|r| *r > 0.0 && r.is_finite()) {
                        ox.push(own.centre_hz);
                        oy.push(10.0 * r.log10());
                    }
                }
                // Steps drawn as separate segments: break between bands.
                bands = bands.with("prediction", &px, &py);
                let (x0, x1) = (
                    bx.first().copied().unwrap_or(1.0),
                    bx.last().copied().unwrap_or(10.0),
                );
                let mut ratio = Chart::new("", "Frequency (Hz)", "Time / prediction (dB)")
                    .log(true, false)
                    .x_range(x0, x1)
                    .with_markers("all bins", &rx, &ry)
                    .hline(0.0, "equal");
                if !ox.is_empty() {
                    ratio = ratio.with_markers("off the sleeper-passing lines", &ox, &oy);
                }
                if !hx.is_empty() {
                    ratio = ratio.with_points("band holds k V/d", &hx, &hy);
                }
                render_figure(&Figure::new(&title, vec![bands, ratio]), &stem, dir)?;
            }
            None => render(&bands, &stem, dir)?,
        }
    }

    // Prediction: the table, and each compared signal over it.
    if let Some(p) = &spectra.prediction {
        let nw = p.contact_force.len();
        let mut names = vec!["frequency_hz".to_string(), "roughness_psd_m2_per_hz".into()];
        for &wheel in p.wheels.iter().take(nw) {
            for c in [
                Channel::ContactForce { wheel },
                Channel::WheelDisplacement { wheel },
                Channel::WheelAcceleration { wheel },
                Channel::RailDisplacement { wheel },
            ] {
                names.push(c.psd_name());
            }
            names.push(format!(
                "rail_contact_point_acceleration_psd_m2_per_s4_per_hz_{}",
                wheel.label
            ));
        }
        dir.write_table(
            "prediction",
            &names,
            &mut (0..p.frequency_hz.len()).map(|k| {
                let mut row = vec![p.frequency_hz[k], p.roughness_m2_per_hz[k]];
                for j in 0..nw {
                    row.extend([
                        p.contact_force[j][k],
                        p.wheel_displacement[j][k],
                        p.wheel_acceleration[j][k],
                        p.rail_displacement[j][k],
                        p.rail_acceleration[j][k],
                    ]);
                }
                row
            }),
        )?;
        let mut rows = Vec::new();
        for c in &spectra.comparisons {
            for b in &c.bands {
                rows.push(vec![
                    c.signal.clone(),
                    format!("{}", b.nominal_hz),
                    format!("{:.6e}", b.time_domain),
                    format!("{:.6e}", b.predicted),
                    format!("{:.4}", b.ratio),
                    b.sleeper_passing_harmonic.to_string(),
                    b.ratio_off_lines
                        .map_or(String::new(), |r| format!("{r:.4}")),
                ]);
            }
        }
        dir.write_records(
            "comparison",
            &[
                "signal",
                "band_nominal_hz",
                "time_domain_band_power",
                "predicted_band_power",
                "ratio",
                "holds_sleeper_passing_harmonic",
                "ratio_off_sleeper_passing_lines",
            ],
            &rows,
        )?;
        // One figure per compared signal: the ones report.md shows.
        for c in &spectra.comparisons {
            let Some(x) = s.iter().find(|x| x.signal == c.signal) else {
                continue;
            };
            let Some(pred) = predicted_for(p, &x.channel) else {
                continue;
            };
            let xs: Vec<f64> = ks.iter().map(|&k| f[k]).collect();
            let y: Vec<f64> = ks.iter().map(|&k| x.psd.psd[k]).collect();
            let (pf, pp): (Vec<f64>, Vec<f64>) = p
                .frequency_hz
                .iter()
                .zip(pred)
                .filter(|(_, v)| **v > 0.0)
                .map(|(a, b)| (*a, *b))
                .unzip();
            let mut chart = Chart::new(
                &format!("{heading}: the {} and its prediction", words(&x.signal)),
                "Frequency (Hz)",
                &format!("PSD ({})", x.psd_unit),
            )
            .log(true, true)
            .with("time domain (Welch)", &xs, &y)
            .with("frequency-domain prediction", &pf, &pp);
            if let Some(floor) = psd_floor(&[y.as_slice(), pp.as_slice()].concat()) {
                chart = chart.y_floor(floor);
            }
            render(&chart, &format!("prediction_{}", short(&x.signal)), dir)?;
        }
    }
    dir.write(
        "report.md",
        report_md(spectra, title, subtitle, warnings).as_bytes(),
    )
}

fn report_md(r: &ResponseSpectra, title: &str, subtitle: &str, warnings: &[String]) -> String {
    let st = &r.settings;
    let mut m = String::new();
    let first = &r.signals[0];
    let _ = writeln!(m, "# Spectral report: {title}\n");
    let _ = writeln!(m, "{subtitle}\n");
    let _ = writeln!(
        m,
        "Steady state from t = {:.3} s; Welch (Hann, 50 % overlap, mean removed, one-sided density, as `scipy.signal.welch`) with segments of {} samples ({:.4} s, Δf = {:.4} Hz), {} averaged, sampled at {:.0} Hz. Analysis range {:.2}–{:.0} Hz. Peaks: prominence ≥ {} dB, the {} most prominent per signal, named within max(1.5 Δf, 1 %) of a kinematic frequency (of a harmonic at most a quarter of the harmonic spacing, and not at all where 1.5 Δf exceeds that) or 5 % of a natural frequency.\n",
        st.settle_s,
        st.nperseg,
        st.segment_s,
        first.psd.df(),
        first.psd.segments,
        first.psd.fs,
        st.f_min_hz,
        st.f_max_hz,
        st.prominence_db,
        st.max_peaks
    );
    if !warnings.is_empty() {
        let _ = writeln!(m, "## Warnings\n");
        for w in warnings {
            let _ = writeln!(m, "- {w}");
        }
        let _ = writeln!(m);
    }
    let _ = writeln!(m, "## Signals\n");
    let _ = writeln!(
        m,
        "| signal | rms | rms above {:.0} Hz | steady state | largest named peaks |",
        st.f_max_hz
    );
    let _ = writeln!(m, "|---|---|---|---|---|");
    for x in &r.signals {
        let mut named: Vec<_> = x.peaks.iter().filter(|p| p.name.is_some()).collect();
        named.sort_by(|a, b| b.psd.total_cmp(&a.psd));
        let names: Vec<String> = named
            .iter()
            .take(3)
            .map(|p| {
                format!(
                    "{:.1} Hz: {}",
                    p.frequency_hz,
                    p.name.as_deref().unwrap_or("")
                )
            })
            .collect();
        let steady = if x.stationary {
            "yes".to_string()
        } else {
            match x.segment_rms_ratio {
                Some(r) => format!("**no** (segment rms ×{r:.1})"),
                None => "**no** (silent segments)".to_string(),
            }
        };
        let _ = writeln!(
            m,
            "| `{}` | {:.4e} {} | {:.4e} | {} | {} |",
            x.signal,
            x.rms,
            x.unit,
            x.rms_above_range,
            steady,
            if names.is_empty() {
                "–".to_string()
            } else {
                names.join("; ")
            }
        );
    }
    let _ = writeln!(m, "\nTables: `spectrum.csv` (PSD per bin), `bands.csv` (one-third-octave levels, dB re the ISO 1683 references: force 1 µN, displacement 1 pm, acceleration 1 µm/s²), `peaks.json`, `spectrum.json`.\n");
    for x in &r.signals {
        let s = short(&x.signal);
        let _ = writeln!(m, "![PSD of {0}](psd_{1}.png)\n", x.signal, s);
    }
    if !r.comparisons.is_empty() {
        let _ = writeln!(
            m,
            "## Time domain against the frequency-domain prediction\n"
        );
        let _ = writeln!(
            m,
            "The prediction (`prediction.csv`) takes the roughness spectrum at the run's speed through the linearised coupled model (moving irregularity, Hertz springs linearised at the static loads, receptances averaged over {} wheel positions in a sleeper bay). It leaves out the parametric excitation of the discrete supports: bands holding a sleeper-passing harmonic k·V/d are marked *, and the comparison is also given over the Welch bins farther than {} bins from every k·V/d (\"off the lines\").\n",
            r.prediction.as_ref().map_or(1, |p| p.positions),
            crate::analysis::response_spectra::LINE_HALF_WIDTH_BINS
        );
        let _ = writeln!(
            m,
            "| signal | range (Hz) | rms, time domain | rms, prediction | ratio | off the lines: time | prediction | ratio |"
        );
        let _ = writeln!(m, "|---|---|---|---|---|---|---|---|");
        for c in &r.comparisons {
            let _ = writeln!(
                m,
                "| `{}` | {:.2}–{:.1} | {:.4e} | {:.4e} | {:.3} | {:.4e} | {:.4e} | {:.3} |",
                c.signal,
                c.f_lo_hz,
                c.f_hi_hz,
                c.rms_time_domain,
                c.rms_predicted,
                c.rms_time_domain / c.rms_predicted,
                c.rms_time_domain_off_lines,
                c.rms_predicted_off_lines,
                c.rms_time_domain_off_lines / c.rms_predicted_off_lines
            );
        }
        for c in &r.comparisons {
            let _ = writeln!(
                m,
                "\nBand by band, `{}` (time / predicted band power):\n",
                c.signal
            );
            let _ = writeln!(m, "| band (Hz) | ratio | off the lines |");
            let _ = writeln!(m, "|---|---|---|");
            for b in &c.bands {
                let _ = writeln!(
                    m,
                    "| {}{} | {:.3} | {} |",
                    b.nominal_hz,
                    if b.sleeper_passing_harmonic { " *" } else { "" },
                    b.ratio,
                    b.ratio_off_lines.map_or("–".into(), |r| format!("{r:.3}"))
                );
            }
            let _ = writeln!(
                m,
                "\n![{0} in time and frequency domain](prediction_{1}.png)",
                c.signal,
                short(&c.signal)
            );
        }
    }
    m
}

/// The console's summary of `spectra`, one line a signal: the Welch
/// settings, each signal's rms and first three named peaks, each
/// comparison with the prediction.
pub fn console_lines(spectra: &ResponseSpectra) -> Vec<String> {
    let mut lines = Vec::new();
    let s0 = &spectra.signals[0];
    lines.push(format!(
        "Welch: {} segments of {:.4} s (Δf {:.3} Hz), {:.2}–{:.0} Hz",
        s0.psd.segments,
        spectra.settings.segment_s,
        s0.psd.df(),
        spectra.settings.f_min_hz,
        spectra.settings.f_max_hz
    ));
    for x in &spectra.signals {
        let named: Vec<String> = x
            .peaks
            .iter()
            .filter_map(|p| {
                p.name.as_ref().map(|n| {
                    format!(
                        "{:.1} Hz {}",
                        p.frequency_hz,
                        n.split(" (").next().unwrap_or(n)
                    )
                })
            })
            .take(3)
            .collect();
        lines.push(format!(
            "{}: rms {:.4e} {}; {}",
            x.signal,
            x.rms,
            x.unit,
            named.join(", ")
        ));
    }
    for c in &spectra.comparisons {
        lines.push(format!(
            "{}: rms {:.4e} (time) vs {:.4e} (prediction), ratio {:.3}",
            c.signal,
            c.rms_time_domain,
            c.rms_predicted,
            c.rms_time_domain / c.rms_predicted
        ));
    }
    lines
}

#[cfg(test)]
mod tests {
    #[test]
    fn psd_floors() {
        assert_eq!(super::psd_floor(&[1e-3, 1e-9, 0.0]), None);
        let a = super::psd_floor(&[1e-3, 1e-20, 1e-9]).unwrap();
        assert!((a / 1e-15 - 1.0).abs() < 1e-12, "{a}");
    }

    #[test]
    fn signal_names_in_words() {
        use super::words;
        assert_eq!(
            words("wheel_acceleration_m_per_s2_w4"),
            "wheel acceleration at wheel 4"
        );
        assert_eq!(
            words("rail_displacement_m_w12"),
            "rail displacement at wheel 12"
        );
        assert_eq!(
            words("sleeper_acceleration_m_per_s2"),
            "sleeper acceleration"
        );
        assert_eq!(words("contact_force_n_w1"), "contact force at wheel 1");
        assert_eq!(
            words("rail_acceleration_m_per_s2_v1a4"),
            "rail acceleration at v1a4"
        );
    }
}
