//! `trackdyn figures`: rebuild `figures/` from the paper's four examples.

use std::path::Path;

use anyhow::{Context, Result};

use trackdyn::analysis::modes::ModalAnalysis;
use trackdyn::analysis::receptance::ReceptanceAnalysis;
use trackdyn::output::{Files, OutputDir};
use trackdyn::report;
use trackdyn::scenario::Scenario;

/// The paper's examples, in order.
pub const PAPER_EXAMPLES: [&str; 4] = [
    "dong-1994",
    "newton-clark-1979",
    "fermer-nielsen-1995",
    "zhai-1996",
];

pub fn main(analyses: &Path, out: &Path, quiet: bool) -> Result<()> {
    let mut dir = OutputDir::create(out)?;
    for name in PAPER_EXAMPLES {
        let path = analyses.join(format!("{name}.toml"));
        let sc = Scenario::load(&path, &[])?;
        let sim = sc.build()?;
        let result = super::simulate(&sim, quiet, name, None)
            .with_context(|| format!("simulation of {} failed", path.display()))?;
        let mut sub = dir.subdir(name);
        sub.write_json("summary.json", &result.summary)?;
        for (file, chart) in report::run::charts(&result) {
            trackdyn::plot::render(&chart, file, &mut sub)?;
        }
        let heading = report::heading(&sim.title, &sim.subtitle);
        let modal = ModalAnalysis::compute(&sim.system, 2000.0, false)?;
        report::modes::write(
            &sim.system,
            &heading,
            &modal,
            &mut dir.subdir(&format!("{name}/modes")),
        )?;
        let rec = ReceptanceAnalysis::compute(&sim.system, (1.0, 5000.0, 2000))?;
        report::receptance::write(
            &heading,
            &rec,
            &mut dir.subdir(&format!("{name}/receptance")),
        )?;
        if !quiet {
            let s = &result.summary;
            let k = s.peak_factor.iter().cloned().fold(f64::MIN, f64::max);
            println!(
                "{name}: peak/static {k:.3}, contact loss {:?} s",
                s.contact_loss_duration_s
            );
        }
    }
    let files = dir.file_count();
    let path = dir.publish()?;
    if !quiet {
        println!("wrote {files} files to {}", path.display());
    }
    Ok(())
}
