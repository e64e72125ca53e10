//! `trackdyn validate`: the validation suite run from the library and
//! written as a report that regenerates itself (`report.md` with figures,
//! `validation.json`).
//!
//! Groups (each check names its reference, source and tolerance):
//! * **paper**: the four examples of Sun & Dhanasekar (2002) against the
//!   values the paper states, with the reason where the model differs;
//! * **closed forms**: Hertz compression (Eq. 5), the pinned–pinned
//!   frequency (Timoshenko), a rail on a Winkler foundation, the simply
//!   supported Timoshenko beam, the moving load's critical-speed trend,
//!   the Jenkins P2;
//! * **convergence**: the accuracy criteria behind the defaults (Δt, rail
//!   modes per bay, window length);
//! * **roughness** and **spectra**: generated profiles against their
//!   spectra, Welch against scipy, the time domain against the
//!   frequency-domain prediction band by band;
//! * **energy**: conservation without damping, second-order error;
//! * **determinism**: a Monte Carlo bit for bit on one and two threads.
//!
//! `quick` keeps every group with shorter runs (under 2 minutes on 2
//! cores); the full suite adds the convergence tables and longer
//! realisations.

pub mod cases;
mod closed;
mod numerics;
mod paper;
mod spectral;

use std::path::{Path, PathBuf};

use super::Finished;
use crate::error::Result;
use crate::output::{Files, OutputDir};
use crate::plot::{render_figure, Figure, FigureStyle, Styled};
use crate::report::validation::{Check, Spec, ValidationReport};
use crate::scenario::Scenario;
use crate::simulation::RunOutput;

/// What the checks share: where the paper's scenarios are, the suite, and
/// a scratch folder for files a check writes (a sine profile).
pub(crate) struct Ctx {
    analyses: PathBuf,
    quick: bool,
    scratch: PathBuf,
}

impl Ctx {
    fn analysis(&self, name: &str) -> PathBuf {
        self.analyses.join(format!("{name}.toml"))
    }
    fn load(&self, name: &str, set: &[&str]) -> Result<Scenario> {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        Scenario::load(&self.analysis(name), &set)
    }
    fn run(&self, name: &str, set: &[&str]) -> Result<RunOutput> {
        self.load(name, set)?.build()?.run(&mut [])
    }
}

type Figures = Vec<(String, Figure)>;

/// The description of a check of `group`.
fn spec<'a>(group: &'a str, name: &'a str, quantity: &'a str, source: &'a str) -> Spec<'a> {
    Spec {
        group,
        name,
        quantity,
        source,
    }
}

/// What an item computes: its checks and its figures (file stem, figure).
pub(crate) type Outcome = (Vec<Check>, Figures);

/// One item of the suite: its name (for progress and errors), its group
/// and the function computing its checks and figures.
struct Item {
    group: &'static str,
    name: &'static str,
    run: fn(&Ctx) -> Result<Outcome>,
}

fn plain(f: fn(&Ctx) -> Result<Vec<Check>>) -> impl Fn(&Ctx) -> Result<Outcome> {
    move |c| Ok((f(c)?, Vec::new()))
}

macro_rules! item {
    ($group:expr, $name:expr, plain $f:path) => {
        Item {
            group: $group,
            name: $name,
            run: |c| plain($f)(c),
        }
    };
    ($group:expr, $name:expr, $f:path) => {
        Item {
            group: $group,
            name: $name,
            run: $f,
        }
    };
}

fn items() -> Vec<Item> {
    vec![
        item!("paper", "Example 1 (Dong et al. 1994)", plain paper::example1),
        item!("paper", "Example 2 (Newton & Clark 1979)", plain paper::example2),
        item!("paper", "Example 3 (Fermér & Nielsen 1995)", plain paper::example3),
        item!("paper", "Example 4 (Zhai 1996)", plain paper::example4),
        item!("closed forms", "pinned–pinned frequency", plain closed::pinned_pinned),
        item!("closed forms", "Winkler beam", plain closed::winkler),
        item!("closed forms", "simply supported Timoshenko beam", plain closed::timoshenko_beam),
        item!(
            "closed forms",
            "moving load and critical speed",
            closed::moving_load
        ),
        item!("closed forms", "Jenkins P2", closed::jenkins),
        item!(
            "convergence",
            "accuracy criteria of the defaults",
            numerics::convergence
        ),
        item!("convergence", "moving-window length", plain numerics::window),
        item!(
            "roughness",
            "profiles against their spectra",
            spectral::roughness
        ),
        item!("spectra", "Welch against scipy", plain spectral::welch_scipy),
        item!("spectra", "one wavelength against the prediction", plain spectral::one_wavelength),
        item!(
            "spectra",
            "random roughness against the prediction, band by band",
            spectral::bands
        ),
        item!("energy", "energy balance", numerics::energy),
        item!("determinism", "determinism across threads", plain numerics::determinism),
    ]
}

/// Captions of the figures the suite draws, by file stem.
fn caption(stem: &str) -> &'static str {
    match stem {
        "moving_load" => "A constant load moving on a beam on an elastic foundation: the rail deflection under the load against speed, trackdyn (points) and the undamped closed form 1/√(1 − (v/v_cr)²).",
        "jenkins" => "The dipped joint of Example 4: the model's P2 and the Jenkins et al. (1974) formula's against speed.",
        "convergence_modes" => "Example 2's impact peak against the rail modes per sleeper bay (the paper's 120 modes on 100 sleepers are 1.2 per bay).",
        "convergence_dt" => "Example 2's impact peak against the time step (4 modes per bay).",
        "roughness_psd" => "The Welch PSD of a generated 20 km FRA class 4 profile against the spectrum's formula.",
        "bands_contact_force" => "The contact force on German low-disturbance roughness: time domain over the frequency-domain prediction in one-third-octave bands (off the sleeper-passing lines).",
        "energy" => "The energy balance of the undamped wagon and track after a kick of 0.02 m/s on the leading wheel: the change of the total energy over the energy injected.",
        _ => "",
    }
}

/// The validation job.
#[derive(Debug, Clone)]
pub struct Validate {
    /// Folder of the paper's scenario files (`analyses/`).
    pub analyses: PathBuf,
    /// Output folder (replaced whole when published).
    pub out: PathBuf,
    /// The quick suite (CI) instead of the full one.
    pub quick: bool,
    /// Figure style.
    pub style: FigureStyle,
    /// Only the items of these groups (`paper`, `closed forms`,
    /// `convergence`, `roughness`, `spectra`, `energy`, `determinism`);
    /// empty: all.
    pub only: Vec<String>,
    /// The command line recorded in `run.json`.
    pub command: Vec<String>,
}

impl Validate {
    /// Names of the suite's items, in order (for a progress bar).
    pub fn item_names(&self) -> Vec<&'static str> {
        self.items().iter().map(|i| i.name).collect()
    }

    /// The groups of the suite, in order.
    pub fn groups() -> Vec<&'static str> {
        let mut g: Vec<&'static str> = Vec::new();
        for i in items() {
            if !g.contains(&i.group) {
                g.push(i.group);
            }
        }
        g
    }

    fn items(&self) -> Vec<Item> {
        items()
            .into_iter()
            .filter(|i| self.only.is_empty() || self.only.iter().any(|o| o == i.group))
            .collect()
    }

    /// Run every check (`progress` is called with each item's index and
    /// name before it runs), write the report and publish it. A check that
    /// cannot be computed is a failed check with its error, not an abort;
    /// the report is published either way and [`ValidationReport::failed`]
    /// says whether the suite passed.
    pub fn execute(
        self,
        progress: &mut dyn FnMut(usize, &str),
    ) -> Result<Finished<ValidationReport>> {
        if let Some(bad) = self
            .only
            .iter()
            .find(|o| !Self::groups().contains(&o.as_str()))
        {
            return Err(crate::Error::invalid(
                "--only",
                bad,
                format!("must be one of: {}", Self::groups().join(", ")),
            ));
        }
        for name in [
            "dong-1994",
            "newton-clark-1979",
            "fermer-nielsen-1995",
            "zhai-1996",
            "rough-track-fra4",
        ] {
            let p = self.analyses.join(format!("{name}.toml"));
            if !p.is_file() {
                return Err(crate::Error::invalid(
                    "--analyses",
                    self.analyses.display(),
                    format!(
                        "must be the folder of the paper's scenarios; {} is missing",
                        p.display()
                    ),
                ));
            }
        }
        let mut dir = Styled::new(OutputDir::create(&self.out)?, self.style);
        let scratch = std::env::temp_dir().join(format!(
            "trackdyn-validate-{}-{}",
            std::process::id(),
            unique()
        ));
        let ctx = Ctx {
            analyses: self.analyses.clone(),
            quick: self.quick,
            scratch: scratch.clone(),
        };
        let mut checks = Vec::new();
        let mut figures = Vec::new();
        let mut timing = serde_json::Map::new();
        for (i, item) in self.items().iter().enumerate() {
            progress(i, item.name);
            let clock = std::time::Instant::now();
            match (item.run)(&ctx) {
                Ok((c, f)) => {
                    checks.extend(c);
                    figures.extend(f);
                }
                Err(e) => checks.push(Check::error(item.group, item.name, &e)),
            }
            timing.insert(item.name.into(), clock.elapsed().as_secs_f64().into());
        }
        let _ = std::fs::remove_dir_all(&scratch);
        let mut listed = Vec::new();
        for (stem, fig) in &figures {
            render_figure(fig, stem, &mut dir)?;
            listed.push((stem.clone(), caption(stem).to_string()));
        }
        let report = ValidationReport::new(self.quick, checks, listed);
        report.write(&mut dir)?;
        dir.write_json("timing.json", &serde_json::Value::Object(timing))?;
        let extra = serde_json::json!({"suite": report.suite, "only": self.only});
        super::finish_without_scenario(dir, &self.command, extra, report, Vec::new())
    }
}

fn unique() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    N.fetch_add(1, Ordering::Relaxed)
}

/// The default folder of the paper's scenarios: `analyses/` beside the
/// working directory.
pub fn default_analyses() -> &'static Path {
    Path::new("analyses")
}
