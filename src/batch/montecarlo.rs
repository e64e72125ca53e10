//! Monte Carlo studies: realisations of the scenario's random roughness
//! and track fields, with parameters drawn per run, every run in parallel
//! and its seeds derived from the master seed and its index alone; the
//! statistics of the study.

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::scenario::Scenario;

use super::sample;
use super::sweep::run_row;
use super::{Distribution, Quantity, Sample, MAX_POINTS};

/// A Monte Carlo study: `runs` realisations of the scenario's random
/// roughness. Run i's roughness k takes the seed drawn from the ChaCha8
/// stream `(master seed, i·2¹⁶ + k)`: a run's seeds depend on the master
/// seed and the run's index only, so the runs (done in parallel) give the
/// same results on any thread count and any split into shards.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    /// Number of realisations.
    pub runs: usize,
    /// Seed of the first; run `i` uses a seed derived from it and `i`.
    pub seed: u64,
    /// `--set` overrides applied to every run.
    pub set: Vec<String>,
    /// Parameters drawn per run (`--sample`); parameter j of run i takes
    /// the uniform from the ChaCha8 stream `(master seed, i·2¹⁶ + 2¹⁵ + j)`.
    pub sample: Vec<Sample>,
}

/// One realisation's results.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Realisation {
    /// Index of the realisation (0-based).
    pub run: usize,
    /// The seed of each random excitation, in scenario order, then of each
    /// random track field (`[[track.field]]`).
    pub seeds: Vec<u64>,
    /// The value of each sampled parameter, in `--sample` order.
    #[serde(default)]
    pub parameters: Vec<f64>,
    /// Largest contact force over the wheels (N).
    pub max_contact_force_n: f64,
    /// Largest max / static of a wheel.
    pub dynamic_factor: f64,
    /// Smallest contact force over the wheels (N).
    pub min_contact_force_n: f64,
    /// Standard deviation of the contact force (N).
    pub contact_force_std_n: f64,
    /// Longest contact loss (s).
    pub contact_loss_max_s: f64,
    /// Largest P2 (N) where the run has impacts.
    pub p2_max_n: Option<f64>,
    /// Largest P1 (N) where the run has impacts.
    #[serde(default)]
    pub p1_max_n: Option<f64>,
    /// Largest compression of a secondary and of a primary suspension (N).
    #[serde(default)]
    pub secondary_force_max_n: Option<f64>,
    #[serde(default)]
    /// Largest primary suspension force (N), for a wagon.
    pub primary_force_max_n: Option<f64>,
}

impl MonteCarlo {
    /// The seed of random excitation `k` in run `run` (63 bits: a TOML
    /// integer is signed).
    pub fn seed_of(&self, run: usize, k: usize) -> u64 {
        use rand::{Rng, SeedableRng};
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        r.set_stream(((run as u64) << 16) | k as u64);
        r.next_u64() >> 1
    }

    /// The seed of random track field `k` (`[[track.field]]`) in run `run`:
    /// from the stream `(master seed, i·2¹⁶ + 2¹⁴ + k)`.
    pub fn field_seed_of(&self, run: usize, k: usize) -> u64 {
        use rand::{Rng, SeedableRng};
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        r.set_stream(((run as u64) << 16) | (1 << 14) | k as u64);
        r.next_u64() >> 1
    }

    /// The value of sampled parameter `j` in run `run`.
    pub fn parameter_of(&self, run: usize, j: usize) -> f64 {
        use rand::{Rng, SeedableRng};
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        r.set_stream(((run as u64) << 16) | (1 << 15) | j as u64);
        self.sample[j]
            .dist
            .quantile(sample::open_unit(r.next_u64()))
    }

    /// Run `run`'s scenario, its roughness seeds and parameter values: the
    /// overrides, then the derived seeds and the drawn parameters.
    pub fn scenario(&self, path: &Path, run: usize) -> Result<(Scenario, Vec<u64>, Vec<f64>)> {
        let base = Scenario::load(path, &self.set)?;
        let random: Vec<usize> = base
            .model
            .excitations
            .iter()
            .enumerate()
            .filter(|(_, e)| matches!(e.kind(), "roughness" | "wheel_roughness"))
            .map(|(k, _)| k)
            .collect();
        let fields = base.model.track.fields.len();
        if random.is_empty() && self.sample.is_empty() && fields == 0 {
            return Err(Error::invalid(
                "[[excitation]]",
                "none random",
                "a Monte Carlo study needs a roughness or wheel_roughness excitation, a [[track.field]], or a --sample",
            ));
        }
        if random.len() >= 1 << 14 || fields >= 1 << 14 {
            return Err(Error::invalid(
                "[[excitation]] / [[track.field]]",
                random.len().max(fields),
                "at most 16383 random excitations and 16383 track fields",
            ));
        }
        if let Some((j, p)) = self
            .sample
            .iter()
            .enumerate()
            .find(|(j, p)| self.sample[..*j].iter().any(|q| q.key == p.key))
        {
            return Err(Error::invalid(
                "--sample",
                &p.key,
                format!(
                    "is sampled twice (parameters {} and {j}): give each key one distribution",
                    self.sample.iter().position(|q| q.key == p.key).unwrap_or(0)
                ),
            ));
        }
        if self.sample.len() >= 1 << 15 {
            return Err(Error::invalid(
                "--sample",
                self.sample.len(),
                "at most 32767 sampled parameters",
            ));
        }
        let seeds: Vec<u64> = (0..random.len()).map(|k| self.seed_of(run, k)).collect();
        let values: Vec<f64> = (0..self.sample.len())
            .map(|j| self.parameter_of(run, j))
            .collect();
        let mut set = self.set.clone();
        set.extend(
            random
                .iter()
                .zip(&seeds)
                .map(|(k, s)| format!("excitation.{k}.seed={s}")),
        );
        let field_seeds: Vec<u64> = (0..fields).map(|k| self.field_seed_of(run, k)).collect();
        set.extend(
            field_seeds
                .iter()
                .enumerate()
                .map(|(k, s)| format!("track.field.{k}.seed={s}")),
        );
        set.extend(
            self.sample
                .iter()
                .zip(&values)
                .map(|(p, v)| format!("{}={v:?}", p.key)),
        );
        let sc = Scenario::load(path, &set).map_err(|e| {
            Error::invalid(
                "Monte Carlo run",
                run,
                format!("its drawn parameters are not a valid scenario: {e}"),
            )
        })?;
        let mut seeds = seeds;
        seeds.extend(field_seeds);
        Ok((sc, seeds, values))
    }

    /// `runs` within 1 to [`MAX_POINTS`].
    pub fn check_runs(&self) -> Result<()> {
        if self.runs == 0 || self.runs > MAX_POINTS {
            return Err(Error::invalid(
                "--runs",
                self.runs,
                format!("must be 1 to {MAX_POINTS}"),
            ));
        }
        Ok(())
    }

    /// The runs `range` (all: `0..runs`) in parallel, in run order.
    pub fn run(
        &self,
        path: &Path,
        range: std::ops::Range<usize>,
        done: &(dyn Fn() + Sync),
    ) -> Result<Vec<Realisation>> {
        self.check_runs()?;
        self.scenario(path, 0)?;
        range
            .into_par_iter()
            .map(|i| {
                let (sc, seeds, parameters) = self.scenario(path, i)?;
                let out = sc
                    .build()?
                    .run(&mut [])
                    .map_err(|e| Error::invalid("Monte Carlo run", i, e.to_string()))?;
                done();
                let s = &out.summary;
                let row = run_row(&out);
                Ok(Realisation {
                    run: i,
                    seeds,
                    parameters,
                    max_contact_force_n: row.max_contact_force_n,
                    dynamic_factor: s.peak_factor.iter().cloned().fold(f64::MIN, f64::max),
                    min_contact_force_n: row.min_contact_force_n,
                    contact_force_std_n: s.contact_force_std_n.iter().cloned().fold(0.0, f64::max),
                    contact_loss_max_s: row.contact_loss_max_s,
                    p2_max_n: row.p2_max_n,
                    p1_max_n: row.p1_max_n,
                    secondary_force_max_n: row.secondary_force_max_n,
                    primary_force_max_n: row.primary_force_max_n,
                })
            })
            .collect()
    }
}

/// The statistics of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloStats {
    /// Number of realisations.
    pub runs: usize,
    /// Seed of the study.
    pub seed: u64,
    /// Statistics of the largest contact force (N).
    pub max_contact_force_n: Option<crate::analysis::statistics::Summary>,
    /// Statistics of the dynamic factor (largest over static force, 1).
    pub dynamic_factor: Option<crate::analysis::statistics::Summary>,
    /// Statistics of the contact force's standard deviation (N).
    pub contact_force_std_n: Option<crate::analysis::statistics::Summary>,
    /// Statistics of P2 (N).
    pub p2_max_n: Option<crate::analysis::statistics::Summary>,
    /// Each sampled parameter: its distribution, the sample's statistics
    /// and its correlation with the largest contact force.
    pub parameters: Vec<ParameterStats>,
    /// Each quantity asked for (`--quantity`), its statistics over the runs
    /// that have it and its correlation with each sampled parameter.
    pub quantities: Vec<QuantityStats>,
    /// Samples whose coefficient of variation exceeds 1, or whose draws lie
    /// outside the plausible range of their key
    /// ([`sample::sample_warnings`]); quantities some runs lack.
    pub warnings: Vec<String>,
}

/// One quantity over the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantityStats {
    /// The quantity summarised.
    pub quantity: Quantity,
    /// Runs that have a value (P1, P2: those with an impact).
    pub runs_with_value: usize,
    /// Statistics over those runs.
    pub summary: Option<crate::analysis::statistics::Summary>,
    /// Pearson's correlation with each sampled parameter, in `--sample`
    /// order (None where undefined).
    pub correlations: Vec<Option<f64>>,
}

/// A sampled parameter over the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterStats {
    /// Dotted scenario key of the drawn parameter.
    pub key: String,
    /// The distribution it was drawn from.
    pub dist: Distribution,
    /// Statistics of the drawn values.
    pub sample: Option<crate::analysis::statistics::Summary>,
    /// Pearson's correlation with the run's largest contact force.
    pub correlation_with_max_contact_force: Option<f64>,
}

/// Statistics of the realisations (in run order, whatever the order of
/// completion), with those of each of `quantities`.
pub fn monte_carlo_stats(
    seed: u64,
    sample: &[Sample],
    quantities: &[Quantity],
    runs: &[Realisation],
) -> MonteCarloStats {
    use crate::analysis::statistics::summarise;
    let col = |f: &dyn Fn(&Realisation) -> f64| -> Vec<f64> { runs.iter().map(f).collect() };
    let p2: Vec<f64> = runs.iter().filter_map(|r| r.p2_max_n).collect();
    let force = col(&|r| r.max_contact_force_n);
    let parameters = sample
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let x = col(&|r| r.parameters.get(j).copied().unwrap_or(f64::NAN));
            ParameterStats {
                key: p.key.clone(),
                dist: p.dist,
                sample: summarise(&x),
                correlation_with_max_contact_force: Some(sample::correlation(&x, &force))
                    .filter(|c| c.is_finite()),
            }
        })
        .collect();
    let mut warnings = sample::sample_warnings(
        sample,
        &runs
            .iter()
            .map(|r| r.parameters.clone())
            .collect::<Vec<_>>(),
    );
    let quantities = quantities
        .iter()
        .map(|&q| {
            let with: Vec<(usize, f64)> = runs
                .iter()
                .enumerate()
                .filter_map(|(i, r)| q.of(r).map(|v| (i, v)))
                .collect();
            if with.len() < runs.len() {
                warnings.push(format!(
                    "--quantity {}: {} of {} runs have none (no impact), its statistics are over the other {}",
                    q.name(),
                    runs.len() - with.len(),
                    runs.len(),
                    with.len()
                ));
            }
            let y: Vec<f64> = with.iter().map(|p| p.1).collect();
            let correlations = (0..sample.len())
                .map(|j| {
                    let x: Vec<f64> = with
                        .iter()
                        .map(|&(i, _)| runs[i].parameters.get(j).copied().unwrap_or(f64::NAN))
                        .collect();
                    Some(sample::correlation(&x, &y)).filter(|c| c.is_finite())
                })
                .collect();
            QuantityStats {
                quantity: q,
                runs_with_value: with.len(),
                summary: summarise(&y),
                correlations,
            }
        })
        .collect();
    MonteCarloStats {
        parameters,
        quantities,
        warnings,
        runs: runs.len(),
        seed,
        max_contact_force_n: summarise(&col(&|r| r.max_contact_force_n)),
        dynamic_factor: summarise(&col(&|r| r.dynamic_factor)),
        contact_force_std_n: summarise(&col(&|r| r.contact_force_std_n)),
        p2_max_n: (p2.len() == runs.len()).then(|| summarise(&p2)).flatten(),
    }
}
