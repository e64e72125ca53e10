//! Shards of a study: `--shard K/N` runs a contiguous part of a sweep's
//! points or a Monte Carlo's runs and writes its [`Part`]; [`merge_parts`]
//! checks that parts are one [`Study`] covering every index once and gives
//! the study's results in index order.

use serde::Serialize;

use super::{Analysis, MonteCarlo, Point, Quantity, Realisation, Sample, Sweep, Vary};
use crate::error::{Error, Result};

/// `K/N` (1-based K): the K-th of N contiguous parts of `total` indices,
/// `[(K−1)·total/N, K·total/N)`.
pub fn shard_range(spec: &str, total: usize) -> Result<std::ops::Range<usize>> {
    let bad = |rule: &str| Error::invalid("--shard", spec, rule.to_string());
    let (k, n) = spec.split_once('/').ok_or_else(|| bad("must be K/N"))?;
    let (k, n): (usize, usize) = (
        k.trim()
            .parse()
            .map_err(|_| bad("K must be a whole number"))?,
        n.trim()
            .parse()
            .map_err(|_| bad("N must be a whole number"))?,
    );
    if n == 0 || k == 0 || k > n {
        return Err(bad("needs 1 <= K <= N"));
    }
    Ok((k - 1) * total / n..k * total / n)
}

/// What every part of one sharded study shares, as its command gave it:
/// the grid of a sweep, or the runs, seed and draws of a Monte Carlo
/// (`part.json`'s `study`).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum Study {
    /// `trackdyn sweep --shard`.
    Sweep {
        /// The varied keys.
        vary: Vec<Vary>,
        /// What each point computes.
        analysis: Analysis,
        /// The command's `--set` overrides.
        set: Vec<String>,
    },
    /// `trackdyn montecarlo --shard`.
    MonteCarlo {
        /// Number of realisations.
        runs: usize,
        /// Seed of the study.
        seed: u64,
        /// The command's `--set` overrides.
        set: Vec<String>,
        #[serde(default)]
        /// Drawn parameters.
        sample: Vec<Sample>,
        /// The summarised quantities (empty: the largest contact force).
        #[serde(default)]
        quantity: Vec<Quantity>,
    },
}

impl Study {
    /// `part.json`'s `kind` of the study.
    pub fn kind(&self) -> &'static str {
        match self {
            Study::Sweep { .. } => "sweep",
            Study::MonteCarlo { .. } => "montecarlo",
        }
    }

    /// The overrides every point or run applies.
    pub fn set(&self) -> &[String] {
        match self {
            Study::Sweep { set, .. } | Study::MonteCarlo { set, .. } => set,
        }
    }

    /// The study of a sweep.
    pub fn of_sweep(s: &Sweep) -> Study {
        Study::Sweep {
            vary: s.vary.clone(),
            analysis: s.analysis,
            set: s.set.clone(),
        }
    }

    /// The study of a Monte Carlo summarising `quantities`.
    pub fn of_monte_carlo(mc: &MonteCarlo, quantities: &[Quantity]) -> Study {
        Study::MonteCarlo {
            runs: mc.runs,
            seed: mc.seed,
            set: mc.set.clone(),
            sample: mc.sample.clone(),
            quantity: quantities.to_vec(),
        }
    }
}

/// The results of one shard, as written to `part.json` and read by `merge`.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Part {
    /// Name and version of the tool that wrote the part.
    pub tool: String,
    /// `"sweep"` or `"montecarlo"` (as [`Study::kind`]).
    pub kind: String,
    /// What must be equal in every part of one study: the scenario file as
    /// given, its resolved text, the overrides, the grid or runs and seed.
    pub scenario_path: String,
    /// The fully resolved scenario (TOML).
    pub scenario_resolved: String,
    /// The study the part belongs to.
    pub study: Study,
    /// Number of points or runs in the whole study.
    pub total: usize,
    /// The part's index range `[from, to)`.
    pub range: (usize, usize),
    /// The points ([`Point`]) or runs ([`Realisation`]) of `range`.
    pub results: serde_json::Value,
}

/// A merged study: the whole grid's points or every run, in index order.
#[derive(Debug, Clone, PartialEq)]
pub enum Merged {
    /// A sweep's grid and its points.
    Sweep {
        /// The sweep.
        sweep: Sweep,
        /// Every point, in index order.
        points: Vec<Point>,
    },
    /// A Monte Carlo and its runs.
    MonteCarlo {
        /// The study.
        study: MonteCarlo,
        /// The quantities the study summarises (never empty).
        quantities: Vec<Quantity>,
        /// Every run, in index order.
        runs: Vec<Realisation>,
    },
}

/// Check that `parts` are one study and cover `0..total` exactly once;
/// the first part and the study's results in index order.
pub fn merge_parts(mut parts: Vec<Part>) -> Result<(Part, Merged)> {
    let Some(first) = parts.first().cloned() else {
        return Err(Error::invalid(
            "merge",
            "no parts",
            "give at least one shard directory",
        ));
    };
    for p in &parts {
        if (&p.kind, &p.scenario_resolved, &p.study, p.total)
            != (
                &first.kind,
                &first.scenario_resolved,
                &first.study,
                first.total,
            )
        {
            return Err(Error::invalid(
                "merge",
                format!("shard {}..{}", p.range.0, p.range.1),
                "is not a part of the same study (kind, resolved scenario, grid or seed, size differ)",
            ));
        }
    }
    if first.kind != first.study.kind() {
        return Err(Error::invalid(
            "merge",
            &first.kind,
            format!(
                "the part's kind differs from its study, a {}",
                first.study.kind()
            ),
        ));
    }
    parts.sort_by_key(|p| p.range.0);
    let mut next = 0;
    let mut out = Vec::with_capacity(first.total);
    for p in &parts {
        if p.range.0 != next {
            return Err(Error::invalid(
                "merge",
                format!("shard {}..{}", p.range.0, p.range.1),
                format!("indices {next}..{} are missing or given twice", p.range.0),
            ));
        }
        let items = p.results.as_array().cloned().unwrap_or_default();
        if items.len() != p.range.1 - p.range.0 {
            return Err(Error::invalid(
                "merge",
                format!("shard {}..{}", p.range.0, p.range.1),
                format!("holds {} results", items.len()),
            ));
        }
        out.extend(items);
        next = p.range.1;
    }
    if next != first.total {
        return Err(Error::invalid(
            "merge",
            format!("{next} of {}", first.total),
            "the shards do not cover the study",
        ));
    }
    let typed = |e: serde_json::Error| {
        Error::invalid(
            "merge",
            format!("a {} part", first.kind),
            format!("its results are not those of its kind: {e}"),
        )
    };
    let merged = match &first.study {
        Study::Sweep {
            vary,
            analysis,
            set,
        } => Merged::Sweep {
            sweep: Sweep {
                vary: vary.clone(),
                analysis: *analysis,
                set: set.clone(),
            },
            points: out
                .into_iter()
                .map(serde_json::from_value)
                .collect::<std::result::Result<_, _>>()
                .map_err(typed)?,
        },
        Study::MonteCarlo {
            runs,
            seed,
            set,
            sample,
            quantity,
        } => Merged::MonteCarlo {
            study: MonteCarlo {
                runs: *runs,
                seed: *seed,
                set: set.clone(),
                sample: sample.clone(),
            },
            quantities: if quantity.is_empty() {
                vec![Quantity::MaxContactForce]
            } else {
                quantity.clone()
            },
            runs: out
                .into_iter()
                .map(serde_json::from_value)
                .collect::<std::result::Result<_, _>>()
                .map_err(typed)?,
        },
    };
    Ok((first, merged))
}
