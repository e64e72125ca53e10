//! `trackdyn receptance`: frequency response of the track and of the
//! coupled system at a wheel, with labelled resonance peaks.

use anyhow::Result;

use trackdyn::analysis::receptance::ReceptanceAnalysis;
use trackdyn::report;

use crate::Common;

pub fn main(c: &Common, grid: (f64, f64, usize)) -> Result<()> {
    let (sc, mut dir) = super::open(c, super::Job::Receptance { points: grid.2 })?;
    let sim = sc.build()?;
    let _ = super::interrupt_flag(false);
    let res = ReceptanceAnalysis::compute(&sim.system, grid)?;
    let summary =
        report::receptance::write(&report::heading(&sim.title, &sim.subtitle), &res, &mut dir)?;
    super::write_provenance(&mut dir, &sc, c)?;
    let files = dir.file_count();
    let path = dir.publish()?;
    if !c.quiet {
        println!("{}", report::heading(&sim.title, &sim.subtitle));
        println!(
            "  {} frequencies {:.0}–{:.0} Hz: track {:.2} s, coupled {:.2} s",
            summary.frequencies,
            summary.f_min_hz,
            summary.f_max_hz,
            res.track_time_s,
            res.coupled_time_s
        );
        for (name, ps) in &summary.peaks {
            for p in ps {
                println!(
                    "  {name:>22}: {:8.1} Hz  {:.3e} m/N  {}",
                    p.frequency_hz, p.magnitude_m_per_n, p.label
                );
            }
        }
        println!("  wrote {files} files to {}", path.display());
    }
    Ok(())
}
