//! `wagon.static_wheel_load_n`: the body mass set by the static wheel load
//! it must give (the paper's footnotes), the pitch inertia scaled with it.
mod common;

/// Example 2's tables give 85.347 kN per wheel; asking for the footnote's
/// (as `analyses/newton-clark-1979.toml` does)
/// 82 kN gives 82 kN in the model's own statics (`summary.json`), the
/// body mass `4 (P/(s g) − M_b/2 − M_w)` = 55 670.5 kg against 58 400 kg
/// tabulated, and the pitch inertia scaled by the same ratio (J/M as
/// tabulated).
#[test]
fn the_body_mass_follows_the_static_load() {
    let out = common::run(
        "newton-clark-1979",
        &[
            "wagon.static_wheel_load_n=82000",
            "run.duration_s=0.02",
            "excitation=[]",
        ],
    );
    for p in &out.summary.static_wheel_load_n {
        assert!(common::rel(*p, 82e3) < 1e-9, "{p}");
    }
    let sc = common::load("newton-clark-1979", &["wagon.static_wheel_load_n=82000"]);
    let w = match &sc.model.wagon {
        Some(w) => w.clone(),
        None => panic!("a wagon"),
    };
    let m = w.body_mass_for(9.81).unwrap();
    let expected = 4.0 * (82e3 / (0.5 * 9.81) - 3600.0 / 2.0 - 1000.0);
    assert!(
        (m - expected).abs() < 1e-6 && (m - 55_670.5).abs() < 0.1,
        "{m}"
    );
    let p = w.params(9.81).unwrap();
    assert!(common::rel(p.body_pitch_inertia / p.body_mass, 617_282.0 / 58_400.0) < 1e-12);
}

/// A load the bogie and wheelset already exceed is refused, naming the
/// field, the value and the rule.
#[test]
fn an_impossible_static_load_is_refused() {
    let sc = common::load("newton-clark-1979", &["wagon.static_wheel_load_n=10000"]);
    let e = sc.build().unwrap_err().to_string();
    assert!(
        e.contains("wagon.static_wheel_load_n")
            && e.contains("10000")
            && e.contains("half a bogie and a wheelset"),
        "{e}"
    );
}
