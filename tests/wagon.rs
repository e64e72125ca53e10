//! The wagon on a rigid track (wheels held): body and bogie frequencies
//! against closed-form two-degree-of-freedom results; static wheel loads by hand.
mod common;

use faer::{Mat, Side};

#[test]
fn rigid_track_frequencies_match_closed_form() {
    for name in ["newton-clark-1979", "fermer-nielsen-1995", "zhai-1996"] {
        let sc = common::load(name, &[]);
        let w = sc.model.wagon.clone().unwrap();
        let model = sc.build().unwrap();
        let veh = &model.system.vehicle;
        // Eigenvalues of the sprung DOFs with the wheels fixed, via faer:
        // M^{-1/2} K M^{-1/2} (M diagonal), symmetric eigensolver.
        let sprung = veh.sprung_dofs();
        let n = sprung.len();
        let a = Mat::from_fn(n, n, |i, j| {
            veh.stiffness[(sprung[i], sprung[j])]
                / (veh.mass[sprung[i]] * veh.mass[sprung[j]]).sqrt()
        });
        let evd = a.self_adjoint_eigen(Side::Lower).unwrap();
        let mut got: Vec<f64> = (0..n).map(|i| evd.S()[i]).collect();
        got.sort_by(f64::total_cmp);

        let expected = common::rigid_track_omega2(&w);
        for (g, e) in got.iter().zip(&expected) {
            assert!(
                common::rel(*g, *e) < 1e-9,
                "{name}: ω² {g} vs closed form {e}"
            );
        }
        let hz: Vec<f64> = expected
            .iter()
            .map(|l| l.sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        eprintln!("{name}: rigid-track frequencies (Hz) {hz:.3?}");
        // Body bounce of a loaded freight wagon is a few Hz.
        assert!(hz[0] > 0.5 && hz[0] < 5.0);
    }
}

#[test]
fn static_wheel_loads_by_hand() {
    // The examples give the footnotes' loads (82 / 106 / 100 kN): every
    // wheel of the model's own statics carries that load.
    for (name, p0) in [
        ("newton-clark-1979", 82e3),
        ("fermer-nielsen-1995", 106e3),
        ("zhai-1996", 100e3),
    ] {
        let model = common::load(name, &[]).build().unwrap();
        for p in model.system.vehicle.static_wheel_loads() {
            assert!(common::rel(p, p0) < 1e-12, "{name}: {p} vs {p0}");
        }
    }
    // The tabulated masses without the footnote: one rail carries half of
    // body, bogies and wheelsets, P = ½ (M_c/4 + M_b/2 + M_ws) g.
    for (name, mc, mb) in [
        ("newton-clark-1979", 58400.0, 3600.0),
        ("fermer-nielsen-1995", 80600.0, 3600.0),
        ("zhai-1996", 75300.0, 3823.0),
    ] {
        let mut sc = common::load(name, &[]);
        sc.model.wagon.as_mut().unwrap().static_wheel_load_n = None;
        let model = sc.build().unwrap();
        let hand = 0.5 * (mc / 4.0 + mb / 2.0 + 1000.0) * 9.81;
        for p in model.system.vehicle.static_wheel_loads() {
            assert!(common::rel(p, hand) < 1e-12, "{name}: {p} vs {hand}");
        }
    }
}
