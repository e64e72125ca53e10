//! `trackdyn figures`: rebuild `figures/` from the paper's four examples.

use std::path::Path;

use anyhow::{Context, Result};

use trackdyn::analysis::modes::ModalAnalysis;
use trackdyn::analysis::receptance::ReceptanceAnalysis;
use trackdyn::analysis::response_spectra::{complete, SpectralOptions};
use trackdyn::analysis::spectrum::WelchParams;
use trackdyn::output::{Files, OutputDir};
use trackdyn::report;
use trackdyn::results::spectra::SpectrumRecorder;
use trackdyn::scenario::Scenario;

/// The paper's examples, in order.
pub const PAPER_EXAMPLES: [&str; 4] = [
    "dong-1994",
    "newton-clark-1979",
    "fermer-nielsen-1995",
    "zhai-1996",
];

/// Each figure folder is its own output directory (replaced whole); other
/// folders under `out` (e.g. `performance/`) are left alone.
pub fn main(
    analyses: &Path,
    out: &Path,
    quiet: bool,
    style: trackdyn::plot::FigureStyle,
) -> Result<()> {
    let _ = super::interrupt_flag(false);
    let create = |p: &Path| -> Result<trackdyn::plot::Styled<OutputDir>> {
        Ok(trackdyn::plot::Styled::new(OutputDir::create(p)?, style))
    };
    let mut files = 0;
    for name in PAPER_EXAMPLES {
        let mut dir = create(&out.join(name))?;
        let path = analyses.join(format!("{name}.toml"));
        let sc = Scenario::load(&path, &[])?;
        let sim = sc.build()?;
        let mut result = super::simulate(&sim, quiet, name, None, None)
            .with_context(|| format!("simulation of {} failed", path.display()))?;
        super::add_warnings(&sc, &mut result);
        dir.write_json("summary.json", &result.summary)?;
        for (file, chart) in report::run::charts(&result, sc.output.impact_window_s) {
            trackdyn::plot::render_figure(&chart, file, &mut dir)?;
        }
        let heading = report::heading(&sim.title, &sim.subtitle);
        let modal = ModalAnalysis::compute(&sim.system, 2000.0, false)?;
        report::modes::write(&sim.system, &heading, &modal, &mut dir.subdir("modes"))?;
        let f_max = trackdyn::analysis::receptance::default_max_frequency_hz(&sim.system);
        let rec = ReceptanceAnalysis::compute(&sim.system, (1.0, f_max, 2000))?;
        report::receptance::write(&heading, &rec, &[], &mut dir.subdir("receptance"))?;
        if !quiet {
            let s = &result.summary;
            let k = s.peak_factor.iter().cloned().fold(f64::MIN, f64::max);
            say!(
                "{name}: peak/static {k:.3}, contact loss {:?} s",
                s.contact_loss_duration_s
            );
        }
        files += dir.file_count();
        super::publish(dir)?;
    }
    // The rough-track study: the run's figures, its profile, and its
    // spectral report with the frequency-domain prediction (as `trackdyn
    // spectrum --predict`, from the same run).
    let rough = analyses.join("rough-track-fra4.toml");
    let sc = Scenario::load(&rough, &[])?;
    let sim = sc.build()?;
    let inputs = sc.spectral_inputs()?;
    let options = SpectralOptions {
        predict_points: Some(2000),
        moving_window: sim.settings.window.is_some(),
        ..Default::default()
    };
    let dt = sim.settings.newmark.dt;
    let settings = options.settings(&sim.system, &inputs, sim.settings.steps as f64 * dt, dt)?;
    let mut rec = SpectrumRecorder::new(
        options.channels(&sim.system),
        sim.settings.monitor_sleeper,
        settings.settle_s,
        dt,
        1,
        WelchParams::new(settings.nperseg),
    )?;
    let mut result = super::simulate(&sim, quiet, "rough-track-fra4", Some(&mut rec), None)
        .with_context(|| format!("simulation of {} failed", rough.display()))?;
    super::add_warnings(&sc, &mut result);
    let (spectra, _) = complete(&sim.system, &inputs, &options, settings, rec.finish())?;
    let mut dir = create(&out.join("rough-track-fra4"))?;
    dir.write_json("summary.json", &result.summary)?;
    for (file, chart) in report::run::charts(&result, sc.output.impact_window_s) {
        trackdyn::plot::render_figure(&chart, file, &mut dir)?;
    }
    // The profile the wheels ran over, and its PSD over the target.
    let ctx = sc.excitation_context();
    for e in &sc.model.excitations {
        if let Some(gen) = e.rail_generation(&ctx)? {
            let profile = gen.generate();
            // Named by its spectrum and band; the title adds the seed.
            let name = e.roughness_spectrum().unwrap_or_else(|| e.describe());
            report::roughness::write(&name, &gen, &profile, &mut dir.subdir("profile"))?;
        }
    }
    report::spectrum::write(
        &spectra,
        &sim.title,
        &sim.subtitle,
        &result.summary.warnings,
        &mut dir.subdir("spectrum"),
    )?;
    files += dir.file_count();
    super::publish(dir)?;
    // A speed sweep of Example 4's dipped joint: P1, P2 and the Jenkins P2.
    let joint = analyses.join("zhai-1996.toml");
    let sweep = trackdyn::batch::Sweep {
        vary: vec![trackdyn::batch::Vary::parse("run.speed_kmh=20:150:10")?],
        analysis: trackdyn::batch::Analysis::Run,
        set: Vec::new(),
    };
    let points = sweep.run(&joint, &|| {})?;
    let mut dir = create(&out.join("sweep-zhai-1996-speed"))?;
    let title = Scenario::load(&joint, &[])?.title;
    report::sweep::write(&sweep, &points, &title, &[], &[], &mut dir)?;
    files += dir.file_count();
    super::publish(dir)?;
    // Two keys: speed and pad stiffness (a heat map).
    let grid = trackdyn::batch::Sweep {
        vary: vec![
            trackdyn::batch::Vary::parse("run.speed_kmh=40:120:20")?,
            trackdyn::batch::Vary::parse("pad.stiffness_n_per_m=100e6,200e6,400e6")?,
        ],
        analysis: trackdyn::batch::Analysis::Run,
        set: Vec::new(),
    };
    let points = grid.run(&joint, &|| {})?;
    let mut dir = create(&out.join("sweep-zhai-1996-speed-pads"))?;
    report::sweep::write(&grid, &points, &title, &[], &[], &mut dir)?;
    files += dir.file_count();
    super::publish(dir)?;
    // The natural-frequency study: Newton & Clark's track over pad
    // stiffness, modes tracked by shape (P2, pinned-pinned, ...), and the
    // receptance over the same pads as heat maps with the tracked peaks.
    let nc = analyses.join("newton-clark-1979.toml");
    let nc_title = Scenario::load(&nc, &[])?.title;
    for (analysis, grid, name) in [
        (
            trackdyn::batch::Analysis::Modes,
            "pad.stiffness_n_per_m=50e6:500e6:25e6",
            "sweep-newton-clark-1979-pads",
        ),
        (
            trackdyn::batch::Analysis::Receptance,
            "pad.stiffness_n_per_m=50e6:500e6:75e6",
            "sweep-newton-clark-1979-pads-receptance",
        ),
    ] {
        let study = trackdyn::batch::Sweep {
            vary: vec![trackdyn::batch::Vary::parse(grid)?],
            analysis,
            set: Vec::new(),
        };
        let mut points = study.run(&nc, &|| {})?;
        let warnings = trackdyn::batch::tracked::track(&study.vary, &mut points);
        let mut dir = create(&out.join(name))?;
        report::sweep::write(&study, &points, &nc_title, &[], &warnings, &mut dir)?;
        files += dir.file_count();
        super::publish(dir)?;
    }
    // A Monte Carlo study: 100 realisations of 100 m of FRA class 4 track
    // at 100 km/h (the benchmark case).
    let mc = trackdyn::batch::MonteCarlo {
        runs: 100,
        seed: 1,
        set: vec!["run.distance_m=100".into(), "run.speed_kmh=100".into()],
        sample: Vec::new(),
    };
    let runs = mc.run(&rough, 0..mc.runs, &|| {})?;
    let stats = trackdyn::batch::monte_carlo_stats(
        mc.seed,
        &mc.sample,
        &[trackdyn::batch::Quantity::MaxContactForce],
        &runs,
    );
    let mut dir = create(&out.join("montecarlo-rough-track-fra4"))?;
    report::montecarlo::write(&runs, &stats, &sim.title, &mut dir)?;
    files += dir.file_count();
    super::publish(dir)?;
    // A P2 Monte Carlo: Example 4's dipped joint on random pads
    // (lognormal, mean 44 MN/m, cov 0.3), 30 runs.
    let mc = trackdyn::batch::MonteCarlo {
        runs: 30,
        seed: 1,
        set: Vec::new(),
        sample: vec![trackdyn::batch::Sample::parse(
            "pad.stiffness_n_per_m=lognormal:44e6:0.3",
        )?],
    };
    let runs = mc.run(&joint, 0..mc.runs, &|| {})?;
    let stats = trackdyn::batch::monte_carlo_stats(
        mc.seed,
        &mc.sample,
        &[trackdyn::batch::Quantity::P2],
        &runs,
    );
    let mut dir = create(&out.join("montecarlo-zhai-1996-p2"))?;
    report::montecarlo::write(&runs, &stats, &title, &mut dir)?;
    files += dir.file_count();
    super::publish(dir)?;
    if !quiet {
        say!("wrote {files} files to {}", out.display());
    }
    Ok(())
}
