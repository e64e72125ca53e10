//! The validation table of the user guide (docs/validation.md), read from `summary.json` as a run writes it
//! (the summary serialised to JSON, keys as cited in the table), at the
//! precision the table prints; and each value against its independent
//! reference where one exists.
mod common;

use serde_json::Value;

fn summary(name: &str) -> Value {
    serde_json::to_value(&common::run(name, &[]).summary).unwrap()
}

fn f(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = match p.parse::<usize>() {
            Ok(i) => &x[i],
            Err(_) => &x[*p],
        };
    }
    x.as_f64().unwrap_or_else(|| panic!("{path:?} is {x}"))
}

/// Within half a unit of the printed last digit.
fn printed(value: f64, shown: f64, unit: f64) {
    assert!(
        (value - shown).abs() <= 0.5 * unit,
        "{value} is not {shown} (±{})",
        0.5 * unit
    );
}

#[test]
fn example1_dong() {
    let s = summary("dong-1994");
    let period = f(&s, &["readings", "dominant_period_s", "0"]);
    printed(period, 0.01922, 1e-5);
    // The sleeper passing d/V = 0.79 m / (148/3.6 m/s).
    assert!(common::rel(period, 0.79 / (148.0 / 3.6)) < 1e-3);
    let mean = f(&s, &["readings", "settled_mean_contact_force_n", "0"]);
    printed(mean, 82003.0, 1.0);
    assert!(common::rel(mean, 82e3) < 1e-3);
    let c = f(&s, &["readings", "settled_wheel_minus_rail_m", "0"]);
    printed(c * 1e3, 0.0876, 1e-4);
    // The Hertz compression (P/C_H)^{2/3} at 82 kN, C_H = 1e11 N/m^1.5.
    assert!(common::rel(c, (82e3f64 / 1e11).powf(2.0 / 3.0)) < 0.01);
    printed(f(&s, &["peak_factor", "0"]), 1.071, 1e-3);
}

#[test]
fn example2_newton_clark() {
    let s = summary("newton-clark-1979");
    printed(f(&s, &["peak_factor", "3"]), 4.35, 1e-2);
    printed(f(&s, &["max_contact_force_n", "3"]) / 1e3, 356.3, 0.1);
    printed(f(&s, &["static_wheel_load_n", "3"]) / 1e3, 82.0, 0.1);
    printed(f(&s, &["contact_loss_duration_s", "3"]) * 1e3, 4.00, 1e-2);
    printed(f(&s, &["first_contact_loss_s", "3"]), 0.0505, 1e-4);
    let ranges = s["readings"]["suspension_force_range"].as_array().unwrap();
    let secondary: Vec<f64> = ranges
        .iter()
        .filter(|r| r[0].as_str().unwrap().starts_with("secondary"))
        .map(|r| r[1].as_f64().unwrap())
        .collect();
    assert_eq!(secondary.len(), 2);
    assert!(secondary.iter().all(|r| *r < 0.02), "{secondary:?}");
}

#[test]
fn example3_fermer_nielsen() {
    let s = summary("fermer-nielsen-1995");
    let p0 = f(&s, &["static_wheel_load_n", "3"]);
    printed(p0 / 1e3, 106.0, 0.1);
    printed(f(&s, &["first_positive_peak", "3", "1"]) / p0, 1.533, 1e-3);
    printed(
        100.0 * f(&s, &["readings", "wheel_displacement_rise", "3"]),
        3.5,
        0.1,
    );
    printed(f(&s, &["peak_factor", "3"]), 1.774, 1e-3);
}

#[test]
fn example4_zhai() {
    let s = summary("zhai-1996");
    printed(f(&s, &["static_wheel_load_n", "3"]) / 1e3, 100.0, 0.1);
    printed(f(&s, &["peak_factor", "3"]), 1.464, 1e-3);
    for j in 0..4 {
        assert_eq!(f(&s, &["contact_loss_duration_s", &j.to_string()]), 0.0);
    }
}

/// `output.settle_s` moves the settled window: from 0.15 s (where the
/// sleeper-passing response has settled) the period and the mean agree
/// with the default half-way window; a window outside the run is refused.
#[test]
fn the_settled_window_is_settable() {
    let s =
        serde_json::to_value(&common::run("dong-1994", &["output.settle_s=0.15"]).summary).unwrap();
    assert_eq!(f(&s, &["readings", "settled_from_s"]), 0.15);
    assert!(
        common::rel(
            f(&s, &["readings", "dominant_period_s", "0"]),
            0.79 / (148.0 / 3.6)
        ) < 2e-3
    );
    assert!(
        common::rel(
            f(&s, &["readings", "settled_mean_contact_force_n", "0"]),
            82e3
        ) < 1e-3
    );
    let e = common::load_err("dong-1994", &["output.settle_s=5"]);
    assert!(
        e.contains("output.settle_s") && e.contains("must lie in the run"),
        "{e}"
    );
}
