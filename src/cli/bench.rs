//! `trackdyn bench`: time the time-domain core on a scenario, with the same
//! loop as `run` (`Newmark::run`), without recorders, and beside it the
//! whole run with its recorders and streamed history (the cost of
//! recording and set-up).

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Result};

use trackdyn::scenario::Scenario;

use crate::LimitArgs;

/// Peak resident memory of this process (bytes), from /proc (Linux).
pub fn peak_rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

pub fn main(scenario: &Path, set: &[String], repeats: usize, limits: &LimitArgs) -> Result<()> {
    if repeats == 0 {
        bail!("--repeats 0: at least one timed repetition is needed");
    }
    let sc = Scenario::load(scenario, set)?;
    sc.estimate_bench(repeats)
        .check(&super::limits(limits)?, None)?;
    let sim = sc.build()?;
    let sys = &sim.system;
    let steps = sim.settings.steps;
    // The bare loop and the whole run (recorders, history.csv and
    // history.npy streamed to a scratch directory that is never published),
    // alternately, so that both see the same machine.
    let scratch = std::env::temp_dir().join(format!("trackdyn-bench-{}", std::process::id()));
    let mut bare = Vec::new();
    let mut run = Vec::new();
    let mut setup = Vec::new();
    for _ in 0..repeats {
        let mut nm = sim.integrator()?;
        let t0 = Instant::now();
        nm.run(steps, &mut [])?;
        bare.push(t0.elapsed().as_secs_f64());
        let mut dir = trackdyn::output::OutputDir::create(&scratch)?;
        let mut history = trackdyn::report::run::HistoryWriter::create(&mut dir, &sim)?;
        let out = sim.run_streaming(&mut [], Some(&mut history))?;
        history.finish()?;
        run.push(out.timing.integration_s);
        setup.push(out.timing.setup_s);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let median_bare = median(&mut bare);
    let median_run = median(&mut run);
    let median_setup = median(&mut setup);
    let per_step = median_bare / steps.max(1) as f64;
    let per_step_run = median_run / steps.max(1) as f64;
    let dt = sim.settings.newmark.dt;
    say!("scenario        {}", scenario.display());
    say!(
        "model           {} DOF, {} rail modes, {} sleepers",
        sys.n_dofs(),
        sys.track.n_modes(),
        sys.track.n_sleepers()
    );
    say!(
        "steps           {} x dt = {:.1e} s ({:.3} s simulated)",
        steps,
        dt,
        steps as f64 * dt
    );
    say!("median of {}    {:.3} s", bare.len(), median_bare);
    say!("time per step   {:.2} us", per_step * 1e6);
    say!("steps per s     {:.0}", 1.0 / per_step);
    say!(
        "real-time factor {:.3} (simulated s per wall s)",
        dt / per_step
    );
    say!(
        "run, recorded   {:.2} us per step ({:.2} x the loop; history every {} steps{})",
        per_step_run * 1e6,
        per_step_run / per_step,
        sim.settings.record_every,
        if sim.settings.anti_alias && sim.settings.record_every > 1 {
            ", anti-aliased"
        } else {
            ""
        }
    );
    say!("run, set-up     {:.1} ms", median_setup * 1e3);
    if let Some(b) = peak_rss_bytes() {
        say!("peak memory     {:.1} MiB", b as f64 / 1048576.0);
    }
    Ok(())
}
