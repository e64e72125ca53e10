//! Command-line front end: parse, load, call the library, print. Nothing
//! here computes or formats results; that is `trackdyn::report`.
pub mod bench;
pub mod figures;
pub mod merge;
pub mod modes;
pub mod montecarlo;
pub mod receptance;
pub mod roughness;
pub mod run;
pub mod spectrum;
pub mod sweep;
pub mod validate;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};

use trackdyn::solver::observe::StopFlag;

use trackdyn::resources::Limits;

use crate::{Common, LimitArgs};

/// A progress bar over `total` steps, hidden when `quiet`.
pub fn progress(total: usize, quiet: bool, label: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total as u64);
    pb.set_style(
        ProgressStyle::with_template("{msg:>24} [{bar:40}] {pos}/{len} steps ({eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_message(label.to_string());
    pb
}

/// Default output folder: `out/<scenario-stem>/`.
pub fn default_out(scenario: &Path) -> PathBuf {
    PathBuf::from("out").join(stem(scenario))
}

/// File stem of a scenario path.
pub fn stem(scenario: &Path) -> String {
    scenario
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into())
}

static STOP: OnceLock<StopFlag> = OnceLock::new();
static COOPERATIVE: AtomicBool = AtomicBool::new(false);

/// The flag raised by SIGINT/SIGTERM. The first signal stops a time loop
/// at its next step (`cooperative`); otherwise, or on a second signal, the
/// staging directories are removed and the process exits with 130.
pub fn interrupt_flag(cooperative: bool) -> StopFlag {
    COOPERATIVE.store(cooperative, Ordering::Relaxed);
    STOP.get_or_init(|| {
        let flag = StopFlag(Arc::new(AtomicBool::new(false)));
        let f = flag.clone();
        let _ = ctrlc::set_handler(move || {
            let again = f.0.swap(true, Ordering::Relaxed);
            if again || !COOPERATIVE.load(Ordering::Relaxed) {
                trackdyn::output::abandon_all();
                tell!("error: interrupted; no outputs were written");
                std::process::exit(130);
            }
        });
        flag
    })
    .clone()
}

/// `trackdyn check-figures DIR`: every defect of every figure below `dir`,
/// one a line; an error (exit 1) when there is one.
pub fn check_figures(dir: &std::path::Path) -> Result<()> {
    let (count, defects) = trackdyn::plot::check::check_dir(dir)?;
    for (path, d) in &defects {
        say!("{}: {d}", path.display());
    }
    if !defects.is_empty() {
        anyhow::bail!(
            "{} defect{} in {count} figure files below {}",
            defects.len(),
            if defects.len() == 1 { "" } else { "s" },
            dir.display()
        );
    }
    say!("{count} figure files below {}: no defect", dir.display());
    Ok(())
}

/// `trackdyn schema`: every scenario key, or the JSON Schema, on stdout.
pub fn schema(json: bool, markdown: bool) -> Result<()> {
    if markdown {
        print!("{}", trackdyn::scenario::keys::markdown());
    } else if json {
        let s = trackdyn::scenario::keys::json_schema();
        say!("{}", serde_json::to_string_pretty(&s)?);
    } else {
        print!("{}", trackdyn::scenario::keys::listing());
    }
    Ok(())
}

/// `trackdyn config`: the resolved scenario, annotated, on stdout.
pub fn config(path: &std::path::Path, set: &[String]) -> Result<()> {
    let sc = trackdyn::scenario::Scenario::load(path, set)?;
    let text = trackdyn::scenario::read_limited(path, 4 << 20)?;
    print!("{}", sc.annotated(&text, set)?);
    for w in sc.warnings() {
        tell!("warning: {w}");
    }
    Ok(())
}

/// The limits given on the command line, over the defaults.
pub fn limits(a: &LimitArgs) -> Result<Limits> {
    Ok(Limits::with(
        a.max_memory.as_deref(),
        a.max_steps,
        a.max_gflop,
    )?)
}

/// The command line, for `run.json` (args_os: a non-UTF-8 argument, a
/// path, would panic std::env::args; recorded lossily).
pub fn command_line() -> Vec<String> {
    std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect()
}

/// The job request of a scenario command's common arguments.
pub fn request(c: &Common) -> Result<trackdyn::jobs::Request> {
    Ok(trackdyn::jobs::Request {
        scenario: c.scenario.clone(),
        set: c.set.clone(),
        out: c.out.clone().unwrap_or_else(|| default_out(&c.scenario)),
        style: c.figure.style(),
        limits: limits(&c.limits)?,
        command: command_line(),
    })
}

/// The CLI's watch over a job's time loops: a progress bar labelled by
/// the loop (none with `quiet` or no steps), SIGINT/SIGTERM stopping the
/// loop cooperatively, and ending the process at once outside it (after
/// the loop the staging directory is abandoned on a signal).
pub struct Console {
    pub quiet: bool,
}

impl trackdyn::jobs::Watcher for Console {
    fn watch<T>(
        &mut self,
        label: &str,
        steps: usize,
        run: impl FnOnce(trackdyn::jobs::Watch<'_>) -> trackdyn::Result<T>,
    ) -> trackdyn::Result<T> {
        let stop = interrupt_flag(steps > 0);
        let pb = progress(steps, self.quiet || steps == 0, label);
        let mut progress = trackdyn::solver::observe::Progress {
            every: 1000,
            report: |k| pb.set_position(k as u64),
        };
        let mut loop_done = || {
            pb.finish_and_clear();
            interrupt_flag(false);
        };
        run(trackdyn::jobs::Watch {
            observer: Some(&mut progress),
            stop: Some(&stop),
            loop_done: Some(&mut loop_done),
        })
    }
}

/// Run a job's time loop of `steps` steps under the [`Console`]'s watch.
pub fn watched<T>(
    steps: usize,
    quiet: bool,
    label: &str,
    job: impl FnOnce(trackdyn::jobs::Watch<'_>) -> trackdyn::Result<T>,
) -> Result<T> {
    use trackdyn::jobs::Watcher as _;
    Ok(Console { quiet }.watch(label, steps, job)?)
}

/// Print `estimate`'s announcement of a long job (unless `quiet`).
pub fn announce(estimate: &trackdyn::resources::Estimate, quiet: bool) {
    if let (false, Some(line)) = (quiet, estimate.announcement()) {
        tell!("{line}");
    }
}

/// "`kind` part a..b of N: wrote PATH".
pub fn say_part(kind: &str, s: &trackdyn::jobs::Shard, path: &Path) {
    say!(
        "{kind} part {}..{} of {}: wrote {}",
        s.range.start,
        s.range.end,
        s.total,
        path.display()
    );
}

/// Print a finished job's warnings and figure defects (stderr, also with
/// `--quiet`).
pub fn tell_finished<T>(done: &trackdyn::jobs::Finished<T>) {
    for w in &done.warnings {
        tell!("warning: {w}");
    }
    for d in &done.figure_defects {
        tell!("warning: figure {d}");
    }
}
