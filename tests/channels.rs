//! The recorded channels against the equations they come from: the sleeper
//! in static equilibrium between its rail seat and its support, and the
//! accelerations consistent with the displacements through the Newmark
//! relations (average acceleration: `x₊ − 2x + x₋ = Δt²(a₊ + 2a + a₋)/4`).
mod common;

#[test]
fn sleeper_forces_balance_its_weight_in_the_static_state() {
    for name in ["dong-1994", "newton-clark-1979"] {
        // At rest: the moving quasi-static state has velocities, and with
        // them damping forces; standing still it is pure statics.
        let out = common::run(
            name,
            &[
                "run.speed_kmh=0",
                "run.duration_s=0.002",
                "output.record_every=1",
            ],
        );
        let pad = out.history.column("pad_force_n").unwrap();
        let support = out.history.column("sleeper_support_force_n").unwrap();
        let sc = common::load(name, &[]);
        let ms = sc.model.support.sleeper.mass_kg;
        let g = sc.run.gravity_m_per_s2;
        // Row 0 is the static equilibrium: support = pad + sleeper weight.
        let residual = support[0] - pad[0] - ms * g;
        eprintln!(
            "{name}: pad {:.1} N, support {:.1} N, sleeper weight {:.1} N, residual {residual:.2e} N",
            pad[0],
            support[0],
            ms * g
        );
        assert!(residual.abs() < 1e-6 * support[0].abs(), "{residual}");
        assert!(
            pad[0] > 0.0,
            "the rail seat is compressed by the wagon and the rail"
        );
    }
}

#[test]
fn accelerations_are_consistent_with_the_displacements() {
    let out = common::run(
        "newton-clark-1979",
        &[
            "run.duration_s=0.08",
            "output.record_every=1",
            "output.monitor_sleeper=51",
        ],
    );
    let dt = out.history.sample_interval_s;
    for (xn, an) in [
        ("wheel_displacement_m_w4", "wheel_acceleration_m_per_s2_w4"),
        (
            "rail_above_sleeper_displacement_m",
            "rail_above_sleeper_acceleration_m_per_s2",
        ),
        ("sleeper_displacement_m", "sleeper_acceleration_m_per_s2"),
        ("ballast_displacement_m", "ballast_acceleration_m_per_s2"),
    ] {
        let x = out.history.column(xn).unwrap();
        let a = out.history.column(an).unwrap();
        let amax = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = (1..x.len() - 1)
            .map(|n| {
                let lhs = (x[n + 1] - 2.0 * x[n] + x[n - 1]) / (dt * dt);
                let rhs = (a[n + 1] + 2.0 * a[n] + a[n - 1]) / 4.0;
                (lhs - rhs).abs()
            })
            .fold(0.0f64, f64::max);
        eprintln!("{an}: max |a| {amax:.3e}, largest Newmark residual {worst:.3e}");
        assert!(amax > 0.0);
        assert!(worst < 1e-6 * amax, "{worst} vs {amax}");
    }
}
