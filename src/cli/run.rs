//! `trackdyn run`: one time-domain simulation and its outputs.

use anyhow::Result;

use trackdyn::report;
use trackdyn::solver::observe::Progress;

use crate::Common;

pub fn main(c: &Common) -> Result<()> {
    let job = trackdyn::jobs::Run::new(super::request(c)?)?;
    let stop = super::interrupt_flag(true);
    let pb = super::progress(job.scenario().steps(), c.quiet, &super::stem(&c.scenario));
    let mut progress = Progress {
        every: 1000,
        report: |k| pb.set_position(k as u64),
    };
    let mut loop_done = || {
        pb.finish_and_clear();
        // Outside the time loop a signal ends the process at once.
        super::interrupt_flag(false);
    };
    let done = job.execute(trackdyn::jobs::Watch {
        observer: Some(&mut progress),
        stop: Some(&stop),
        loop_done: Some(&mut loop_done),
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
