//! Conservation: with every damper zero and the wagon at rest on a perfect
//! rail, an initial wheel velocity sets the system vibrating; kinetic +
//! strain + Hertz energy − work of gravity stays constant.
mod common;

use trackdyn::jobs::validate::cases::energy_drift as energy_drift_of;

/// The largest energy change over the injected kinetic energy.
fn energy_drift(wheel_velocity: f64, dt: f64, steps: usize) -> f64 {
    energy_drift_of(
        &common::analysis("newton-clark-1979"),
        wheel_velocity,
        dt,
        steps,
    )
    .unwrap()
    .0
}

#[test]
fn total_energy_is_conserved_without_damping() {
    // 0.02 m/s on the leading wheel (125 mJ), 20 ms: contact stays closed.
    let drift = energy_drift(0.02, 1e-5, 2000);
    eprintln!("relative energy drift {drift:.3e} of the injected kinetic energy");
    assert!(drift < 1e-6, "drift {drift:e}");
}

#[test]
fn energy_error_converges_with_the_time_step() {
    // The only non-conserving term is the trapezoidal work of the nonlinear
    // Hertz force: its error falls as Δt² (linear parts conserve exactly).
    let d1 = energy_drift(0.3, 2e-5, 1000);
    let d2 = energy_drift(0.3, 1e-5, 2000);
    eprintln!("large-amplitude drift: dt 2e-5 -> {d1:.3e}, dt 1e-5 -> {d2:.3e}");
    assert!(d2 < d1 / 3.0, "{d1:e} -> {d2:e}");
}
