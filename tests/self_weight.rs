//! `run.track_self_weight = false`: gravity on the vehicle only.
mod common;

/// Example 1 (one wheel, perfect track). Without the track's weight the
/// wheel still carries its 82 kN (the settled mean contact force), and the
/// monitored sleeper — 10 m from the wheel at t = 0 — starts almost
/// undeflected, while with the weight it starts at the track's self-weight
/// deflection. By superposition on the linear track, the rail under the
/// wheel sits lower by that deflection plus its pad's compression under the
/// rail's own weight (60 kg/m × 0.79 m × g = 465 N, a few % more).
#[test]
fn gravity_on_the_vehicle_only() {
    let with = common::run("dong-1994", &["run.duration_s=0.3"]);
    let without = common::run(
        "dong-1994",
        &["run.duration_s=0.3", "run.track_self_weight=false"],
    );
    let mean = |o: &trackdyn::simulation::RunOutput| {
        o.summary.readings.settled_mean_contact_force_n[0].unwrap()
    };
    assert!(
        common::rel(mean(&without), 82e3) < 1e-3,
        "{}",
        mean(&without)
    );
    assert!(common::rel(mean(&with), 82e3) < 1e-3);
    let s0 = |o: &trackdyn::simulation::RunOutput| {
        o.history.column("sleeper_displacement_m").unwrap()[0]
    };
    let (sw, sn) = (s0(&with), s0(&without));
    eprintln!("monitored sleeper at t = 0: {sw:.4e} m with the weight, {sn:.4e} m without");
    assert!(sw > 0.0 && sn.abs() < 0.05 * sw, "{sw} {sn}");
    let r0 = |o: &trackdyn::simulation::RunOutput| {
        o.history.column("rail_displacement_m_w1").unwrap()[0]
    };
    let shift = r0(&with) - r0(&without);
    eprintln!("rail under the wheel: {shift:.4e} m lower with the weight");
    assert!(shift > sw && shift < 1.1 * sw, "{shift} against {sw}");
}
