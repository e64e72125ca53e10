//! Spectral reports end to end: named peaks on a perfect track and on a
//! sinusoidal profile, the time domain against the frequency-domain
//! prediction on a small random roughness, and the `spectrum` command
//! (tables, figures, report, `--from` a finished run).
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use trackdyn::analysis::response_spectra::{complete, ResponseSpectra, SpectralOptions};
use trackdyn::analysis::spectrum::WelchParams;
use trackdyn::results::channel::Channel;
use trackdyn::results::spectra::SpectrumRecorder;
use trackdyn::scenario::Scenario;

/// Example 1 (Dong et al. 1994: one wheel, 148 km/h, two-layer track, d =
/// 0.79 m, V/d = 52.03 Hz) on a moving window over `distance` m, with the
/// `excitation` TOML appended (may be empty).
fn example1(distance: f64, excitation: &str) -> Scenario {
    let text = std::fs::read_to_string(common::analysis("dong-1994"))
        .unwrap()
        .replace("sleepers = 100\n", "window = true\n")
        .replace(
            "duration_s = 0.5 ",
            &format!("distance_m = {distance}\n# was: duration_s = 0.5 "),
        )
        .replace("[output]", &format!("{excitation}\n[output]"));
    Scenario::from_toml_str(&text, &[], "example1").unwrap_or_else(|e| panic!("{e}"))
}

/// Run `sc` and analyse `signals` as `trackdyn spectrum` does.
fn spectra(sc: &Scenario, options: SpectralOptions) -> ResponseSpectra {
    let sim = sc.build().unwrap();
    let sys = &sim.system;
    let inputs = sc.spectral_inputs().unwrap();
    let dt = sim.settings.newmark.dt;
    let duration = sim.settings.steps as f64 * dt;
    let settings = options.settings(sys, &inputs, duration, dt).unwrap();
    let mut rec = SpectrumRecorder::new(
        options.channels(sys, sim.settings.monitor_sleeper),
        settings.settle_s,
        dt,
        1,
        WelchParams::new(settings.nperseg),
    )
    .unwrap();
    let out = sim.run(&mut [&mut rec]).unwrap();
    // The linear regime the prediction assumes: the wheel never leaves the rail.
    assert!(out
        .summary
        .contact_loss_duration_s
        .iter()
        .all(|&t| t == 0.0));
    complete(sys, &inputs, &options, settings, rec.finish())
        .unwrap()
        .0
}

/// The contact-force spectrum with 0.6 s segments (Δf 1.5–1.8 Hz).
fn force_spectrum(sc: &Scenario) -> ResponseSpectra {
    spectra(
        sc,
        SpectralOptions {
            signals: vec![Channel::ContactForce { wheel: 0.into() }],
            segment_s: Some(0.6),
            ..Default::default()
        },
    )
}

#[test]
fn a_perfect_track_puts_the_loudest_force_peak_at_the_sleeper_passing_frequency() {
    let sc = example1(200.0, "");
    let r = force_spectrum(&sc);
    let s = &r.signals[0];
    let loudest = s
        .peaks
        .iter()
        .max_by(|a, b| a.psd.total_cmp(&b.psd))
        .unwrap();
    let vd = (148.0 / 3.6) / 0.79;
    let df = s.psd.df();
    eprintln!(
        "perfect track: loudest peak {:.2} Hz ({:?}), V/d = {vd:.2} Hz, Δf = {df:.3} Hz",
        loudest.frequency_hz, loudest.name
    );
    assert!((loudest.frequency_hz - vd).abs() <= df);
    let name = loudest.name.as_deref().unwrap();
    assert!(name.starts_with("sleeper passing V/d"), "{name}");
    // Its harmonics are named too (2 V/d = 104.1 Hz).
    assert!(s.peaks.iter().any(|p| p
        .name
        .as_deref()
        .is_some_and(|n| n.starts_with("2 × sleeper passing"))));
}

#[test]
fn a_sinusoidal_profile_gives_a_peak_named_v_over_lambda() {
    // A measured profile: a 0.05 mm sine of wavelength 0.5 m (V/λ = 82.2 Hz,
    // 1.58 V/d: no sleeper-passing harmonic), 260 m long.
    let dir = std::env::temp_dir().join(format!("trackdyn-sine-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sine.csv");
    let mut text = String::from("x_m,z_m\n");
    for i in 0..=26000 {
        let x = i as f64 * 0.01;
        let z = 0.05e-3 * (2.0 * std::f64::consts::PI * x / 0.5).sin();
        text.push_str(&format!("{x},{z}\n"));
    }
    std::fs::write(&file, text).unwrap();
    let sc = example1(
        200.0,
        &format!(
            "[[excitation]]\nkind = \"profile\"\nfile = {:?}\n",
            file.display().to_string()
        ),
    );
    let r = force_spectrum(&sc);
    let _ = std::fs::remove_dir_all(&dir);
    let s = &r.signals[0];
    let f = (148.0 / 3.6) / 0.5;
    let named: Vec<_> = s
        .peaks
        .iter()
        .filter(|p| {
            p.name
                .as_deref()
                .is_some_and(|n| n.starts_with("V/λ of the profile of excitation 1"))
        })
        .collect();
    eprintln!(
        "sine λ = 0.5 m: V/λ = {f:.2} Hz; peaks named V/λ: {:?}",
        named
            .iter()
            .map(|p| (p.frequency_hz, p.level_db))
            .collect::<Vec<_>>()
    );
    assert_eq!(named.len(), 1);
    assert!((named[0].frequency_hz - f).abs() <= s.psd.df());
    // A line standing clear of the broadband floor.
    assert!(named[0].prominence_db > 20.0, "{}", named[0].prominence_db);
}

/// The frequency-domain prediction against the time domain on a small
/// random roughness (German low-disturbance spectrum, 0.05–2 m: 20.6–822
/// Hz at 148 km/h; dynamic force 4.9 kN rms on 82 kN, no contact loss),
/// 400 m (9.7 s, 27 Welch averages of 0.66 s). Compared off the
/// sleeper-passing lines (bins within 2 bins of k·V/d left out: the
/// parametric excitation of the discrete supports, which the prediction
/// leaves out by design, puts a line at V/d 3.3 times the roughness
/// response in the 50 Hz band). The band holding the pinned-pinned
/// resonance (599 Hz, the 630 Hz band) is excluded as well: a moving wheel
/// excites it less than a stationary one at any position in the bay
/// (Nordborg 1998; Wu & Thompson 2001), which a stationary-wheel
/// prediction averaged over positions cannot show (measured: 0.65).
#[test]
fn the_prediction_matches_the_time_domain_band_by_band() {
    let sc = example1(
        400.0,
        "[[excitation]]\nkind = \"roughness\"\nspectrum = \"german_low\"\nband_m = [0.05, 2.0]\nseed = 3\n",
    );
    let r = spectra(
        &sc,
        SpectralOptions {
            signals: vec![
                Channel::ContactForce { wheel: 0.into() },
                Channel::WheelAcceleration { wheel: 0.into() },
                Channel::RailDisplacement { wheel: 0.into() },
            ],
            predict_points: Some(2000),
            ..Default::default()
        },
    );
    let pinned = r
        .references
        .iter()
        .find(|x| x.name.starts_with("pinned-pinned"))
        .map(|x| x.frequency_hz)
        .unwrap();
    assert!((pinned - 599.0).abs() < 5.0, "{pinned}");
    assert_eq!(r.comparisons.len(), 3);
    for c in &r.comparisons {
        let ratio = c.rms_time_domain_off_lines / c.rms_predicted_off_lines;
        eprintln!(
            "{}: {:.2}–{:.1} Hz, rms off the lines {:.4e} (time) vs {:.4e} (prediction): {ratio:.3}",
            c.signal, c.f_lo_hz, c.f_hi_hz, c.rms_time_domain_off_lines, c.rms_predicted_off_lines
        );
        assert!((ratio - 1.0).abs() < 0.10, "{}: {ratio}", c.signal);
        let mut compared = 0;
        for b in &c.bands {
            let lower = b.nominal_hz * 2f64.powf(-1.0 / 6.0);
            let upper = b.nominal_hz * 2f64.powf(1.0 / 6.0);
            let r = b.ratio_off_lines.unwrap();
            let holds_pinned = lower <= pinned && pinned < upper;
            eprintln!(
                "  {} Hz: {r:.3}{}",
                b.nominal_hz,
                if holds_pinned {
                    " (pinned-pinned, excluded)"
                } else {
                    ""
                }
            );
            if (20.0..=1000.0).contains(&b.nominal_hz) && !holds_pinned {
                assert!(
                    (r - 1.0).abs() < 0.25,
                    "{} {} Hz: {r}",
                    c.signal,
                    b.nominal_hz
                );
                compared += 1;
            }
        }
        assert!(compared >= 13, "{compared}");
    }
    // The sleeper-passing line the prediction leaves out is really there.
    let f50 = r.comparisons[0]
        .bands
        .iter()
        .find(|b| b.nominal_hz == 50.0)
        .unwrap();
    assert!(
        f50.ratio > 2.0 && f50.sleeper_passing_harmonic,
        "{}",
        f50.ratio
    );
}

use common::trackdyn;

fn column(dir: &Path, file: &str, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let k = rdr
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == name)
        .unwrap();
    rdr.records()
        .map(|r| r.unwrap()[k].parse::<f64>().unwrap())
        .collect()
}

#[test]
fn the_spectrum_command_writes_a_whole_report_and_reads_a_finished_run() {
    let base = std::env::temp_dir().join(format!("trackdyn-spectrum-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let scenario = base.join("rough.toml");
    let text = std::fs::read_to_string(common::analysis("dong-1994"))
        .unwrap()
        .replace("sleepers = 100\n", "window = true\n")
        .replace("duration_s = 0.5 ", "distance_m = 60.0\n# was 0.5 ")
        .replace("record_every = 5", "record_every = 1")
        .replace(
            "[output]",
            "[[excitation]]\nkind = \"roughness\"\nspectrum = \"german_low\"\nband_m = [0.05, 2.0]\nseed = 3\n\n[output]",
        );
    std::fs::write(&scenario, text).unwrap();
    let sc = scenario.to_str().unwrap();
    let direct: PathBuf = base.join("direct");
    trackdyn(&[
        "spectrum",
        sc,
        "--predict",
        "--quiet",
        "--out",
        direct.to_str().unwrap(),
    ]);
    for f in [
        "spectrum.csv",
        "bands.csv",
        "peaks.json",
        "spectrum.json",
        "prediction.csv",
        "comparison.csv",
        "report.md",
        "run.json",
        "scenario.toml",
        "psd_contact_force_w1.png",
        "psd_contact_force_w1.svg",
        "bands_contact_force_w1.png",
        "prediction_contact_force_w1.svg",
    ] {
        let p = direct.join(f);
        assert!(
            std::fs::metadata(&p).map(|m| m.len() > 0).unwrap_or(false),
            "{} missing",
            p.display()
        );
    }
    let report = std::fs::read_to_string(direct.join("report.md")).unwrap();
    assert!(report.contains("sleeper passing V/d") && report.contains("off the lines"));
    let peaks: serde_json::Value =
        serde_json::from_slice(&std::fs::read(direct.join("peaks.json")).unwrap()).unwrap();
    assert!(peaks[0]["peaks"].as_array().unwrap().len() >= 3);
    // The same spectra from the run's directory (history every step).
    let run = base.join("run");
    trackdyn(&["run", sc, "--quiet", "--out", run.to_str().unwrap()]);
    let from = base.join("from");
    trackdyn(&[
        "spectrum",
        "--from",
        run.to_str().unwrap(),
        "--quiet",
        "--out",
        from.to_str().unwrap(),
    ]);
    let name = "contact_force_psd_n2_per_hz_w1";
    let (a, b) = (
        column(&direct, "spectrum.csv", name),
        column(&from, "spectrum.csv", name),
    );
    assert_eq!(a.len(), b.len());
    let peak = a.iter().fold(0.0f64, |m, v| m.max(*v));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / peak)
        .fold(0.0, f64::max);
    eprintln!("spectrum --from vs direct: largest difference {worst:.2e} of the peak PSD");
    assert!(worst < 1e-6, "{worst}");
    // --predict without a roughness is one clear error, and writes nothing.
    let out = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args([
            "spectrum",
            common::analysis("dong-1994").to_str().unwrap(),
            "--predict",
            "--quiet",
            "--out",
            base.join("none").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("--predict") && err.contains("roughness"));
    assert!(!base.join("none").join("spectrum.csv").exists());
    let _ = std::fs::remove_dir_all(&base);
}

/// On a moving window the default signals are those under the leading
/// wheel: the monitored sleeper's (pad force, support force, sleeper and
/// ballast, rail above the sleeper) are fixed on the line and steady only
/// while the wagon passes, so a steady-state report leaves them out (they
/// stay available with `--signal`, flagged as not a steady state).
#[test]
fn a_window_report_analyses_the_signals_under_the_wheel() {
    let sc = Scenario::load(&common::analysis("rough-track-fra4"), &[]).unwrap();
    let sim = sc.build().unwrap();
    assert!(sim.settings.window.is_some());
    let options = SpectralOptions {
        moving_window: true,
        ..Default::default()
    };
    let names: Vec<String> = options
        .channels(&sim.system, sim.settings.monitor_sleeper)
        .iter()
        .map(|c| c.name())
        .collect();
    assert_eq!(
        names,
        [
            "contact_force_n_w4",
            "wheel_acceleration_m_per_s2_w4",
            "rail_displacement_m_w4",
            "rail_acceleration_m_per_s2_w4"
        ]
    );
    let fixed: Vec<String> = SpectralOptions::default()
        .channels(&sim.system, sim.settings.monitor_sleeper)
        .iter()
        .map(|c| c.name())
        .collect();
    assert!(fixed.contains(&"pad_force_n".to_string()));
}
