//! What makes a spectrum less than it seems, checked after the analysis:
//! a transient analysed as a steady state, power above the analysis range
//! or above the highest rail mode kept, roughness beyond the model's
//! resolved range, and a history decimated below its own content.

use super::response_spectra::{ResponseSpectra, SignalSpectrum, SpectralInputs};
use super::spectrum::NONSTATIONARY_RMS_RATIO;
use crate::error::Result;

/// The highest frequency a run's responses carry (Hz): the highest rail
/// mode kept `f_rail`, or the top of the rail roughness at the run's speed
/// when no contact filter cuts it (the wheel follows the roughness
/// kinematically there, whatever the rail modes).
pub fn response_content_hz(inputs: &SpectralInputs, f_rail: f64) -> f64 {
    match (&inputs.roughness, inputs.roughness_band_hz) {
        (Some(r), Some((_, hi))) if r.contact_filter_m.is_none() => f_rail.max(hi),
        _ => f_rail,
    }
}

/// Refuses a history sampled every `every` steps of `dt_run` s (a run's
/// `output.record_every`) unless it was low-passed before decimation
/// (`output.anti_alias`): content above its Nyquist frequency folds below
/// it, and a run always has some (the rail's rotation modes lie far above
/// its bending modes, the Newmark response of every mode kept is in the
/// samples). `content_hz` ([`response_content_hz`]) is named in the
/// message. Measured on the rough-track study (30 m at 80 km/h) read at
/// every 4th step of 20 µs (Nyquist 6250 Hz, above its highest rail
/// bending mode, 3761 Hz): without the filter the 3150 Hz band of the
/// contact force was 10.9 times that of every step, of the rail
/// acceleration 985 times; with it every band to 4 kHz within 0.4 %.
/// Example 2 at every 5th step: a 500 Hz band ratio of 1.111 against
/// 1.031, the pad force rms 27 % high.
pub fn check_history_rate(
    every: usize,
    dt_run: f64,
    content_hz: f64,
    anti_alias: bool,
) -> Result<()> {
    let nyquist = 0.5 / (every as f64 * dt_run);
    if every > 1 && !anti_alias {
        return Err(crate::Error::invalid(
            "output.record_every",
            every,
            format!(
                "the history holds every {every}th step (Nyquist {nyquist:.0} Hz) without an anti-alias filter, and the run carries content up to {content_hz:.0} Hz and beyond (rail rotation modes), which folds below the Nyquist frequency: rerun with output.anti_alias = true (or output.record_every = 1), or run the spectrum from the scenario (trackdyn spectrum SCENARIO, every step)"
            ),
        ));
    }
    Ok(())
}

/// Power above the analysis range beyond this share of the total is
/// warned about (an rms ratio of √0.1 = 0.32).
pub const ABOVE_RANGE_POWER_SHARE: f64 = 0.1;

/// The warnings of the analysed signals, one per kind: transients
/// analysed as a steady state; much of a signal's power above the analysis
/// range.
pub(crate) fn signal_warnings(signals: &[SignalSpectrum]) -> Vec<String> {
    let mut w = Vec::new();
    let transient: Vec<String> = signals
        .iter()
        .filter(|x| !x.stationary)
        .map(|x| {
            let r = match x.segment_rms_ratio {
                None => "silent segments".to_string(),
                Some(r) if r > 1e3 => "over ×1000".to_string(),
                Some(r) => format!("×{r:.1}"),
            };
            format!("{} ({r})", x.signal)
        })
        .collect();
    if !transient.is_empty() {
        w.push(format!(
            "not a steady state: {}: the rms of their Welch segments differ by more than ×{NONSTATIONARY_RMS_RATIO}, so their spectra are those of transients (an impact, a wheel passing a fixed sleeper) averaged with quiet segments, not steady-state PSDs (on a moving window the monitored sleeper's signals are steady only while the wagon is over it: analyse the signals under a wheel)",
            transient.join(", ")
        ));
    }
    let above: Vec<String> = signals
        .iter()
        .filter(|x| {
            let total = x.rms_total * x.rms_total;
            total > 0.0 && x.rms_above_range.powi(2) > ABOVE_RANGE_POWER_SHARE * total
        })
        .map(|x| {
            format!(
                "{} ({:.0} %, rms {:.4e} of {:.4e} {})",
                x.signal,
                100.0 * (x.rms_above_range / x.rms_total).powi(2),
                x.rms_above_range,
                x.rms_total,
                x.unit
            )
        })
        .collect();
    if !above.is_empty() {
        w.push(format!(
            "power above the analysis range ({:.0} % or more of the total) that the rms, bands and peaks leave out: {} (raise --f-max-hz, or filter the excitation)",
            100.0 * ABOVE_RANGE_POWER_SHARE,
            above.join(", ")
        ));
    }
    w
}

/// A response with more than this share of its power above the highest
/// rail mode kept is warned about: the model cannot resolve it.
pub const BEYOND_RAIL_MODES_POWER_SHARE: f64 = 0.01;

/// Warnings of a spectral analysis about the model's own resolved range:
/// the roughness reaching beyond the highest rail mode kept `f_rail` (Hz)
/// without a contact filter, and responses with power beyond it.
pub fn model_range_warnings(
    spectra: &ResponseSpectra,
    inputs: &SpectralInputs,
    f_rail: f64,
) -> Vec<String> {
    let mut w = Vec::new();
    if let (Some(r), Some((_, hi))) = (&inputs.roughness, inputs.roughness_band_hz) {
        if r.contact_filter_m.is_none() && hi > f_rail {
            w.push(format!(
                "the roughness reaches {hi:.0} Hz at {:.1} km/h, beyond the highest rail mode kept ({f_rail:.0} Hz), with no contact filter: the response above it is not resolved (set the roughness excitation's contact_filter_m, shorten its band, or keep more rail modes with track.rail_modes)",
                inputs.speed_m_per_s * 3.6
            ));
        }
    }
    let beyond: Vec<String> = spectra
        .signals
        .iter()
        .filter_map(|x| {
            let nyq = x.psd.fs / 2.0;
            let beyond = x.psd.power_between(f_rail, nyq);
            let total = x.rms_total * x.rms_total;
            (f_rail < nyq && total > 0.0 && beyond > BEYOND_RAIL_MODES_POWER_SHARE * total).then(
                || {
                    format!(
                        "{} ({:.1} %, rms {:.4e} {})",
                        x.signal,
                        100.0 * beyond / total,
                        beyond.sqrt(),
                        x.unit
                    )
                },
            )
        })
        .collect();
    if !beyond.is_empty() {
        w.push(format!(
            "power above the highest rail mode kept ({f_rail:.0} Hz), where the model is truncated: {} (keep more rail modes with track.rail_modes, or filter the excitation)",
            beyond.join(", ")
        ));
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A history at every 5th step of 20 µs (Nyquist 5 kHz) is refused
    /// unless anti-aliased, whatever the content estimate; every step is
    /// always accepted. The message names the key and the rule.
    #[test]
    fn a_decimated_history_with_content_above_its_nyquist_is_refused() {
        let e = check_history_rate(5, 2e-5, 6000.0, false)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("output.record_every = 5") && e.contains("Nyquist 5000 Hz"),
            "{e}"
        );
        assert!(check_history_rate(5, 2e-5, 4000.0, false).is_err());
        assert!(check_history_rate(1, 2e-5, 1e6, false).is_ok());
        // An anti-aliased history is accepted.
        assert!(check_history_rate(5, 2e-5, 6000.0, true).is_ok());
    }
}
