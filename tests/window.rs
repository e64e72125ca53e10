//! The moving track window against long fixed tracks, its length criterion,
//! and measured profiles.
mod common;

use std::path::PathBuf;

use trackdyn::analysis::spectrum::dominant_frequency;
use trackdyn::scenario::Scenario;
use trackdyn::simulation::RunOutput;

fn rough(set: &[&str]) -> RunOutput {
    let mut all = vec![
        "run.distance_m=60",
        "run.start_position_m=35",
        "excitation.0.start_m=0",
        "excitation.0.length_m=130",
    ];
    all.extend_from_slice(set);
    common::run("rough-track-fra4", &all)
}

fn forces(o: &RunOutput, wheel: usize) -> Vec<f64> {
    o.history
        .column(&format!("contact_force_n_w{}", wheel + 1))
        .unwrap()
}

fn dynamic_rms(p: &[f64]) -> f64 {
    let m = p.iter().sum::<f64>() / p.len() as f64;
    (p.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / p.len() as f64).sqrt()
}

#[test]
fn the_window_reproduces_a_long_fixed_track_on_a_rough_profile() {
    // 60 m at 80 km/h on FRA class 4 (1.5–30 m): a 39-sleeper window
    // (default margin 10 bays) against a fixed track of 160 sleepers.
    let win = rough(&[]);
    let fixed = rough(&["track.window=false", "track.sleepers=160"]);
    assert_eq!(win.summary.sleepers, 39);
    for j in 0..4 {
        let (a, b) = (forces(&win, j), forces(&fixed, j));
        assert_eq!(a.len(), b.len());
        let peak =
            (win.summary.max_contact_force_n[j] / fixed.summary.max_contact_force_n[j]) - 1.0;
        let rms = dynamic_rms(&a) / dynamic_rms(&b) - 1.0;
        let diff = dynamic_rms(&a.iter().zip(&b).map(|(x, y)| x - y).collect::<Vec<_>>())
            / dynamic_rms(&b);
        eprintln!(
            "wheel {}: peak {:+.4} %, dynamic rms {:+.4} %, history difference {:.3} % of the dynamic rms",
            j + 1,
            100.0 * peak,
            100.0 * rms,
            100.0 * diff
        );
        assert!(peak.abs() < 0.01 && rms.abs() < 0.01 && diff < 0.01);
    }
}

/// On a perfect track the only dynamics is sleeper passing (about 200 N
/// rms on a 112 kN wheel), so what the window's shifts do shows plainly.
/// Before the end correction (`solver::window::EndCorrection`) and the
/// quasi-static re-equilibration at the shift, the window's contact force
/// differed from a long fixed track's by a 358 N sawtooth at V/d (68 N rms,
/// 34 % of the dynamics); now the difference is 37 N at most and 10 N rms,
/// what the end reflections of a 10-bay margin leave.
#[test]
fn shifts_leave_no_sawtooth_on_a_perfect_track() {
    let set = |extra: &[&'static str]| {
        let mut v = vec![
            "excitation=[]",
            "run.distance_m=5",
            "run.start_position_m=42.12",
            "output.record_every=1",
        ];
        v.extend_from_slice(extra);
        common::run("rough-track-fra4", &v)
    };
    let win = set(&[]);
    let fixed = set(&["track.window=false", "track.end_margin_m=30"]);
    let t = win.history.column("time_s").unwrap();
    let (a, b) = (forces(&win, 3), forces(&fixed, 3));
    let steady: Vec<usize> = (0..t.len()).filter(|&k| t[k] > 0.1).collect();
    let diff: Vec<f64> = steady.iter().map(|&k| a[k] - b[k]).collect();
    let dynamics: Vec<f64> = steady.iter().map(|&k| b[k]).collect();
    let worst = diff.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let rms = (diff.iter().map(|v| v * v).sum::<f64>() / diff.len() as f64).sqrt();
    let dyn_rms = dynamic_rms(&dynamics);
    eprintln!(
        "window − fixed: largest {worst:.1} N, rms {rms:.2} N; fixed track dynamic rms {dyn_rms:.1} N"
    );
    assert!(dyn_rms > 150.0 && dyn_rms < 250.0, "{dyn_rms}");
    assert!(worst < 80.0, "{worst}");
    assert!(rms < 0.1 * dyn_rms, "{rms}");
}

#[test]
fn window_length_convergence() {
    // Example 2's impact peak (the indentation at the mid-span 39.5 m) with
    // end margins of 5, 10 and 20 bays, against the paper's fixed
    // 100-sleeper track; the rough-track rms force with margins of 5, 10, 20.
    let ex2 = |set: &[&str]| {
        let mut all = vec!["run.duration_s=0.07", "excitation.0.position_m=39.5"];
        all.extend_from_slice(set);
        common::run("newton-clark-1979", &all)
            .summary
            .max_contact_force_n[3]
    };
    let fixed = ex2(&[]);
    let mut peaks = Vec::new();
    for bays in [5.0f64, 10.0, 20.0] {
        let m = bays * 0.79;
        let n = ((12.035 + 2.0 * m) / 0.79 - 1e-9).ceil() as usize + 1;
        let p = ex2(&[
            "track.window=true",
            &format!("track.sleepers={n}"),
            &format!("track.end_margin_m={m}"),
        ]);
        eprintln!(
            "Example 2, margin {bays} bays ({n} sleepers): peak {:.2} kN, {:+.3} % vs the fixed track",
            p / 1e3,
            100.0 * (p / fixed - 1.0)
        );
        peaks.push(p);
    }
    assert!(common::rel(peaks[1], fixed) < 0.005);
    assert!(common::rel(peaks[1], peaks[2]) < 0.005);
    let mut rms = Vec::new();
    for bays in [5.0f64, 10.0, 20.0] {
        let m = bays * 0.685;
        let n = ((12.035 + 2.0 * m) / 0.685 - 1e-9).ceil() as usize + 1;
        let o = rough(&[
            &format!("track.sleepers={n}"),
            &format!("track.end_margin_m={m}"),
        ]);
        let r = dynamic_rms(&forces(&o, 3));
        eprintln!(
            "rough track, margin {bays} bays ({n} sleepers): dynamic rms force (wheel 4) {r:.1} N"
        );
        rms.push(r);
    }
    assert!(common::rel(rms[1], rms[2]) < 0.005);
}

#[test]
fn a_measured_sine_gives_a_force_spectrum_at_v_over_lambda() {
    // A measured profile: a 0.2 mm sine of wavelength 2.5 m, 300 m long.
    let dir = std::env::temp_dir().join(format!("trackdyn-sine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sine.csv");
    let mut text = String::from("x_m,z_m\n");
    for i in 0..=30000 {
        let x = i as f64 * 0.01;
        text.push_str(&format!(
            "{x},{}\n",
            0.2e-3 * (2.0 * std::f64::consts::PI * x / 2.5).sin()
        ));
    }
    std::fs::write(&file, text).unwrap();
    let scenario = std::fs::read_to_string(common::analysis("rough-track-fra4"))
        .unwrap()
        .replace(
            "kind = \"roughness\"",
            &format!(
                "kind = \"profile\"\nfile = {:?}",
                file.display().to_string()
            ),
        )
        .replace(
            "spectrum = \"fra4\"            # US FRA class 4, vertical profile\n",
            "",
        )
        .replace("band_m = [1.5, 30.0]         # wavelengths kept (m)\n", "")
        .replace("seed = 1\n", "");
    let sc = Scenario::from_toml_str(
        &scenario,
        &["run.distance_m=100".into(), "output.record_every=5".into()],
        "sine",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let out = sc.build().unwrap().run(&mut []).unwrap();
    let p = forces(&out, 3);
    let fs = 1.0 / out.history.sample_interval_s;
    // Skip the first second (start-up of the wagon's slow modes).
    let f = dominant_frequency(&p[(fs as usize)..], fs, 2.0).unwrap();
    let expected = (80.0 / 3.6) / 2.5;
    eprintln!("measured sine: force spectrum peaks at {f:.3} Hz, V/λ = {expected:.3} Hz");
    assert!(common::rel(f, expected) < 0.01);
    let _ = std::fs::remove_dir_all(&dir);
    let _: PathBuf = file;
}

#[test]
fn a_fixed_track_without_a_sleeper_count_is_the_shortest_that_fits() {
    // Example 2 with `sleepers` left out: the track is sized by the window
    // criterion (every wheel 10 bays from both rail ends for the whole run).
    let text = std::fs::read_to_string(common::analysis("newton-clark-1979"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("sleepers ="))
        .collect::<Vec<_>>()
        .join("\n");
    let sc = Scenario::from_toml_str(&text, &[], "example 2 without sleepers").unwrap();
    let n = sc.n_sleepers();
    // By hand: wheel span 12.035 m, margin 7.9 m, 0.45 s at 32.5 m/s =
    // 14.625 m of travel, the leading wheel starting 1.625 m before the
    // defect at the mid-span c = d·round(N/2) nearest the centre. The rear
    // wheel keeps the margin if c ≥ 1.625 + 12.035 + 7.9 = 21.56 m, the
    // leading one if c + 20.9 m ≤ N d: N = 55 (c = 22.12 m, 43.02 ≤ 43.45 m);
    // N = 54 gives c = 21.33 m.
    assert_eq!(n, 55);
    // One sleeper fewer does not fit (the defect, at the centre, moves too).
    let fewer = format!("track.sleepers={}", n - 1);
    let err = Scenario::from_toml_str(&text, &[fewer], "fewer").unwrap_err();
    assert!(err.to_string().contains("track.end_margin_m"), "{err}");
    // The answer is the 100-sleeper track's: Example 2's peak within 0.1 %,
    // its contact loss within one recorded step.
    let short = sc.build().unwrap().run(&mut []).unwrap().summary;
    let long = common::run("newton-clark-1979", &[]).summary;
    let dpeak = common::rel(short.max_contact_force_n[3], long.max_contact_force_n[3]);
    eprintln!(
        "Example 2 on {n} sleepers: peak {:.2} kN vs {:.2} kN on 100 ({:+.3} %), contact loss {:.2} vs {:.2} ms",
        short.max_contact_force_n[3] / 1e3,
        long.max_contact_force_n[3] / 1e3,
        100.0 * dpeak,
        short.contact_loss_duration_s[3] * 1e3,
        long.contact_loss_duration_s[3] * 1e3
    );
    assert!(dpeak < 1e-3);
    assert!((short.contact_loss_duration_s[3] - long.contact_loss_duration_s[3]).abs() <= 2e-5);
}
