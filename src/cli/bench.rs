//! `trackdyn bench`: time the core on a scenario ([`trackdyn::jobs::Bench`]).

use std::path::Path;

use anyhow::Result;

use crate::LimitArgs;

pub fn main(scenario: &Path, set: &[String], repeats: usize, limits: &LimitArgs) -> Result<()> {
    let job = trackdyn::jobs::Bench::new(scenario, set, repeats, super::limits(limits)?)?;
    let b = job.execute()?;
    let (sim, steps) = (&b.simulation, b.simulation.settings.steps);
    let dt = sim.settings.newmark.dt;
    say!("scenario        {}", scenario.display());
    say!(
        "model           {} DOF, {} rail modes, {} sleepers",
        sim.system.n_dofs(),
        sim.system.track.n_modes(),
        sim.system.track.n_sleepers()
    );
    say!(
        "steps           {steps} x dt = {dt:.1e} s ({:.3} s simulated)",
        steps as f64 * dt
    );
    say!("median of {}    {:.3} s", b.repeats, b.loop_s);
    say!("time per step   {:.2} us", b.loop_step_s() * 1e6);
    say!("steps per s     {:.0}", 1.0 / b.loop_step_s());
    say!(
        "real-time factor {:.3} (simulated s per wall s)",
        b.real_time_factor()
    );
    say!(
        "run, recorded   {:.2} us per step ({:.2} x the loop; history every {} steps{})",
        b.run_step_s() * 1e6,
        b.run_step_s() / b.loop_step_s(),
        sim.settings.record_every,
        if sim.settings.anti_alias && sim.settings.record_every > 1 {
            ", anti-aliased"
        } else {
            ""
        }
    );
    say!("run, set-up     {:.1} ms", b.setup_s * 1e3);
    if let Some(m) = trackdyn::resources::peak_rss_bytes() {
        say!("peak memory     {:.1} MiB", m as f64 / 1048576.0);
    }
    Ok(())
}
