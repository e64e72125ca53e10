//! `trackdyn bench`: time the time-domain core on a scenario, with the same
//! loop as `run` (`Newmark::run`), without recorders.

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
    let mut times = Vec::new();
    for _ in 0..repeats {
        let mut nm = sim.integrator()?;
        let t0 = Instant::now();
        nm.run(steps, &mut [])?;
        times.push(t0.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let per_step = median / steps.max(1) as f64;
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
    say!("median of {}    {:.3} s", times.len(), median);
    say!("time per step   {:.2} us", per_step * 1e6);
    say!("steps per s     {:.0}", 1.0 / per_step);
    say!(
        "real-time factor {:.3} (simulated s per wall s)",
        dt / per_step
    );
    if let Some(b) = peak_rss_bytes() {
        say!("peak memory     {:.1} MiB", b as f64 / 1048576.0);
    }
    Ok(())
}
