//! `trackdyn roughness`: generate a random profile from a spectrum.

use std::path::PathBuf;

use anyhow::Result;

use trackdyn::jobs::roughness;
use trackdyn::model::excitation::profile::Generation;

/// Arguments of `roughness`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Spectrum: fra1 … fra6, german_low, german_high, iso3095 or a CSV table
    /// (`*.csv`); several joined by `+` are summed (e.g. german_low+iso3095).
    #[arg(long)]
    pub spectrum: String,
    /// Length of the profile (m).
    #[arg(long, default_value_t = 1000.0)]
    pub length_m: f64,
    /// Where the profile starts on the line (m). With the `start_m`,
    /// `length_m`, `spacing_m`, `band_m` and `seed` of a run's resolved
    /// `scenario.toml` this writes the very profile that run used.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub start_m: f64,
    /// Sample spacing (m); default a tenth of the shortest wavelength, at most 5 cm.
    #[arg(long)]
    pub dx_m: Option<f64>,
    /// Seed of the random phases (same seed, same bytes).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Wavelength band kept, `shortest:longest` (m); default the spectrum's stated band.
    #[arg(long)]
    pub band_m: Option<String>,
    /// `fft` (inverse FFT) or `cosines` (direct sum at random wavenumbers).
    #[arg(long, default_value = "fft")]
    pub method: String,
    /// Number of cosines for `--method cosines`.
    #[arg(long, default_value_t = 1000)]
    pub cosines: usize,
    /// Gaussian amplitudes as well as random phases.
    #[arg(long)]
    pub random_amplitudes: bool,
    /// Output folder (default out/roughness-<spectrum>-seed<seed>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No console summary.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub limits: crate::LimitArgs,
    #[command(flatten)]
    pub figure: crate::FigureArgs,
}

pub fn main(a: &Args) -> Result<()> {
    let s = roughness::spectrum_of(&a.spectrum)?;
    let (lo, hi) = roughness::band_of(a.band_m.as_deref(), &s)?;
    let method = roughness::method_of(&a.method)?;
    let gen = Generation {
        spectrum: s,
        min_wavelength_m: lo,
        max_wavelength_m: hi,
        spacing_m: a.dx_m.unwrap_or((lo / 10.0).min(0.05)),
        length_m: a.length_m,
        start_m: a.start_m,
        seed: a.seed,
        stream: 0,
        method,
        cosines: a.cosines,
        random_amplitudes: a.random_amplitudes,
    };
    let safe: String = a
        .spectrum
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let target = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("roughness-{safe}-seed{}", a.seed)));
    let job = roughness::Roughness::new(
        &a.spectrum,
        gen,
        target,
        a.figure.style(),
        super::limits(&a.limits)?,
        super::command_line(),
    )?;
    let estimate = job.check()?;
    super::announce(&estimate, a.quiet);
    let _ = super::interrupt_flag(false);
    let done = job.execute()?;
    super::tell_finished(&done);
    let (summary, files, path) = (&done.result, done.files, &done.path);
    if !a.quiet {
        say!("{}", summary.console_line(&a.spectrum));
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
