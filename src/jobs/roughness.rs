//! `trackdyn roughness`: a random profile generated from a roughness
//! spectrum, its `summary.json` (rms against the target) and figures.

use std::path::PathBuf;

use super::Finished;
use crate::error::{Error, Result};
use crate::model::excitation::profile::{Generation, Method};
use crate::model::excitation::roughness::{parse_table, Spectrum};
use crate::output::OutputDir;
use crate::plot::{FigureStyle, Styled};
use crate::report::roughness::RoughnessSummary;
use crate::resources::{free_disk_bytes, Estimate, Limits};
use crate::scenario::{read_limited, MAX_DATA_BYTES};

/// The roughness job: `generation` (checked by [`Roughness::new`]) under
/// the spectrum's `name` (as the summary and figures give it).
#[derive(Debug)]
pub struct Roughness {
    /// Name of the profile (file stem).
    pub name: String,
    /// What to generate.
    pub generation: Generation,
    /// Output folder.
    pub out: PathBuf,
    /// Figure style.
    pub style: FigureStyle,
    /// Resource limits.
    pub limits: Limits,
    /// The command line recorded in `run.json`.
    pub command: Vec<String>,
}

impl Roughness {
    /// Check the generation (fields named as the command's options,
    /// `--length-m`); nothing is generated yet.
    pub fn new(
        name: &str,
        generation: Generation,
        out: PathBuf,
        style: FigureStyle,
        limits: Limits,
        command: Vec<String>,
    ) -> Result<Self> {
        generation.validate("--").map_err(|e| {
            crate::Error::Message(e.to_string().replace("--.", "--").replace('_', "-"))
        })?;
        Ok(Roughness {
            name: name.into(),
            generation,
            out,
            style,
            limits,
            command,
        })
    }

    /// Memory, work and output of the profile (the direct sum's cosines ×
    /// samples counted).
    pub fn estimate(&self) -> Estimate {
        let g = &self.generation;
        let mut e = crate::resources::profile(g.samples(), g.method, g.cosines);
        e.flops_hint = Some(
            "; use fewer cosines (--cosines), the fft method, a shorter profile (--length-m) or a coarser --dx-m, or raise --max-gflop"
                .into(),
        );
        e
    }

    /// The estimate, checked against the limits and the free space.
    pub fn check(&self) -> Result<Estimate> {
        let e = self.estimate();
        e.check(&self.limits, free_disk_bytes(&self.out))?;
        Ok(e)
    }

    /// Generate, write and publish.
    pub fn execute(self) -> Result<Finished<RoughnessSummary>> {
        self.check()?;
        let mut dir = Styled::new(OutputDir::create(&self.out)?, self.style);
        let profile = self.generation.generate();
        let summary =
            crate::report::roughness::write(&self.name, &self.generation, &profile, &mut dir)?;
        let warnings = summary.warnings.clone();
        super::finish_without_scenario(dir, &self.command, serde_json::json!({}), summary, warnings)
    }
}

/// The spectrum of `--spectrum`: a named one, a CSV table (`*.csv`), or
/// several joined by `+` (summed).
pub fn spectrum_of(arg: &str) -> Result<Spectrum> {
    let mut parts = Vec::new();
    for name in arg.split('+').map(str::trim) {
        if name.to_ascii_lowercase().ends_with(".csv") {
            let text = read_limited(std::path::Path::new(name), MAX_DATA_BYTES)?;
            parts.push(Spectrum::Table(parse_table(&text, name)?));
        } else {
            parts.push(Spectrum::named(name).map_err(|_| {
                Error::invalid(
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

/// The wavelength band of `--band-m` (`shortest:longest`, m), default the
/// spectrum's stated band.
pub fn band_of(arg: Option<&str>, s: &Spectrum) -> Result<(f64, f64)> {
    let Some(b) = arg else {
        return Ok(s.natural_band_m());
    };
    let parsed = b
        .split_once(':')
        .and_then(|(a, c)| Some((a.trim().parse::<f64>().ok()?, c.trim().parse::<f64>().ok()?)));
    parsed.ok_or_else(|| {
        Error::invalid(
            "--band-m",
            b,
            "must be shortest:longest in metres, e.g. 0.1:30",
        )
    })
}

/// The generation method of `--method`: `fft` or `cosines`.
pub fn method_of(arg: &str) -> Result<Method> {
    match arg {
        "fft" => Ok(Method::Fft),
        "cosines" => Ok(Method::Cosines),
        m => Err(Error::invalid("--method", m, "must be fft or cosines")),
    }
}
