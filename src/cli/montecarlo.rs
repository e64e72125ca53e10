//! `trackdyn montecarlo`: N realisations of a scenario's random roughness
//! in parallel; runs.csv, stats.json, figures.

use std::path::PathBuf;

use anyhow::Result;

use trackdyn::jobs;

/// Arguments of `montecarlo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario (with a roughness), output folder (default
    /// out/<scenario-stem>-montecarlo/), `--set` overrides for every run,
    /// `--quiet`, limits.
    #[command(flatten)]
    pub common: crate::Common,
    /// Number of realisations.
    #[arg(long)]
    pub runs: usize,
    /// Master seed: run i's roughness seeds derive from it and i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A parameter drawn per run, repeatable: `KEY=normal:MEAN:SD`,
    /// `KEY=lognormal:MEAN:COV` (positive quantities) or
    /// `KEY=uniform:LO:HI`; a run's draws derive from the seed and its
    /// index.
    #[arg(long, value_name = "KEY=DIST")]
    pub sample: Vec<String>,
    /// A scalar of each run to summarise (statistics in stats.json and
    /// stats.md, exceedance and histogram figures), repeatable: a runs.csv
    /// column (max_contact_force_n, p1_max_n, p2_max_n, dynamic_factor,
    /// min_contact_force_n, contact_force_std_n, contact_loss_max_s,
    /// secondary_force_max_n, primary_force_max_n) or p1, p2
    /// [default: max_contact_force_n].
    #[arg(long = "quantity", value_name = "NAME")]
    pub quantities: Vec<String>,
    /// Run only the K-th of N contiguous parts of the runs and write its
    /// `part.json`; `trackdyn merge` combines the parts.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
}

pub fn main(args: &Args) -> Result<()> {
    // SIGINT/SIGTERM: the staging directory and its lock are removed, exit
    // 130 (they were left beside --out).
    let _ = super::interrupt_flag(false);
    let a = &args.common;
    let mut req = super::request(a)?;
    if a.out.is_none() {
        req.out = PathBuf::from("out").join(format!("{}-montecarlo", super::stem(&a.scenario)));
    }
    let sample = args
        .sample
        .iter()
        .map(|s| trackdyn::batch::Sample::parse(s))
        .collect::<trackdyn::Result<_>>()?;
    let quantities = trackdyn::batch::quantity::parse_list(&args.quantities)?;
    let job = jobs::MonteCarlo::new(
        req,
        args.runs,
        args.seed,
        sample,
        quantities,
        args.shard.as_deref(),
    )?;
    super::announce(&job.estimate(), a.quiet);
    let pb = super::progress(job.range().len(), a.quiet, "montecarlo");
    let done = job.execute(&|| pb.inc(1))?;
    pb.finish_and_clear();
    super::tell_finished(&done);
    if a.quiet {
        return Ok(());
    }
    let r = &done.result;
    match (&r.shard, &r.stats) {
        (Some(s), _) => super::say_part("montecarlo", s, &done.path),
        (None, Some(stats)) => {
            say!("{}: {} runs", r.title, stats.runs);
            for line in trackdyn::report::montecarlo::console_lines(stats) {
                say!("  {line}");
            }
            say!("  wrote {} files to {}", done.files, done.path.display());
        }
        (None, None) => {}
    }
    Ok(())
}
