//! `position_m` marks a defect's start, or with `position_at = "centre"`
//! its middle: both forms give the same model, and the resolved scenario
//! writes the start.
mod common;

/// Example 2's 150 mm indentation starting at 39.5 m is the one centred at
/// 39.575 m: the same extent, the same run (bit for bit), and the centred
/// file resolves to `position_m = 39.5` without `position_at`.
#[test]
fn a_centred_indentation_is_the_started_one_shifted() {
    let start = common::load("newton-clark-1979", &["excitation.0.position_m=39.5"]);
    let centre = common::load(
        "newton-clark-1979",
        &[
            "excitation.0.position_m=39.575",
            "excitation.0.position_at=\"centre\"",
        ],
    );
    let ctx = start.excitation_context();
    let (a, b) = start.model.excitations[0].extent(&ctx);
    let (c, d) = centre.model.excitations[0].extent(&centre.excitation_context());
    assert!(
        (a - 39.5).abs() < 1e-12 && (b - 39.65).abs() < 1e-12,
        "{a} {b}"
    );
    assert!((c - a).abs() < 1e-12 && (d - b).abs() < 1e-12, "{c} {d}");
    let short = ["run.duration_s=0.03"];
    let run = |sc: &trackdyn::scenario::Scenario| {
        let text = sc.resolved().to_toml().unwrap();
        let sc = trackdyn::scenario::Scenario::from_toml_str(
            &text,
            &short.map(String::from),
            "resolved",
        )
        .unwrap();
        (
            text,
            sc.build()
                .unwrap()
                .run(&mut [])
                .unwrap()
                .summary
                .max_contact_force_n,
        )
    };
    let (ts, fs) = run(&start);
    let (tc, fc) = run(&centre);
    assert!(!tc.contains("position_at"), "{tc}");
    assert_eq!(ts, tc);
    assert_eq!(fs, fc);
}

/// A geometric dipped joint centred on c: its ramps (0.5 m in, 0.5 m out
/// for equal angles) put the joint at c itself; with α_in = 3/4 of the
/// total angle the ramp out is 1.5 m and the joint moves 0.5 m back.
#[test]
fn a_centred_geometric_joint() {
    let base = [
        "excitation.0.model=\"geometry\"",
        "excitation.0.position_at=\"centre\"",
        "excitation.0.position_m=27.0",
    ];
    let sc = common::load("zhai-1996", &base);
    let ctx = sc.excitation_context();
    let (a, b) = sc.model.excitations[0].extent(&ctx);
    assert!(
        ((a + b) / 2.0 - 27.0).abs() < 1e-12 && (a - 26.5).abs() < 1e-12,
        "{a} {b}"
    );
    let mut set = base.to_vec();
    set.push("excitation.0.angle_in_rad=0.015");
    let sc = common::load("zhai-1996", &set);
    let (a, b) = sc.model.excitations[0].extent(&sc.excitation_context());
    assert!(((a + b) / 2.0 - 27.0).abs() < 1e-12, "{a} {b}");
    assert!(
        (a - 26.0).abs() < 1e-12 && (b - 28.0).abs() < 1e-12,
        "{a} {b}"
    );
}
