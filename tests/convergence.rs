//! Convergence of the Example 2 impact peak in Δt, rail modes and track length.
mod common;

fn peak(set: &[&str]) -> f64 {
    let mut all = vec!["run.duration_s=0.07"];
    all.extend_from_slice(set);
    let out = common::run("newton-clark-1979", &all);
    out.summary.max_contact_force_n[3]
}

#[test]
fn impact_peak_is_converged_in_time_step_modes_and_length() {
    let base = peak(&[]);
    let half_dt = peak(&["run.dt_s=5e-6"]);
    let modes = common::load("newton-clark-1979", &[]).rail_modes();
    let double_modes = peak(&[&format!("track.rail_modes={}", 2 * modes)]);
    let double_length = peak(&["track.sleepers=200"]);
    eprintln!(
        "Example 2 peak: base {base:.1} N; dt/2 {:+.3} %; 2 x modes ({}) {:+.3} %; 2 x length {:+.3} %",
        100.0 * (half_dt / base - 1.0),
        2 * modes,
        100.0 * (double_modes / base - 1.0),
        100.0 * (double_length / base - 1.0)
    );
    assert!(common::rel(half_dt, base) < 0.01);
    assert!(common::rel(double_modes, base) < 0.02);
    assert!(common::rel(double_length, base) < 0.02);
}

#[test]
fn the_papers_120_modes_are_not_converged() {
    // With N_c well below 2 N_s the sleepers act almost as a continuous
    // support; the impact peak is far off the converged value.
    let base = peak(&[]);
    let paper = peak(&["track.rail_modes=120"]);
    eprintln!(
        "Example 2 peak with 120 modes: {:+.1} % vs default",
        100.0 * (paper / base - 1.0)
    );
    assert!(common::rel(paper, base) > 0.2);
}
