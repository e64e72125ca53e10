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

/// The impacts of `signal` sampled at `fs` for 5000 samples, one event at
/// `t0`, settings from a P2 mode at `f2`.
fn synthetic_impacts(
    signal: &dyn Fn(f64) -> f64,
    t0: f64,
    fs: f64,
    f2: f64,
) -> Vec<trackdyn::analysis::impact::Impact> {
    let t: Vec<f64> = (0..5000).map(|i| i as f64 / fs).collect();
    let f: Vec<f64> = t.iter().map(|&t| signal(t)).collect();
    let settings = ImpactOptions::default().resolve(Some(f2));
    let spans = [Span {
        from_s: t0,
        to_s: t0,
        cause: "synthetic".into(),
    }];
    impacts(&t, &f, &spans, &settings)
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
    let found = synthetic_impacts(&signal, t0, fs, f2);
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
        "f2 {f2} Hz, zeta {zeta}: P1 {:.1} kN at {:.3} ms (exact {:.1} kN at {:.3} ms); P1 pulse end {:.3} ms; P2 {:.1} kN at {:.3} ms (exact {:.1} kN at {:.3} ms)",
        i.p1_n / 1e3,
        i.p1_after_s * 1e3,
        p1 / 1e3,
        p1_t * 1e3,
        i.p1_end_after_s * 1e3,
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
/// label rule; a 204 Hz bed mode took the label and "P2" was 220 kN, 0.98
/// P1). Over 20–400 MN/m pads on Example 4: the P2 frequency rises with
/// the pad stiffness but barely (the ballast, in series, dominates:
/// within 2 %); P2 rises with the pad (track) stiffness as the Jenkins
/// formula's does, and stays well below P1. Before P2 was read after the
/// P1 pulse it did not (114.22 / 114.43 / 114.48 / 114.45 / 114.35 kN at
/// 20 / 30 / 44 / 60 / 100 MN/m: the low-passed P1 pulse, not the P2
/// response). The ratios are printed for the record.
#[test]
fn p2_follows_the_pad_stiffness() {
    let mut rows = Vec::new();
    for k in ["2e7", "4.4e7", "1e8", "4e8"] {
        let o = common::run("zhai-1996", &[&format!("pad.stiffness_n_per_m={k}")]);
        let i = impacts_of(&o, 3)[0].clone();
        let j = o.summary.jenkins.clone().unwrap();
        let fp2 = o.summary.impact_settings.p2_mode_hz.unwrap();
        eprintln!(
            "pads {k} N/m: P2 mode {fp2:.3} Hz, Kt {:.2} MN/m, P1 {:.1} kN, P2 {:.2} kN at +{:.2} ms, Jenkins {:.2} kN, ratio {:.3}",
            j.track_stiffness_n_per_m / 1e6,
            i.p1_n / 1e3,
            i.p2_n / 1e3,
            i.p2_after_s * 1e3,
            j.p2_n / 1e3,
            i.p2_n / j.p2_n
        );
        assert!(i.p2_n < 0.8 * i.p1_n, "{k}: P2 {} P1 {}", i.p2_n, i.p1_n);
        rows.push((fp2, i.p2_n, j.p2_n, j.track_stiffness_n_per_m));
    }
    let rising = |f: fn(&(f64, f64, f64, f64)) -> f64| rows.windows(2).all(|w| f(&w[1]) > f(&w[0]));
    assert!(
        rising(|r| r.0) && rows[3].0 / rows[0].0 - 1.0 < 0.02,
        "{rows:?}"
    );
    assert!(rising(|r| r.1), "model P2 not rising: {rows:?}");
    assert!(rising(|r| r.2) && rising(|r| r.3), "Jenkins: {rows:?}");
    // The dynamic part rises by a sizeable amount, not within noise.
    let p0 = 100e3;
    assert!((rows[3].1 - p0) / (rows[0].1 - p0) > 2.0, "{rows:?}");
}

/// The P2 time on Example 4 (Table 2 impulse, a broad P1 pulse, every
/// step recorded) against the P2 mode's closed form: a pulse short against
/// the P2 period excites the mode as an impulse at the pulse's centroid
/// `t_c = ∫(F − P0) t dt / ∫(F − P0) dt` (over the P1 pulse, up to
/// `p1_end_after_s`), so the P2 peak comes `τ* = atan(ω_d/σ)/ω_d` after
/// it (27.4 Hz, ζ 0.111: 8.53 ms). Within 25 %. Measured from the impact
/// instant itself (the pulse's start) the time is longer by `t_c`.
#[test]
fn the_p2_time_is_the_p2_modes_peak_after_the_p1_pulse() {
    let o = common::run(
        "zhai-1996",
        &["output.record_every=1", "run.distance_m=1.5"],
    );
    let i = impacts_of(&o, 3)[0].clone();
    let j = o.summary.jenkins.clone().unwrap();
    let tau = trackdyn::analysis::impact::p2_peak_time_s(j.p2_mode_hz, j.p2_mode_damping_ratio);
    let t = o.history.column("time_s").unwrap();
    let f = o.history.column("contact_force_n_w4").unwrap();
    let p0 = j.static_wheel_load_n;
    let (mut m0, mut m1) = (0.0, 0.0);
    for (tk, fk) in t.iter().zip(&f) {
        let after = tk - i.impact_s;
        if (0.0..=i.p1_end_after_s).contains(&after) {
            m0 += fk - p0;
            m1 += (fk - p0) * after;
        }
    }
    let tc = m1 / m0;
    let after_pulse = i.p2_after_s - tc;
    eprintln!(
        "P1 pulse ends +{:.2} ms, centroid +{:.2} ms; P2 {:.2} kN at +{:.2} ms from the impact, +{:.2} ms from the centroid; closed form {:.2} ms ({:+.1} %)",
        i.p1_end_after_s * 1e3,
        tc * 1e3,
        i.p2_n / 1e3,
        i.p2_after_s * 1e3,
        after_pulse * 1e3,
        tau * 1e3,
        (after_pulse / tau - 1.0) * 100.0
    );
    assert!(i.p1_end_after_s > i.p1_after_s && i.p2_after_s > i.p1_end_after_s);
    assert!(
        common::rel(after_pulse, tau) < 0.25,
        "{after_pulse} vs {tau}"
    );
    // The P2 read at every step (the impact recorder) equals the one from
    // this every-step history.
    let spans = [Span {
        from_s: i.meets_defect_s,
        to_s: i.meets_defect_s,
        cause: i.cause.clone(),
    }];
    let again = impacts(&t, &f, &spans, &o.summary.impact_settings);
    assert!(
        common::rel(again[0].p2_n, i.p2_n) < 1e-9,
        "{again:?} vs {i:?}"
    );
}

/// A broad P1 pulse (a half-sine of 4 ms, 40 kN, as Table 2's impulse
/// gives on Example 4) followed by the P2 response of a 30 Hz, ζ 0.1 mode
/// to its impulse: P2 is that response's peak (closed form), not the
/// low-passed pulse. Filtering the whole window (the earlier rule) put
/// the peak on the pulse's flank.
#[test]
fn p2_after_a_broad_pulse() {
    let (p0, t0, fs) = (100e3, 0.05, 50e3);
    let (width, a1) = (4e-3, 40e3);
    let (f2, zeta, a2) = (30.0, 0.1, 8e3);
    let tc = width / 2.0; // the half-sine's centroid
    let signal = |t: f64| {
        let tau = t - t0;
        let pulse = if (0.0..width).contains(&tau) {
            a1 * (PI * tau / width).sin()
        } else {
            0.0
        };
        p0 + pulse + damped(a2, f2, zeta, tau - tc)
    };
    let i = synthetic_impacts(&signal, t0, fs, f2)[0].clone();
    let tau = trackdyn::analysis::impact::p2_peak_time_s(f2, zeta);
    let p2 = p0 + damped(a2, f2, zeta, tau);
    eprintln!(
        "broad pulse: P1 {:.1} kN at {:.2} ms, pulse end {:.2} ms, P2 {:.2} kN at {:.2} ms (exact {:.2} kN at {:.2} ms)",
        i.p1_n / 1e3,
        i.p1_after_s * 1e3,
        i.p1_end_after_s * 1e3,
        i.p2_n / 1e3,
        i.p2_after_s * 1e3,
        p2 / 1e3,
        (tau + tc) * 1e3
    );
    assert!(common::rel(i.p1_n, p0 + a1 + damped(a2, f2, zeta, i.p1_after_s - tc)) < 0.01);
    assert!(
        common::rel(i.p2_n - p0, p2 - p0) < 0.05,
        "{} vs {}",
        i.p2_n,
        p2
    );
    assert!(
        common::rel(i.p2_after_s, tau + tc) < 0.05,
        "{}",
        i.p2_after_s
    );
}
