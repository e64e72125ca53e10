//! `trackdyn spectrum`: spectra of a run's responses (the run done here, or
//! read back from a finished run's directory), named peaks, band levels,
//! and the frequency-domain prediction.

use std::path::PathBuf;

use anyhow::{bail, Result};

use trackdyn::report;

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
    /// [default: see the user guide, "Spectra"].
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
    let scenario_path = match (&a.from, &a.scenario) {
        (Some(d), _) => d.join("scenario.toml"),
        (None, Some(s)) => s.clone(),
        (None, None) => bail!("give a scenario file, or --from DIR of a finished run"),
    };
    let stem = match &a.from {
        Some(d) => super::stem(d),
        None => super::stem(&scenario_path),
    };
    let req = trackdyn::jobs::Request {
        scenario: scenario_path,
        set: a.set.clone(),
        out: a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}-spectrum"))),
        style: a.figure.style(),
        limits: super::limits(&a.limits)?,
        command: super::command_line(),
    };
    let options = trackdyn::jobs::SpectrumOptions {
        signals: a.signals.clone(),
        settle_s: a.settle_s,
        segment_s: a.segment_s,
        f_min_hz: a.f_min_hz,
        f_max_hz: a.f_max_hz,
        prominence_db: a.prominence_db,
        predict_points: a.predict.then_some(a.points),
    };
    let job = trackdyn::jobs::Spectrum::new(req, a.from.clone(), options)?;
    let done = super::watched(job.steps(), a.quiet, &stem, |w| job.execute(w))?;
    super::tell_finished(&done);
    let (files, path) = (done.files, &done.path);
    let (spectra, sim) = (&done.result.spectra, &done.result.simulation);
    if !a.quiet {
        say!("{}", report::heading(&sim.title, &sim.subtitle));
        for line in report::spectrum::console_lines(spectra) {
            say!("  {line}");
        }
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
