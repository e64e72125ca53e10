//! The frequency-domain prediction against the time domain: a single
//! wavelength on a densely supported track (where the moving-irregularity
//! model is exact but for the contact nonlinearity), the steady-state
//! contact-force amplitude against `|T(V/λ)|` × the amplitude.
mod common;

use std::f64::consts::PI;

use trackdyn::analysis::prediction::transfer;
use trackdyn::scenario::Scenario;

/// Example 1's wheel on a track of the same support per metre with
/// sleepers every `d` m (pads, sleepers and support scaled by d / 0.79),
/// on a moving window, over a sine profile of wavelength `lambda` and
/// amplitude `a` (a file written into `dir`).
fn dense_track(d: f64, lambda: f64, a: f64, dir: &std::path::Path) -> Scenario {
    std::fs::create_dir_all(dir).unwrap();
    let file = dir.join("sine.csv");
    let mut text = String::from("x_m,z_m\n");
    let dx = lambda / 40.0;
    for i in 0..=((140.0 / dx) as usize) {
        let x = -20.0 + i as f64 * dx;
        text.push_str(&format!("{x},{}\n", a * (2.0 * PI * x / lambda).sin()));
    }
    std::fs::write(&file, text).unwrap();
    let s = d / 0.79;
    let base = std::fs::read_to_string(common::analysis("dong-1994")).unwrap();
    let scenario = format!(
        "{base}\n[[excitation]]\nkind = \"profile\"\nfile = {:?}\n",
        file.display().to_string()
    );
    let set: Vec<String> = [
        format!("track.sleeper_spacing_m={d}"),
        "track.window=true".into(),
        "track.end_margin_m=8".into(),
        format!("pad.stiffness_n_per_m={}", 200e6 * s),
        format!("pad.damping_n_s_per_m={}", 21.8e3 * s),
        format!("sleeper.mass_kg={}", 50.0 * s),
        format!("ballast_support.stiffness_n_per_m={}", 31.6e6 * s),
        format!("ballast_support.damping_n_s_per_m={}", 21.8e3 * s),
        "run.duration_s=0.6".into(),
        "output.record_every=1".into(),
        // The wheel starts well inside the profile (which begins at −20 m).
        "run.start_position_m=5".into(),
    ]
    .into();
    Scenario::from_toml_str(
        &scenario.replace("sleepers = 100\n", ""),
        &set,
        "dense track",
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Least-squares amplitude of a sinusoid of frequency `f` (plus a mean).
fn amplitude(t: &[f64], y: &[f64], f: f64) -> f64 {
    let w = 2.0 * PI * f;
    let n = t.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        let (s, c) = (w * ti).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += (yi - mean) * s;
        yc += (yi - mean) * c;
    }
    let det = ss * cc - sc * sc;
    let (bs, bc) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
    (bs * bs + bc * bc).sqrt()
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
        let measured = amplitude(&t[k0..], &p[k0..], f);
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
