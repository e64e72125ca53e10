//! Warnings for inputs that run but are probably not what was meant: one
//! test per warning, the paper examples free of them where every wheel
//! passes its defect, and the warnings carried into `summary.json`.
mod common;

use std::path::PathBuf;

use trackdyn::scenario::warnings::time_step_warning;

fn warnings(name: &str, set: &[&str]) -> Vec<String> {
    common::load(name, set).warnings()
}

#[test]
fn a_wheel_that_never_reaches_the_defect() {
    // Example 2: every wheel passes the indentation as given.
    assert!(warnings("newton-clark-1979", &[]).is_empty());
    // Cut to 0.1 s (3.25 m of travel), only the leading wheel (4) passes.
    let w = warnings("newton-clark-1979", &["run.duration_s=0.1"]);
    assert_eq!(w.len(), 3, "{w:#?}");
    for (k, line) in w.iter().enumerate() {
        assert!(
            line.starts_with(&format!(
                "wheel {} never passes excitation.0 (rail_indentation",
                k + 1
            )),
            "{line}"
        );
        assert!(line.contains("run.duration_s"), "{line}");
    }
}

#[test]
fn a_run_that_starts_past_the_defect() {
    let w = warnings(
        "newton-clark-1979",
        &["run.start_position_m=60", "run.duration_s=0.1"],
    );
    assert!(
        !w.is_empty() && w.iter().all(|l| l.contains("starts past it")),
        "{w:#?}"
    );
}

#[test]
fn an_extreme_dip_angle() {
    let w = warnings("zhai-1996", &["excitation.0.total_angle_rad=0.2"]);
    assert!(
        w.iter()
            .any(|l| l.starts_with("excitation.0.total_angle_rad = 0.2 rad is above 0.1 rad")),
        "{w:#?}"
    );
    assert!(!warnings("zhai-1996", &[])
        .iter()
        .any(|l| l.contains("total_angle_rad")));
}

#[test]
fn zero_speed_and_zero_pad_stiffness() {
    let w = warnings("dong-1994", &["run.speed_kmh=0", "run.duration_s=0.01"]);
    assert!(
        w.iter().any(|l| l.starts_with("run.speed_kmh = 0")),
        "{w:#?}"
    );
    let w = warnings("newton-clark-1979", &["pad.stiffness_n_per_m=0"]);
    assert!(
        w.iter().any(|l| l.starts_with("pad.stiffness_n_per_m = 0")),
        "{w:#?}"
    );
}

/// 8 steps per period is the limit: 4893 Hz at 2e-5 s is 10.2 (quiet), at
/// 6e-5 s 3.4 (the period ≈ (ωΔt)²/12 = 28 % long).
#[test]
fn a_time_step_too_coarse_for_the_highest_rail_mode() {
    assert!(time_step_warning(4893.0, 2e-5).is_none());
    let w = time_step_warning(4893.0, 6e-5).unwrap();
    assert!(
        w.contains("3.4 steps per period") && w.contains("28 %"),
        "{w}"
    );
}

/// `command` on Example 1 with Δt = 6e-5 s (5.4 steps per period of the
/// highest rail mode): its stderr, the `warnings` of the JSON file `json`
/// it writes, and its output folder.
fn coarse_step(command: &str, json: &str, extra: &[&str]) -> (String, Vec<String>, PathBuf) {
    let out = std::env::temp_dir().join(format!("trackdyn-warn-{command}-{}", std::process::id()));
    let scenario = common::analysis("dong-1994");
    let mut args = vec![
        command,
        scenario.to_str().unwrap(),
        "--set",
        "run.dt_s=6e-5",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let status = common::trackdyn(&args);
    let stderr = String::from_utf8_lossy(&status.stderr).to_string();
    assert!(stderr.contains("warning: run.dt_s = 6e-5 s"), "{stderr}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join(json)).unwrap()).unwrap();
    let w = s["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    (stderr, w, out)
}

/// A run writes its warnings into summary.json (and prints them).
#[test]
fn warnings_reach_summary_json() {
    let (_, w, out) = coarse_step("run", "summary.json", &["--set", "run.duration_s=0.02"]);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("run.dt_s = 6e-5 s"));
    let _ = std::fs::remove_dir_all(&out);
}

/// `spectrum` writes no `summary.json`: its warnings go to stderr,
/// `spectrum.json` `warnings` and a section of `report.md`. Its own: the
/// monitored sleeper's signals are a passage, not a steady state (the
/// wheel passes the sleeper once), the contact force under the wheel is.
#[test]
fn spectrum_reports_its_warnings() {
    let (stderr, w, out) = coarse_step("spectrum", "spectrum.json", &[]);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].contains("5.4 steps per period"));
    assert!(w[1].starts_with("not a steady state: "), "{w:?}");
    assert!(w[1].contains("pad_force_n") && w[1].contains("sleeper_support_force_n"));
    assert!(!w[1].contains("contact_force_n_w1"), "{w:?}");
    assert!(stderr.contains("warning: not a steady state"), "{stderr}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("spectrum.json")).unwrap()).unwrap();
    let signal = |name: &str| {
        s["signals"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["signal"] == name)
            .unwrap()
            .clone()
    };
    assert_eq!(signal("pad_force_n")["stationary"], false);
    assert_eq!(signal("contact_force_n_w1")["stationary"], true);
    assert!(
        signal("contact_force_n_w1")["rms_above_range"]
            .as_f64()
            .unwrap()
            >= 0.0
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("## Warnings\n\n- run.dt_s = 6e-5 s"),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// `receptance` stops its default grid at 80 % of the highest rail mode
/// kept (Example 2: 3107 Hz → 2485 Hz), and warns, in stderr and
/// `receptance.json`, when `--f-max-hz` asks for more.
#[test]
fn receptance_keeps_to_the_resolved_range() {
    let sc = common::load("newton-clark-1979", &[]).build().unwrap();
    let highest = sc.system.track.rail.highest_bending_frequency_hz();
    let read = |out: &PathBuf| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join("receptance.json")).unwrap())
            .unwrap()
    };
    let out = common::cli_into(
        "receptance",
        "newton-clark-1979",
        &["--points", "50"],
        "rdef",
    );
    let s = read(&out);
    assert!(common::rel(s["f_max_hz"].as_f64().unwrap(), 0.8 * highest) < 1e-12);
    assert!(s["warnings"].as_array().unwrap().is_empty());
    let _ = std::fs::remove_dir_all(&out);
    let (out, run) = common::cli_output(
        "receptance",
        "newton-clark-1979",
        &["--points", "50", "--f-max-hz", "5000"],
        "rwarn",
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("warning: --f-max-hz = 5000 Hz is above 2485 Hz"),
        "{stderr}"
    );
    let s = read(&out);
    assert_eq!(s["f_max_hz"], 5000.0);
    assert_eq!(s["warnings"].as_array().unwrap().len(), 1);
    let _ = std::fs::remove_dir_all(&out);
}

/// `trackdyn spectrum --from run --quiet --out spec`, its output (which
/// may fail).
fn spectrum_from(run: &std::path::Path, spec: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(["spectrum", "--from"])
        .arg(run)
        .args(["--quiet", "--out"])
        .arg(spec)
        .output()
        .unwrap()
}

/// `spectrum --from` a history decimated without an anti-alias filter is
/// refused (Example 1 recorded every 10th and every 5th step of 20 µs,
/// Nyquist 2500 and 5000 Hz, against its highest rail mode, 3107 Hz: the
/// rail rotation modes lie above both); with `output.anti_alias` the
/// 5th-step history is read.
#[test]
fn spectrum_from_a_decimated_history_is_refused() {
    let base = std::env::temp_dir().join(format!("trackdyn-alias-{}", std::process::id()));
    let scenario = common::analysis("dong-1994");
    for (every, filter, ok) in [("10", false, false), ("5", false, false), ("5", true, true)] {
        let run = base.join(format!("run{every}{filter}"));
        let set = format!("output.record_every={every}");
        let aa = format!("output.anti_alias={filter}");
        let status = common::trackdyn(&[
            "run",
            scenario.to_str().unwrap(),
            "--set",
            &set,
            "--set",
            &aa,
            "--quiet",
            "--out",
            run.to_str().unwrap(),
        ]);
        assert!(status.status.success());
        let spec = base.join(format!("spec{every}{filter}"));
        let status = spectrum_from(&run, &spec);
        let stderr = String::from_utf8_lossy(&status.stderr);
        assert_eq!(status.status.success(), ok, "{stderr}");
        if !ok {
            assert!(
                stderr.contains(&format!("output.record_every = {every}"))
                    && stderr.contains("3107 Hz")
                    && stderr.contains("output.anti_alias = true"),
                "{stderr}"
            );
            assert!(!spec.exists());
        }
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// `spectrum --from` an anti-aliased history recorded every 4th step
/// agrees with the spectrum of the same run recorded at every step in
/// every one-third-octave band up to 4 kHz (below the filter's 5 kHz
/// passband edge, 0.8 × the 6250 Hz Nyquist frequency) within 2 % of the
/// band power (measured: 0.4 % at worst), for every signal. The same
/// history decimated without the filter put 10.9 times the power in the
/// contact force's 3150 Hz band. Same Welch segments (0.1 s: every 4th
/// sample of a power-of-two segment is one too).
#[test]
fn an_anti_aliased_history_has_the_full_rate_spectrum() {
    let base = std::env::temp_dir().join(format!("trackdyn-aa-{}", std::process::id()));
    let scenario = common::analysis("rough-track-fra4");
    let bands = |every: &str, filter: bool| -> Vec<Vec<f64>> {
        let run = base.join(format!("run{every}"));
        let status = common::trackdyn(&[
            "run",
            scenario.to_str().unwrap(),
            "--set",
            "run.distance_m=30",
            "--set",
            &format!("output.record_every={every}"),
            "--set",
            &format!("output.anti_alias={filter}"),
            "--quiet",
            "--out",
            run.to_str().unwrap(),
        ]);
        assert!(status.status.success());
        let spec = base.join(format!("spec{every}"));
        let status = common::trackdyn(&[
            "spectrum",
            "--from",
            run.to_str().unwrap(),
            "--segment-s",
            "0.1",
            "--f-max-hz",
            "4000",
            "--quiet",
            "--out",
            spec.to_str().unwrap(),
        ]);
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        let text = std::fs::read_to_string(spec.join("bands.csv")).unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let full = bands("1", false);
    let aa = bands("4", true);
    let mut worst: f64 = 0.0;
    for row in &full {
        let Some(other) = aa.iter().find(|r| r[0] == row[0]) else {
            continue;
        };
        assert!(row[3] <= 4000.0 * 1.13);
        // Columns 4.. are levels in dB.
        for (a, b) in row[4..].iter().zip(&other[4..]) {
            let ratio = 10f64.powf((b - a) / 10.0);
            worst = worst.max((ratio - 1.0).abs());
        }
    }
    eprintln!("anti-aliased every 4th step against every step: worst band power ratio {worst:.4}");
    assert!(worst < 0.02, "{worst}");
    assert!(full.len() >= 20);
    let _ = std::fs::remove_dir_all(&base);
}

/// A full stderr and stdout (ENOSPC: /dev/full) lose the warnings and the
/// summary, not the run: it used to panic ("failed printing to stderr",
/// exit 101) on the first warning.
#[cfg(target_os = "linux")]
#[test]
fn a_full_stderr_does_not_crash_a_run() {
    let out = std::env::temp_dir().join(format!("trackdyn-devfull-{}", std::process::id()));
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args([
            "run",
            common::analysis("dong-1994").to_str().unwrap(),
            "--set",
            "run.dt_s=6e-5",
            "--set",
            "run.duration_s=0.02",
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(full())
        .stderr(full())
        .status()
        .unwrap();
    assert!(status.success(), "{status:?}");
    assert!(out.join("summary.json").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// A scenario path and an `--out` path with non-UTF-8 bytes (valid file
/// names on Linux) run: `std::env::args` panicked on them when the
/// provenance recorded the command line ("called `Result::unwrap()` on an
/// `Err` value", exit 101). The command is recorded lossily (U+FFFD).
#[cfg(target_os = "linux")]
#[test]
fn non_utf8_paths_do_not_panic() {
    use std::ffi::OsStr;
    use std::os::unix::ffi::OsStrExt;
    let base = std::env::temp_dir().join(format!("trackdyn-nonutf8-{}", std::process::id()));
    std::fs::create_dir_all(&base).unwrap();
    let scenario = base.join(OsStr::from_bytes(b"sc\xff.toml"));
    std::fs::copy(common::analysis("dong-1994"), &scenario).unwrap();
    let out = base.join(OsStr::from_bytes(b"out\xfe"));
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .arg("run")
        .arg(&scenario)
        .args(["--set", "run.duration_s=0.01", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert!(
        run["command"].to_string().contains('\u{FFFD}'),
        "{}",
        run["command"]
    );
    let _ = std::fs::remove_dir_all(&base);
}

/// `spectrum --from` a history whose rows are out of order (two rows
/// swapped) is refused, naming `time_s`, the row and the rule: read as
/// they stood, the samples gave a spectrum without a sign of the edit.
#[test]
fn spectrum_from_a_history_out_of_order_is_refused() {
    let base = std::env::temp_dir().join(format!("trackdyn-order-{}", std::process::id()));
    let run = base.join("run");
    let status = common::trackdyn(&[
        "run",
        common::analysis("dong-1994").to_str().unwrap(),
        "--set",
        "output.record_every=1",
        "--set",
        "run.duration_s=0.05",
        "--quiet",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(status.status.success());
    let path = run.join("history.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.swap(101, 102);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let out = spectrum_from(&run, &base.join("spec"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("history.csv time_s")
            && err.contains("row 102")
            && err.contains("one sample interval apart"),
        "{err}"
    );
    assert!(!base.join("spec").exists());
    let _ = std::fs::remove_dir_all(&base);
}
