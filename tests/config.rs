//! `trackdyn config`: the resolved scenario with units and defaults marked.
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
    // Given in the file: a unit, no "default".
    assert_eq!(line("speed_kmh"), "speed_kmh = 48.7  # km/h");
    // Filled in: marked.
    assert!(line("dt_s").ends_with("# s, default"), "{}", line("dt_s"));
    assert!(line("newmark_beta").ends_with("# default"));
    // Given by --set: no longer a default.
    let set = config(&["run.dt_s=1e-5"]);
    assert!(set.lines().any(|l| l == "dt_s = 0.00001  # s"), "{set}");
    // The text is the resolved scenario: it loads and equals the original.
    let sc = trackdyn::scenario::Scenario::from_toml_str(&text, &[], "config").unwrap();
    assert_eq!(
        sc.resolved().to_toml().unwrap(),
        common::load("zhai-1996", &[]).resolved().to_toml().unwrap()
    );
}
