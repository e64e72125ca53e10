//! Spectral analysis of a run's steady-state responses: the PSD of each
//! signal over the analysis range, its one-third-octave band levels, its
//! prominent peaks named after what makes them (sleeper passing, wheel
//! revolution, a wavelength, a natural frequency of the coupled system),
//! and, against a frequency-domain prediction, the comparison band by band
//! and in rms.

use serde::Serialize;

use super::modes::ModalAnalysis;
use super::peak_names::{name_for, references, Reference};
use super::prediction::{predict, Prediction, RoughnessInput};
use super::receptance::log_grid;
use super::spectrum::{peaks_db, third_octave_bands, Band, Psd};
use crate::error::{Error, Result};
use crate::model::system::System;
use crate::results::channel::{BedLayer, Channel, Wheel};

mod complete;
pub use complete::{analyse, complete};

/// What is analysed and how.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectralSettings {
    /// Column names of the signals.
    pub signals: Vec<String>,
    /// Time skipped at the start (s).
    pub settle_s: f64,
    /// Welch segment (samples) and its length (s).
    pub nperseg: usize,
    /// Welch segment length (s).
    pub segment_s: f64,
    /// Analysis range (Hz): tables, bands, peaks, prediction.
    pub f_min_hz: f64,
    /// Highest frequency reported (Hz).
    pub f_max_hz: f64,
    /// Smallest prominence of a reported peak (dB) and most peaks per signal.
    pub prominence_db: f64,
    /// Most peaks named per signal.
    pub max_peaks: usize,
}

impl SpectralSettings {
    /// Defaults for a run of `duration_s` sampled every `dt_s`, whose
    /// slowest excitation has frequency `f_low_hz` (`V/λ_max` of a
    /// roughness), on a model whose highest rail mode is `f_rail_hz`:
    ///
    /// * settle `min(0.5 s, duration/10)`: the run starts from the moving
    ///   quasi-static equilibrium; 0.5 s is 15 periods of a 30 Hz P2
    ///   resonance, while the car-body modes (1–3 Hz) stay below the range;
    /// * segment: the power of two of samples nearest below 1 s or
    ///   (duration − settle)/8 if shorter (at least 15 averages with 50 %
    ///   overlap); with a roughness, max(1 s, 4/f_low) (four periods of the
    ///   longest wavelength) or (duration − settle)/4 if shorter (7
    ///   averages); at least 256 samples;
    /// * range: from max(2 Δf, 0.5 Hz) to min(2 kHz, 0.8 f_rail, fs/2).
    pub fn defaults(
        signals: Vec<String>,
        duration_s: f64,
        dt_s: f64,
        f_low_hz: Option<f64>,
        f_rail_hz: f64,
    ) -> Self {
        let settle = (0.5f64).min(duration_s / 10.0);
        let steady = (duration_s - settle).max(dt_s);
        let want = match f_low_hz.filter(|f| *f > 0.0) {
            // Resolve the longest wavelength, with at least 7 averages.
            Some(f) => (4.0 / f).max(1.0).min(steady / 4.0),
            None => (1.0f64).min(steady / 8.0),
        };
        let samples = (want / dt_s).max(256.0);
        let nperseg = 1usize << (samples.log2().floor() as u32).min(24);
        let df = 1.0 / (nperseg as f64 * dt_s);
        SpectralSettings {
            signals,
            settle_s: settle,
            nperseg,
            segment_s: nperseg as f64 * dt_s,
            f_min_hz: (2.0 * df).max(0.5),
            f_max_hz: 2000f64
                .min(crate::model::rail::RESOLVED_FRACTION * f_rail_hz)
                .min(0.5 / dt_s),
            prominence_db: 6.0,
            max_peaks: 12,
        }
    }

    /// Check the settings against the run (fields named as CLI options).
    pub fn validate(&self, duration_s: f64, dt_s: f64) -> Result<()> {
        if !(self.settle_s >= 0.0 && self.settle_s < duration_s) {
            return Err(Error::invalid(
                "--settle-s",
                self.settle_s,
                format!("must be in [0, {duration_s}) s, the run's duration"),
            ));
        }
        let samples = ((duration_s - self.settle_s) / dt_s) as usize;
        if self.nperseg < 16 || self.nperseg > samples {
            return Err(Error::invalid(
                "--segment-s",
                format!("{:.6}", self.segment_s),
                format!(
                    "a segment needs 16 samples to {samples} (the {:.4} s after settling)",
                    duration_s - self.settle_s
                ),
            ));
        }
        if !(self.f_min_hz > 0.0 && self.f_max_hz > self.f_min_hz && self.f_max_hz <= 0.5 / dt_s) {
            return Err(Error::invalid(
                "--f-min-hz, --f-max-hz",
                format!("{}, {}", self.f_min_hz, self.f_max_hz),
                format!(
                    "need 0 < f_min < f_max <= {} Hz (half the sampling rate)",
                    0.5 / dt_s
                ),
            ));
        }
        // The Welch grid k / (N Δt) must hold frequencies inside the
        // analysis range, or the spectrum written would be empty.
        let df = 1.0 / (self.nperseg as f64 * dt_s);
        let inside = (self.f_max_hz / df).floor() - (self.f_min_hz / df).ceil() + 1.0;
        if inside < MIN_BINS_IN_RANGE as f64 {
            return Err(Error::invalid(
                "--segment-s",
                format!("{:.6}", self.segment_s),
                format!(
                    "a segment of {} samples resolves {df:.4e} Hz, which leaves {} frequencies \
                     in the analysis range {:.1}–{:.1} Hz (at least {MIN_BINS_IN_RANGE} needed): \
                     give a segment of at least {:.3e} s",
                    self.nperseg,
                    inside.max(0.0),
                    self.f_min_hz,
                    self.f_max_hz,
                    MIN_BINS_IN_RANGE as f64 / (self.f_max_hz - self.f_min_hz)
                ),
            ));
        }
        if self.signals.is_empty() {
            return Err(Error::invalid(
                "--signal",
                "none",
                "give at least one signal",
            ));
        }
        Ok(())
    }
}

/// Fewest Welch frequencies inside the analysis range: a spectrum of fewer
/// has no peaks or bands to name.
pub const MIN_BINS_IN_RANGE: usize = 4;

/// The signals analysed by default: at the leading wheel the contact force,
/// the wheel acceleration, the rail displacement and acceleration; at the monitored sleeper the rail,
/// sleeper and (four layers) ballast accelerations, the rail-seat and
/// sleeper-support forces.
pub fn default_signals(sys: &System, sleeper: usize) -> Vec<Channel> {
    let lead = Wheel::of(sys, sys.n_wheels() - 1);
    let mut c = vec![
        Channel::ContactForce { wheel: lead },
        Channel::WheelAcceleration { wheel: lead },
        Channel::RailDisplacement { wheel: lead },
        Channel::RailAcceleration { wheel: lead },
        Channel::RailAboveSleeperAcceleration { sleeper },
        Channel::BedAcceleration {
            layer: BedLayer::Sleeper,
            sleeper,
        },
    ];
    if sys.track.bed.layers > 1 {
        c.push(Channel::BedAcceleration {
            layer: BedLayer::Ballast,
            sleeper,
        });
    }
    c.extend([
        Channel::PadForce { sleeper },
        Channel::SleeperSupportForce { sleeper },
    ]);
    c
}

/// A spectral peak.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NamedPeak {
    /// Frequency of the peak (Hz).
    pub frequency_hz: f64,
    /// PSD value (units²/Hz).
    pub psd: f64,
    /// `10 log10(PSD / ref²)` per hertz (dB).
    pub level_db: f64,
    /// Prominence over the surrounding floor (dB).
    pub prominence_db: f64,
    /// What makes it, if a reference lies within tolerance.
    pub name: Option<String>,
}

/// The spectrum of one signal.
#[derive(Debug, Clone, Serialize)]
pub struct SignalSpectrum {
    /// Column name of the signal.
    pub signal: String,
    /// The channel it was recorded from (a train's wheels by their names,
    /// which a column name alone does not give back without the consist).
    #[serde(skip)]
    pub channel: Channel,
    /// Column name of its PSD.
    pub psd_name: String,
    /// Unit of the signal (`N`, `m/s²`).
    pub unit: String,
    /// Unit of its PSD (`N²/Hz`).
    pub psd_unit: String,
    /// Reference of the dB levels.
    pub reference: f64,
    /// The dB reference in words (`re 1 N`).
    pub reference_words: String,
    #[serde(skip)]
    /// The one-sided Welch PSD.
    pub psd: Psd,
    /// One-third-octave band levels.
    pub bands: Vec<Band>,
    /// Named peaks, highest first.
    pub peaks: Vec<NamedPeak>,
    /// rms over the analysis range (units).
    pub rms: f64,
    /// rms over the whole spectrum, 0 to the Nyquist frequency (units).
    pub rms_total: f64,
    /// rms above the analysis range, `f_max_hz` to the Nyquist frequency
    /// (units): what the bands, peaks and `rms` leave out.
    pub rms_above_range: f64,
    /// The largest segment rms over the smallest
    /// ([`Psd::segment_rms_ratio`]; `null` when a segment is silent).
    pub segment_rms_ratio: Option<f64>,
    /// Whether the signal is a steady state over the analysed time
    /// ([`Psd::stationary`]); a spectrum of a transient is flagged in the
    /// report and warned about.
    pub stationary: bool,
}

/// Time domain against the prediction in one band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandComparison {
    /// Nominal band centre (Hz).
    pub nominal_hz: f64,
    /// Band powers (units²).
    pub time_domain: f64,
    /// Band power of the prediction (signal units²).
    pub predicted: f64,
    /// time / predicted.
    pub ratio: f64,
    /// The band holds a sleeper-passing harmonic `k V/d` (parametric
    /// excitation the prediction leaves out).
    pub sleeper_passing_harmonic: bool,
    /// The same ratio over the band's Welch bins farther than
    /// [`LINE_HALF_WIDTH_BINS`] bins from every `k V/d` (the predicted PSD
    /// interpolated at those bins); `None` when no bin is left.
    pub ratio_off_lines: Option<f64>,
}

/// Bins on either side of a sleeper-passing harmonic `k V/d` left out of
/// the comparisons "off the lines": a Hann-windowed line spreads over
/// ±2 bins (its main lobe).
pub const LINE_HALF_WIDTH_BINS: f64 = 2.0;

/// Time domain against the prediction for one signal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SignalComparison {
    /// Name of the signal (a history column).
    pub signal: String,
    /// The range compared (Hz): the roughness band within the analysis range.
    pub f_lo_hz: f64,
    /// Upper end of the compared range (Hz).
    pub f_hi_hz: f64,
    /// RMS of the time-domain signal in the range (signal units).
    pub rms_time_domain: f64,
    /// RMS of the prediction in the range (signal units).
    pub rms_predicted: f64,
    /// Both over the bins off the sleeper-passing lines (see
    /// [`BandComparison::ratio_off_lines`]): what the prediction describes.
    pub rms_time_domain_off_lines: f64,
    /// RMS of the time-domain signal with the sleeper-passing lines removed (signal units).
    pub rms_predicted_off_lines: f64,
    /// Band-by-band comparison.
    pub bands: Vec<BandComparison>,
}

/// The whole spectral analysis of a run.
#[derive(Debug, Clone, Serialize)]
pub struct ResponseSpectra {
    /// The settings used.
    pub settings: SpectralSettings,
    /// The frequencies peaks are named after.
    pub references: Vec<Reference>,
    /// One spectrum per signal.
    pub signals: Vec<SignalSpectrum>,
    #[serde(skip)]
    /// The frequency-domain prediction, where asked for.
    pub prediction: Option<Prediction>,
    /// Time domain against prediction, per compared signal.
    pub comparisons: Vec<SignalComparison>,
    /// What makes some of these numbers less than they seem (transients,
    /// power above the analysis range or the model's resolved range),
    /// printed and written with the scenario's warnings.
    pub warnings: Vec<String>,
}

/// The predicted PSD for a channel, if the prediction covers it.
pub fn predicted_for<'a>(p: &'a Prediction, c: &Channel) -> Option<&'a [f64]> {
    let rows = match c {
        Channel::ContactForce { wheel } => (&p.contact_force, wheel.index),
        Channel::WheelDisplacement { wheel } => (&p.wheel_displacement, wheel.index),
        Channel::WheelAcceleration { wheel } => (&p.wheel_acceleration, wheel.index),
        Channel::RailDisplacement { wheel } => (&p.rail_displacement, wheel.index),
        // The recorded rail acceleration is that of the material section
        // under the wheel (∂²w/∂t²); the prediction's is the second
        // derivative along the wheel's path (it includes the convective
        // terms 2V ∂²w/∂x∂t + V² ∂²w/∂x²): not the same quantity.
        _ => return None,
    };
    rows.0.get(rows.1).map(|v| v.as_slice())
}

/// Scenario facts for the spectral analysis.
#[derive(Debug, Clone)]
pub struct SpectralInputs {
    /// Train speed (m/s).
    pub speed_m_per_s: f64,
    /// Sleeper spacing (m), for the passing frequency.
    pub sleeper_spacing_m: f64,
    /// Wheel radius (m), for the wheel's rotation frequency.
    pub wheel_radius_m: f64,
    /// A wheel excitation (flat, wheel roughness) makes the wheel-revolution
    /// harmonics meaningful.
    pub wheel_excitation: bool,
    /// `(λ, name)` of excitations with one wavelength (measured profiles:
    /// their dominant wavelength), and of the wagon's geometry (bogie and
    /// axle passing, `V/L_c` and `V/L_w`, seen at a fixed point of the
    /// track such as the monitored sleeper).
    pub wavelengths: Vec<(f64, String)>,
    /// The rail roughness (the sum of every `roughness` excitation).
    pub roughness: Option<RoughnessInput>,
    /// Its frequency range at the run's speed, `V/λ_max .. V/λ_min` (Hz).
    pub roughness_band_hz: Option<(f64, f64)>,
}

/// What a user asks of a spectral analysis (the `trackdyn spectrum`
/// options); `None` takes the default of [`SpectralSettings::defaults`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralOptions {
    /// Signals (empty: [`default_signals`]).
    pub signals: Vec<Channel>,
    /// Time discarded at the start (s); None: from the settling rule.
    pub settle_s: Option<f64>,
    /// Welch segment (s), rounded down to a power of two of samples.
    pub segment_s: Option<f64>,
    /// Lowest frequency reported (Hz); None: from the segment.
    pub f_min_hz: Option<f64>,
    /// Highest frequency reported (Hz); None: from the sampling.
    pub f_max_hz: Option<f64>,
    /// Smallest prominence of a reported peak (dB).
    pub prominence_db: f64,
    /// Predict from the roughness spectrum at this many log-spaced
    /// frequencies (`None`: no prediction).
    pub predict_points: Option<usize>,
    /// The highest frequency the samples hold faithfully: an anti-aliased
    /// history's passband edge ([`crate::results::decimate::PASSBAND`] ×
    /// its Nyquist frequency). The default `f_max_hz` is at most this, and
    /// a larger `f_max_hz` is refused.
    pub passband_hz: Option<f64>,
    /// The run is a moving window: the default signals leave out those of
    /// the monitored sleeper ([`at_monitored_sleeper`]), fixed on the line
    /// and so steady only while the wagon passes it (a steady-state report
    /// of one passage, as the rough-track study's pad force was, with a
    /// 3.1 Hz "car body pitch" that was bogie passing). Asked for with
    /// `--signal`, they are analysed and flagged as not a steady state.
    pub moving_window: bool,
}

/// Whether a channel is taken at a sleeper (fixed on the line), not under
/// a wheel.
pub fn at_monitored_sleeper(c: &Channel) -> bool {
    c.sleeper().is_some()
}

impl Default for SpectralOptions {
    fn default() -> Self {
        SpectralOptions {
            signals: Vec::new(),
            settle_s: None,
            segment_s: None,
            f_min_hz: None,
            f_max_hz: None,
            prominence_db: 6.0,
            predict_points: None,
            passband_hz: None,
            moving_window: false,
        }
    }
}

impl SpectralOptions {
    /// The signals analysed for `sys` monitoring `sleeper` (0-based on the
    /// line).
    pub fn channels(&self, sys: &System, sleeper: usize) -> Vec<Channel> {
        if self.signals.is_empty() {
            let mut all = default_signals(sys, sleeper);
            if self.moving_window {
                all.retain(|c| !at_monitored_sleeper(c));
            }
            all
        } else {
            self.signals.clone()
        }
    }

    /// The settings for a run of `duration_s` sampled every `dt_s`, with the
    /// defaults resolved and everything checked (errors name the option).
    pub fn settings(
        &self,
        sys: &System,
        inputs: &SpectralInputs,
        duration_s: f64,
        dt_s: f64,
    ) -> Result<SpectralSettings> {
        let mut st = SpectralSettings::defaults(
            // The names only (they do not carry the sleeper).
            self.channels(sys, 0).iter().map(|c| c.name()).collect(),
            duration_s,
            dt_s,
            inputs.roughness_band_hz.map(|b| b.0),
            sys.track.rail.highest_bending_frequency_hz(),
        );
        if let Some(s) = self.settle_s {
            st.settle_s = s;
        }
        if let Some(seg) = self.segment_s {
            if !(seg.is_finite() && seg > 0.0) {
                return Err(Error::invalid("--segment-s", seg, "must be positive"));
            }
            let n = ((seg / dt_s).max(16.0).log2().floor() as u32).min(24);
            st.nperseg = 1 << n;
            st.segment_s = st.nperseg as f64 * dt_s;
        }
        if let Some(f) = self.f_min_hz {
            st.f_min_hz = f;
        }
        if let Some(p) = self.passband_hz {
            st.f_max_hz = st.f_max_hz.min(p);
        }
        if let Some(f) = self.f_max_hz {
            if let Some(p) = self.passband_hz.filter(|p| f > *p) {
                return Err(Error::invalid(
                    "--f-max-hz",
                    f,
                    format!("the anti-aliased history holds content up to {p:.1} Hz (0.8 × its Nyquist frequency); give at most that"),
                ));
            }
            st.f_max_hz = f;
        }
        st.prominence_db = self.prominence_db;
        if !self.prominence_db.is_finite() || self.prominence_db < 0.0 {
            return Err(Error::invalid(
                "--prominence-db",
                self.prominence_db,
                "must be a finite value of 0 dB or more",
            ));
        }
        if let Some(n) = self.predict_points {
            if inputs.roughness.is_none() {
                return Err(Error::invalid(
                    "--predict",
                    "set",
                    "needs a rail roughness (an [[excitation]] of kind \"roughness\") in the scenario",
                ));
            }
            if n < 2 {
                return Err(Error::invalid("--points", n, "must be at least 2"));
            }
        }
        st.validate(duration_s, dt_s)?;
        Ok(st)
    }
}

/// Wall times of the parts of [`complete`] (s).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SpectralTiming {
    /// Wall time of the natural frequencies (s).
    pub natural_frequencies_s: f64,
    /// Wall time of the prediction (s).
    pub prediction_s: f64,
    /// Wall time of bands and peaks (s).
    pub bands_and_peaks_s: f64,
}
