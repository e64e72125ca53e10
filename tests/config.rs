//! `trackdyn config`: the resolved scenario with units, defaults and rules.
mod common;

fn config(set: &[&str]) -> String {
    let mut args = vec![
        "config".to_string(),
        common::analysis("zhai-1996").display().to_string(),
    ];
    for s in set {
        args.push("--set".into());
        args.push(s.to_string());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = common::trackdyn(&args);
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn every_value_with_its_unit_and_defaults_marked() {
    let text = config(&[]);
    let line = |k: &str| {
        text.lines()
            .find(|l| l.starts_with(&format!("{k} = ")))
            .unwrap_or_else(|| panic!("{k} missing"))
            .to_string()
    };
    // Given in the file: a unit and the rule, no "default".
    assert_eq!(
        line("speed_kmh"),
        "speed_kmh = 48.7  # km/h — rule: >= 0, <= 1000"
    );
    // Filled in: marked; every rule the validation applies to the key.
    assert_eq!(
        line("dt_s"),
        "dt_s = 0.00002  # s, default — rule: > 0, <= 0.01; <= run.duration_s"
    );
    assert!(line("newmark_beta").contains(
        "# default — rule: > 0, <= 10; >= (newmark_gamma + 0.5)^2 / 4 (unconditionally stable)"
    ));
    assert!(line("layers").ends_with("rule: \"four\" or \"two\""));
    // Derived, not defaulted: the duration from the file's distance, the
    // body mass from the static wheel load (4 (100 kN/(0.5 g) − 3823/2 −
    // 1000) kg).
    assert!(line("duration_s").contains("from run.distance_m / run.speed_kmh"));
    assert!(
        line("body_mass_kg").contains("the model uses 69903.4 kg (from static_wheel_load_n)"),
        "{}",
        line("body_mass_kg")
    );
    // Given by --set: no longer a default.
    let set = config(&["run.dt_s=1e-5"]);
    assert!(
        set.lines()
            .any(|l| l == "dt_s = 0.00001  # s — rule: > 0, <= 0.01; <= run.duration_s"),
        "{set}"
    );
    // The text is the resolved scenario: it loads and equals the original.
    let sc = trackdyn::scenario::Scenario::from_toml_str(&text, &[], "config").unwrap();
    assert_eq!(
        sc.resolved().to_toml().unwrap(),
        common::load("zhai-1996", &[]).resolved().to_toml().unwrap()
    );
}

/// In every example scenario (both track models, a wagon and one wheel,
/// discrete defects and random roughness on a moving window), every value
/// that is not a switch or the title states its rule.
#[test]
fn every_value_of_every_example_states_its_rule() {
    for name in common::EXAMPLES {
        let path = common::analysis(name).display().to_string();
        let out = common::trackdyn(&["config", &path]);
        let text = String::from_utf8(out.stdout).unwrap();
        let values: Vec<&str> = text.lines().filter(|l| l.contains(" = ")).collect();
        assert!(values.len() > 30, "{name}: {text}");
        for l in values {
            let switch = l.contains(" = true") || l.contains(" = false");
            assert!(
                switch || l.starts_with("title") || l.contains("rule: "),
                "{name}: no rule: {l}"
            );
        }
    }
}
