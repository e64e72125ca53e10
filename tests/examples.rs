//! The paper's four validation examples (Sun & Dhanasekar 2002, Section 4).
mod common;

use trackdyn::analysis::impact::first_positive_peak;
use trackdyn::analysis::spectrum::dominant_frequency;

#[test]
fn example1_dong_sleeper_passing_period_and_mean_force() {
    let out = common::run("dong-1994", &[]);
    let h = &out.history;
    let t = h.column("time_s").unwrap();
    let p = h.column("contact_force_n_w1").unwrap();
    let fs = 1.0 / (t[1] - t[0]);
    // Skip the first 0.15 s: the quasi-static start settles into the dynamic
    // sleeper-passing response slowly, because the passing frequency (52 Hz)
    // lies near the wheel-on-track resonance.
    let k0 = t.iter().position(|&x| x >= 0.15).unwrap();
    let f = dominant_frequency(&p[k0..], fs, 10.0).unwrap();
    let period = 1.0 / f;
    let expected = 0.79 / (148.0 / 3.6);
    eprintln!(
        "Example 1: period {period:.5} s (sleeper spacing / speed {expected:.5} s; paper 0.0192 s)"
    );
    assert!(common::rel(period, expected) < 0.01);
    // Mean contact force over whole periods equals the static load.
    let n_per = ((expected * fs).round()) as usize;
    let whole = ((p.len() - k0) / n_per) * n_per;
    let mean = p[k0..k0 + whole].iter().sum::<f64>() / whole as f64;
    eprintln!("Example 1: mean contact force {mean:.1} N (static 82000 N)");
    assert!(common::rel(mean, 82e3) < 0.005);
    // Wheel minus rail displacement is the Hertz compression (P/C_H)^{2/3}:
    // 0.0876 mm at 82 kN (the paper: "about 0.1 mm").
    let w = h.column("wheel_displacement_m_w1").unwrap();
    let r = h.column("rail_displacement_m_w1").unwrap();
    let diff = (k0..k0 + whole).map(|i| w[i] - r[i]).sum::<f64>() / whole as f64;
    let hertz = (82e3f64 / 1e11).powf(2.0 / 3.0);
    eprintln!(
        "Example 1: wheel - rail {:.4} mm (Hertz {:.4} mm)",
        diff * 1e3,
        hertz * 1e3
    );
    assert!(common::rel(diff, hertz) < 0.01);
    // summary.json's statistics against a direct computation: the sample
    // standard deviation, and the 99th percentile as numpy.percentile takes
    // it (linear between the order statistics at (n − 1) 0.99).
    let n = p.len() as f64;
    let m = p.iter().sum::<f64>() / n;
    let sd = (p.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(common::rel(out.summary.contact_force_std_n[0], sd) < 1e-9);
    let p99 = out.summary.contact_force_p99_n[0];
    let mut sorted = p.clone();
    sorted.sort_by(f64::total_cmp);
    let h = (n - 1.0) * 0.99;
    let lo = sorted[h.floor() as usize];
    let numpy = lo + (h - h.floor()) * (sorted[h.floor() as usize + 1] - lo);
    assert!(common::rel(p99, numpy) < 1e-12, "{p99} against {numpy}");
    let below = p.iter().filter(|&&x| x <= p99).count() as f64 / n;
    assert!((0.985..=0.995).contains(&below), "{below}");
    // The force does fluctuate with the sleeper passing (not a flat line).
    let (lo, hi) = p[k0..]
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!((hi - lo) / 82e3 > 0.02);
}

#[test]
fn example2_newton_clark_wheel_leaves_the_rail_then_impacts() {
    let out = common::run("newton-clark-1979", &["run.duration_s=0.1"]);
    let s = &out.summary;
    let lead = 3;
    eprintln!(
        "Example 2: leading wheel peak {:.1} kN = {:.2} x static, contact lost {:.2} ms from t = {:?} s",
        s.max_contact_force_n[lead] / 1e3,
        s.peak_factor[lead],
        s.contact_loss_duration_s[lead] * 1e3,
        s.first_contact_loss_s[lead]
    );
    assert!(
        s.contact_loss_duration_s[lead] > 0.5e-3,
        "the wheel must leave the rail for a finite time"
    );
    assert!(s.peak_factor[lead] > 2.0, "impact well above static");
    assert!(s.first_contact_loss_s[lead].unwrap() < s.time_of_max_contact_force_s[lead]);
    // While the wheel is in the air the rail springs back up.
    let h = &out.history;
    let p = h.column("contact_force_n_w4").unwrap();
    let r = h.column("rail_displacement_m_w4").unwrap();
    let k_loss = p.iter().position(|&x| x == 0.0).unwrap();
    let r_min_air = (k_loss..p.len())
        .take_while(|&k| p[k] == 0.0)
        .map(|k| r[k])
        .fold(f64::MAX, f64::min);
    assert!(
        r_min_air < r[k_loss - 1] - 0.5e-3,
        "rail rises by more than 0.5 mm"
    );
    // Secondary suspension almost unchanged (paper): within 2 % of static.
    let sec = h.column("secondary_2_force_n").unwrap();
    let (lo, hi) = sec
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(
        (hi - lo) / sec[0] < 0.02,
        "secondary force range {lo}..{hi}"
    );
}

#[test]
fn example3_fermer_nielsen_first_peak_about_one_and_a_half() {
    let out = common::run("fermer-nielsen-1995", &["run.duration_s=0.1"]);
    let h = &out.history;
    let t = h.column("time_s").unwrap();
    let p = h.column("contact_force_n_w4").unwrap();
    let p0 = out.summary.static_wheel_load_n[3];
    let (tp, peak) = first_positive_peak(&t, &p, p0, 0.05).unwrap();
    let w = h.column("wheel_displacement_m_w4").unwrap();
    let w_mean = w[..t.iter().position(|&x| x > 0.045).unwrap()]
        .iter()
        .sum::<f64>()
        / t.iter().position(|&x| x > 0.045).unwrap() as f64;
    let w_max = w.iter().cloned().fold(f64::MIN, f64::max);
    eprintln!(
        "Example 3: first positive peak {:.3} x static at t = {tp:.4} s (paper about 1.5); wheel displacement +{:.1} % (paper about 11 %)",
        peak / p0,
        100.0 * (w_max / w_mean - 1.0)
    );
    assert!((1.3..=1.7).contains(&(peak / p0)));
    assert_eq!(out.summary.contact_loss_duration_s[3], 0.0);
}

#[test]
fn example4_zhai_dipped_joint_no_separation() {
    let out = common::run("zhai-1996", &["run.duration_s=0.1"]);
    let s = &out.summary;
    let k = s.peak_factor.iter().cloned().fold(f64::MIN, f64::max);
    eprintln!(
        "Example 4: peak / static = {k:.3} (paper: about 2), min contact force {:.1} kN",
        s.min_contact_force_n
            .iter()
            .cloned()
            .fold(f64::MAX, f64::min)
            / 1e3
    );
    for j in 0..4 {
        assert_eq!(
            s.contact_loss_duration_s[j],
            0.0,
            "wheel {} separated",
            j + 1
        );
        assert!(s.min_contact_force_n[j] > 0.0);
    }
    assert!(k > 1.2, "the impulse must produce a clear impact");
}
