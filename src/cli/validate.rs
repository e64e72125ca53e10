//! `trackdyn validate`: the validation suite ([`trackdyn::jobs::Validate`]).

use std::path::Path;

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressStyle};

/// Run the suite, publish the report, print the verdicts; exit status 1
/// when a check fails.
pub fn main(
    analyses: &Path,
    out: &Path,
    quick: bool,
    only: &[String],
    quiet: bool,
    style: trackdyn::plot::FigureStyle,
) -> Result<()> {
    let _ = super::interrupt_flag(false);
    let job = trackdyn::jobs::Validate {
        analyses: analyses.to_path_buf(),
        out: out.to_path_buf(),
        quick,
        style,
        only: only.to_vec(),
        command: std::env::args().collect(),
    };
    let names = job.item_names();
    let pb = if quiet {
        ProgressBar::hidden()
    } else {
        let pb = ProgressBar::new(names.len() as u64);
        pb.set_style(
            ProgressStyle::with_template("validate [{bar:30}] {pos}/{len} {msg} ({elapsed})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        pb
    };
    let done = job.execute(&mut |i, name| {
        pb.set_position(i as u64);
        pb.set_message(name.to_string());
    })?;
    pb.finish_and_clear();
    for d in &done.figure_defects {
        tell!("warning: figure {d}");
    }
    let r = &done.result;
    if !quiet {
        for c in &r.checks {
            let verdict = match c.status {
                trackdyn::report::validation::Status::Pass => "pass   ",
                trackdyn::report::validation::Status::Fail => "FAIL   ",
                trackdyn::report::validation::Status::Differs => "differs",
            };
            say!("{verdict} {}: {}", c.group, c.name);
        }
        say!(
            "{} checks: {} pass, {} fail, {} differ from the paper for a stated reason; report in {}",
            r.checks_total,
            r.passed,
            r.failed,
            r.differ,
            done.path.display()
        );
    }
    if r.failed > 0 {
        bail!("{} check(s) failed: {}", r.failed, r.failures().join("; "));
    }
    Ok(())
}
