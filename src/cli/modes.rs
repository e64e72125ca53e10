//! `trackdyn modes`: natural frequencies, damping, labelled mode shapes.

use anyhow::Result;

use trackdyn::report;

use crate::Common;

pub fn main(c: &Common, max_hz: f64, damped: bool) -> Result<()> {
    let job = trackdyn::jobs::Modes::new(super::request(c)?, max_hz, damped)?;
    let _ = super::interrupt_flag(false);
    if !c.quiet {
        tell!(
            "eigenanalysis of {} DOF{}...",
            job.scenario().run_sizes().dofs,
            if damped {
                " (undamped and state-space)"
            } else {
                ""
            }
        );
    }
    let done = job.execute()?;
    super::tell_finished(&done);
    let ((res, sim), files, path) = (&done.result, done.files, &done.path);
    if !c.quiet {
        say!("{}", report::heading(&sim.title, &sim.subtitle));
        say!(
            "  {} DOF, {} modes below {max_hz} Hz (undamped: {:.2} s{})",
            res.dof_count,
            res.info.len(),
            res.undamped_time_s,
            res.damped_time_s
                .map(|t| format!(", state space: {t:.2} s"))
                .unwrap_or_default()
        );
        for m in res.named() {
            say!(
                "  {:>9.2} Hz  ζ = {:.3}  {} (mode {})",
                m.frequency_hz,
                m.damping_ratio,
                m.label,
                m.mode
            );
        }
        if let Some((a, b, f)) = trackdyn::analysis::modes::contact_band(&res.info, 0.8) {
            say!("  contact-spring energy: 80 % in {a:.0}–{b:.0} Hz (mean {f:.0} Hz)");
        }
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
