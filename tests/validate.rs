//! `trackdyn validate`: the quick suite passes (as CI runs it), its report
//! is whole and self-consistent, and a check that fails makes the command
//! fail while the report is still written.
mod common;

use std::path::Path;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_quick_suite_passes_and_writes_a_whole_report() {
    let out = std::env::temp_dir().join(format!("trackdyn-validate-quick-{}", std::process::id()));
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args([
            "validate",
            "--quick",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v = json(&out.join("validation.json"));
    assert_eq!(v["suite"], "quick");
    assert_eq!(v["failed"], 0);
    let checks = v["checks"].as_array().unwrap();
    assert!(checks.len() >= 40, "{}", checks.len());
    assert_eq!(
        v["passed"].as_u64().unwrap() + v["differ"].as_u64().unwrap(),
        checks.len() as u64
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for group in [
        "paper",
        "closed forms",
        "convergence",
        "roughness",
        "spectra",
        "energy",
        "determinism",
    ] {
        assert!(
            checks.iter().any(|c| c["group"] == group),
            "no check in {group}"
        );
        let mut h = group.to_string();
        h[..1].make_ascii_uppercase();
        assert!(report.contains(&format!("## {h}\n")), "no section {h}");
    }
    for c in checks {
        // Every check says what it compares with, where that comes from
        // and how close it must be; every pass keeps its tolerance.
        assert!(!c["source"].as_str().unwrap().is_empty(), "{c}");
        assert!(!c["tolerance_words"].as_str().unwrap().is_empty(), "{c}");
        let obtained = c["obtained"].as_f64().unwrap();
        if c["status"] == "pass" {
            let t = &c["tolerance"];
            let lim = |k: &str| t[k].as_f64().unwrap();
            let ok = match t["kind"].as_str().unwrap() {
                "relative" => {
                    (obtained / c["reference"].as_f64().unwrap() - 1.0).abs() <= lim("of")
                }
                "absolute" => (obtained - c["reference"].as_f64().unwrap()).abs() <= lim("of"),
                "at_most" => obtained <= lim("limit"),
                "at_least" => obtained >= lim("limit"),
                k => panic!("{k}"),
            };
            assert!(ok, "{c}");
        } else {
            assert_eq!(c["status"], "differs");
            assert!(
                !c["note"].as_str().unwrap().is_empty(),
                "a difference without its reason: {c}"
            );
        }
    }
    // Every figure the report shows is there, in both formats.
    for f in v["figures"].as_array().unwrap() {
        let stem = f[0].as_str().unwrap();
        assert!(report.contains(&format!("({stem}.png)")));
        assert!(
            out.join(format!("{stem}.png")).is_file() && out.join(format!("{stem}.svg")).is_file()
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_failing_check_fails_the_command_and_is_reported() {
    // Example 4 with a joint ten times as deep: its peak leaves the range
    // where the model is known to differ from the paper (1.40–1.60 × static)
    // and is a failure, not a known difference.
    let base = std::env::temp_dir().join(format!("trackdyn-validate-fail-{}", std::process::id()));
    let analyses = base.join("analyses");
    std::fs::create_dir_all(&analyses).unwrap();
    for e in std::fs::read_dir(common::analysis("dong-1994").parent().unwrap()).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, analyses.join(p.file_name().unwrap())).unwrap();
    }
    let zhai = analyses.join("zhai-1996.toml");
    let text = std::fs::read_to_string(&zhai).unwrap();
    assert!(text.contains("total_angle_rad = 0.02"));
    std::fs::write(
        &zhai,
        text.replace("total_angle_rad = 0.02", "total_angle_rad = 0.2"),
    )
    .unwrap();
    let out = base.join("report");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args([
            "validate",
            "--quick",
            "--quiet",
            "--only",
            "paper",
            "--analyses",
            analyses.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(err.contains("Example 4: peak of the dipped joint"), "{err}");
    let v = json(&out.join("validation.json"));
    assert!(v["failed"].as_u64().unwrap() >= 1);
    assert!(v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["group"] == "paper"));
    assert!(std::fs::read_to_string(out.join("report.md"))
        .unwrap()
        .contains("**FAIL**"));
    let _ = std::fs::remove_dir_all(&base);
}
