//! `trackdyn montecarlo`: N realisations of a scenario's random roughness
//! in parallel; runs.csv, stats.json, figures.

use std::path::PathBuf;

use anyhow::Result;

use trackdyn::batch::{monte_carlo_stats, MonteCarlo};
use trackdyn::output::OutputDir;
use trackdyn::report;
use trackdyn::resources::{free_disk_bytes, Estimate};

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
    let mc = MonteCarlo {
        runs: args.runs,
        seed: args.seed,
        set: a.set.clone(),
        sample: args
            .sample
            .iter()
            .map(|s| trackdyn::batch::Sample::parse(s))
            .collect::<trackdyn::Result<_>>()?,
    };
    let quantities = trackdyn::batch::quantity::parse_list(&args.quantities)?;
    let (sc, _, _) = mc.scenario(&a.scenario, 0)?;
    let target = a.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!("{}-montecarlo", super::stem(&a.scenario)))
    });
    let range = match &args.shard {
        Some(spec) => trackdyn::batch::shard_range(spec, args.runs)?,
        None => 0..args.runs,
    };
    let count = range.len();
    let one = sc.estimate_run();
    let threads = rayon::current_num_threads().min(count.max(1)) as f64;
    let total = Estimate {
        job: format!("Monte Carlo of {count} runs"),
        memory_bytes: one.memory_bytes * threads,
        steps: one.steps * count as f64,
        flops: one.flops * count as f64,
        output_bytes: 2e6 + 300.0 * count as f64,
        seconds: one.seconds * count as f64 / threads,
        flops_hint: None,
    };
    total.check(&super::limits(&a.limits)?, free_disk_bytes(&target))?;
    if let (false, Some(line)) = (a.quiet, total.announcement()) {
        tell!("{line}");
    }
    let mut dir = trackdyn::plot::Styled::new(OutputDir::create(&target)?, a.figure.style());
    let pb = super::progress(count, a.quiet, "montecarlo");
    let runs = mc.run(&a.scenario, range.clone(), &|| pb.inc(1))?;
    pb.finish_and_clear();
    if args.shard.is_some() {
        let study = serde_json::json!({
            "runs": mc.runs, "seed": mc.seed, "set": mc.set, "sample": mc.sample,
            "quantity": quantities
        });
        let base = trackdyn::scenario::Scenario::load(&a.scenario, &a.set)?;
        return super::merge::write_part(
            "montecarlo",
            a,
            &base,
            study,
            args.runs,
            range,
            serde_json::to_value(&runs)?,
            dir,
        );
    }
    let stats = monte_carlo_stats(args.seed, &mc.sample, &quantities, &runs);
    for w in &stats.warnings {
        tell!("warning: {w}");
    }
    report::montecarlo::write(&runs, &stats, &sc.title, &mut dir)?;
    // The study's scenario, as a merge of its shards records it: the file
    // with the overrides; each run's seeds and drawn values are in
    // runs.csv (run 0's derived scenario made the provenance of the same
    // study differ from the merged one's, seed = 1).
    let base = trackdyn::scenario::Scenario::load(&a.scenario, &a.set)?;
    super::write_provenance(&mut dir, &base, a)?;
    let files = dir.file_count();
    let path = super::publish(dir)?;
    if !a.quiet {
        say!("{}: {} runs", sc.title, stats.runs);
        for q in &stats.quantities {
            let Some(s) = &q.summary else { continue };
            let (k, unit) = q.quantity.display_unit();
            let ci = s.mean.ci95.unwrap_or((f64::NAN, f64::NAN));
            say!(
                "  {}: mean {:.4} {unit} (95 % CI {:.4}–{:.4}), std {:.4}, p99 {:.4} ({} runs)",
                q.quantity.words(),
                s.mean.value * k,
                ci.0 * k,
                ci.1 * k,
                s.std * k,
                s.percentiles[2].1.value * k,
                q.runs_with_value
            );
        }
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
