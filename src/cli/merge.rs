//! Shards and `trackdyn merge`: a shard writes its `part.json`; `merge`
//! checks the parts are one study covering every index once and writes the
//! outputs of the unsharded study.

use std::path::PathBuf;

use anyhow::{Context, Result};

use trackdyn::batch::{merge_parts, monte_carlo_stats, Part, Point, Realisation, Sweep, Vary};
use trackdyn::output::{Files, OutputDir};
use trackdyn::report;
use trackdyn::scenario::Scenario;

/// Write a shard's `part.json` (and provenance) and publish.
#[allow(clippy::too_many_arguments)]
pub fn write_part(
    kind: &str,
    c: &crate::Common,
    sc: &Scenario,
    study: serde_json::Value,
    total: usize,
    range: std::ops::Range<usize>,
    results: serde_json::Value,
    mut dir: trackdyn::plot::Styled<OutputDir>,
) -> Result<()> {
    let part = Part {
        tool: "trackdyn".into(),
        kind: kind.into(),
        scenario_path: c.scenario.display().to_string(),
        scenario_resolved: sc.resolved().to_toml()?,
        study,
        total,
        range: (range.start, range.end),
        results,
    };
    dir.write_json("part.json", &part)?;
    super::write_provenance(&mut dir, sc, c)?;
    let path = super::publish(dir)?;
    if !c.quiet {
        say!(
            "{kind} part {}..{} of {total}: wrote {}",
            range.start,
            range.end,
            path.display()
        );
    }
    Ok(())
}

/// Arguments of `merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The shards' output directories (each with a part.json).
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output folder of the merged study.
    #[arg(long)]
    pub out: PathBuf,
    /// No summary on the console.
    #[arg(long)]
    pub quiet: bool,
    /// Mode families drawn by a modes or receptance sweep (as `sweep
    /// --modes`).
    #[arg(long, value_name = "FAMILIES", value_delimiter = ',')]
    pub modes: Vec<String>,
    #[command(flatten)]
    pub figure: crate::FigureArgs,
}

pub fn main(a: &Args) -> Result<()> {
    // SIGINT/SIGTERM: the staging directory and its lock are removed, exit
    // 130 (they were left beside --out).
    let _ = super::interrupt_flag(false);
    let parts = a
        .parts
        .iter()
        .map(|d| {
            let f = d.join("part.json");
            let text = trackdyn::scenario::read_limited(&f, 1 << 30)?;
            serde_json::from_str::<Part>(&text).with_context(|| format!("{}", f.display()))
        })
        .collect::<Result<Vec<_>>>()?;
    let (first, items) = merge_parts(parts)?;
    let set: Vec<String> = serde_json::from_value(first.study["set"].clone())?;
    let scenario = PathBuf::from(&first.scenario_path);
    let sc = Scenario::load(&scenario, &set)?;
    if sc.resolved().to_toml()? != first.scenario_resolved {
        return Err(trackdyn::Error::invalid(
            "merge",
            first.scenario_path.as_str(),
            "the scenario file changed since the shards ran",
        )
        .into());
    }
    let mut dir = trackdyn::plot::Styled::new(OutputDir::create(&a.out)?, a.figure.style());
    match first.kind.as_str() {
        "sweep" => {
            let sweep = Sweep {
                vary: serde_json::from_value::<Vec<Vary>>(first.study["vary"].clone())?,
                analysis: serde_json::from_value(first.study["analysis"].clone())?,
                set: set.clone(),
            };
            let mut points: Vec<Point> = items
                .into_iter()
                .map(serde_json::from_value)
                .collect::<std::result::Result<_, _>>()?;
            let warnings = trackdyn::batch::tracked::track(&sweep.vary, &mut points);
            for w in &warnings {
                tell!("warning: {w}");
            }
            report::sweep::write(&sweep, &points, &sc.title, &a.modes, &warnings, &mut dir)?;
        }
        "montecarlo" => {
            let seed: u64 = serde_json::from_value(first.study["seed"].clone())?;
            let runs: Vec<Realisation> = items
                .into_iter()
                .map(serde_json::from_value)
                .collect::<std::result::Result<_, _>>()?;
            let sample: Vec<trackdyn::batch::Sample> =
                serde_json::from_value(first.study["sample"].clone()).unwrap_or_default();
            let quantities: Vec<trackdyn::batch::Quantity> = match first.study.get("quantity") {
                Some(v) => trackdyn::batch::quantity::parse_list(&serde_json::from_value::<
                    Vec<String>,
                >(v.clone())?)?,
                None => vec![trackdyn::batch::Quantity::MaxContactForce],
            };
            let stats = monte_carlo_stats(seed, &sample, &quantities, &runs);
            report::montecarlo::write(&runs, &stats, &sc.title, &mut dir)?;
        }
        other => {
            return Err(trackdyn::Error::invalid("merge", other, "unknown kind of part").into())
        }
    }
    let common = crate::Common {
        scenario,
        out: Some(a.out.clone()),
        set,
        quiet: a.quiet,
        limits: Default::default(),
        figure: a.figure.clone(),
    };
    super::write_provenance(&mut dir, &sc, &common)?;
    let files = dir.file_count();
    let path = super::publish(dir)?;
    if !a.quiet {
        say!(
            "merged {} results: wrote {files} files to {}",
            first.total,
            path.display()
        );
    }
    Ok(())
}
