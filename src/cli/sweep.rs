//! `trackdyn sweep`: a grid of one or two scenario values, every point run
//! (or its modes computed) in parallel; `sweep.csv`, `sweep.json`, figures.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Result;

use trackdyn::batch::{Analysis, Sweep, Vary};
use trackdyn::output::OutputDir;
use trackdyn::report;
use trackdyn::resources::{free_disk_bytes, Estimate};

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
    #[arg(long, value_enum, default_value = "run")]
    pub analysis: AnalysisArg,
    /// Mode families drawn in sweep_frequencies (modes and receptance
    /// sweeps), comma-separated: car_body_bounce, car_body_pitch,
    /// bogie_bounce, bogie_pitch, p2, rail_on_pads, pinned_pinned. Default:
    /// up to four of those whose frequency changes by more than 1 %.
    /// sweep.csv has every family.
    #[arg(long, value_name = "FAMILIES", value_delimiter = ',')]
    pub modes: Vec<String>,
    /// Run only the K-th of N contiguous parts of the grid and write its
    /// `part.json`; `trackdyn merge` combines the parts.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum AnalysisArg {
    Run,
    Modes,
    Receptance,
}

pub fn main(args: &Args) -> Result<()> {
    // SIGINT/SIGTERM: the staging directory and its lock are removed, exit
    // 130 (they were left beside --out).
    let _ = super::interrupt_flag(false);
    let a = &args.common;
    let sweep = Sweep {
        vary: args
            .vary
            .iter()
            .map(|v| Vary::parse(v))
            .collect::<Result<_, _>>()?,
        analysis: match args.analysis {
            AnalysisArg::Run => Analysis::Run,
            AnalysisArg::Modes => Analysis::Modes,
            AnalysisArg::Receptance => Analysis::Receptance,
        },
        set: a.set.clone(),
    };
    let all = sweep.points()?;
    let range = match &args.shard {
        Some(spec) => trackdyn::batch::shard_range(spec, all.len())?,
        None => 0..all.len(),
    };
    let points = all[range.clone()].to_vec();
    let target = a.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!("{}-sweep", super::stem(&a.scenario)))
    });
    // The whole sweep's work, and the memory of the points run at once.
    let threads = rayon::current_num_threads().min(points.len()) as f64;
    let mut total = Estimate {
        job: format!("sweep of {} points", points.len()),
        ..Default::default()
    };
    let mut kept = 0.0;
    for p in &points {
        let sc = sweep.scenario(&a.scenario, p)?;
        let e = match sweep.analysis {
            Analysis::Run => sc.estimate_run(),
            Analysis::Modes => sc.estimate_modes(false),
            Analysis::Receptance => sc.estimate_receptance(trackdyn::batch::RECEPTANCE_GRID.1),
        };
        total.memory_bytes = total.memory_bytes.max(e.memory_bytes * threads);
        total.steps += e.steps;
        total.flops += e.flops;
        total.seconds += e.seconds / threads;
        // Each point's modes and shapes are kept for tracking until the
        // grid is done: at most one mode per DOF.
        if sweep.analysis != Analysis::Run {
            let dofs = sc.run_sizes().dofs;
            kept += trackdyn::analysis::modes::tracking::ModeSet::bytes(dofs, dofs);
        }
    }
    total.memory_bytes += kept;
    total.output_bytes = 4e6;
    total.check(&super::limits(&a.limits)?, free_disk_bytes(&target))?;
    if let (false, Some(line)) = (a.quiet, total.announcement()) {
        tell!("{line}");
    }
    let mut dir = trackdyn::plot::Styled::new(OutputDir::create(&target)?, a.figure.style());
    let pb = super::progress(points.len(), a.quiet, "sweep");
    let done = AtomicUsize::new(0);
    let mut results = sweep.run_range(&a.scenario, range.clone(), &|| {
        done.fetch_add(1, Ordering::Relaxed);
        pb.inc(1);
    })?;
    pb.finish_and_clear();
    let base = trackdyn::scenario::Scenario::load(&a.scenario, &a.set)?;
    if args.shard.is_some() {
        let study = serde_json::json!({
            "vary": sweep.vary, "analysis": sweep.analysis, "set": sweep.set,
        });
        return super::merge::write_part(
            "sweep",
            a,
            &base,
            study,
            all.len(),
            range,
            serde_json::to_value(&results)?,
            dir,
        );
    }
    let warnings = trackdyn::batch::tracked::track(&sweep.vary, &mut results);
    for w in &warnings {
        tell!("warning: {w}");
    }
    report::sweep::write(
        &sweep,
        &results,
        &base.title,
        &args.modes,
        &warnings,
        &mut dir,
    )?;
    super::write_provenance(&mut dir, &base, a)?;
    let files = dir.file_count();
    let path = super::publish(dir)?;
    if !a.quiet {
        say!(
            "{}: {} points ({}), wrote {files} files to {}",
            base.title,
            results.len(),
            sweep
                .vary
                .iter()
                .map(|v| format!("{} × {}", v.key, v.values.len()))
                .collect::<Vec<_>>()
                .join(", "),
            path.display()
        );
    }
    Ok(())
}
