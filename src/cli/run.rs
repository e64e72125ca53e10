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
        for j in 0..s.static_wheel_load_n.len() {
            say!(
                "  wheel {}: static {:.1} kN, max {:.1} kN ({:.3} x static), min {:.1} kN, contact lost {:.2} ms",
                j + 1,
                s.static_wheel_load_n[j] / 1e3,
                s.max_contact_force_n[j] / 1e3,
                s.peak_factor[j],
                s.min_contact_force_n[j] / 1e3,
                s.contact_loss_duration_s[j] * 1e3
            );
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
