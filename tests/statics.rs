//! Static equilibrium against independent references.
mod common;

use trackdyn::scenario::Scenario;
use trackdyn::solver::statics::{static_equilibrium, track_static_stiffness};

#[test]
fn contact_forces_carry_the_vehicle_weight_and_the_state_is_in_equilibrium() {
    let model = common::load("newton-clark-1979", &["run.speed_kmh=0", "excitation=[]"])
        .build()
        .unwrap();
    let sys = &model.system;
    let state = static_equilibrium(sys).unwrap();
    let weight: f64 = sys.vehicle.load.iter().sum();
    let carried: f64 = state.contact.iter().sum();
    assert!(
        common::rel(carried, weight) < 1e-12,
        "{carried} vs {weight}"
    );
    // Every equation of motion is satisfied: accelerations vanish (forces
    // balance to round-off relative to the wheel load).
    let nv = sys.vehicle.n_dofs();
    let mt = sys.track.mass_diagonal();
    for (i, a) in state.a.iter().enumerate() {
        let m = if i < nv {
            sys.vehicle.mass[i]
        } else {
            mt[i - nv]
        };
        assert!(
            (a * m).abs() < 1e-7 * state.contact[0],
            "DOF {i}: residual force {}",
            a * m
        );
    }
}

fn beam(sleepers: usize, spacing: f64, modes: usize, shear: f64, pad: f64) -> Scenario {
    trackdyn::jobs::validate::cases::beam(sleepers, spacing, modes, shear, pad).unwrap()
}

#[test]
fn densely_supported_rail_deflects_as_a_winkler_beam() {
    // Euler rail (shear made stiff) on supports every 0.15 m of 15 MN/m:
    // foundation modulus k = 1e8 N/m², β = (k / 4EI)^{1/4}, w0 = Pβ/(2k).
    let (d, kp) = (0.15, 15e6);
    let sc = beam(400, d, 1600, 8.1e14, kp);
    let sys = sc.build().unwrap().system;
    let ei = 2.07e11 * 2.35e-5;
    let k = kp / d;
    let beta = (k / (4.0 * ei)).powf(0.25);
    let winkler = 2.0 * k / beta; // P / w0
    let mid = 200.0 * d; // mid-span between sleepers 200 and 201
    let k_mid = track_static_stiffness(&sys, mid, 1e5).unwrap();
    let k_above = track_static_stiffness(&sys, mid + d / 2.0, 1e5).unwrap();
    eprintln!("Winkler {winkler:.4e}, mid-span {k_mid:.4e}, above sleeper {k_above:.4e} N/m");
    assert!(common::rel(k_mid, winkler) < 0.02);
    assert!(common::rel(k_above, winkler) < 0.02);
    // Discreteness: softer between sleepers than above one.
    assert!(k_mid < k_above);
}

#[test]
fn modal_rail_alone_reproduces_the_simply_supported_timoshenko_beam() {
    // Two sleepers with negligible pads: the rail spans L = 2 m on its end
    // supports. Centre load: w = P L³/(48 EI) + P L/(4 κGA).
    let sc = beam(2, 1.0, 4000, 8.1e10, 1e-6);
    let sys = sc.build().unwrap().system;
    let (l, ei, kga): (f64, f64, f64) = (2.0, 2.07e11 * 2.35e-5, 0.34 * 8.1e10 * 7.17e-3);
    let w_exact = l.powi(3) / (48.0 * ei) + l / (4.0 * kga);
    let w = 1.0 / track_static_stiffness(&sys, 1.0, 1.0).unwrap();
    eprintln!("Timoshenko beam: modal {w:.6e} m/N, closed form {w_exact:.6e} m/N");
    assert!(common::rel(w, w_exact) < 1e-4);
    // The shear term matters here (about 7 %): Euler alone would fail.
    assert!(common::rel(w, l.powi(3) / (48.0 * ei)) > 0.05);
}
