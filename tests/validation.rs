//! Bad input fails with a message naming the field; unstable runs stop with
//! the time and the quantity; failed commands write nothing.
mod common;

use std::process::Command;

use std::sync::Arc;

use trackdyn::model::excitation::Excitation;
use trackdyn::scenario::Scenario;
use trackdyn::Error;

fn error_of(set: &[&str]) -> String {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    match Scenario::load(&common::analysis("newton-clark-1979"), &set) {
        Ok(_) => panic!("{set:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_values_name_the_field_the_value_and_the_rule() {
    let cases: &[(&str, &[&str])] = &[
        (
            "wagon.body_mass_kg=-5",
            &["wagon.body_mass_kg", "-5", "must be positive"],
        ),
        (
            "track.sleeper_spacing_m=0",
            &["track.sleeper_spacing_m", "must be positive"],
        ),
        ("run.speed_kmh=nan", &["run.speed_kmh", "NaN", "finite"]),
        (
            "excitation.0.position_m=500",
            &["excitation[0].position_m", "500", "must lie on the track"],
        ),
        (
            "run.duration_s=10",
            &["run.duration_s", "at most", "track.sleepers"],
        ),
        ("track.layers=three", &["track.layers", "three"]),
        ("output.record_every=0", &["output.record_every"]),
        (
            "excitation.0.depth_m=-1e-3",
            &["excitation[0].depth_m", "must be positive"],
        ),
        ("rail.poisson_ratio=0.7", &["rail.poisson_ratio", "0.7"]),
        (
            "run.newmark_gamma=0.4",
            &["run.newmark_gamma", "at least 0.5"],
        ),
    ];
    for (set, needles) in cases {
        let msg = error_of(&[set]);
        for n in *needles {
            assert!(msg.contains(n), "`{set}` gave «{msg}», missing «{n}»");
        }
    }
}

#[test]
fn unknown_keys_and_malformed_overrides_are_errors() {
    let msg = error_of(&["run.sped_kmh=80"]);
    assert!(
        msg.contains("sped_kmh") && msg.contains("unknown field"),
        "{msg}"
    );
    let msg = error_of(&["wagon.bogie_mass=1"]);
    assert!(msg.contains("bogie_mass"), "{msg}");
    let msg = error_of(&["run.speed_kmh"]);
    assert!(msg.contains("key.path=value"), "{msg}");
    let text = std::fs::read_to_string(common::analysis("newton-clark-1979")).unwrap();
    let typo = text.replace("[ballast]", "[ballast]\nyoung_modulus_pa = 1.0");
    let msg = Scenario::from_toml_str(&typo, &[], "typo.toml")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("young_modulus_pa") && msg.contains("typo.toml"),
        "{msg}"
    );
}

#[test]
fn overrides_reach_nested_values_and_array_elements() {
    let sc = common::load(
        "newton-clark-1979",
        &[
            "run.speed_kmh=80",
            "excitation.0.depth_m=1e-3",
            "track.rail_modes=123",
        ],
    );
    assert_eq!(sc.run.speed_kmh, 80.0);
    assert_eq!(sc.rail_modes(), 123);
    match &sc.model.excitations[0] {
        trackdyn::model::excitation::ExcitationSpec::RailIndentation { depth_m, .. } => {
            assert_eq!(*depth_m, 1e-3)
        }
        other => panic!("{other:?}"),
    }
}

/// A defect that returns NaN past a rail position: a corrupted excitation.
#[derive(Debug)]
struct Poisoned(f64);
impl Excitation for Poisoned {
    fn irregularity(&self, _wheel: usize, x: f64) -> f64 {
        if x > self.0 {
            f64::NAN
        } else {
            0.0
        }
    }
}

#[test]
fn non_finite_state_stops_the_run_with_time_and_quantity() {
    let sc = common::load(
        "newton-clark-1979",
        &["run.duration_s=0.05", "excitation=[]"],
    );
    let mut model = sc.build().unwrap();
    let x_lead = model.system.wheel_position(3, 0.0);
    model
        .system
        .excitations
        .push(Arc::new(Poisoned(x_lead + 0.3)));
    let err = model.run(&mut []).unwrap_err();
    match &err {
        Error::Unstable { time, quantity, .. } => {
            let expected = 0.3 / model.system.speed;
            assert!(
                (time - expected).abs() < 2e-5,
                "stopped at {time}, expected about {expected}"
            );
            assert!(quantity.contains("wheel 4"), "{quantity}");
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("t = "), "{err}");
}

/// `trackdyn run analyses/<name>.toml --quiet --out dir --set …`.
fn run_cli(name: &str, dir: &std::path::Path, set: &[&str]) -> std::process::Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_trackdyn"));
    cmd.args([
        "run",
        common::analysis(name).to_str().unwrap(),
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    for s in set {
        cmd.args(["--set", s]);
    }
    cmd.output().unwrap()
}

#[test]
fn a_failing_run_writes_no_outputs() {
    let dir = std::env::temp_dir().join(format!("trackdyn-fail-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // A raised weld 90 mm high over 100 mm, as geometry: the leading wheel
    // is thrown off the rail and the run must stop, not write garbage.
    let out = run_cli(
        "zhai-1996",
        &dir,
        &[
            "excitation=[{kind = \"welded_joint\", model = \"geometry\", height_m = 0.09}]",
            "run.duration_s=0.1",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "run succeeded: {stderr}");
    assert!(
        stderr.contains("t = ")
            && stderr.contains("lift of wheel 4")
            && stderr.contains("no outputs were written"),
        "{stderr}"
    );
    let files: Vec<_> = std::fs::read_dir(&dir)
        .map(|d| d.collect())
        .unwrap_or_default();
    assert!(files.is_empty(), "files written: {files:?}");
}

#[test]
fn a_successful_run_writes_every_output() {
    let dir = std::env::temp_dir().join(format!("trackdyn-ok-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = run_cli(
        "dong-1994",
        &dir,
        &["run.duration_s=0.02", "output.record_every=10"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    for want in [
        "summary.json",
        "history.csv",
        "contact_force.png",
        "contact_force.svg",
        "displacement.png",
        "track_layers.svg",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} missing from {names:?}"
        );
    }
    assert!(
        !names.iter().any(|n| n.contains(".tmp")),
        "temporaries left: {names:?}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "static_wheel_load_n",
        "track_static_stiffness_n_per_m",
        "foundation_series_stiffness_n_per_m",
        "max_contact_force_n",
        "min_contact_force_n",
        "contact_loss_duration_s",
        "rail_modes",
        "dof_count",
        "steps",
        "dt_s",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    // Wall time is not a result: it is in timing.json, so that summary.json
    // is the same on every run.
    let timing: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("timing.json")).unwrap()).unwrap();
    assert!(timing["wall_time_s"].as_f64().unwrap() > 0.0);
    assert!(summary.get("wall_time_s").is_none());
    // 0.02 s at the default Δt = 2e-5 s.
    assert_eq!(summary["steps"], 1000);
    let csv = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with(
            "time_s,wheel_position_m_w1,contact_force_n_w1,wheel_displacement_m_w1,wheel_acceleration_m_per_s2_w1"
        ),
        "{header}"
    );
    assert_eq!(csv.lines().count(), 1 + 101);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn default_duration_lets_every_wheel_pass_the_defect() {
    // Without run.duration_s: the leading wheel starts 0.05 s before the
    // defect and the run ends 0.05 s after the rear wheel passed it:
    // T = 0.1 s + (wheel span)/V.
    let text = std::fs::read_to_string(common::analysis("newton-clark-1979")).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("duration_s"))
        .collect::<Vec<_>>()
        .join("\n");
    let sc = Scenario::from_toml_str(&text, &[], "no-duration").unwrap();
    assert!(sc.run.duration_s.is_none());
    let span = 10.36 + 1.675;
    let expected = 0.1 + span / (117.0 / 3.6);
    assert!(
        (sc.duration_s() - expected).abs() < 1e-12,
        "{} vs {expected}",
        sc.duration_s()
    );
    assert_eq!(sc.steps(), (expected / 2e-5).round() as usize);
    let none = Scenario::from_toml_str(&text, &["excitation=[]".into()], "no-defect").unwrap();
    assert_eq!(none.duration_s(), 0.2);
}
