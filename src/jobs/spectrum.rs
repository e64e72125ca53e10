//! `trackdyn spectrum`: the spectra of a run's responses — the run done
//! here (every step streamed into Welch accumulators), or a finished run's
//! `history.csv` read back — with named peaks, band levels and, asked for,
//! the frequency-domain prediction.

use std::path::{Path, PathBuf};

use super::{finish, open, simulate, warnings, Finished, Request, Watch};
use crate::analysis::response_spectra::{complete, ResponseSpectra, SpectralOptions};
use crate::analysis::spectral_checks::{check_history_rate, response_content_hz};
use crate::analysis::spectrum::{Psd, WelchAccumulator, WelchParams};
use crate::error::{Error, Result};
use crate::output::Files;
use crate::report;
use crate::results::channel::Channel;
use crate::results::spectra::SpectrumRecorder;
use crate::scenario::Scenario;
use crate::simulation::Simulation;

/// What the spectral analysis is asked for (the options of the command;
/// `None` takes the default of
/// [`SpectralSettings::defaults`](crate::analysis::response_spectra::SpectralSettings::defaults)).
#[derive(Debug, Clone, Default)]
pub struct SpectrumOptions {
    /// Signals by column name (empty: the defaults).
    pub signals: Vec<String>,
    /// Time discarded at the start (s); None: the settling rule.
    pub settle_s: Option<f64>,
    /// Welch segment length (s); None: the default.
    pub segment_s: Option<f64>,
    /// Lowest frequency reported (Hz).
    pub f_min_hz: Option<f64>,
    /// Highest frequency reported (Hz).
    pub f_max_hz: Option<f64>,
    /// Smallest prominence of a reported peak (dB).
    pub prominence_db: f64,
    /// Predict from the roughness spectrum at this many frequencies.
    pub predict_points: Option<usize>,
}

/// The spectrum job: from a scenario (`from` = `None`; the request's
/// scenario is run) or from a finished run's directory (`from`; the
/// request's scenario is that directory's `scenario.toml`).
#[derive(Debug)]
pub struct Spectrum {
    req: Request,
    scenario: Scenario,
    from: Option<PathBuf>,
    options: SpectrumOptions,
}

/// The spectra and the model they are of.
#[derive(Debug)]
pub struct SpectrumResult {
    /// The spectra and the comparisons.
    pub spectra: ResponseSpectra,
    /// The simulation that was run.
    pub simulation: Simulation,
}

impl Spectrum {
    /// Load the scenario (for `from`, its `scenario.toml`, after checking
    /// that it is a run's directory).
    pub fn new(mut req: Request, from: Option<PathBuf>, options: SpectrumOptions) -> Result<Self> {
        if let Some(d) = &from {
            // A modes, receptance or spectrum directory has a scenario.toml
            // but no history: say so rather than judge its settings.
            if !d.join("history.csv").is_file() {
                return Err(Error::invalid(
                    "--from",
                    d.display(),
                    "must be the output directory of `trackdyn run` (it holds no history.csv)",
                ));
            }
            req.scenario = d.join("scenario.toml");
        }
        let scenario = Scenario::load(&req.scenario, &req.set)?;
        Ok(Spectrum {
            req,
            scenario,
            from,
            options,
        })
    }

    /// The scenario as loaded.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The steps of the run done here (0 when a history is read).
    pub fn steps(&self) -> usize {
        if self.from.is_some() {
            0
        } else {
            self.scenario.steps()
        }
    }

    /// Check every estimate before any work: the run (unless a history is
    /// read) and the prediction's receptance.
    fn check_estimates(&self) -> Result<()> {
        if self.from.is_none() {
            let mut e = self.scenario.estimate_run();
            e.output_bytes = 20e6;
            e.check(
                &self.req.limits,
                crate::resources::free_disk_bytes(&self.req.out),
            )?;
        }
        if let Some(points) = self.options.predict_points {
            self.scenario
                .estimate_receptance(points)
                .check(&self.req.limits, None)
                .map_err(|e| Error::Failed {
                    context: "the prediction".into(),
                    cause: Box::new(e),
                })?;
        }
        Ok(())
    }

    /// Run (or read), analyse, write and publish.
    pub fn execute(self, watch: Watch<'_>) -> Result<Finished<SpectrumResult>> {
        self.check_estimates()?;
        let mut dir = open(&self.req, crate::resources::Estimate::new("the spectrum"))?;
        let sc = &self.scenario;
        let sim = sc.build()?;
        let mut all_warnings = warnings(sc, sim.model_warnings());
        let sys = &sim.system;
        if self.options.predict_points.is_some() && !sys.track_is_uniform() {
            all_warnings.push(
                "the frequency-domain prediction is valid for a uniform track only: it averages the wheels over one bay of a periodic track, and this track varies from sleeper to sleeper (it takes the track around the wheels at the start); compare it with the measured spectra with care".into(),
            );
        }
        let inputs = sc.spectral_inputs()?;
        let monitor = sim.settings.monitor_sleeper;
        let signals = self
            .options
            .signals
            .iter()
            .map(|n| {
                Channel::parse(n, sys, monitor).ok_or_else(|| {
                    let all: Vec<String> = Channel::standard(sys, monitor)
                        .iter()
                        .map(|c| c.name())
                        .collect();
                    Error::invalid("--signal", n, format!("must be one of {}", all.join(", ")))
                })
            })
            .collect::<Result<_>>()?;
        let o = &self.options;
        let options = SpectralOptions {
            signals,
            settle_s: o.settle_s,
            segment_s: o.segment_s,
            f_min_hz: o.f_min_hz,
            f_max_hz: o.f_max_hz,
            prominence_db: o.prominence_db,
            predict_points: o.predict_points,
            moving_window: sim.settings.window.is_some(),
            passband_hz: (self.from.is_some()
                && sim.settings.anti_alias
                && sim.settings.record_every > 1)
                .then(|| {
                    crate::results::decimate::PASSBAND * 0.5
                        / (sim.settings.newmark.dt * sim.settings.record_every as f64)
                }),
        };
        let channels = options.channels(sys, monitor);
        let clock = std::time::Instant::now();
        let dt_run = sim.settings.newmark.dt;
        let duration = sim.settings.steps as f64 * dt_run;
        // Samples: every step of a run done here; the history's rows when read.
        let dt = if self.from.is_some() {
            dt_run * sim.settings.record_every as f64
        } else {
            dt_run
        };
        if let Some(d) = &self.from {
            let content =
                response_content_hz(&inputs, sys.track.rail.highest_bending_frequency_hz());
            check_history_rate(
                sim.settings.record_every,
                dt_run,
                content,
                sim.settings.anti_alias,
            )
            .map_err(|e| Error::Failed {
                context: format!("spectrum --from {}", d.display()),
                cause: Box::new(e),
            })?;
        }
        let settings = options.settings(sys, &inputs, duration, dt)?;
        let params = WelchParams::new(settings.nperseg);
        let recorded = match &self.from {
            Some(d) => read_history(
                &d.join("history.csv"),
                &channels,
                settings.settle_s,
                dt,
                params,
            )?,
            None => {
                run_recording(&sim, &channels, settings.settle_s, params, watch, || {
                    format!("simulation of {} failed", self.req.scenario.display())
                })?
                .1
            }
        };
        let run_s = clock.elapsed().as_secs_f64();
        let (spectra, timing) = complete(sys, &inputs, &options, settings, recorded)?;
        let clock = std::time::Instant::now();
        report::spectrum::write(&spectra, &sim.title, &sim.subtitle, &all_warnings, &mut dir)?;
        dir.write_json(
            "timing.json",
            &serde_json::json!({
                "run_or_read_s": run_s,
                "natural_frequencies_s": timing.natural_frequencies_s,
                "prediction_s": timing.prediction_s,
                "bands_and_peaks_s": timing.bands_and_peaks_s,
                "tables_and_figures_s": clock.elapsed().as_secs_f64(),
            }),
        )?;
        all_warnings.extend(spectra.warnings.iter().cloned());
        let result = SpectrumResult {
            spectra,
            simulation: sim,
        };
        finish(dir, sc, &self.req, result, all_warnings)
    }
}

/// A run of `sim` with every step of `channels` after `settle_s` streamed
/// into Welch accumulators: the run's output and the PSDs. A failure is
/// put in `context`.
pub fn run_recording(
    sim: &Simulation,
    channels: &[Channel],
    settle_s: f64,
    params: WelchParams,
    watch: Watch<'_>,
    context: impl FnOnce() -> String,
) -> Result<(crate::simulation::RunOutput, Vec<(Channel, Psd)>)> {
    let mut rec = SpectrumRecorder::new(
        channels.to_vec(),
        settle_s,
        sim.settings.newmark.dt,
        1,
        params,
    )?;
    let out =
        simulate(sim, watch, Some(&mut rec), None).map_err(|e| super::in_context(context(), e))?;
    Ok((out, rec.finish()))
}

/// The PSDs of `channels` from a finished run's `history.csv` (rows every
/// `dt` s), after `settle_s`. The rows must be the run's samples: in order,
/// one sample interval apart, every cell finite.
pub fn read_history(
    path: &Path,
    channels: &[Channel],
    settle_s: f64,
    dt: f64,
    params: WelchParams,
) -> Result<Vec<(Channel, Psd)>> {
    let shown = path.display().to_string();
    let bad = |m: String| Error::Parse {
        origin: shown.clone(),
        message: m,
    };
    let text = crate::scenario::read_limited(path, 64 << 30)?;
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .map(|s| s.to_string())
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let t_col = col("time_s").ok_or_else(|| bad("history.csv has no time_s column".into()))?;
    let cols: Vec<usize> = channels
        .iter()
        .map(|c| {
            col(&c.name()).ok_or_else(|| bad(format!("history.csv has no column {}", c.name())))
        })
        .collect::<Result<_>>()?;
    let mut acc = channels
        .iter()
        .map(|_| WelchAccumulator::new(1.0 / dt, params))
        .collect::<Result<Vec<_>>>()?;
    let mut last_t: Option<f64> = None;
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad(format!("row {}: {e}", row + 2)))?;
        let num = |k: usize| -> Result<f64> {
            rec.get(k)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "row {}, column {}: not a finite number",
                        row + 2,
                        header[k]
                    ))
                })
        };
        // In order, one sample interval apart: an edited or concatenated
        // history would give a spectrum on a wrong frequency axis without
        // a sign. Tolerance: the CSV's 10 significant digits (2e-9 t) and
        // 0.1 % of the interval.
        let t = num(t_col)?;
        if let Some(prev) = last_t {
            if (t - prev - dt).abs() > 1e-3 * dt + 2e-9 * t.abs() {
                return Err(Error::invalid(
                    "history.csv time_s",
                    format!("{t} at row {} after {prev}", row + 2),
                    format!(
                        "rows must be one sample interval apart, {dt:e} s (the scenario's run.dt_s × output.record_every), in order"
                    ),
                ));
            }
        }
        last_t = Some(t);
        if t + 0.5 * dt < settle_s {
            continue;
        }
        for (a, &k) in acc.iter_mut().zip(&cols) {
            a.push(num(k)?);
        }
    }
    Ok(channels
        .iter()
        .copied()
        .zip(acc.into_iter().map(|a| a.finish()))
        .collect())
}
