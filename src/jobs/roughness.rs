//! `trackdyn roughness`: a random profile generated from a roughness
//! spectrum, its `summary.json` (rms against the target) and figures.

use std::path::PathBuf;

use super::Finished;
use crate::error::Result;
use crate::model::excitation::profile::Generation;
use crate::output::{Files, OutputDir};
use crate::plot::{FigureStyle, Styled};
use crate::report::roughness::RoughnessSummary;
use crate::resources::{free_disk_bytes, Estimate, Limits};

/// The roughness job: `generation` (checked by [`Roughness::new`]) under
/// the spectrum's `name` (as the summary and figures give it).
#[derive(Debug)]
pub struct Roughness {
    pub name: String,
    pub generation: Generation,
    pub out: PathBuf,
    pub style: FigureStyle,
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
        dir.write_json(
            "run.json",
            &serde_json::json!({
                "tool": "trackdyn",
                "version": env!("CARGO_PKG_VERSION"),
                "command": self.command,
            }),
        )?;
        let files = dir.file_count();
        let figure_defects = dir.figure_defects().to_vec();
        let path = dir.files.publish()?;
        Ok(Finished {
            warnings: summary.warnings.clone(),
            result: summary,
            path,
            files,
            figure_defects,
        })
    }
}
