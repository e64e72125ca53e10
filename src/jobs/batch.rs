//! The batch jobs: [`Sweep`], [`MonteCarlo`] and [`Merge`] of their shards.
//!
//! A sweep or Monte Carlo given a shard (`K/N`) runs only its part of the
//! indices and writes `part.json` (the typed [`Study`], the resolved
//! scenario and its results); [`Merge`] checks that parts are one study
//! covering every index once and writes the unsharded study's outputs, byte
//! for byte.

use std::ops::Range;
use std::path::{Path, PathBuf};

use super::{finish, open, Finished, Request};
use crate::analysis::modes::tracking::ModeSet;
use crate::batch::{
    self, Analysis, Merged, MonteCarloStats, Part, Point, Quantity, Realisation, Study,
};
use crate::error::{Error, Result};
use crate::output::{Files, OutputDir};
use crate::plot::Styled;
use crate::report;
use crate::resources::{self, Estimate, TABLE_ROW_BYTES};
use crate::scenario::Scenario;

/// The part of a study's indices a shard ran.
#[derive(Debug, Clone, PartialEq)]
pub struct Shard {
    /// The indices run (grid points or runs), `[start, end)`.
    pub range: Range<usize>,
    /// The indices of the whole study.
    pub total: usize,
}

/// The indices of `K/N` of a study of `total` (all with `None`).
fn shard_of(spec: Option<&str>, total: usize) -> Result<Option<Shard>> {
    spec.map(|s| {
        Ok(Shard {
            range: batch::shard_range(s, total)?,
            total,
        })
    })
    .transpose()
}

/// Threads a batch of `count` independent jobs runs on at once.
fn threads(count: usize) -> usize {
    rayon::current_num_threads().min(count.max(1))
}

/// The work of the sweep's `points` of the scenario file `path` and the
/// memory of the points run at once (and, for modes and receptance, of
/// every point's modes kept for the tracking: at most one mode per DOF);
/// every point's scenario is loaded and checked.
pub fn sweep_estimate(sweep: &batch::Sweep, path: &Path, points: &[Vec<f64>]) -> Result<Estimate> {
    let mut kept = 0.0;
    let mut each = Vec::with_capacity(points.len());
    for p in points {
        let sc = sweep.scenario(path, p)?;
        each.push(match sweep.analysis {
            Analysis::Run => sc.estimate_run(),
            Analysis::Modes => sc.estimate_modes(false),
            Analysis::Receptance => sc.estimate_receptance(batch::RECEPTANCE_GRID.1),
        });
        if sweep.analysis != Analysis::Run {
            let dofs = sc.run_sizes().dofs;
            kept += ModeSet::bytes(dofs, dofs);
        }
    }
    Ok(resources::batch(
        format!("sweep of {} points", points.len()),
        each,
        threads(points.len()),
        kept,
        TABLE_ROW_BYTES,
    ))
}

/// The work of `count` runs like `first` (run 0 of a Monte Carlo) and the
/// memory of those run at once.
pub fn monte_carlo_estimate(first: &Scenario, count: usize) -> Estimate {
    resources::batch_of(
        format!("Monte Carlo of {count} runs"),
        first.estimate_run(),
        count,
        threads(count),
        TABLE_ROW_BYTES,
    )
}

/// A shard's `part.json`, then the one finish path (provenance, publish).
fn write_part<T>(
    mut dir: Styled<OutputDir>,
    req: &Request,
    base: &Scenario,
    study: Study,
    shard: &Shard,
    results: &impl serde::Serialize,
    result: T,
) -> Result<Finished<T>> {
    let results = serde_json::to_value(results)
        .map_err(|e| Error::Message(format!("part.json: the results: {e}")))?;
    let part = Part {
        tool: "trackdyn".into(),
        kind: study.kind().into(),
        scenario_path: req.scenario.display().to_string(),
        scenario_resolved: base.resolved().to_toml()?,
        study,
        total: shard.total,
        range: (shard.range.start, shard.range.end),
        results,
    };
    dir.write_json("part.json", &part)?;
    finish(dir, base, req, result, Vec::new())
}

/// A sweep's results: its points (tracked when the study is whole), the
/// tracking's warnings, or a shard's untracked points.
#[derive(Debug)]
pub struct SweepResult {
    /// The scenario's title.
    pub title: String,
    /// The sweep that ran.
    pub sweep: batch::Sweep,
    /// Every point, in grid order.
    pub points: Vec<Point>,
    /// `Some` for a shard (its `part.json` written, no report).
    pub shard: Option<Shard>,
}

/// `trackdyn sweep`: a grid of one or two scenario values, each point run
/// (or its modes or receptance computed) in parallel; `sweep.csv`,
/// `sweep.json`, figures.
#[derive(Debug)]
pub struct Sweep {
    req: Request,
    base: Scenario,
    sweep: batch::Sweep,
    /// The mode families drawn (empty: those that change).
    families: Vec<String>,
    shard: Option<Shard>,
    /// Every point of the grid, in order.
    grid: Vec<Vec<f64>>,
    /// The work of the points run (computed once: it loads every point).
    estimate: Estimate,
}

impl Sweep {
    /// The sweep of `req`'s scenario (the request's `set` applies to every
    /// point), only the shard `K/N` of it when given.
    pub fn new(
        req: Request,
        vary: Vec<batch::Vary>,
        analysis: Analysis,
        families: Vec<String>,
        shard: Option<&str>,
    ) -> Result<Self> {
        let sweep = batch::Sweep {
            vary,
            analysis,
            set: req.set.clone(),
        };
        let grid = sweep.points()?;
        let shard = shard_of(shard, grid.len())?;
        let base = Scenario::load(&req.scenario, &req.set)?;
        let range = shard.as_ref().map_or(0..grid.len(), |s| s.range.clone());
        let estimate = sweep_estimate(&sweep, &req.scenario, &grid[range])?;
        Ok(Sweep {
            req,
            base,
            sweep,
            families,
            shard,
            grid,
            estimate,
        })
    }

    /// The grid indices this job runs.
    pub fn range(&self) -> Range<usize> {
        self.shard
            .as_ref()
            .map_or(0..self.grid.len(), |s| s.range.clone())
    }

    /// The whole sweep's work ([`sweep_estimate`]; every point's scenario
    /// was checked by [`Sweep::new`]).
    pub fn estimate(&self) -> Estimate {
        self.estimate.clone()
    }

    /// Run the points (`done` after each, from any thread) and publish the
    /// report, or the shard's part.
    pub fn execute(self, done: &(dyn Fn() + Sync)) -> Result<Finished<SweepResult>> {
        let dir = open(&self.req, self.estimate())?;
        let range = self.range();
        let points = self.sweep.run_range(&self.req.scenario, range, done)?;
        let title = self.base.title.clone();
        if let Some(shard) = &self.shard {
            let results = points.clone();
            let result = SweepResult {
                title,
                sweep: self.sweep.clone(),
                points,
                shard: Some(shard.clone()),
            };
            let study = Study::of_sweep(&self.sweep);
            return write_part(dir, &self.req, &self.base, study, shard, &results, result);
        }
        sweep_report(
            dir,
            &self.req,
            &self.base,
            self.sweep,
            points,
            &self.families,
        )
    }
}

/// A Monte Carlo's results: every run and their statistics, or a shard's
/// runs.
#[derive(Debug)]
pub struct MonteCarloResult {
    /// The scenario's title.
    pub title: String,
    /// Every realisation, in run order.
    pub runs: Vec<Realisation>,
    /// `None` for a shard.
    pub stats: Option<MonteCarloStats>,
    /// `Some` for a shard (its `part.json` written, no report).
    pub shard: Option<Shard>,
}

/// `trackdyn montecarlo`: realisations of a scenario's random inputs in
/// parallel; `runs.csv`, `stats.json`, `stats.md`, figures.
#[derive(Debug)]
pub struct MonteCarlo {
    req: Request,
    /// The study's scenario (the file with the request's overrides; each
    /// run's seeds and draws are in `runs.csv`).
    base: Scenario,
    /// Run 0's scenario (its estimate stands for every run's).
    first: Scenario,
    mc: batch::MonteCarlo,
    quantities: Vec<Quantity>,
    shard: Option<Shard>,
}

impl MonteCarlo {
    /// `runs` realisations with master seed `seed` and the draws `sample`
    /// of `req`'s scenario, summarising `quantities` (empty: the largest
    /// contact force), only the shard `K/N` when given.
    pub fn new(
        req: Request,
        runs: usize,
        seed: u64,
        sample: Vec<batch::Sample>,
        quantities: Vec<Quantity>,
        shard: Option<&str>,
    ) -> Result<Self> {
        let mc = batch::MonteCarlo {
            runs,
            seed,
            set: req.set.clone(),
            sample,
        };
        let quantities = if quantities.is_empty() {
            vec![Quantity::MaxContactForce]
        } else {
            quantities
        };
        mc.check_runs()?;
        let (first, _, _) = mc.scenario(&req.scenario, 0)?;
        let shard = shard_of(shard, runs)?;
        let base = Scenario::load(&req.scenario, &req.set)?;
        Ok(MonteCarlo {
            req,
            base,
            first,
            mc,
            quantities,
            shard,
        })
    }

    /// The run indices this job runs.
    pub fn range(&self) -> Range<usize> {
        self.shard
            .as_ref()
            .map_or(0..self.mc.runs, |s| s.range.clone())
    }

    /// The runs' work ([`monte_carlo_estimate`]).
    pub fn estimate(&self) -> Estimate {
        monte_carlo_estimate(&self.first, self.range().len())
    }

    /// Run (`done` after each run, from any thread) and publish the report,
    /// or the shard's part.
    pub fn execute(self, done: &(dyn Fn() + Sync)) -> Result<Finished<MonteCarloResult>> {
        let dir = open(&self.req, self.estimate())?;
        let runs = self.mc.run(&self.req.scenario, self.range(), done)?;
        let title = self.first.title.clone();
        if let Some(shard) = &self.shard {
            let results = runs.clone();
            let study = Study::of_monte_carlo(&self.mc, &self.quantities);
            let result = MonteCarloResult {
                title,
                runs,
                stats: None,
                shard: Some(shard.clone()),
            };
            return write_part(dir, &self.req, &self.base, study, shard, &results, result);
        }
        let quantities = &self.quantities;
        monte_carlo_report(
            dir, &self.req, &self.base, title, &self.mc, quantities, runs,
        )
    }
}

/// A merged study's results.
#[derive(Debug)]
pub enum MergeResult {
    /// A merged sweep.
    Sweep(SweepResult),
    /// A merged Monte Carlo.
    MonteCarlo(Box<MonteCarloResult>),
}

impl MergeResult {
    /// Points or runs merged.
    pub fn count(&self) -> usize {
        match self {
            MergeResult::Sweep(s) => s.points.len(),
            MergeResult::MonteCarlo(m) => m.runs.len(),
        }
    }
}

/// `trackdyn merge`: the parts written by `sweep --shard` or `montecarlo
/// --shard` combined into the outputs of the whole study.
#[derive(Debug)]
pub struct Merge {
    req: Request,
    base: Scenario,
    merged: Merged,
    families: Vec<String>,
}

/// Largest `part.json` read (bytes).
pub const MAX_PART_BYTES: u64 = 1 << 30;

impl Merge {
    /// Read the `part.json` of each of `parts` (shard directories) and
    /// check they are one study of a scenario file that has not changed.
    /// `out`, `style` and `command` as in a [`Request`]; `families` as for
    /// a sweep.
    pub fn new(
        parts: &[PathBuf],
        out: PathBuf,
        style: crate::plot::FigureStyle,
        families: Vec<String>,
        command: Vec<String>,
    ) -> Result<Self> {
        let parts = parts
            .iter()
            .map(|d| {
                let f = d.join("part.json");
                let text = crate::scenario::read_limited(&f, MAX_PART_BYTES)?;
                serde_json::from_str::<Part>(&text).map_err(|e| {
                    Error::invalid(
                        "merge",
                        f.display().to_string(),
                        format!("is not a shard's part.json: {e}"),
                    )
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let (first, merged) = batch::merge_parts(parts)?;
        let req = Request {
            scenario: PathBuf::from(&first.scenario_path),
            set: first.study.set().to_vec(),
            out,
            style,
            limits: Default::default(),
            command,
        };
        let base = Scenario::load(&req.scenario, &req.set)?;
        if base.resolved().to_toml()? != first.scenario_resolved {
            return Err(Error::invalid(
                "merge",
                first.scenario_path.as_str(),
                "the scenario file changed since the shards ran",
            ));
        }
        Ok(Merge {
            req,
            base,
            merged,
            families,
        })
    }

    /// The report's output (the work was done by the shards).
    pub fn estimate(&self) -> Estimate {
        let count = match &self.merged {
            Merged::Sweep { points, .. } => points.len(),
            Merged::MonteCarlo { runs, .. } => runs.len(),
        };
        Estimate {
            output_bytes: resources::REPORT_FIGURES_BYTES + TABLE_ROW_BYTES * count as f64,
            ..Estimate::new(format!("merge of {count} results"))
        }
    }

    /// Write the whole study's report and publish.
    pub fn execute(self) -> Result<Finished<MergeResult>> {
        let dir = open(&self.req, self.estimate())?;
        let title = self.base.title.clone();
        let (req, base) = (&self.req, &self.base);
        match self.merged {
            Merged::Sweep { sweep, points } => {
                Ok(sweep_report(dir, req, base, sweep, points, &self.families)?
                    .map(MergeResult::Sweep))
            }
            Merged::MonteCarlo {
                study,
                quantities,
                runs,
            } => Ok(
                monte_carlo_report(dir, req, base, title, &study, &quantities, runs)?
                    .map(|r| MergeResult::MonteCarlo(Box::new(r))),
            ),
        }
    }
}

/// A whole sweep's report: the points tracked, `sweep.csv`, `sweep.json`
/// and figures written, then the one finish path.
fn sweep_report(
    mut dir: Styled<OutputDir>,
    req: &Request,
    base: &Scenario,
    sweep: batch::Sweep,
    mut points: Vec<Point>,
    families: &[String],
) -> Result<Finished<SweepResult>> {
    let title = base.title.clone();
    let warnings = batch::tracked::track(&sweep.vary, &mut points);
    report::sweep::write(&sweep, &points, &title, families, &warnings, &mut dir)?;
    let result = SweepResult {
        title,
        sweep,
        points,
        shard: None,
    };
    finish(dir, base, req, result, warnings)
}

/// A whole Monte Carlo's report: the statistics of `quantities` over
/// `runs`, `runs.csv`, `stats.json`, `stats.md` and figures written, then
/// the one finish path.
fn monte_carlo_report(
    mut dir: Styled<OutputDir>,
    req: &Request,
    base: &Scenario,
    title: String,
    mc: &batch::MonteCarlo,
    quantities: &[Quantity],
    runs: Vec<Realisation>,
) -> Result<Finished<MonteCarloResult>> {
    let stats = batch::monte_carlo_stats(mc.seed, &mc.sample, quantities, &runs);
    report::montecarlo::write(&runs, &stats, &title, &mut dir)?;
    let warnings = stats.warnings.clone();
    let result = MonteCarloResult {
        title,
        runs,
        stats: Some(stats),
        shard: None,
    };
    finish(dir, base, req, result, warnings)
}
