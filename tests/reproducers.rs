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
        &["static rail deflection", "[pad]", "[fastener]"],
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
    let e = trackdyn::plot::render(&chart, "figure", &mut FullDisk).unwrap_err();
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
