//! `trackdyn figures`: rebuild `figures/` ([`trackdyn::jobs::Figures`]).

use std::path::Path;

use anyhow::Result;

/// Each figure folder is its own output directory (replaced whole); other
/// folders under `out` (e.g. `performance/`) are left alone.
pub fn main(
    analyses: &Path,
    out: &Path,
    quiet: bool,
    style: trackdyn::plot::FigureStyle,
    limits: &crate::LimitArgs,
) -> Result<()> {
    let _ = super::interrupt_flag(false);
    let job = trackdyn::jobs::Figures {
        analyses: analyses.to_path_buf(),
        out: out.to_path_buf(),
        style,
        limits: super::limits(limits)?,
    };
    super::announce(&job.estimate()?, quiet);
    let done = job.execute(&mut super::Console { quiet })?;
    for w in &done.warnings {
        tell!("warning: {w}");
    }
    for d in done.folders.iter().flat_map(|f| &f.figure_defects) {
        tell!("warning: figure {d}");
    }
    if !quiet {
        for (name, s) in &done.examples {
            let k = s.peak_factor.iter().cloned().fold(f64::MIN, f64::max);
            say!(
                "{name}: peak/static {k:.3}, contact loss {:?} s",
                s.contact_loss_duration_s
            );
        }
        say!("wrote {} files to {}", done.files(), out.display());
    }
    Ok(())
}
