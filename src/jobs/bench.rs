//! `trackdyn bench`: the time-domain core timed on a scenario, with the
//! same loop as `run` (`Newmark::run`) and no recorders, and beside it the
//! whole run with its recorders and streamed history (what recording and
//! set-up cost), alternately, so that both see the same machine.

use std::path::PathBuf;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::output::OutputDir;
use crate::resources::{Estimate, Limits};
use crate::scenario::Scenario;
use crate::simulation::Simulation;

/// The bench job: `repeats` timed repetitions of each.
#[derive(Debug)]
pub struct Bench {
    scenario: Scenario,
    repeats: usize,
    limits: Limits,
}

/// The medians of a benchmark (s) and the model timed.
#[derive(Debug)]
pub struct BenchResult {
    /// The simulation timed.
    pub simulation: Simulation,
    /// How many times the time loop ran.
    pub repeats: usize,
    /// The bare loop (whole, s).
    pub loop_s: f64,
    /// The recorded run's time loop (whole, s).
    pub run_s: f64,
    /// The recorded run's set-up (s).
    pub setup_s: f64,
}

impl BenchResult {
    fn per_step(&self, s: f64) -> f64 {
        s / self.simulation.settings.steps.max(1) as f64
    }

    /// The bare loop's time per step (s).
    pub fn loop_step_s(&self) -> f64 {
        self.per_step(self.loop_s)
    }

    /// The recorded run's time per step (s).
    pub fn run_step_s(&self) -> f64 {
        self.per_step(self.run_s)
    }

    /// Simulated seconds per wall second of the bare loop.
    pub fn real_time_factor(&self) -> f64 {
        self.simulation.settings.newmark.dt / self.loop_step_s()
    }
}

impl Bench {
    /// Load `scenario` with the overrides `set`; `repeats` ≥ 1.
    pub fn new(
        scenario: &std::path::Path,
        set: &[String],
        repeats: usize,
        limits: Limits,
    ) -> Result<Self> {
        if repeats == 0 {
            return Err(Error::invalid(
                "--repeats",
                0,
                "at least one timed repetition is needed",
            ));
        }
        Ok(Bench {
            scenario: Scenario::load(scenario, set)?,
            repeats,
            limits,
        })
    }

    /// Every repetition's steps of both loops.
    pub fn estimate(&self) -> Estimate {
        self.scenario.estimate_bench(self.repeats)
    }

    /// Time both loops `repeats` times; the recorded run's history goes to
    /// a scratch directory that is never published.
    pub fn execute(self) -> Result<BenchResult> {
        self.estimate().check(&self.limits, None)?;
        let sim = self.scenario.build()?;
        let steps = sim.settings.steps;
        let scratch: PathBuf =
            std::env::temp_dir().join(format!("trackdyn-bench-{}", std::process::id()));
        let (mut bare, mut run, mut setup) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..self.repeats {
            let mut nm = sim.integrator()?;
            let t0 = Instant::now();
            nm.run(steps, &mut [])?;
            bare.push(t0.elapsed().as_secs_f64());
            let mut dir = OutputDir::create(&scratch)?;
            let mut history = crate::report::run::HistoryWriter::create(&mut dir, &sim)?;
            let out = sim.run_streaming(&mut [], Some(&mut history))?;
            history.finish()?;
            run.push(out.timing.integration_s);
            setup.push(out.timing.setup_s);
        }
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        Ok(BenchResult {
            simulation: sim,
            repeats: self.repeats,
            loop_s: median(bare),
            run_s: median(run),
            setup_s: median(setup),
        })
    }
}
