//! The frequency-domain prediction against the time domain: a single
//! wavelength on a densely supported track (where the moving-irregularity
//! model is exact but for the contact nonlinearity), the steady-state
//! contact-force amplitude against `|T(V/λ)|` × the amplitude.
mod common;

use trackdyn::analysis::prediction::transfer;
use trackdyn::scenario::Scenario;
use trackdyn::signal::spectrum::sine_amplitude;

fn dense_track(d: f64, lambda: f64, a: f64, dir: &std::path::Path) -> Scenario {
    trackdyn::jobs::validate::cases::dense_sine_track(
        &common::analysis("dong-1994"),
        d,
        lambda,
        a,
        &dir.join("sine.csv"),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn one_wavelength_on_a_dense_track_gives_the_predicted_amplitude() {
    let dir = std::env::temp_dir().join(format!("trackdyn-pred-{}", std::process::id()));
    let a = 2e-5;
    for lambda in [0.6, 0.25] {
        let sc = dense_track(0.1, lambda, a, &dir);
        let sim = sc.build().unwrap();
        let v = sc.speed_m_per_s();
        let f = v / lambda;
        let out = sim.run(&mut []).unwrap();
        let t = out.history.column("time_s").unwrap();
        let p = out.history.column("contact_force_n_w1").unwrap();
        // The last 0.3 s: many periods after the start-up transient.
        let k0 = t.iter().position(|&x| x > 0.3).unwrap();
        let measured = sine_amplitude(&t[k0..], &p[k0..], f);
        let tr = transfer(&sim.system, v, &[f], 8).unwrap();
        let predicted = tr.contact_force[0][0].sqrt() * a;
        eprintln!(
            "λ = {lambda} m ({f:.1} Hz): contact force amplitude {measured:.2} N in time, {predicted:.2} N predicted ({:+.2} %)",
            100.0 * (measured / predicted - 1.0)
        );
        assert!(common::rel(measured, predicted) < 0.02);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
