//! `trackdyn roughness`: generate a random profile from a spectrum.

use std::path::PathBuf;

use anyhow::Result;

use trackdyn::model::excitation::profile::{Generation, Method};
use trackdyn::model::excitation::roughness::{parse_table, Spectrum};
use trackdyn::scenario::{read_limited, MAX_DATA_BYTES};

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

fn spectrum(arg: &str) -> Result<Spectrum> {
    let mut parts = Vec::new();
    for name in arg.split('+').map(str::trim) {
        if name.to_ascii_lowercase().ends_with(".csv") {
            let text = read_limited(std::path::Path::new(name), MAX_DATA_BYTES)?;
            parts.push(Spectrum::Table(parse_table(&text, name)?));
        } else {
            parts.push(Spectrum::named(name).map_err(|_| {
                trackdyn::Error::invalid(
                    "--spectrum",
                    format!("\"{name}\""),
                    "must be fra1 … fra6, german_low, german_high, iso3095 or a .csv table (several joined by +)",
                )
            })?);
        }
    }
    Ok(if parts.len() == 1 {
        parts.remove(0)
    } else {
        Spectrum::Sum(parts)
    })
}

fn band(arg: &Option<String>, s: &Spectrum) -> Result<(f64, f64)> {
    let Some(b) = arg else {
        return Ok(s.natural_band_m());
    };
    let parsed = b
        .split_once(':')
        .and_then(|(a, c)| Some((a.trim().parse::<f64>().ok()?, c.trim().parse::<f64>().ok()?)));
    parsed.ok_or_else(|| {
        trackdyn::Error::invalid(
            "--band-m",
            b,
            "must be shortest:longest in metres, e.g. 0.1:30",
        )
        .into()
    })
}

pub fn main(a: &Args) -> Result<()> {
    let s = spectrum(&a.spectrum)?;
    let (lo, hi) = band(&a.band_m, &s)?;
    let method = match a.method.as_str() {
        "fft" => Method::Fft,
        "cosines" => Method::Cosines,
        m => {
            return Err(trackdyn::Error::invalid("--method", m, "must be fft or cosines").into());
        }
    };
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
    let job = trackdyn::jobs::Roughness::new(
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
        say!(
            "{}: {} samples at {} m over {} m, band {}–{} m, seed {}",
            a.spectrum,
            summary.samples,
            summary.spacing_m,
            summary.length_m,
            lo,
            hi,
            a.seed
        );
        say!(
            "  rms {:.4} mm (target sqrt(∫S) {:.4} mm)",
            summary.rms_m * 1e3,
            summary.target_rms_m * 1e3
        );
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
