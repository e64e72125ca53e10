//! `trackdyn run`: one time-domain simulation and its outputs.

use anyhow::Result;

use trackdyn::report;

use crate::Common;

pub fn main(c: &Common) -> Result<()> {
    let job = trackdyn::jobs::Run::new(super::request(c)?)?;
    let steps = job.scenario().steps();
    let done = super::watched(steps, c.quiet, &super::stem(&c.scenario), |w| {
        job.execute(w)
    })?;
    super::tell_finished(&done);
    let (out, files, path) = (&done.result, done.files, &done.path);
    if !c.quiet {
        let s = &out.summary;
        say!("{}", report::heading(&s.title, &s.subtitle));
        say!(
            "  {} DOF ({} rail modes, {} sleepers), {} steps of {:.1e} s in {:.2} s",
            s.dof_count,
            s.rail_modes,
            s.sleepers,
            s.steps,
            s.dt_s,
            out.timing.wall_time_s
        );
        for line in report::run::wheel_lines(out) {
            say!("  {line}");
        }
        say!(
            "  track static stiffness {:.1} MN/m (mid-span), foundation in series {:.1} MN/m",
            s.track_static_stiffness_n_per_m / 1e6,
            s.foundation_series_stiffness_n_per_m / 1e6
        );
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
