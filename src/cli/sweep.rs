//! `trackdyn sweep`: a grid of one or two scenario values, every point run
//! (or its modes computed) in parallel; `sweep.csv`, `sweep.json`, figures.

use std::path::PathBuf;

use anyhow::Result;

use trackdyn::batch::{Analysis, Vary};
use trackdyn::jobs;

/// Arguments of `sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario, output folder (default out/<scenario-stem>-sweep/),
    /// `--set` overrides for every point, `--quiet`, limits.
    #[command(flatten)]
    pub common: crate::Common,
    /// A varied value: KEY=FROM:TO:STEP or KEY=V1,V2,... (any dotted
    /// scenario key). Once or twice (a grid).
    #[arg(long = "vary", value_name = "KEY=VALUES", required = true)]
    pub vary: Vec<String>,
    /// What each point computes: run (impact forces, extremes), modes
    /// (named natural frequencies and damping ratios) or receptance (the
    /// labelled receptance peaks, 1–5000 Hz, 2000 points).
    #[arg(long, default_value = "run", value_parser = analysis_names())]
    pub analysis: Analysis,
    /// Mode families drawn in sweep_frequencies (modes and receptance
    /// sweeps), comma-separated: car_body_bounce, car_body_pitch,
    /// bogie_bounce, bogie_pitch, p2, rail_on_pads, pinned_pinned (in a
    /// train of several vehicle kinds the vehicle families per class of
    /// vehicles: car_body_bounce_v1, car_body_bounce_v2_v3, …). Default:
    /// up to four of those whose frequency changes by more than 1 %.
    /// sweep.csv has every family.
    #[arg(long, value_name = "FAMILIES", value_delimiter = ',')]
    pub modes: Vec<String>,
    /// Run only the K-th of N contiguous parts of the grid and write its
    /// `part.json`; `trackdyn merge` combines the parts.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
}

/// `--analysis`: one of [`Analysis::NAMES`], shown in the help.
fn analysis_names() -> impl clap::builder::TypedValueParser<Value = Analysis> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(Analysis::NAMES.map(|(n, _)| n))
        .map(|s| s.parse::<Analysis>().unwrap_or(Analysis::Run))
}

pub fn main(args: &Args) -> Result<()> {
    // SIGINT/SIGTERM: the staging directory and its lock are removed, exit
    // 130 (they were left beside --out).
    let _ = super::interrupt_flag(false);
    let a = &args.common;
    let mut req = super::request(a)?;
    if a.out.is_none() {
        req.out = PathBuf::from("out").join(format!("{}-sweep", super::stem(&a.scenario)));
    }
    let vary = args
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<_, _>>()?;
    let job = jobs::Sweep::new(
        req,
        vary,
        args.analysis,
        args.modes.clone(),
        args.shard.as_deref(),
    )?;
    super::announce(&job.estimate(), a.quiet);
    let pb = super::progress(job.range().len(), a.quiet, "sweep");
    let done = job.execute(&|| pb.inc(1))?;
    pb.finish_and_clear();
    super::tell_finished(&done);
    if !a.quiet {
        let r = &done.result;
        match &r.shard {
            Some(s) => super::say_part("sweep", s, &done.path),
            None => say!(
                "{}: {} points ({}), wrote {} files to {}",
                r.title,
                r.points.len(),
                r.sweep
                    .vary
                    .iter()
                    .map(|v| format!("{} × {}", v.key, v.values.len()))
                    .collect::<Vec<_>>()
                    .join(", "),
                done.files,
                done.path.display()
            ),
        }
    }
    Ok(())
}
