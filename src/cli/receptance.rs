//! `trackdyn receptance`: frequency response of the track and of the
//! coupled system at a wheel, with labelled resonance peaks.

use anyhow::Result;

use trackdyn::analysis::receptance::ReceptanceAnalysis;
use trackdyn::report;

use crate::Common;

pub fn main(c: &Common, (f_min, f_max, points): (f64, Option<f64>, usize)) -> Result<()> {
    let (sc, mut dir) = super::open(c, super::Job::Receptance { points })?;
    let sim = sc.build()?;
    let _ = super::interrupt_flag(false);
    let resolved = sim.system.track.rail.resolved_frequency_hz();
    let f_max = f_max.unwrap_or(trackdyn::analysis::receptance::default_max_frequency_hz(
        &sim.system,
    ));
    ReceptanceAnalysis::check_grid((f_min, f_max, points))?;
    let mut warnings = Vec::new();
    if f_max > resolved {
        let w = format!(
            "--f-max-hz = {f_max} Hz is above {resolved:.0} Hz, 80 % of the highest rail mode kept ({:.0} Hz): the receptance there lacks the modes beyond it; raise track.modes_per_bay",
            sim.system.track.rail.highest_bending_frequency_hz()
        );
        tell!("warning: {w}");
        warnings.push(w);
    }
    let res = ReceptanceAnalysis::compute(&sim.system, (f_min, f_max, points))?;
    let summary = report::receptance::write(
        &report::heading(&sim.title, &sim.subtitle),
        &res,
        &warnings,
        &mut dir,
    )?;
    super::write_provenance(&mut dir, &sc, c)?;
    let files = dir.file_count();
    let path = super::publish(dir)?;
    if !c.quiet {
        say!("{}", report::heading(&sim.title, &sim.subtitle));
        say!(
            "  {} frequencies {:.0}–{:.0} Hz: track {:.2} s, coupled {:.2} s",
            summary.frequencies,
            summary.f_min_hz,
            summary.f_max_hz,
            res.track_time_s,
            res.coupled_time_s
        );
        for (name, ps) in &summary.peaks {
            for p in ps {
                say!(
                    "  {name:>22}: {:8.1} Hz  {:.3e} m/N  {}",
                    p.frequency_hz,
                    p.magnitude_m_per_n,
                    p.label
                );
            }
        }
        say!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
