//! `trackdyn spectrum`: spectra of a run's responses (the run done here, or
//! read back from a finished run's directory), named peaks, band levels,
//! and the frequency-domain prediction.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};

use trackdyn::analysis::response_spectra::{complete, SpectralOptions};
use trackdyn::analysis::spectrum::{WelchAccumulator, WelchParams};
use trackdyn::output::{Files, OutputDir};
use trackdyn::report;
use trackdyn::results::channel::Channel;
use trackdyn::results::spectra::SpectrumRecorder;
use trackdyn::scenario::Scenario;

use crate::LimitArgs;

/// Arguments of `spectrum`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (TOML); not needed with --from.
    pub scenario: Option<PathBuf>,
    /// Read a finished run's directory (its scenario.toml and history.csv,
    /// sampled at the run's output.record_every) instead of running.
    #[arg(long, value_name = "DIR")]
    pub from: Option<PathBuf>,
    /// Output folder (default out/<scenario-stem>-spectrum/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario value (as for `run`). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// A signal to analyse, by its history column name (e.g.
    /// contact_force_n_w4, rail_acceleration_m_per_s2_w4, pad_force_n).
    /// Repeatable; default: contact force and wheel and rail accelerations
    /// of the leading wheel, the rail, sleeper and ballast accelerations and
    /// the rail-seat and sleeper-support forces at the monitored sleeper.
    #[arg(long = "signal", value_name = "NAME")]
    pub signals: Vec<String>,
    /// Also predict the response spectra from the roughness spectrum through
    /// the linearised model, and compare.
    #[arg(long)]
    pub predict: bool,
    /// Time skipped at the start (s) [default: min(0.5 s, duration/10)].
    #[arg(long)]
    pub settle_s: Option<f64>,
    /// Welch segment length (s), rounded down to a power of two of samples
    /// [default: see README "Spectra"].
    #[arg(long)]
    pub segment_s: Option<f64>,
    /// Lowest frequency of the analysis range (Hz) [default: max(2 Δf, 0.5)].
    #[arg(long)]
    pub f_min_hz: Option<f64>,
    /// Highest frequency (Hz) [default: min(2000, 0.8 × the highest rail mode)].
    #[arg(long)]
    pub f_max_hz: Option<f64>,
    /// Smallest prominence of a reported peak (dB).
    #[arg(long, default_value_t = 6.0)]
    pub prominence_db: f64,
    /// Frequencies of the prediction (log-spaced).
    #[arg(long, default_value_t = 2000)]
    pub points: usize,
    /// No progress bar and no summary on the console.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub limits: LimitArgs,
    #[command(flatten)]
    pub figure: crate::FigureArgs,
}

pub fn main(a: &Args) -> Result<()> {
    // SIGINT/SIGTERM: the staging directory and its lock are removed, exit
    // 130 (they were left beside --out).
    let _ = super::interrupt_flag(false);
    let (scenario_path, history) = match (&a.from, &a.scenario) {
        (Some(d), _) => (d.join("scenario.toml"), Some(d.join("history.csv"))),
        (None, Some(s)) => (s.clone(), None),
        (None, None) => bail!("give a scenario file, or --from DIR of a finished run"),
    };
    if let (Some(d), Some(h)) = (&a.from, &history) {
        // A modes, receptance or spectrum directory has a scenario.toml
        // but no history: say so rather than judge its settings.
        if !h.is_file() {
            return Err(trackdyn::Error::invalid(
                "--from",
                d.display(),
                "must be the output directory of `trackdyn run` (it holds no history.csv)",
            )
            .into());
        }
    }
    let sc = Scenario::load(&scenario_path, &a.set)?;
    let stem = match &a.from {
        Some(d) => super::stem(d),
        None => super::stem(&scenario_path),
    };
    let target = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}-spectrum")));
    let limits = super::limits(&a.limits)?;
    if history.is_none() {
        let mut e = sc.estimate_run();
        e.output_bytes = 20e6;
        e.check(&limits, trackdyn::resources::free_disk_bytes(&target))?;
    }
    if a.predict {
        sc.estimate_receptance(a.points)
            .check(&limits, None)
            .context("the prediction")?;
    }
    let mut dir = trackdyn::plot::Styled::new(OutputDir::create(&target)?, a.figure.style());
    let sim = sc.build()?;
    let warnings = super::warnings_of(&sc, &sim);
    let sys = &sim.system;
    let inputs = sc.spectral_inputs()?;
    let signals = a
        .signals
        .iter()
        .map(|n| {
            Channel::parse(n, sys).ok_or_else(|| {
                let all: Vec<String> = Channel::standard(sys).iter().map(|c| c.name()).collect();
                trackdyn::Error::invalid(
                    "--signal",
                    n,
                    format!("must be one of {}", all.join(", ")),
                )
            })
        })
        .collect::<std::result::Result<_, _>>()?;
    let options = SpectralOptions {
        signals,
        settle_s: a.settle_s,
        segment_s: a.segment_s,
        f_min_hz: a.f_min_hz,
        f_max_hz: a.f_max_hz,
        prominence_db: a.prominence_db,
        predict_points: a.predict.then_some(a.points),
        moving_window: sim.settings.window.is_some(),
        passband_hz: (a.from.is_some() && sim.settings.anti_alias && sim.settings.record_every > 1)
            .then(|| {
                trackdyn::results::decimate::PASSBAND * 0.5
                    / (sim.settings.newmark.dt * sim.settings.record_every as f64)
            }),
    };
    let channels = options.channels(sys);
    let clock = std::time::Instant::now();
    let dt_run = sim.settings.newmark.dt;
    let duration = sim.settings.steps as f64 * dt_run;
    // Samples: every step of a run done here; the history's rows when read.
    let dt = if history.is_some() {
        dt_run * sim.settings.record_every as f64
    } else {
        dt_run
    };
    if let Some(dir) = &a.from {
        use trackdyn::analysis::spectral_checks::{check_history_rate, response_content_hz};
        let content = response_content_hz(&inputs, sys.track.rail.highest_bending_frequency_hz());
        check_history_rate(
            sim.settings.record_every,
            dt_run,
            content,
            sim.settings.anti_alias,
        )
        .with_context(|| format!("spectrum --from {}", dir.display()))?;
    }
    let settings = options.settings(sys, &inputs, duration, dt)?;
    let params = WelchParams::new(settings.nperseg);
    let recorded = match &history {
        Some(h) => read_history(h, &channels, settings.settle_s, dt, params)?,
        None => {
            let mut rec = SpectrumRecorder::new(
                channels.clone(),
                sim.settings.monitor_sleeper,
                settings.settle_s,
                dt_run,
                1,
                params,
            )?;
            super::simulate(&sim, a.quiet, &stem, Some(&mut rec), None)
                .with_context(|| format!("simulation of {} failed", scenario_path.display()))?;
            rec.finish()
        }
    };
    let run_s = clock.elapsed().as_secs_f64();
    let (spectra, timing) = complete(sys, &inputs, &options, settings, recorded)?;
    for w in &spectra.warnings {
        tell!("warning: {w}");
    }
    let clock = std::time::Instant::now();
    report::spectrum::write(&spectra, &sim.title, &sim.subtitle, &warnings, &mut dir)?;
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
    let common = crate::Common {
        scenario: scenario_path.clone(),
        out: Some(target.clone()),
        set: a.set.clone(),
        quiet: a.quiet,
        limits: a.limits.clone(),
        figure: a.figure.clone(),
    };
    super::write_provenance(&mut dir, &sc, &common)?;
    let files = dir.file_count();
    let path = super::publish(dir)?;
    if !a.quiet {
        say!("{}", report::heading(&sim.title, &sim.subtitle));
        let s0 = &spectra.signals[0];
        say!(
            "  Welch: {} segments of {:.4} s (Δf {:.3} Hz), {:.2}–{:.0} Hz",
            s0.psd.segments,
            spectra.settings.segment_s,
            s0.psd.df(),
            spectra.settings.f_min_hz,
            spectra.settings.f_max_hz
        );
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
            say!(
                "  {}: rms {:.4e} {}; {}",
                x.signal,
                x.rms,
                x.unit,
                named.join(", ")
            );
        }
        for c in &spectra.comparisons {
            say!(
                "  {}: rms {:.4e} (time) vs {:.4e} (prediction), ratio {:.3}",
                c.signal,
                c.rms_time_domain,
                c.rms_predicted,
                c.rms_time_domain / c.rms_predicted
            );
        }
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}

/// The PSDs of `channels` from a finished run's `history.csv` (rows every
/// `dt` s), after `settle_s`.
fn read_history(
    path: &std::path::Path,
    channels: &[Channel],
    settle_s: f64,
    dt: f64,
    params: WelchParams,
) -> Result<Vec<(Channel, trackdyn::analysis::spectrum::Psd)>> {
    let text = trackdyn::scenario::read_limited(path, 64 << 30)?;
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = rdr.headers()?.iter().map(|s| s.to_string()).collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let t_col = col("time_s").context("history.csv has no time_s column")?;
    let cols: Vec<usize> = channels
        .iter()
        .map(|c| col(&c.name()).with_context(|| format!("history.csv has no column {}", c.name())))
        .collect::<Result<_>>()?;
    let mut acc = channels
        .iter()
        .map(|_| WelchAccumulator::new(1.0 / dt, params))
        .collect::<trackdyn::Result<Vec<_>>>()?;
    let mut last_t: Option<f64> = None;
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: row {}", path.display(), row + 2))?;
        let num = |k: usize| -> Result<f64> {
            rec.get(k)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .with_context(|| {
                    format!(
                        "{}: row {}, column {}: not a finite number",
                        path.display(),
                        row + 2,
                        header[k]
                    )
                })
        };
        // The rows must be the run's samples: in order, one sample
        // interval apart (an edited or concatenated history would give a
        // spectrum on a wrong frequency axis without a sign).
        let t = num(t_col)?;
        if let Some(prev) = last_t {
            // Tolerance: the CSV's 10 significant digits (2e-9 t) and 0.1 % of
            // the interval.
            if (t - prev - dt).abs() > 1e-3 * dt + 2e-9 * t.abs() {
                return Err(trackdyn::Error::invalid(
                    "history.csv time_s",
                    format!("{t} at row {} after {prev}", row + 2),
                    format!(
                        "rows must be one sample interval apart, {dt:e} s (the scenario's run.dt_s × output.record_every), in order"
                    ),
                )
                .into());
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
