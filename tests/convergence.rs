//! Convergence and the accuracy criteria of the defaults (user guide,
//! "Convergence and the defaults"): against a fully refined run
//! (Δt = 2.5e-6 s, 8 rail modes per sleeper bay), the default Δt = 2e-5 s and
//! 3 modes per bay keep the Example 2 impact peak within 0.5 %, its
//! contact-loss time within 1 %, the Example 3 first positive peak within
//! 0.5 %, and the rough-track rms force within 0.5 %.
mod common;

use trackdyn::analysis::impact::first_positive_peak;
use trackdyn::jobs::validate::cases::rms_after;

const REFINED: [&str; 2] = ["run.dt_s=2.5e-6", "track.modes_per_bay=8"];

fn example2(set: &[&str]) -> (f64, f64) {
    let mut all = vec!["run.duration_s=0.07", "output.record_every=1000"];
    all.extend_from_slice(set);
    let s = common::run("newton-clark-1979", &all).summary;
    (s.max_contact_force_n[3], s.contact_loss_duration_s[3])
}

fn example3(set: &[&str]) -> f64 {
    let mut all = vec!["run.duration_s=0.1", "output.record_every=1"];
    all.extend_from_slice(set);
    let out = common::run("fermer-nielsen-1995", &all);
    let t = out.history.column("time_s").unwrap();
    let p = out.history.column("contact_force_n_w4").unwrap();
    let p0 = out.summary.static_wheel_load_n[3];
    first_positive_peak(&t, &p, p0, 0.05).unwrap().1 / p0
}

fn rough_rms(set: &[&str]) -> f64 {
    let mut all = vec!["run.distance_m=30", "output.record_every=1"];
    all.extend_from_slice(set);
    let out = common::run("rough-track-fra4", &all);
    let t = out.history.column("time_s").unwrap();
    let p = out.history.column("contact_force_n_w4").unwrap();
    rms_after(&t, &p, 0.3)
}

#[test]
fn the_defaults_meet_the_accuracy_criteria() {
    let (peak, loss) = example2(&[]);
    let (peak_r, loss_r) = example2(&REFINED);
    let first = example3(&[]);
    let first_r = example3(&REFINED);
    let rms = rough_rms(&[]);
    let rms_r = rough_rms(&["run.dt_s=5e-6", "track.modes_per_bay=6"]);
    eprintln!(
        "defaults vs refined: Example 2 peak {:.2} vs {:.2} kN ({:+.3} %), contact loss {:.3} vs {:.3} ms ({:+.2} %); Example 3 first peak {first:.4} vs {first_r:.4} ({:+.3} %); rough-track rms {rms:.1} vs {rms_r:.1} N ({:+.3} %)",
        peak / 1e3,
        peak_r / 1e3,
        100.0 * (peak / peak_r - 1.0),
        loss * 1e3,
        loss_r * 1e3,
        100.0 * (loss / loss_r - 1.0),
        100.0 * (first / first_r - 1.0),
        100.0 * (rms / rms_r - 1.0)
    );
    assert!(common::rel(peak, peak_r) < 0.005);
    assert!(common::rel(loss, loss_r) < 0.01);
    assert!(common::rel(first, first_r) < 0.005);
    assert!(common::rel(rms, rms_r) < 0.005);
}

#[test]
fn impact_peak_is_converged_in_time_step_modes_and_length() {
    let (base, _) = example2(&[]);
    let (half_dt, _) = example2(&["run.dt_s=1e-5"]);
    let modes = common::load("newton-clark-1979", &[]).rail_modes();
    let (double_modes, _) = example2(&[&format!("track.rail_modes={}", 2 * modes)]);
    let (double_length, _) = example2(&["track.sleepers=200"]);
    eprintln!(
        "Example 2 peak: base {base:.1} N; dt/2 {:+.3} %; 2 x modes ({}) {:+.3} %; 2 x length {:+.3} %",
        100.0 * (half_dt / base - 1.0),
        2 * modes,
        100.0 * (double_modes / base - 1.0),
        100.0 * (double_length / base - 1.0)
    );
    assert!(common::rel(half_dt, base) < 0.005);
    assert!(common::rel(double_modes, base) < 0.005);
    assert!(common::rel(double_length, base) < 0.005);
}

#[test]
fn the_papers_120_modes_are_not_converged() {
    // With N_c well below 2 N_s the sleepers act almost as a continuous
    // support; the impact peak is far off the converged value.
    let (base, _) = example2(&[]);
    let (paper, _) = example2(&["track.rail_modes=120"]);
    eprintln!(
        "Example 2 peak with 120 modes: {:+.1} % vs default",
        100.0 * (paper / base - 1.0)
    );
    assert!(common::rel(paper, base) > 0.2);
}
