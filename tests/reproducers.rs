//! The reproducers of the reliability report (issue 12), each a regression
//! test: what once panicked, aborted, hung or exited 0 with a wrong answer
//! now fails at once with one clear message (or, for stale files, cannot
//! happen). Timings are not asserted; a hang shows as the 60 s guard.
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn tmp(name: &str) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let n = N.fetch_add(1, Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("trackdyn-repro-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Run `trackdyn args`; (exit code, stderr). Killed (and failed) after 60 s.
fn trackdyn(args: &[&str]) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.code().unwrap_or(-1), err);
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("{args:?} still running after 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The command fails with exit 1 and one `error:` line holding every needle,
/// and leaves no output directory.
fn fails(args: &[&str], needles: &[&str]) {
    let out = tmp("fail");
    let mut all: Vec<&str> = args.to_vec();
    let o = out.display().to_string();
    {
        all.extend(["--quiet", "--out", &o]);
    }
    let (code, err) = trackdyn(&all);
    assert_eq!(code, 1, "{args:?}: exit {code}, «{err}»");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "{args:?}: one message expected, got «{err}»"
    );
    assert!(lines[0].starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: «{err}» lacks «{n}»");
    }
    assert!(!out.exists(), "{args:?} left {}", out.display());
}

fn ex(name: &str) -> String {
    common::analysis(name).display().to_string()
}

#[test]
fn wrong_physics_with_exit_0_is_now_an_error() {
    // 1. Eq. (6) with a profile radius equal to the wheel radius: an
    // infinite Hertz constant had run with every wheel "off the rail".
    let text = std::fs::read_to_string(common::analysis("newton-clark-1979")).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("hertz_constant_n_per_m1_5"))
        .map(|l| format!("{l}\n"))
        .collect();
    let dir = tmp("hertz");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("no-hertz.toml");
    std::fs::write(&file, text).unwrap();
    fails(
        &[
            "run",
            file.to_str().unwrap(),
            "--set",
            "contact.wheel_profile_radius_m=0.5",
            "--set",
            "run.duration_s=0.02",
        ],
        &["Hertz constant", "inf", "contact.wheel_profile_radius_m"],
    );
    let _ = std::fs::remove_dir_all(&dir);
    fails(
        &[
            "run",
            &ex("newton-clark-1979"),
            "--set",
            "excitation=[{kind=\"welded_joint\",model=\"geometry\",height_m=1e300}]",
        ],
        &["excitation[0].height_m", "1e300"],
    );
    fails(
        &[
            "run",
            &ex("newton-clark-1979"),
            "--set",
            "rail.youngs_modulus_pa=1e300",
        ],
        &["rail.youngs_modulus_pa", "1e300"],
    );
}

#[test]
fn former_panics_are_clean_errors() {
    let e2 = ex("newton-clark-1979");
    for (set, needle) in [
        (
            "wagon.secondary_stiffness_n_per_m=1e300",
            "wagon.secondary_stiffness_n_per_m",
        ),
        (
            "wagon.primary_stiffness_n_per_m=1e300",
            "wagon.primary_stiffness_n_per_m",
        ),
        (
            "wagon.wheelset_base_m=1e-300",
            "wagon.wheelset_base_m = 1e-300",
        ),
        ("track.modes_per_bay=1e300", "track.modes_per_bay"),
    ] {
        fails(&["run", &e2, "--set", set], &[needle]);
    }
    fails(
        &["modes", &ex("dong-1994"), "--max-frequency-hz", "nan"],
        &["--max-frequency-hz", "NaN"],
    );
    fails(
        &["modes", &ex("dong-1994"), "--max-frequency-hz", "0"],
        &["--max-frequency-hz", "positive"],
    );
    fails(
        &[
            "modes",
            &ex("dong-1994"),
            "--set",
            "track.sleepers=5000",
            "--set",
            "excitation=[]",
        ],
        &["track.sleepers", "5000"],
    );
}

#[test]
fn memory_and_work_are_estimated_before_they_are_spent() {
    let e2 = ex("newton-clark-1979");
    for (set, needles) in [
        ("track.sleepers=20000", &["track.sleepers", "20000"][..]),
        ("track.rail_modes=10000000", &["track.rail_modes"][..]),
        ("run.dt_s=1e-12", &["time steps", "--max-steps", "days"][..]),
    ] {
        fails(&["run", &e2, "--set", set], needles);
    }
    fails(
        &[
            "run",
            &e2,
            "--set",
            "run.speed_kmh=0",
            "--set",
            "run.duration_s=1e6",
        ],
        &["5.000e10 time steps", "--max-steps"],
    );
    fails(
        &["receptance", &e2, "--points", "1000000000"],
        &["memory", "--max-memory"],
    );
    fails(
        &["modes", &e2, "--set", "track.sleepers=1000"],
        &["9010 DOF", "memory", "--max-memory"],
    );
    fails(
        &["modes", &e2, "--set", "track.sleepers=1000", "--no-damped"],
        &["floating-point operations", "--max-gflop"],
    );
    fails(
        &[
            "roughness",
            "--spectrum",
            "fra4",
            "--length-m",
            "1e7",
            "--dx-m",
            "1e-4",
        ],
        &["profile", "samples"],
    );
    fails(&["run", "/dev/zero"], &["/dev/zero", "4194304 bytes"]);
    // The limits are the user's: a small run refused at 1 MB of memory, or
    // at 1000 steps.
    fails(&["run", &e2, "--max-memory", "1MB"], &["--max-memory"]);
    fails(
        &["run", &e2, "--max-steps", "1000"],
        &["22500 steps", "--max-steps"],
    );
}

#[test]
fn the_output_directory_is_checked_before_the_work() {
    let dir = tmp("parent-file");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("afile");
    std::fs::write(&file, "x").unwrap();
    let target = file.join("out");
    let (code, err) = trackdyn(&[
        "run",
        &ex("newton-clark-1979"),
        "--quiet",
        "--out",
        target.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("is a file, not a directory"), "{err}");
    // A non-empty folder trackdyn did not write is never replaced.
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("thesis.tex"), "precious").unwrap();
    let (code, err) = trackdyn(&[
        "run",
        &ex("newton-clark-1979"),
        "--quiet",
        "--out",
        foreign.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("was not written by trackdyn"), "{err}");
    assert_eq!(
        std::fs::read_to_string(foreign.join("thesis.tex")).unwrap(),
        "precious"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn messages_name_the_input() {
    let e2 = ex("newton-clark-1979");
    fails(
        &[
            "run",
            &e2,
            "--set",
            "pad.stiffness_n_per_m=0",
            "--set",
            "fastener.stiffness_n_per_m=1",
        ],
        &[
            "static rail deflection",
            "pad.stiffness_n_per_m + fastener.stiffness_n_per_m",
        ],
    );
    fails(
        &["run", &e2, "--set", "run.speed_kmh=1e300"],
        &["run.speed_kmh = 1e300"],
    );
    fails(
        &[
            "run",
            &e2,
            "--set",
            "excitation=[{kind=\"welded_joint\",height_m=\"x\"}]",
        ],
        &["excitation[0].height_m", "expected f64"],
    );
}

/// Files whose every write fails as on a full disk.
struct FullDisk;

impl trackdyn::output::Files for FullDisk {
    fn path_for(&mut self, _rel: &str) -> trackdyn::Result<PathBuf> {
        Ok(PathBuf::from("/dev/full"))
    }
    fn shown(&self, rel: &str) -> PathBuf {
        Path::new("/results").join(rel)
    }
}

#[test]
fn a_full_disk_names_the_file() {
    let chart = trackdyn::plot::Chart::new("t", "x", "y").with("a", &[0.0, 1.0], &[0.0, 1.0]);
    let mut full = trackdyn::plot::Styled::new(FullDisk, trackdyn::plot::FigureStyle::default());
    let e = trackdyn::plot::render(&chart, "figure", &mut full).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("/results/figure.png"), "{msg}");
    use trackdyn::output::Files;
    let e = FullDisk.write("summary.json", b"{}").unwrap_err();
    assert!(e.to_string().contains("/results/summary.json"), "{e}");
}

#[test]
fn a_second_run_never_leaves_the_first_runs_files() {
    let out = tmp("stale");
    let o = out.display().to_string();
    let e2 = ex("newton-clark-1979");
    let listing = || -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        v.sort();
        v
    };
    assert_eq!(trackdyn(&["run", &e2, "--quiet", "--out", &o]).0, 0);
    assert!(listing().contains(&"contact_force_impact.png".to_string()));
    // Without the defect there is no impact figure: it must be gone.
    assert_eq!(
        trackdyn(&["run", &e2, "--quiet", "--out", &o, "--set", "excitation=[]"]).0,
        0
    );
    assert!(
        !listing().contains(&"contact_force_impact.png".to_string()),
        "{:?}",
        listing()
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// Run `trackdyn args --quiet --out <fresh>`: (exit code, stderr, out dir).
fn runs(args: &[&str]) -> (i32, String, PathBuf) {
    let out = tmp("ok");
    let o = out.display().to_string();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--quiet", "--out", &o]);
    let (code, err) = trackdyn(&all);
    (code, err, out)
}

/// Issue 24, "accepted, but wrong or unreadable": each now refused with
/// one message naming the input and the rule, or warned.
#[test]
fn accepted_but_wrong_inputs_are_refused_or_warned() {
    let dong = ex("dong-1994");
    let e2 = ex("newton-clark-1979");
    // A key with a newline: the resolved scenario.toml must read back.
    let (code, err, out) = runs(&["run", &dong, "--set", "run.speed_kmh\n=1"]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    let t: toml::Table = text.parse().expect("scenario.toml is TOML");
    assert_eq!(t["run"]["speed_kmh"].as_float(), Some(1.0), "{text}");
    let _ = std::fs::remove_dir_all(&out);
    fails(
        &["run", &dong, "--set", "run.speed kmh=1"],
        &["\"speed kmh\"", "not a bare TOML key"],
    );
    // The rail seat is checked on a two-layer track too.
    fails(
        &["run", &dong, "--set", "rail_seat.length_m=nan"],
        &["rail_seat.length_m = NaN"],
    );
    fails(
        &["run", &dong, "--set", "rail_seat.width_m=inf"],
        &["rail_seat.width_m"],
    );
    // The single wheel's static load includes its weight.
    fails(
        &[
            "run",
            &dong,
            "--set",
            "single_wheel.static_wheel_load_n=1000",
        ],
        &[
            "single_wheel.static_wheel_load_n = 1000",
            "at least the weight",
        ],
    );
    fails(
        &["run", &dong, "--set", "run.gravity_m_per_s2=1000"],
        &["single_wheel.static_wheel_load_n", "run.gravity_m_per_s2"],
    );
    // Profiles whose band does not fit, and positions beyond resolution.
    for (args, needles) in [
        (
            vec!["--length-m", "1e-9"],
            vec!["--length-m", "too short for the band"],
        ),
        (
            vec!["--length-m", "100", "--band-m", "1000:2000"],
            vec!["--length-m = 100", "no wavelength of the band fits"],
        ),
        (
            vec!["--start-m", "1e15"],
            vec!["--start-m", "within ±1e7 m"],
        ),
        (vec!["--start-m", "-1e300"], vec!["--start-m = -1e300"]),
        (vec!["--start-m", "nan"], vec!["--start-m = NaN"]),
        (vec!["--band-m", "0:10"], vec!["--band-m", "0 < shortest"]),
    ] {
        let mut a = vec!["roughness", "--spectrum", "fra4"];
        a.extend(args);
        fails(&a, &needles);
    }
    // A band longer than the profile: generated, and said.
    let (code, err, out) = runs(&[
        "roughness",
        "--spectrum",
        "fra4",
        "--length-m",
        "100",
        "--band-m",
        "10:2000",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: the band reaches 2000"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let w = summary["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1, "{summary}");
    assert!(summary["rms_m"].as_f64().unwrap() > 0.0);
    let _ = std::fs::remove_dir_all(&out);
    // A segment too short for any frequency of the range: no empty spectrum.
    let rough = ex("rough-track-fra4");
    fails(
        &[
            "spectrum",
            &rough,
            "--set",
            "run.duration_s=0.2",
            "--segment-s",
            "1e-9",
        ],
        &["--segment-s", "frequencies in the analysis range"],
    );
    // The window's end margin: at least one bay.
    fails(
        &[
            "run",
            &ex("zhai-1996"),
            "--set",
            "track.window=true",
            "--set",
            "track.end_margin_m=0",
        ],
        &["track.end_margin_m = 0", "one sleeper bay"],
    );
    fails(
        &["receptance", &dong, "--f-max-hz", "1e300"],
        &["--f-max-hz = 1e300", "at most 1e6 Hz"],
    );
    fails(
        &["run", &e2, "--set", "run.start_position_m=1e300"],
        &["run.start_position_m = 1e300"],
    );
    // A nearly vertical pyramid face is a column, not an infinite spring.
    let (code, err, out) = runs(&[
        "run",
        &e2,
        "--set",
        "subballast.friction_angle_deg=1e-300",
        "--set",
        "run.duration_s=0.005",
    ]);
    assert_eq!(code, 0, "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

/// Issue 24, "errors that do not name the input": the key and the rule.
#[test]
fn errors_from_derived_values_name_their_inputs() {
    let e2 = ex("newton-clark-1979");
    fails(
        &["run", &e2, "--set", "run.newmark_gamma=1e-300"],
        &["run.newmark_gamma = 1e-300", "at least 0.5"],
    );
    fails(
        &["run", &e2, "--set", "run.newmark_beta=0.1"],
        &[
            "run.newmark_beta = 0.1",
            "(newmark_gamma + 0.5)² / 4 = 0.25",
        ],
    );
    fails(
        &[
            "run",
            &e2,
            "--set",
            "wagon.primary_stiffness_n_per_m=1e-300",
        ],
        &["wagon.primary_stiffness_n_per_m = 1e-300"],
    );
    fails(
        &["run", &e2, "--set", "rail_seat.length_m=1e-300"],
        &["rail_seat.length_m = 1e-300"],
    );
    fails(
        &["run", &e2, "--set", "ballast.youngs_modulus_pa=1e3"],
        &[
            "static rail deflection",
            "ballast block K_bl",
            "ballast.youngs_modulus_pa",
            "rail_seat.length_m",
        ],
    );
    // A modes directory is not a run's.
    let (code, err, modes) = runs(&["modes", &ex("dong-1994")]);
    assert_eq!(code, 0, "{err}");
    let m = modes.display().to_string();
    fails(&["spectrum", "--from", &m], &["--from", "no history.csv"]);
    let _ = std::fs::remove_dir_all(&modes);
    // A key of 20 000 segments: refused, and not echoed whole.
    let key = vec!["a"; 20_000].join(".");
    let arg = format!("{key}=1");
    let (code, err) = trackdyn(&["config", &e2, "--set", &arg]);
    assert_eq!(code, 1);
    assert!(err.contains("at most 16 dotted segments"), "{err}");
    assert!(err.len() < 400, "{} characters", err.len());
}

/// Issue 24, "long work without an estimate": the direct sum of cosines is
/// costed (cosines × samples) and refused beyond --max-gflop, with the
/// estimate and the limit.
#[test]
fn a_profile_of_many_cosines_is_estimated() {
    fails(
        &[
            "roughness",
            "--spectrum",
            "german_high",
            "--method",
            "cosines",
            "--cosines",
            "100000",
            "--length-m",
            "1e4",
            "--max-gflop",
            "10",
        ],
        &[
            "the profile of 200001 samples from 100000 cosines",
            "1.400e11 floating-point operations",
            "--max-gflop 10",
            "--cosines",
        ],
    );
}

/// Issue 24: a write cut short (here by a file-size limit, as a full disk
/// or quota cuts it) fails the command naming the file, and nothing is
/// published; it had published a truncated PNG with exit 0.
#[test]
fn a_write_cut_short_publishes_nothing() {
    use std::os::unix::process::CommandExt;
    let out = tmp("fsize");
    // history.csv (streamed, 52 kB), contact_force.png (357 kB),
    // displacement.png (376 kB: only its last bytes beyond the limit).
    for limit in [40_000u64, 200_000, 370_000] {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_trackdyn"));
        cmd.args([
            "run",
            &ex("dong-1994"),
            "--quiet",
            "--set",
            "output.record_every=100",
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
        // SAFETY: setrlimit is async-signal-safe; nothing else runs between
        // fork and exec.
        unsafe {
            cmd.pre_exec(move || {
                let r = libc::rlimit {
                    rlim_cur: limit,
                    rlim_max: limit,
                };
                if libc::setrlimit(libc::RLIMIT_FSIZE, &r) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let o = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "limit {limit}: «{err}»");
        assert!(err.contains("error: cannot write"), "{err}");
        assert!(err.contains(&out.display().to_string()), "{err}");
        assert!(!out.exists(), "published under a {limit}-byte limit");
        let parent = out.parent().unwrap();
        let name = out.file_name().unwrap().to_string_lossy().to_string();
        let left: Vec<String> = std::fs::read_dir(parent)
            .unwrap()
            .filter_map(|e| {
                let n = e.ok()?.file_name().to_string_lossy().to_string();
                n.contains(&name).then_some(n)
            })
            .collect();
        assert!(left.is_empty(), "left behind: {left:?}");
    }
}
