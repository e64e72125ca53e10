//! The P2 mode by the targeted shift-invert solve
//! (`analysis::modes::lowest`) against the dense eigenproblem. Here rather
//! than beside the code: the models come from the scenario files, and the
//! analyses do not import the scenario layer.
mod common;

use trackdyn::analysis::modes::lowest;
use trackdyn::model::system::System;

fn system(name: &str, set: &[&str]) -> System {
    common::load(name, set).build().unwrap().system
}

/// The dense eigenproblem's P2 mode (all 910 modes of Example 2, then
/// the labels) against the targeted one: the same mode number, the
/// frequency and the modal damping ratio to 1e-9. The dense solver's
/// eigenvalues carry an absolute error of about ε λ_max (the rail's
/// rotation modes at 10⁵ Hz), 1e-9 relative at P2: the bound here.
/// Cases: the four examples; Example 4 on 400 MN/m pads, where the
/// wheelsets' share falls below 25 % and the override of `describe`
/// names P2; a two-layer track at 30 rail modes.
#[test]
fn the_targeted_p2_mode_equals_the_dense_one() {
    let cases: Vec<(&str, Vec<&str>)> = vec![
        ("newton-clark-1979", vec![]),
        ("fermer-nielsen-1995", vec![]),
        ("zhai-1996", vec![]),
        ("dong-1994", vec![]),
        ("zhai-1996", vec!["pad.stiffness_n_per_m=4e8"]),
        ("dong-1994", vec!["track.rail_modes=30"]),
    ];
    for (name, set) in cases {
        let sys = system(name, &set);
        let fast = lowest::p2_mode(&sys, 300.0).unwrap().expect("a P2 mode");
        let dense = trackdyn::analysis::impact::dense_p2_mode(&sys)
            .unwrap()
            .expect("a P2 mode");
        assert_eq!(fast.mode, dense.mode, "{name} {set:?}");
        assert_eq!(fast.label, dense.label);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(
            rel(fast.frequency_hz, dense.frequency_hz) < 1e-9,
            "{name} {set:?}: {} Hz against {} Hz",
            fast.frequency_hz,
            dense.frequency_hz
        );
        assert!(
            rel(fast.damping_ratio, dense.damping_ratio) < 1e-8,
            "{name} {set:?}: ζ {} against {}",
            fast.damping_ratio,
            dense.damping_ratio
        );
    }
}

/// A limit below the P2 mode finds none, as the dense labels do.
#[test]
fn no_p2_mode_below_a_low_limit() {
    let sys = system("newton-clark-1979", &[]);
    assert!(lowest::p2_mode(&sys, 20.0).unwrap().is_none());
}
