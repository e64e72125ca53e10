//! Jobs: a command's whole work in the library — load the scenario,
//! estimate the resources and check them against the limits, open the output
//! directory, compute, write the report and the provenance, publish — so
//! that the CLI keeps only argument parsing, progress, signals and printing,
//! and a program (or a test) gets the very bytes the CLI writes.
//!
//! Each job is built from a [`Request`] (what the command line says), tells
//! its [`Estimate`] before any work, and `execute`s into a [`Finished`]:
//! the typed result, where it was published and what to tell the user.
//! Jobs: [`Run`], [`Modes`], [`Receptance`], [`Spectrum`], [`Roughness`],
//! [`Sweep`], [`MonteCarlo`], [`Merge`], [`Figures`], [`Bench`].

use std::path::{Path, PathBuf};

pub mod batch;
pub mod bench;
pub mod figures;
pub mod roughness;
pub mod spectrum;
pub mod validate;
pub use batch::{Merge, MergeResult, MonteCarlo, MonteCarloResult, Shard, Sweep, SweepResult};
pub use bench::{Bench, BenchResult};
pub use figures::{Figures, FiguresResult};
pub use roughness::Roughness;
pub use spectrum::{Spectrum, SpectrumOptions, SpectrumResult};
pub use validate::Validate;

use crate::analysis::modes::ModalAnalysis;
use crate::analysis::receptance::ReceptanceAnalysis;
use crate::error::{Error, Result};
use crate::output::{Files, OutputDir};
use crate::plot::{FigureStyle, Styled};
use crate::report::{self, Provenance};
use crate::resources::{extra_figure_bytes, free_disk_bytes, Estimate, Limits};
use crate::scenario::Scenario;
use crate::simulation::{RunOutput, Simulation};
use crate::solver::observe::{Observer, StopFlag};

/// What a scenario command is asked to do, as its command line says it.
#[derive(Debug, Clone)]
pub struct Request {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// `--set key=value` overrides, in order.
    pub set: Vec<String>,
    /// The output directory (replaced whole when published).
    pub out: PathBuf,
    /// How the figures are drawn.
    pub style: FigureStyle,
    /// The resource limits the estimate is checked against.
    pub limits: Limits,
    /// The command line recorded in `run.json` (the CLI's arguments).
    pub command: Vec<String>,
}

/// A job done: its result, where its outputs were published and what the
/// user should be told (the scenario's and the model's warnings, in
/// order, then what the figure check found).
#[derive(Debug)]
pub struct Finished<T> {
    /// The job's typed result.
    pub result: T,
    /// The published output directory.
    pub path: PathBuf,
    /// Files written into it.
    pub files: usize,
    /// Warnings about the inputs and the results (also in the outputs).
    pub warnings: Vec<String>,
    /// `path: defect` of every figure the figure check flagged.
    pub figure_defects: Vec<String>,
}

impl<T> Finished<T> {
    /// The same job's end with its result mapped by `f`.
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> Finished<U> {
        Finished {
            result: f(self.result),
            path: self.path,
            files: self.files,
            warnings: self.warnings,
            figure_defects: self.figure_defects,
        }
    }
}

/// How a run is watched from outside: progress and the like observe every
/// step; a raised `stop` flag ends the run with [`Error::Interrupted`]
/// before anything is published; `loop_done` is called as the time loop
/// ends (the CLI clears its progress bar and makes a signal end the
/// process at once from there on).
#[derive(Default)]
pub struct Watch<'a> {
    /// Called on every step of a time loop.
    pub observer: Option<&'a mut dyn Observer>,
    /// Raised from outside (a signal) to stop the job.
    pub stop: Option<&'a StopFlag>,
    /// Called once when the time loop ends (to close a progress bar).
    pub loop_done: Option<&'a mut dyn FnMut()>,
}

/// Who watches the time loops of a job that runs several ([`Figures`]):
/// `watch` is given each loop's label and step count and runs it with the
/// [`Watch`] it chooses (a progress bar, a stop flag).
pub trait Watcher {
    /// Run `run` (one time loop of `steps` steps, called `label`) watched.
    fn watch<T>(
        &mut self,
        label: &str,
        steps: usize,
        run: impl FnOnce(Watch<'_>) -> Result<T>,
    ) -> Result<T>;
}

/// No one watches: the loops run to their end.
pub struct Unwatched;

impl Watcher for Unwatched {
    fn watch<T>(
        &mut self,
        _: &str,
        _: usize,
        run: impl FnOnce(Watch<'_>) -> Result<T>,
    ) -> Result<T> {
        run(Watch::default())
    }
}

/// Check `estimate` against the request's limits and the free space where
/// the outputs go, then open the output directory (nothing is written yet).
fn open(req: &Request, mut estimate: Estimate) -> Result<Styled<OutputDir>> {
    estimate.memory_bytes += extra_figure_bytes(&req.style);
    estimate.check(&req.limits, free_disk_bytes(&req.out))?;
    Ok(Styled::new(OutputDir::create(&req.out)?, req.style))
}

/// The one way a job ends: the provenance written (`scenario.toml`,
/// `run.json`), `dir` published, and the result returned with where it went
/// and what to tell the user.
fn finish<T>(
    mut dir: Styled<OutputDir>,
    sc: &Scenario,
    req: &Request,
    result: T,
    warnings: Vec<String>,
) -> Result<Finished<T>> {
    write_provenance(&mut dir, sc, &req.scenario, &req.set, &req.command)?;
    publish(dir, result, warnings)
}

/// The end of a job without a scenario (`roughness`, `validate`): `run.json`
/// with the tool, its version, the command line and `extra`'s fields, then
/// `dir` published.
fn finish_without_scenario<T>(
    mut dir: Styled<OutputDir>,
    command: &[String],
    extra: serde_json::Value,
    result: T,
    warnings: Vec<String>,
) -> Result<Finished<T>> {
    let mut run = serde_json::json!({
        "tool": "trackdyn",
        "version": env!("CARGO_PKG_VERSION"),
        "command": command,
    });
    if let (Some(r), serde_json::Value::Object(e)) = (run.as_object_mut(), extra) {
        r.extend(e);
    }
    dir.write_json("run.json", &run)?;
    publish(dir, result, warnings)
}

fn publish<T>(dir: Styled<OutputDir>, result: T, warnings: Vec<String>) -> Result<Finished<T>> {
    let files = dir.file_count();
    let figure_defects = dir.figure_defects().to_vec();
    let path = dir.files.publish()?;
    Ok(Finished {
        result,
        path,
        files,
        warnings,
        figure_defects,
    })
}

/// Text for a TOML comment: control characters (a newline in a `--set`
/// argument or a file name) escaped, so that the comment stays one line and
/// `scenario.toml` stays readable TOML.
fn one_line(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            let esc: Vec<char> = if c.is_control() {
                c.escape_debug().collect()
            } else {
                vec![c]
            };
            esc
        })
        .collect()
}

/// `scenario.toml` (the scenario resolved, every default filled in, with a
/// header saying where from) and `run.json` (provenance) of a command on
/// the scenario file `scenario_path` with the overrides `set`, run as
/// `command`.
pub fn write_provenance(
    dir: &mut dyn Files,
    sc: &Scenario,
    scenario_path: &Path,
    set: &[String],
    command: &[String],
) -> Result<()> {
    let header = format!(
        "# Resolved by trackdyn {} from {}{}: every default filled in.\n# `trackdyn run` on this file reproduces the run.\n",
        env!("CARGO_PKG_VERSION"),
        one_line(&scenario_path.display().to_string()),
        if set.is_empty() {
            String::new()
        } else {
            one_line(&format!(" with --set {}", set.join(" --set ")))
        }
    );
    dir.write(
        "scenario.toml",
        format!("{header}{}", sc.resolved().to_toml()?).as_bytes(),
    )?;
    let scenario_file = scenario_path.display().to_string();
    dir.write_json(
        "run.json",
        &Provenance::new(sc, command, Some(&scenario_file), set),
    )
}

/// `e` with `context` before it; an interruption stays itself (the CLI
/// exits 130 on it, and its message already says nothing was written).
fn in_context(context: String, e: Error) -> Error {
    match e {
        Error::Interrupted { .. } => e,
        e => Error::Failed {
            context,
            cause: Box::new(e),
        },
    }
}

/// The scenario's warnings, then `model` (the model's or the run's own).
fn warnings(sc: &Scenario, mut model: Vec<String>) -> Vec<String> {
    let mut w = sc.warnings();
    w.append(&mut model);
    w
}

/// `trackdyn run`: one time-domain simulation, its `summary.json`,
/// `history.csv`/`.npy`, figures and provenance.
#[derive(Debug)]
pub struct Run {
    req: Request,
    scenario: Scenario,
}

impl Run {
    /// Load the scenario of `req` (checked; nothing of system size built).
    pub fn new(req: Request) -> Result<Self> {
        let scenario = Scenario::load(&req.scenario, &req.set)?;
        Ok(Run { req, scenario })
    }

    /// With a scenario already loaded (a program's, built from a dict);
    /// `req.scenario` and `req.set` only name it in the provenance.
    pub fn with_scenario(req: Request, scenario: Scenario) -> Self {
        Run { req, scenario }
    }

    /// The scenario as loaded.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Memory, steps, work and output of the run, before any of it is spent.
    pub fn estimate(&self) -> Estimate {
        self.scenario.estimate_run()
    }

    /// Run and publish. The simulation is built after the estimate passed
    /// and the output directory opened; a failure leaves nothing behind.
    pub fn execute(self, watch: Watch<'_>) -> Result<Finished<RunOutput>> {
        let mut dir = open(&self.req, self.estimate())?;
        let sc = &self.scenario;
        let sim = sc.build()?;
        let mut history = report::run::HistoryWriter::create(&mut dir, &sim)?;
        let mut out = simulate(&sim, watch, None, Some(&mut history)).map_err(|e| {
            in_context(
                format!(
                    "simulation of {} failed; no outputs were written",
                    self.req.scenario.display()
                ),
                e,
            )
        })?;
        history.finish()?;
        out.summary.warnings = warnings(sc, std::mem::take(&mut out.summary.warnings));
        report::run::write(&out, sc.output.impact_window_s, &mut dir)?;
        let warnings = out.summary.warnings.clone();
        finish(dir, sc, &self.req, out, warnings)
    }
}

/// The time loop of `sim` with `watch`'s observer and stop flag, an
/// `extra` observer (a recorder) and the history `sink`; a raised stop
/// flag is [`Error::Interrupted`].
pub fn simulate(
    sim: &Simulation,
    watch: Watch<'_>,
    extra: Option<&mut dyn Observer>,
    sink: Option<&mut dyn crate::results::RowSink>,
) -> Result<RunOutput> {
    let mut stop = watch.stop.cloned();
    let out = {
        let mut obs: Vec<&mut dyn Observer> = Vec::new();
        if let Some(s) = stop.as_mut() {
            obs.push(s);
        }
        if let Some(o) = watch.observer {
            obs.push(o);
        }
        if let Some(e) = extra {
            obs.push(e);
        }
        sim.run_streaming(&mut obs, sink)
    };
    if let Some(done) = watch.loop_done {
        done();
    }
    let out = out?;
    if stop.as_ref().is_some_and(|s| s.raised()) {
        return Err(Error::Interrupted {
            time: out.final_state.t,
            reason: "SIGINT/SIGTERM".into(),
        });
    }
    Ok(out)
}

/// `trackdyn modes`: the labelled natural frequencies (and, `damped`, the
/// state-space modes) of the coupled system up to `max_hz`.
#[derive(Debug)]
pub struct Modes {
    req: Request,
    scenario: Scenario,
    /// Highest frequency of the modes listed (Hz).
    pub max_hz: f64,
    /// Also compute the damped (complex) roots.
    pub damped: bool,
}

impl Modes {
    /// Load the scenario of `req`.
    pub fn new(req: Request, max_hz: f64, damped: bool) -> Result<Self> {
        let scenario = Scenario::load(&req.scenario, &req.set)?;
        Ok(Modes::with_scenario(req, scenario, max_hz, damped))
    }

    /// With a scenario already loaded (see [`Run::with_scenario`]).
    pub fn with_scenario(req: Request, scenario: Scenario, max_hz: f64, damped: bool) -> Self {
        Modes {
            req,
            scenario,
            max_hz,
            damped,
        }
    }

    /// The scenario as loaded.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Memory and work of the dense eigenproblems.
    pub fn estimate(&self) -> Estimate {
        self.scenario.estimate_modes(self.damped)
    }

    /// Compute and publish.
    pub fn execute(self) -> Result<Finished<(ModalAnalysis, Simulation)>> {
        let mut dir = open(&self.req, self.estimate())?;
        let sc = &self.scenario;
        let sim = sc.build()?;
        let res = ModalAnalysis::compute(&sim.system, self.max_hz, self.damped)?;
        report::modes::write(
            &sim.system,
            &report::heading(&sim.title, &sim.subtitle),
            &res,
            &mut dir,
        )?;
        finish(dir, sc, &self.req, (res, sim), Vec::new())
    }
}

/// Lowest one-third-octave band of the track decay rate (Hz), EN 15461's.
pub const DECAY_F_MIN_HZ: f64 = 100.0;

/// `trackdyn receptance`: the track's and the coupled system's receptances
/// on a log grid `(f_min, f_max, points)`; `f_max` `None` takes
/// [`default_max_frequency_hz`](crate::analysis::receptance::default_max_frequency_hz).
#[derive(Debug)]
pub struct Receptance {
    req: Request,
    scenario: Scenario,
    /// Lowest frequency (Hz).
    pub f_min_hz: f64,
    /// Highest frequency (Hz); None: the default.
    pub f_max_hz: Option<f64>,
    /// Number of frequencies, log-spaced.
    pub points: usize,
    /// Where the decay rate's excitation acts (m on the modelled rail);
    /// `None`: the mid-span nearest the rail's centre.
    pub decay_from_m: Option<f64>,
    /// Where the track's receptances are taken (m; the sleeper nearest and
    /// the mid-span before it); `None`: the track's centre.
    pub at_m: Option<f64>,
}

impl Receptance {
    /// Load the scenario of `req`.
    pub fn new(req: Request, f_min_hz: f64, f_max_hz: Option<f64>, points: usize) -> Result<Self> {
        let scenario = Scenario::load(&req.scenario, &req.set)?;
        Ok(Receptance::with_scenario(
            req, scenario, f_min_hz, f_max_hz, points,
        ))
    }

    /// With a scenario already loaded (see [`Run::with_scenario`]).
    pub fn with_scenario(
        req: Request,
        scenario: Scenario,
        f_min_hz: f64,
        f_max_hz: Option<f64>,
        points: usize,
    ) -> Self {
        Receptance {
            req,
            scenario,
            f_min_hz,
            f_max_hz,
            points,
            decay_from_m: None,
            at_m: None,
        }
    }

    /// Memory and work of the frequency sweep (and of the decay rate's
    /// [`decay::BAND_SAMPLES`](crate::analysis::decay::BAND_SAMPLES)
    /// frequencies per band, at most 24 bands).
    pub fn estimate(&self) -> Estimate {
        self.scenario
            .estimate_receptance(self.points + 24 * crate::analysis::decay::BAND_SAMPLES)
    }

    /// The EN 15461 decay rate of `track` (gaps fixed in their static
    /// state) in the bands from
    /// [`DECAY_F_MIN_HZ`] (or the grid's f_min) to the grid's f_max or the
    /// resolved frequency, whichever is lower. Without `decay_from_m`, a
    /// track too short for it is a warning, not an error.
    fn decay_rate(
        &self,
        track: &crate::model::track::Track,
        grid: (f64, f64, usize),
        resolved: f64,
        warnings: &mut Vec<String>,
    ) -> Result<Option<crate::analysis::decay::TrackDecay>> {
        use crate::analysis::decay::{TrackDecay, EN15461_SPANS};
        let at = self
            .decay_from_m
            .unwrap_or_else(|| TrackDecay::default_excitation(track));
        let f_hi = grid.1.min(resolved);
        match TrackDecay::compute(track, at, grid.0.max(DECAY_F_MIN_HZ), f_hi) {
            Ok(d) => {
                // A cut grid matters where the wave has not decayed by 20 dB
                // at the last point kept (the sum then misses over 1 % of
                // the integral).
                let reach = d.positions_m.last().copied().unwrap_or(0.0);
                let weakest = d
                    .decay_db_per_m
                    .iter()
                    .zip(&d.nominal_bands_hz)
                    .min_by(|a, b| a.0.total_cmp(b.0));
                if let Some((dr, band)) =
                    weakest.filter(|(dr, _)| d.truncated > 0 && **dr * reach < 20.0)
                {
                    warnings.push(format!(
                        "track decay rate: the modelled track holds {} of EN 15461's {} points (to {} of 66 sleeper spans), and at {band:.0} Hz the wave has decayed by only {:.1} dB there: the decay rate comes out too high in such bands; add track.sleepers (about {} for the whole grid)",
                        d.positions_m.len(),
                        EN15461_SPANS.len(),
                        d.positions_spans.last().copied().unwrap_or(0.0),
                        dr * reach,
                        2 * (66 + crate::analysis::decay::END_CLEARANCE_SPANS as usize) + 2
                    ));
                }
                Ok(Some(d))
            }
            Err(e) if self.decay_from_m.is_none() => {
                warnings.push(format!("no track decay rate: {e}"));
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// Compute and publish; the warnings say where the grid reaches beyond
    /// the rail modes kept.
    pub fn execute(
        self,
    ) -> Result<
        Finished<(
            ReceptanceAnalysis,
            report::receptance::ReceptanceSummary,
            Simulation,
        )>,
    > {
        let mut dir = open(&self.req, self.estimate())?;
        let sc = &self.scenario;
        let sim = sc.build()?;
        let resolved = sim.system.track.rail.resolved_frequency_hz();
        let f_max = self
            .f_max_hz
            .unwrap_or(crate::analysis::receptance::default_max_frequency_hz(
                &sim.system,
            ));
        let grid = (self.f_min_hz, f_max, self.points);
        ReceptanceAnalysis::check_grid(grid)?;
        let mut warnings = Vec::new();
        if f_max > resolved {
            warnings.push(format!(
                "--f-max-hz = {f_max} Hz is above {resolved:.0} Hz, 80 % of the highest rail mode kept ({:.0} Hz): the receptance there lacks the modes beyond it; raise track.modes_per_bay",
                sim.system.track.rail.highest_bending_frequency_hz()
            ));
        }
        // Over gaps, the linear system about the static state: its static
        // solve done once for both analyses.
        let settled = crate::analysis::settled::about_statics(&sim.system)?;
        let res = ReceptanceAnalysis::compute_at(&settled, grid, self.at_m)?;
        let decay = self.decay_rate(&settled.track, grid, resolved, &mut warnings)?;
        let summary = report::receptance::write(
            &report::heading(&sim.title, &sim.subtitle),
            &res,
            decay.as_ref(),
            &warnings,
            &mut dir,
        )?;
        finish(dir, sc, &self.req, (res, summary, sim), warnings)
    }
}
