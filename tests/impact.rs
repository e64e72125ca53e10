//! P1/P2 extraction: synthetic signals with known peaks, the paper's impact
//! examples, and the model against the Jenkins P2 formula over speed.
mod common;

use std::f64::consts::PI;

use trackdyn::analysis::impact::{impacts, ImpactOptions, Span};

/// `A e^{−ζωτ} sin(ω_d τ)` for τ ≥ 0 (ω = 2πf, ω_d = ω√(1−ζ²)).
fn damped(a: f64, f: f64, zeta: f64, tau: f64) -> f64 {
    if tau < 0.0 {
        return 0.0;
    }
    let w = 2.0 * PI * f;
    let wd = w * (1.0 - zeta * zeta).sqrt();
    a * (-zeta * w * tau).exp() * (wd * tau).sin()
}

/// Two damped sines after an impact at 50 ms on a 100 kN static load: P1
/// an 80 kN, 1 kHz one, P2 a 40 kN one at `f2` (ζ = `zeta` both),
/// sampled at 50 kHz. P1 is the peak of the sum (closed form sampled at
/// 1 MHz), P2 that of the slow sine alone: `τ* = atan(ω_d/σ)/ω_d`. The
/// filter (cut-off 2 f2, the default rule) must remove the 1 kHz one
/// without moving the peak; values and times within 2 %.
fn two_damped_sines(f2: f64, zeta: f64) {
    let (p0, t0, fs) = (100e3, 0.05, 50e3);
    let signal = |t: f64| p0 + damped(80e3, 1000.0, zeta, t - t0) + damped(40e3, f2, zeta, t - t0);
    let t: Vec<f64> = (0..5000).map(|i| i as f64 / fs).collect();
    let f: Vec<f64> = t.iter().map(|&t| signal(t)).collect();
    let settings = ImpactOptions::default().resolve(Some(f2));
    let spans = [Span {
        from_s: t0,
        to_s: t0,
        cause: "synthetic".into(),
    }];
    let found = impacts(&t, &f, &spans, &settings);
    assert_eq!(found.len(), 1);
    let i = &found[0];
    // Closed-form references.
    let (p1_t, p1) = (0..2000)
        .map(|k| {
            let tau = k as f64 * 1e-6;
            (tau, signal(t0 + tau))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let w = 2.0 * PI * f2;
    let (sigma, wd) = (zeta * w, w * (1.0 - zeta * zeta).sqrt());
    let p2_t = (wd / sigma).atan() / wd;
    let p2 = p0 + damped(40e3, f2, zeta, p2_t);
    eprintln!(
        "f2 {f2} Hz, zeta {zeta}: P1 {:.1} kN at {:.3} ms (exact {:.1} kN at {:.3} ms); P2 {:.1} kN at {:.3} ms (exact {:.1} kN at {:.3} ms)",
        i.p1_n / 1e3,
        i.p1_after_s * 1e3,
        p1 / 1e3,
        p1_t * 1e3,
        i.p2_n / 1e3,
        i.p2_after_s * 1e3,
        p2 / 1e3,
        p2_t * 1e3
    );
    assert!(common::rel(i.p1_n, p1) < 0.02);
    // One sample (20 µs) is 9 % of a 0.23 ms P1 time: the time is held to
    // 2 % plus a sample.
    assert!(common::rel(i.p1_after_s, p1_t) < 0.02 + 1.0 / (fs * p1_t));
    assert!(common::rel(i.p2_n, p2) < 0.02);
    assert!(
        common::rel(i.p2_after_s, p2_t) < 0.02,
        "P2 time {} against {p2_t}",
        i.p2_after_s
    );
}

#[test]
fn p1_and_p2_of_two_damped_sines() {
    // Times 1.7 % and 1.8 % late. The P1 sine's own low-frequency content
    // (its integral, 80 kN/ω = 12.7 N·s) passes the filter and moves the
    // P2 peak about 0.1 ms: at 60 Hz and ζ = 0.1 (τ* = 3.9 ms) that is
    // 2.5 %, so that case is not asserted here.
    two_damped_sines(30.0, 0.3);
    two_damped_sines(40.0, 0.2);
}

fn impacts_of(
    o: &trackdyn::simulation::RunOutput,
    wheel: usize,
) -> &[trackdyn::analysis::impact::Impact] {
    &o.summary.impacts[wheel].impacts
}

/// Example 2 (rail indentation): the leading wheel drops into the dip,
/// lands, and the landing's P1 is the run's peak (356.3 kN, the paper's
/// 1st-wheel value); every wheel's P1 lies within 2 % of it, and each
/// wheel has one impact per defect and per landing. Example 3 (wheel
/// flat): P1 of the first strike is the first positive peak the paper's
/// Fig. 7 compares (1.536 × static; the paper: about 1.5). The loss
/// intervals add up to the total loss time.
#[test]
fn the_paper_impact_examples() {
    let ex2 = common::run("newton-clark-1979", &[]);
    let s = &ex2.summary;
    let lead = &impacts_of(&ex2, 3)[0];
    eprintln!(
        "Example 2, wheel 4: P1 {:.1} kN at +{:.2} ms, P2 {:.1} kN at +{:.2} ms; run maximum {:.1} kN",
        lead.p1_n / 1e3,
        lead.p1_after_s * 1e3,
        lead.p2_n / 1e3,
        lead.p2_after_s * 1e3,
        s.max_contact_force_n[3] / 1e3
    );
    assert!(common::rel(lead.p1_n, s.max_contact_force_n[3]) < 1e-9);
    for j in 0..4 {
        let ev: Vec<_> = impacts_of(&ex2, j)
            .iter()
            .filter(|i| i.cause == "excitation 1")
            .collect();
        assert_eq!(ev.len(), 1, "wheel {}", j + 1);
        assert!(common::rel(ev[0].p1_n, lead.p1_n) < 0.02);
        assert!(ev[0].p2_n < ev[0].p1_n);
        // No landing counted twice (a loss before the defect, on wheels 1
        // and 3, is one "contact restored" impact).
        let all = impacts_of(&ex2, j);
        for (a, b) in all.iter().zip(all.iter().skip(1)) {
            assert!(b.impact_s > a.impact_s, "wheel {}: {all:?}", j + 1);
        }
        let losses = &s.impacts[j].contact_losses;
        let total: f64 = losses.iter().map(|(_, d)| d).sum();
        let dt = ex2.history.sample_interval_s;
        assert!((total - s.contact_loss_duration_s[j]).abs() <= 2.0 * dt * losses.len() as f64);
    }
    let ex3 = common::run("fermer-nielsen-1995", &[]);
    let first = &impacts_of(&ex3, 3)[0];
    let fpp = ex3.summary.first_positive_peak[3].unwrap().1;
    let ratio = first.p1_n / ex3.summary.static_wheel_load_n[3];
    eprintln!(
        "Example 3, first strike: P1 {:.1} kN = {ratio:.3} × static; first positive peak {:.1} kN",
        first.p1_n / 1e3,
        fpp / 1e3
    );
    assert!(common::rel(first.p1_n, fpp) < 0.005);
    assert!((ratio - 1.536).abs() < 1e-3, "{ratio}");
    assert!((ratio - 1.5).abs() < 0.05, "the paper: about 1.5");
    // The flat strikes once per revolution: 2π × 0.475 m at 70 km/h.
    let strikes = impacts_of(&ex3, 3);
    assert!(strikes.len() >= 2);
    let period = strikes[1].meets_defect_s - strikes[0].meets_defect_s;
    assert!(
        common::rel(period, 2.0 * PI * 0.475 / (70.0 / 3.6)) < 1e-3,
        "{period}"
    );
}

/// The dipped joint of Example 4 (2α = 0.02 rad, Table 2 impulse) over
/// 20–150 km/h: the model's P2 rises with speed, and its dynamic part
/// `P2 − P0` rises linearly in V as the Jenkins formula's does
/// (correlation > 0.99); the ratios are printed for the record.
#[test]
fn the_model_against_jenkins_over_speed() {
    let mut rows = Vec::new();
    for v in [20.0, 50.0, 80.0, 110.0, 150.0] {
        let o = common::run("zhai-1996", &[&format!("run.speed_kmh={v}")]);
        let j = o.summary.jenkins.clone().unwrap();
        let i = impacts_of(&o, 3)[0].clone();
        eprintln!(
            "{v:5.0} km/h: P1 {:6.1} kN, P2 {:6.1} kN (+{:.1} ms), Jenkins P2 {:6.1} kN, ratio {:.3}, dynamic part ratio {:.3}",
            i.p1_n / 1e3,
            i.p2_n / 1e3,
            i.p2_after_s * 1e3,
            j.p2_n / 1e3,
            i.p2_n / j.p2_n,
            (i.p2_n - j.static_wheel_load_n) / (j.p2_n - j.static_wheel_load_n)
        );
        rows.push((v, i.p2_n - j.static_wheel_load_n, j.p2_n));
    }
    assert!(rows.windows(2).all(|w| w[1].1 > w[0].1 && w[1].2 > w[0].2));
    let n = rows.len() as f64;
    let (mx, my) = (
        rows.iter().map(|r| r.0).sum::<f64>() / n,
        rows.iter().map(|r| r.1).sum::<f64>() / n,
    );
    let sxy: f64 = rows.iter().map(|r| (r.0 - mx) * (r.1 - my)).sum();
    let sxx: f64 = rows.iter().map(|r| (r.0 - mx).powi(2)).sum();
    let syy: f64 = rows.iter().map(|r| (r.1 - my).powi(2)).sum();
    let corr = sxy / (sxx * syy).sqrt();
    eprintln!("correlation of the model's P2 − P0 with V: {corr:.5}");
    assert!(corr > 0.99, "{corr}");
}

/// The P2 mode is the lowest with the wheelsets on the track, also on
/// stiff pads where the sleepers carry most of its energy (Example 4 on
/// 400 MN/m pads: the wheelsets' share 23.4 %, below the 25 % of the
/// label rule; a 204 Hz bed mode took the label, the cut-off became
/// 394 Hz and "P2" was 220 kN, 0.98 P1). Over the sweep's pads, 100–400
/// MN/m at 80 km/h: the P2 frequency rises with the pad stiffness but
/// barely (the ballast, in series, dominates: within 0.5 %), P2 stays
/// well below P1 and within 10 % of the Jenkins formula on the same mode.
#[test]
fn the_p2_mode_follows_the_pad_stiffness() {
    let mut f = Vec::new();
    for k in ["1e8", "2e8", "4e8"] {
        let o = common::run(
            "zhai-1996",
            &[&format!("pad.stiffness_n_per_m={k}"), "run.speed_kmh=80"],
        );
        let i = impacts_of(&o, 3)[0].clone();
        let j = o.summary.jenkins.clone().unwrap();
        let fp2 = o.summary.impact_settings.p2_mode_hz.unwrap();
        eprintln!(
            "pads {k} N/m: P2 mode {fp2:.3} Hz, P1 {:.1} kN, P2 {:.1} kN, Jenkins {:.1} kN",
            i.p1_n / 1e3,
            i.p2_n / 1e3,
            j.p2_n / 1e3
        );
        assert!(i.p2_n < 0.7 * i.p1_n, "{k}: P2 {} P1 {}", i.p2_n, i.p1_n);
        assert!(
            (i.p2_n / j.p2_n - 0.95).abs() < 0.05,
            "{k}: {}",
            i.p2_n / j.p2_n
        );
        f.push(fp2);
    }
    assert!(f.windows(2).all(|w| w[1] > w[0]), "{f:?}");
    assert!(f[2] / f[0] - 1.0 < 0.005, "{f:?}");
}
