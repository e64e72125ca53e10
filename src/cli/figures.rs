//! `trackdyn figures`: rebuild `figures/` from the paper's four examples.

use std::path::{Path, PathBuf};

use anyhow::Result;

use trackdyn::output::Staged;

/// The paper's examples, in order.
pub const PAPER_EXAMPLES: [&str; 4] = [
    "dong-1994",
    "newton-clark-1979",
    "fermer-nielsen-1995",
    "zhai-1996",
];

pub fn main(analyses: &Path, out: &Path, quiet: bool) -> Result<()> {
    let mut staged = Staged::new();
    for name in PAPER_EXAMPLES {
        let scenario: PathBuf = analyses.join(format!("{name}.toml"));
        let (_, result) = super::run::run_scenario(&scenario, &[], quiet)?;
        let dir = out.join(name);
        staged.write(
            &dir.join("summary.json"),
            serde_json::to_string_pretty(&result.summary)?.as_bytes(),
        )?;
        for (file, chart) in super::run::run_charts(&result) {
            trackdyn::plot::render(&chart, &dir.join(file), &mut staged)?;
        }
        // Modal and receptance figures of the same scenario.
        let sc = trackdyn::scenario::Scenario::load(&scenario, &[])?;
        let model = sc.build()?;
        let (_, modal) = super::modes::compute(&model.system, &sc.title, 2000.0, false)?;
        super::modes::stage(&model.system, &modal, &dir.join("modes"), &mut staged)?;
        super::receptance::stage(
            &model.system,
            &sc.title,
            (1.0, 5000.0, 2000),
            &dir.join("receptance"),
            &mut staged,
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
    let files = staged.commit()?;
    if !quiet {
        println!("wrote {} files to {}", files.len(), out.display());
    }
    Ok(())
}
