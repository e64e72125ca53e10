//! `trackdyn figures`: the committed `figures/` rebuilt from the scenarios
//! in `analyses/` — the paper's four examples (run, modes, receptance), the
//! rough-track study (run, profile, spectral report with the prediction),
//! the freight train (run with its sleeper loads, modes by vehicle),
//! speed and pad sweeps of the dipped joint, the natural-frequency study
//! over pad stiffness, and two Monte Carlo studies. Each folder is its own
//! output directory, replaced whole; other folders under the output (e.g.
//! `performance/`) are left alone. No provenance or timing is written, so
//! a rebuild is byte for byte the committed folder.

use std::path::PathBuf;

use super::spectrum::run_recording;
use super::{in_context, Watcher};
use crate::analysis::modes::ModalAnalysis;
use crate::analysis::receptance::{default_max_frequency_hz, ReceptanceAnalysis};
use crate::analysis::response_spectra::{complete, SpectralOptions};
use crate::analysis::spectrum::WelchParams;
use crate::batch::{self, Analysis, Quantity, Sample, Vary};
use crate::error::Result;
use crate::output::OutputDir;
use crate::plot::{FigureStyle, Styled};
use crate::report;
use crate::resources::{self, free_disk_bytes, Estimate, Limits};
use crate::scenario::Scenario;
use crate::simulation::summary::RunSummary;

/// The paper's examples, in order (scenario stems in `analyses/`).
pub const PAPER_EXAMPLES: [&str; 4] = [
    "dong-1994",
    "newton-clark-1979",
    "fermer-nielsen-1995",
    "zhai-1996",
];

/// The rough-track study's scenario stem.
pub const ROUGH_TRACK: &str = "rough-track-fra4";

/// The freight train's scenario stem (20 axles, 500 m on the window).
pub const FREIGHT_TRAIN: &str = "freight-train";

/// A sweep of `figures`: its folder, scenario stem, analysis and varied
/// keys (`--vary` syntax).
struct SweepStudy {
    folder: &'static str,
    stem: &'static str,
    analysis: Analysis,
    set: &'static [&'static str],
    vary: &'static [&'static str],
}

/// Example 4's dipped joint over speed (P1, P2, the Jenkins P2) and over
/// speed and pad stiffness (heat maps); Newton & Clark's track over pad
/// stiffness, its modes tracked by shape and its receptance peaks; and
/// its indentation over a gap under sleeper 51 (P1, P2, the sleeper–ballast
/// force).
const SWEEPS: [SweepStudy; 5] = [
    SweepStudy {
        folder: "sweep-zhai-1996-speed",
        stem: "zhai-1996",
        analysis: Analysis::Run,
        set: &[],
        vary: &["run.speed_kmh=20:150:10"],
    },
    SweepStudy {
        folder: "sweep-zhai-1996-speed-pads",
        stem: "zhai-1996",
        analysis: Analysis::Run,
        set: &[],
        vary: &[
            "run.speed_kmh=40:120:20",
            "pad.stiffness_n_per_m=100e6,200e6,400e6",
        ],
    },
    SweepStudy {
        folder: "sweep-newton-clark-1979-pads",
        stem: "newton-clark-1979",
        analysis: Analysis::Modes,
        set: &[],
        vary: &["pad.stiffness_n_per_m=50e6:500e6:25e6"],
    },
    SweepStudy {
        folder: "sweep-newton-clark-1979-pads-receptance",
        stem: "newton-clark-1979",
        analysis: Analysis::Receptance,
        set: &[],
        vary: &["pad.stiffness_n_per_m=50e6:500e6:75e6"],
    },
    SweepStudy {
        folder: "sweep-newton-clark-1979-gap",
        stem: "newton-clark-1979",
        analysis: Analysis::Run,
        set: &["track.variation=[{sleepers=[51,51],gap_m=0.001}]"],
        vary: &["track.variation.0.gap_m=0:0.004:0.0005"],
    },
];

/// A Monte Carlo study of `figures`: its folder, scenario stem, runs
/// (master seed 1), overrides, draws (`--sample` syntax) and summarised
/// quantity.
struct MonteCarloStudy {
    folder: &'static str,
    stem: &'static str,
    runs: usize,
    set: &'static [&'static str],
    sample: &'static [&'static str],
    quantity: Quantity,
}

/// 100 realisations of 100 m of FRA class 4 track at 100 km/h; Example
/// 4's dipped joint on random pads (lognormal, mean 44 MN/m, cov 0.3), 30
/// runs, for P2.
const MONTE_CARLOS: [MonteCarloStudy; 2] = [
    MonteCarloStudy {
        folder: "montecarlo-rough-track-fra4",
        stem: ROUGH_TRACK,
        runs: 100,
        set: &["run.distance_m=100", "run.speed_kmh=100"],
        sample: &[],
        quantity: Quantity::MaxContactForce,
    },
    MonteCarloStudy {
        folder: "montecarlo-zhai-1996-p2",
        stem: "zhai-1996",
        runs: 30,
        set: &[],
        sample: &["pad.stiffness_n_per_m=lognormal:44e6:0.3"],
        quantity: Quantity::P2,
    },
];

/// One folder written: where, how many files, what the figure check found.
#[derive(Debug, Clone)]
pub struct Folder {
    /// The folder written.
    pub path: PathBuf,
    /// Number of files in it.
    pub files: usize,
    /// `path: defect` of every figure the figure check flagged.
    pub figure_defects: Vec<String>,
}

/// What `figures` wrote.
#[derive(Debug, Default)]
pub struct FiguresResult {
    /// Every folder, in the order written.
    pub folders: Vec<Folder>,
    /// Each paper example's run summary (and the freight train's), by
    /// scenario stem.
    pub examples: Vec<(String, RunSummary)>,
    /// The scenarios' and the runs' warnings.
    pub warnings: Vec<String>,
}

impl FiguresResult {
    /// Files written in all folders.
    pub fn files(&self) -> usize {
        self.folders.iter().map(|f| f.files).sum()
    }
}

/// The figures job: scenarios from `analyses`, folders under `out`.
#[derive(Debug)]
pub struct Figures {
    /// Folder of the scenario files (`analyses/`).
    pub analyses: PathBuf,
    /// Folder the figure folders are written into.
    pub out: PathBuf,
    /// Figure style.
    pub style: FigureStyle,
    /// Resource limits.
    pub limits: Limits,
}

impl Figures {
    fn scenario(&self, stem: &str, set: &[String]) -> Result<Scenario> {
        Scenario::load(&self.analyses.join(format!("{stem}.toml")), set)
    }

    fn sweep(s: &SweepStudy) -> Result<batch::Sweep> {
        Ok(batch::Sweep {
            vary: s
                .vary
                .iter()
                .map(|v| Vary::parse(v))
                .collect::<Result<_>>()?,
            analysis: s.analysis,
            set: s.set.iter().map(|v| v.to_string()).collect(),
        })
    }

    fn monte_carlo(m: &MonteCarloStudy) -> Result<batch::MonteCarlo> {
        Ok(batch::MonteCarlo {
            runs: m.runs,
            seed: 1,
            set: m.set.iter().map(|s| s.to_string()).collect(),
            sample: m
                .sample
                .iter()
                .map(|s| Sample::parse(s))
                .collect::<Result<_>>()?,
        })
    }

    /// Every folder's work, one after another (each batch over the
    /// threads); every scenario is loaded and checked.
    pub fn estimate(&self) -> Result<Estimate> {
        let mut parts = Vec::new();
        for name in PAPER_EXAMPLES {
            let sc = self.scenario(name, &[])?;
            parts.push(sc.estimate_run());
            parts.push(sc.estimate_modes(false));
            parts.push(sc.estimate_receptance(2000));
        }
        let rough = self.scenario(ROUGH_TRACK, &[])?;
        parts.push(rough.estimate_run());
        parts.push(rough.estimate_receptance(2000));
        let train = self.scenario(FREIGHT_TRAIN, &[])?;
        parts.push(train.estimate_run());
        parts.push(train.estimate_modes(false));
        for st in &SWEEPS {
            let sweep = Self::sweep(st)?;
            let path = self.analyses.join(format!("{}.toml", st.stem));
            parts.push(super::batch::sweep_estimate(
                &sweep,
                &path,
                &sweep.points()?,
            )?);
        }
        for m in &MONTE_CARLOS {
            let mc = Self::monte_carlo(m)?;
            let (sc, _, _) = mc.scenario(&self.analyses.join(format!("{}.toml", m.stem)), 0)?;
            parts.push(super::batch::monte_carlo_estimate(&sc, m.runs));
        }
        let mut total = parts
            .into_iter()
            .fold(Estimate::new(""), |total, e| total.then(e));
        total.job = format!("the figures of {}", self.analyses.display());
        total.memory_bytes += resources::extra_figure_bytes(&self.style);
        Ok(total)
    }

    /// Check the estimate, then write and publish every folder in turn;
    /// each time loop of the examples and the rough-track study is watched
    /// by `watcher` (labelled by its scenario stem).
    pub fn execute(self, watcher: &mut impl Watcher) -> Result<FiguresResult> {
        let estimate = self.estimate()?;
        estimate.check(&self.limits, free_disk_bytes(&self.out))?;
        let mut done = FiguresResult::default();
        for name in PAPER_EXAMPLES {
            let summary = self.example(name, true, watcher, &mut done)?;
            done.examples.push((name.to_string(), summary));
        }
        self.rough_track(watcher, &mut done)?;
        let summary = self.example(FREIGHT_TRAIN, false, watcher, &mut done)?;
        done.examples.push((FREIGHT_TRAIN.to_string(), summary));
        for st in &SWEEPS {
            let sweep = Self::sweep(st)?;
            let path = self.analyses.join(format!("{}.toml", st.stem));
            let mut points = sweep.run(&path, &|| {})?;
            let warnings = if st.analysis == Analysis::Run {
                Vec::new()
            } else {
                batch::tracked::track(&sweep.vary, &mut points)
            };
            let title = self.scenario(st.stem, &[])?.title;
            let mut dir = self.create(st.folder)?;
            report::sweep::write(&sweep, &points, &title, &[], &warnings, &mut dir)?;
            self.publish(dir, &mut done)?;
        }
        for m in &MONTE_CARLOS {
            let mc = Self::monte_carlo(m)?;
            let path = self.analyses.join(format!("{}.toml", m.stem));
            let results = mc.run(&path, 0..mc.runs, &|| {})?;
            let stats = batch::monte_carlo_stats(mc.seed, &mc.sample, &[m.quantity], &results);
            let title = self.scenario(m.stem, &[])?.title;
            let mut dir = self.create(m.folder)?;
            report::montecarlo::write(&results, &stats, &title, &mut dir)?;
            self.publish(dir, &mut done)?;
        }
        Ok(done)
    }

    fn create(&self, folder: &str) -> Result<Styled<OutputDir>> {
        Ok(Styled::new(
            OutputDir::create(&self.out.join(folder))?,
            self.style,
        ))
    }

    fn publish(&self, dir: Styled<OutputDir>, done: &mut FiguresResult) -> Result<()> {
        let files = dir.file_count();
        let figure_defects = dir.figure_defects().to_vec();
        let path = dir.files.publish()?;
        done.folders.push(Folder {
            path,
            files,
            figure_defects,
        });
        Ok(())
    }

    /// A paper example: the run's summary and figures, `modes/`,
    /// `receptance/` (its default grid) if `receptance`.
    fn example(
        &self,
        name: &str,
        receptance: bool,
        watcher: &mut impl Watcher,
        done: &mut FiguresResult,
    ) -> Result<RunSummary> {
        let path = self.analyses.join(format!("{name}.toml"));
        let sc = Scenario::load(&path, &[])?;
        let sim = sc.build()?;
        let mut dir = self.create(name)?;
        let mut out = watcher
            .watch(name, sim.settings.steps, |w| {
                super::simulate(&sim, w, None, None)
            })
            .map_err(|e| in_context(format!("simulation of {} failed", path.display()), e))?;
        out.summary.warnings = super::warnings(&sc, std::mem::take(&mut out.summary.warnings));
        done.warnings.extend(out.summary.warnings.iter().cloned());
        report::run::write_results(&out, sc.output.impact_window_s, &mut dir)?;
        let heading = report::heading(&sim.title, &sim.subtitle);
        let modal = ModalAnalysis::compute(&sim.system, 2000.0, false)?;
        report::modes::write(&sim.system, &heading, &modal, &mut dir.subdir("modes"))?;
        if receptance {
            let f_max = default_max_frequency_hz(&sim.system);
            let rec = ReceptanceAnalysis::compute(&sim.system, (1.0, f_max, 2000))?;
            report::receptance::write(&heading, &rec, None, &[], &mut dir.subdir("receptance"))?;
        }
        self.publish(dir, done)?;
        Ok(out.summary)
    }

    /// The rough-track study: the run's figures, its profile, and its
    /// spectral report with the frequency-domain prediction (as `trackdyn
    /// spectrum --predict`, from the same run).
    fn rough_track(&self, watcher: &mut impl Watcher, done: &mut FiguresResult) -> Result<()> {
        let path = self.analyses.join(format!("{ROUGH_TRACK}.toml"));
        let sc = Scenario::load(&path, &[])?;
        let sim = sc.build()?;
        let inputs = sc.spectral_inputs()?;
        let options = SpectralOptions {
            predict_points: Some(2000),
            moving_window: sim.settings.window.is_some(),
            ..Default::default()
        };
        let dt = sim.settings.newmark.dt;
        let settings =
            options.settings(&sim.system, &inputs, sim.settings.steps as f64 * dt, dt)?;
        let channels = options.channels(&sim.system, sim.settings.monitor_sleeper);
        let (mut out, psds) = watcher.watch(ROUGH_TRACK, sim.settings.steps, |w| {
            run_recording(
                &sim,
                &channels,
                settings.settle_s,
                WelchParams::new(settings.nperseg),
                w,
                || format!("simulation of {} failed", path.display()),
            )
        })?;
        out.summary.warnings = super::warnings(&sc, std::mem::take(&mut out.summary.warnings));
        done.warnings.extend(out.summary.warnings.iter().cloned());
        let (spectra, _) = complete(&sim.system, &inputs, &options, settings, psds)?;
        let mut dir = self.create(ROUGH_TRACK)?;
        report::run::write_results(&out, sc.output.impact_window_s, &mut dir)?;
        // The profile the wheels ran over, and its PSD over the target.
        let ctx = sc.excitation_context();
        for e in &sc.model.excitations {
            if let Some(gen) = e.rail_generation(&ctx)? {
                let profile = gen.generate();
                // Named by its spectrum and band; the title adds the seed.
                let name = e.roughness_spectrum().unwrap_or_else(|| e.describe());
                report::roughness::write(&name, &gen, &profile, &mut dir.subdir("profile"))?;
            }
        }
        report::spectrum::write(
            &spectra,
            &sim.title,
            &sim.subtitle,
            &out.summary.warnings,
            &mut dir.subdir("spectrum"),
        )?;
        self.publish(dir, done)
    }
}
