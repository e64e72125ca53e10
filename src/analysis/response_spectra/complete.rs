//! The analysis itself, after the PSDs: the natural frequencies and the
//! kinematic references that name the peaks, the prediction, each signal's
//! bands, peaks and rms, the comparison, and the checks of
//! [`crate::analysis::spectral_checks`] as warnings.

use super::*;
use crate::analysis::spectral_checks::{model_range_warnings, signal_warnings};

/// Everything after the PSDs: the natural frequencies of the same model
/// (for names), the kinematic references, the prediction if asked, and
/// the analysis of each recorded PSD.
pub fn complete(
    sys: &System,
    inputs: &SpectralInputs,
    options: &SpectralOptions,
    settings: SpectralSettings,
    recorded: Vec<(Channel, Psd)>,
) -> Result<(ResponseSpectra, SpectralTiming)> {
    let clock = std::time::Instant::now();
    let modal = ModalAnalysis::compute(sys, settings.f_max_hz, false)?;
    let modes: Vec<(f64, String)> = modal
        .named()
        .into_iter()
        .map(|m| (m.frequency_hz, m.label))
        .collect();
    let refs = references(
        inputs.speed_m_per_s,
        inputs.sleeper_spacing_m,
        inputs.wheel_excitation.then_some(inputs.wheel_radius_m),
        &inputs.wavelengths,
        &modes,
        settings.f_max_hz,
    );
    let natural_frequencies_s = clock.elapsed().as_secs_f64();
    let clock = std::time::Instant::now();
    let prediction = match (&inputs.roughness, options.predict_points) {
        (Some(r), Some(points)) => {
            let (lo, hi) = inputs
                .roughness_band_hz
                .unwrap_or((settings.f_min_hz, settings.f_max_hz));
            let freqs = log_grid(
                lo.max(settings.f_min_hz),
                hi.min(settings.f_max_hz),
                points.max(2),
            );
            Some(predict(sys, r, inputs.speed_m_per_s, &freqs, 8)?)
        }
        _ => None,
    };
    let prediction_s = clock.elapsed().as_secs_f64();
    let clock = std::time::Instant::now();
    let mut spectra = analyse(
        recorded,
        settings,
        refs,
        prediction,
        inputs.speed_m_per_s / inputs.sleeper_spacing_m,
        inputs.roughness_band_hz,
    );
    let more = model_range_warnings(
        &spectra,
        inputs,
        sys.track.rail.highest_bending_frequency_hz(),
    );
    spectra.warnings.extend(more);
    Ok((
        spectra,
        SpectralTiming {
            natural_frequencies_s,
            prediction_s,
            bands_and_peaks_s: clock.elapsed().as_secs_f64(),
        },
    ))
}

/// Analyse the recorded PSDs. `sleeper_passing_hz` marks the bands the
/// comparison flags; `roughness_band_hz` is the frequency range of the
/// roughness at the run's speed.
pub fn analyse(
    recorded: Vec<(Channel, Psd)>,
    settings: SpectralSettings,
    references: Vec<Reference>,
    prediction: Option<Prediction>,
    sleeper_passing_hz: f64,
    roughness_band_hz: Option<(f64, f64)>,
) -> ResponseSpectra {
    let (f0, f1) = (settings.f_min_hz, settings.f_max_hz);
    let mut signals = Vec::new();
    let mut comparisons = Vec::new();
    for (c, psd) in recorded {
        let q = c.quantity();
        let reference = q.reference();
        let df = psd.df();
        let range = psd.frequency_hz.partition_point(|&f| f < f0)
            ..psd.frequency_hz.partition_point(|&f| f <= f1);
        let mut peaks: Vec<NamedPeak> = peaks_db(&psd.psd, range, settings.prominence_db)
            .into_iter()
            .map(|(k, prom)| NamedPeak {
                frequency_hz: psd.frequency_hz[k],
                psd: psd.psd[k],
                level_db: 10.0 * (psd.psd[k] / (reference * reference)).log10(),
                prominence_db: prom,
                name: name_for(psd.frequency_hz[k], df, &references),
            })
            .collect();
        // The loudest of the prominent peaks: a report lists what dominates
        // the spectrum; prominence only decides what counts as a peak.
        peaks.sort_by(|a, b| b.psd.total_cmp(&a.psd));
        peaks.truncate(settings.max_peaks);
        peaks.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        let bands = third_octave_bands(&psd, f0, f1, reference);
        let rms = psd.power_between(f0, f1).sqrt();
        if let (Some(p), Some((lo, hi))) = (&prediction, roughness_band_hz) {
            if let Some(pred) = predicted_for(p, &c) {
                let (lo, hi) = (lo.max(f0), hi.min(f1));
                if hi > lo {
                    let band_rows = bands
                        .iter()
                        .filter(|b| b.lower_hz >= lo && b.upper_hz <= hi)
                        .map(|b| {
                            let predicted = p.rms(pred, b.lower_hz, b.upper_hz).powi(2);
                            let k0 = (b.lower_hz / sleeper_passing_hz).ceil();
                            let (t, q) = off_lines(
                                &psd,
                                p,
                                pred,
                                b.lower_hz,
                                b.upper_hz,
                                sleeper_passing_hz,
                            );
                            BandComparison {
                                nominal_hz: b.nominal_hz,
                                time_domain: b.power,
                                predicted,
                                ratio: b.power / predicted,
                                sleeper_passing_harmonic: sleeper_passing_hz > 0.0
                                    && k0 * sleeper_passing_hz <= b.upper_hz,
                                ratio_off_lines: (q > 0.0).then_some(t / q),
                            }
                        })
                        .collect();
                    let (t_off, q_off) = off_lines(&psd, p, pred, lo, hi, sleeper_passing_hz);
                    comparisons.push(SignalComparison {
                        signal: c.name(),
                        f_lo_hz: lo,
                        f_hi_hz: hi,
                        rms_time_domain: psd.power_between(lo, hi).sqrt(),
                        rms_predicted: p.rms(pred, lo, hi),
                        rms_time_domain_off_lines: t_off.sqrt(),
                        rms_predicted_off_lines: q_off.sqrt(),
                        bands: band_rows,
                    });
                }
            }
        }
        signals.push(SignalSpectrum {
            signal: c.name(),
            channel: c,
            psd_name: c.psd_name(),
            unit: q.unit().into(),
            psd_unit: q.psd_unit().into(),
            reference,
            reference_words: q.reference_words().into(),
            rms_total: psd.power_between(0.0, psd.fs / 2.0).sqrt(),
            rms_above_range: psd.power_between(f1, psd.fs / 2.0).sqrt(),
            segment_rms_ratio: Some(psd.segment_rms_ratio()).filter(|r| r.is_finite()),
            stationary: psd.stationary(),
            psd,
            bands,
            peaks,
            rms,
        });
    }
    let warnings = signal_warnings(&signals);
    ResponseSpectra {
        settings,
        references,
        signals,
        prediction,
        comparisons,
        warnings,
    }
}

/// Time-domain and predicted power (units²) over the Welch bins in
/// `[lo, hi)` Hz farther than [`LINE_HALF_WIDTH_BINS`] bins from every
/// `k f_line`: `Σ S_k Δf` both, the prediction interpolated at the bins.
fn off_lines(psd: &Psd, p: &Prediction, pred: &[f64], lo: f64, hi: f64, f_line: f64) -> (f64, f64) {
    let df = psd.df();
    let bins: Vec<usize> = (0..psd.frequency_hz.len())
        .filter(|&k| {
            let f = psd.frequency_hz[k];
            let near = f_line > 0.0 && {
                let m = (f / f_line).round();
                m >= 1.0 && (f - m * f_line).abs() <= LINE_HALF_WIDTH_BINS * df
            };
            f >= lo && f < hi && !near
        })
        .collect();
    if bins.is_empty() {
        return (0.0, 0.0);
    }
    let time: f64 = bins.iter().map(|&k| psd.psd[k]).sum::<f64>() * df;
    let at: Vec<f64> = bins.iter().map(|&k| psd.frequency_hz[k]).collect();
    let predicted = p.mean_at(pred, &at) * at.len() as f64 * df;
    (time, predicted)
}
