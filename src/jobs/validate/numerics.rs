//! The numerics behind the defaults: convergence in Δt, rail modes per bay
//! and window length; energy conservation; determinism across threads.

use super::cases::{energy_drift, rms_after};
use super::spec;
use super::{Ctx, Outcome};
use crate::analysis::impact::first_positive_peak;
use crate::batch::MonteCarlo;
use crate::error::{Error, Result};
use crate::plot::{Chart, Figure};
use crate::report::validation::{Check, Tolerance};

/// The fully refined reference of the accuracy criteria.
const REFINED: [&str; 2] = ["run.dt_s=2.5e-6", "track.modes_per_bay=8"];

impl Ctx {
    /// Example 2's leading-wheel peak (N) and contact loss (s) over its
    /// first 70 ms (the leading wheel's impact), with `set`.
    fn example2(&self, set: &[&str]) -> Result<(f64, f64)> {
        let mut all = vec!["run.duration_s=0.07", "output.record_every=1000"];
        all.extend_from_slice(set);
        let s = self.run("newton-clark-1979", &all)?.summary;
        Ok((s.max_contact_force_n[3], s.contact_loss_duration_s[3]))
    }
}

/// The accuracy criteria of the defaults (Δt 2e-5 s, 3 modes per bay)
/// against a fully refined run (Δt 2.5e-6 s, 8 modes per bay): Example 2's
/// impact peak (0.5 %) and contact loss (1 %), Example 3's first positive
/// peak (0.5 %), the rough-track rms force (0.5 %, against Δt 5e-6 s and 6
/// modes per bay). In the full report also the tables behind them: the
/// peak against the modes per bay and against Δt.
pub(super) fn convergence(ctx: &Ctx) -> Result<Outcome> {
    let g = "convergence";
    let src = "a refined run of the same model (Δt 2.5e-6 s, 8 rail modes per bay)";
    let (peak, loss) = ctx.example2(&[])?;
    let (peak_r, loss_r) = ctx.example2(&REFINED)?;
    let ex3 = |set: &[&str]| -> Result<f64> {
        let mut all = vec!["run.duration_s=0.1", "output.record_every=1"];
        all.extend_from_slice(set);
        let out = ctx.run("fermer-nielsen-1995", &all)?;
        let t = out.history.column("time_s").unwrap_or_default();
        let p = out.history.column("contact_force_n_w4").unwrap_or_default();
        let p0 = out.summary.static_wheel_load_n[3];
        Ok(first_positive_peak(&t, &p, p0, 0.05)
            .map(|x| x.1 / p0)
            .unwrap_or(f64::NAN))
    };
    let rough = |set: &[&str]| -> Result<f64> {
        let mut all = vec!["run.distance_m=30", "output.record_every=1"];
        all.extend_from_slice(set);
        let out = ctx.run("rough-track-fra4", &all)?;
        let t = out.history.column("time_s").unwrap_or_default();
        let p = out.history.column("contact_force_n_w4").unwrap_or_default();
        Ok(rms_after(&t, &p, 0.3))
    };
    let mut checks = vec![
        Check::new(
            spec(
                g,
                "Example 2 impact peak: defaults against refined",
                "peak (N)",
                src,
            ),
            peak,
            Some(peak_r),
            "Δt 2.5e-6 s, 8 modes per bay",
            Tolerance::Relative { of: 0.005 },
        ),
        Check::new(
            spec(
                g,
                "Example 2 contact loss: defaults against refined",
                "contact loss (s)",
                src,
            ),
            loss,
            Some(loss_r),
            "Δt 2.5e-6 s, 8 modes per bay",
            Tolerance::Relative { of: 0.01 },
        ),
        Check::new(
            spec(
                g,
                "Example 3 first positive peak: defaults against refined",
                "peak / static (1)",
                src,
            ),
            ex3(&[])?,
            Some(ex3(&REFINED)?),
            "Δt 2.5e-6 s, 8 modes per bay",
            Tolerance::Relative { of: 0.005 },
        ),
        Check::new(
            spec(
                g,
                "rough-track rms contact force (FRA 4, 30 m): defaults against refined",
                "rms (N)",
                "a refined run of the same model (Δt 5e-6 s, 6 rail modes per bay)",
            ),
            rough(&[])?,
            Some(rough(&["run.dt_s=5e-6", "track.modes_per_bay=6"])?),
            "Δt 5e-6 s, 6 modes per bay",
            Tolerance::Relative { of: 0.005 },
        ),
    ];
    let mut figures = Vec::new();
    if !ctx.quick {
        let per_bay = [1.2, 2.0, 3.0, 4.0, 6.0, 8.0];
        let mut peaks = Vec::new();
        for m in per_bay {
            peaks.push(
                ctx.example2(&["run.dt_s=1e-5", &format!("track.modes_per_bay={m}")])?
                    .0
                    / 1e3,
            );
        }
        let paper = ctx.example2(&["track.rail_modes=120"])?.0;
        checks.push(
            Check::new(
                spec(g, "Example 2 impact peak with the paper's 120 rail modes", "peak (N)", src),
                paper,
                Some(peak_r),
                "Δt 2.5e-6 s, 8 modes per bay",
                Tolerance::Relative { of: 0.005 },
            )
            .known_difference("with fewer than 2 modes per bay the rail cannot bend between sleepers (supports couple modes h, h' only where h ± h' is a multiple of 2N_s): the paper's 120 modes on 100 sleepers miss the impact peak by far; trackdyn's default is 3 per bay", (580e3, 640e3)),
        );
        let dts = [2.5e-6, 5e-6, 1e-5, 2e-5, 4e-5, 8e-5];
        let mut by_dt = Vec::new();
        for dt in dts {
            by_dt.push(
                ctx.example2(&[&format!("run.dt_s={dt}"), "track.modes_per_bay=4"])?
                    .0
                    / 1e3,
            );
        }
        figures.push((
            "convergence_modes".into(),
            Figure::new(
                "Example 2 impact peak against rail modes per bay",
                vec![Chart::new(
                    "Example 2 impact peak against rail modes per bay",
                    "rail modes per sleeper bay",
                    "peak (kN)",
                )
                .with_markers("Δt 1e-5 s", &per_bay, &peaks)],
            ),
        ));
        figures.push((
            "convergence_dt".into(),
            Figure::new(
                "Example 2 impact peak against the time step",
                vec![Chart::new(
                    "Example 2 impact peak against the time step",
                    "time step Δt (s)",
                    "peak (kN)",
                )
                .with_markers("4 modes per bay", &dts, &by_dt)
                .log(true, false)],
            ),
        ));
    }
    Ok((checks, figures))
}

/// The moving window against the paper's fixed 100-sleeper track on
/// Example 2's impact (the indentation moved to mid-track), with end
/// margins of 10 and 20 bays.
pub(super) fn window(ctx: &Ctx) -> Result<Vec<Check>> {
    let g = "convergence";
    let ex2 = |set: &[&str]| -> Result<f64> {
        let mut all = vec!["excitation.0.position_m=39.5"];
        all.extend_from_slice(set);
        Ok(ctx.example2(&all)?.0)
    };
    let fixed = ex2(&[])?;
    let mut peaks = Vec::new();
    for bays in [10.0f64, 20.0] {
        let m = bays * 0.79;
        let n = ((12.035 + 2.0 * m) / 0.79 - 1e-9).ceil() as usize + 1;
        peaks.push(ex2(&[
            "track.window=true",
            &format!("track.sleepers={n}"),
            &format!("track.end_margin_m={m}"),
        ])?);
    }
    Ok(vec![
        Check::new(
            spec(
                g,
                "moving window (10-bay margins) against the fixed track",
                "Example 2 peak (N)",
                "the paper's fixed 100-sleeper track",
            ),
            peaks[0],
            Some(fixed),
            "100 sleepers, fixed",
            Tolerance::Relative { of: 0.005 },
        ),
        Check::new(
            spec(
                g,
                "moving window: 10-bay against 20-bay margins",
                "Example 2 peak (N)",
                "the same window with twice the margins",
            ),
            peaks[0],
            Some(peaks[1]),
            "margins of 20 bays",
            Tolerance::Relative { of: 0.005 },
        ),
    ])
}

/// Energy: conserved to round-off with the contact closed (linear parts
/// conserve exactly under the trapezoidal rule), and the error of the
/// nonlinear Hertz work falling as Δt² at large amplitude.
pub(super) fn energy(ctx: &Ctx) -> Result<Outcome> {
    let g = "energy";
    let src = "conservation: Newmark average acceleration conserves the energy of a linear undamped system";
    let (drift, log) = energy_drift(&ctx.analysis("newton-clark-1979"), 0.02, 1e-5, 2000)?;
    let (d1, _) = energy_drift(&ctx.analysis("newton-clark-1979"), 0.3, 2e-5, 1000)?;
    let (d2, _) = energy_drift(&ctx.analysis("newton-clark-1979"), 0.3, 1e-5, 2000)?;
    let checks = vec![
        Check::new(
            spec(
                g,
                "undamped wagon and track, 0.02 m/s on the leading wheel, 20 ms",
                "energy change / injected (1)",
                src,
            ),
            drift,
            None,
            "conserved: contact closed, every damper zero",
            Tolerance::AtMost { limit: 1e-6 },
        ),
        Check::new(
            spec(
                g,
                "Hertz work error at 0.3 m/s: Δt 2e-5 s over Δt 1e-5 s",
                "error ratio (1)",
                "second-order accuracy of the trapezoidal rule",
            ),
            d1 / d2,
            None,
            "4 for a second-order error; ≥ 3",
            Tolerance::AtLeast { limit: 3.0 },
        ),
    ];
    let t: Vec<f64> = log.time.iter().map(|t| t * 1e3).collect();
    let chart = Chart::new(
        "Energy balance, undamped wagon and track",
        "time (ms)",
        "energy change / injected (1)",
    )
    .with("0.02 m/s on the leading wheel, Δt 1e-5 s", &t, &log.values);
    Ok((
        checks,
        vec![(
            "energy".into(),
            Figure::new(&chart.title.clone(), vec![chart]),
        )],
    ))
}

/// The same Monte Carlo on one and on two threads, and twice on two: every
/// realisation's numbers bit for bit the same.
pub(super) fn determinism(ctx: &Ctx) -> Result<Vec<Check>> {
    let mc = MonteCarlo {
        runs: if ctx.quick { 4 } else { 8 },
        seed: 11,
        set: vec!["run.distance_m=6".into()],
        sample: Vec::new(),
    };
    let path = ctx.analysis("rough-track-fra4");
    let on = |threads: usize| -> Result<Vec<String>> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::Message(format!("cannot start {threads} threads: {e}")))?;
        let runs = pool.install(|| mc.run(&path, 0..mc.runs, &|| {}))?;
        Ok(runs
            .iter()
            .map(|r| serde_json::to_string(r).unwrap_or_default())
            .collect())
    };
    let one = on(1)?;
    let two = on(2)?;
    let again = on(2)?;
    let differ = |a: &[String], b: &[String]| {
        a.iter().zip(b).filter(|(x, y)| x != y).count() as f64 + a.len().abs_diff(b.len()) as f64
    };
    let src = "reproducibility: realisation i draws from the ChaCha8 stream (seed, i), independent of the schedule";
    Ok(vec![
        Check::new(
            spec(
                "determinism",
                &format!("Monte Carlo of {} runs: 1 thread against 2", mc.runs),
                "realisations that differ",
                src,
            ),
            differ(&one, &two),
            None,
            "none: the same bytes",
            Tolerance::AtMost { limit: 0.0 },
        ),
        Check::new(
            spec(
                "determinism",
                &format!("Monte Carlo of {} runs: twice on 2 threads", mc.runs),
                "realisations that differ",
                src,
            ),
            differ(&two, &again),
            None,
            "none: the same bytes",
            Tolerance::AtMost { limit: 0.0 },
        ),
    ])
}
