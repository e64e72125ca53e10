//! Outputs are all-or-nothing: an injected failure at every stage of
//! writing and publishing, a process killed at any instant, an interrupt,
//! and two runs into one directory leave either the old complete directory
//! or the new complete one, never a mix, and no temporaries once a later
//! run has gone through.
mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use trackdyn::output::{Fault, Files, OutputDir};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackdyn-pub-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every file below `dir` with its contents (relative paths).
fn contents(dir: &Path) -> BTreeMap<String, Bytes> {
    fn walk(base: &Path, d: &Path, out: &mut BTreeMap<String, Bytes>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                let rel = p.strip_prefix(base).unwrap().display().to_string();
                out.insert(rel, Bytes(std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = BTreeMap::new();
    if dir.exists() {
        walk(dir, dir, &mut out);
    }
    out
}

/// File contents that print as their length and hash, not as bytes.
#[derive(PartialEq, Eq)]
struct Bytes(Vec<u8>);

impl std::fmt::Debug for Bytes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.0.hash(&mut h);
        write!(f, "{} bytes, hash {:016x}", self.0.len(), h.finish())
    }
}

/// Names in `parent` other than `keep`.
fn others(parent: &Path, keep: &str) -> Vec<String> {
    std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n != keep)
        .collect()
}

fn publish(target: &Path, files: &[(&str, &str)], fault: Option<Fault>) -> trackdyn::Result<()> {
    let mut d = OutputDir::create(target)?;
    if let Some(f) = fault {
        d.inject(f);
    }
    for (name, text) in files {
        d.write(name, text.as_bytes())?;
    }
    d.publish().map(|_| ())
}

#[test]
fn an_injected_failure_at_any_stage_leaves_the_old_directory_whole() {
    let parent = tmp("faults");
    let target = parent.join("out");
    let old = [
        ("a.csv", "old a"),
        ("b.json", "old b"),
        ("sub/c.txt", "old c"),
    ];
    let new = [
        ("a.csv", "new a"),
        ("d.json", "new d"),
        ("sub/e.txt", "new e"),
        ("f.png", "f"),
    ];
    publish(&target, &old, None).unwrap();
    let before = contents(&target);
    assert_eq!(before.len(), 4, "three files and the marker");
    for fault in [
        Fault::File(0),
        Fault::File(2),
        Fault::File(3),
        Fault::Sync,
        Fault::Publish,
    ] {
        let err = publish(&target, &new, Some(fault)).unwrap_err();
        assert!(
            err.to_string().contains("injected failure"),
            "{fault:?}: {err}"
        );
        assert_eq!(
            contents(&target),
            before,
            "{fault:?}: the old directory changed"
        );
        assert!(
            others(&parent, "out").is_empty(),
            "{fault:?}: left {:?}",
            others(&parent, "out")
        );
    }
    // A run that "dies" right after the exchange: the new directory is in
    // place, whole; the old one lies hidden beside it until the next run.
    publish(&target, &new, Some(Fault::DieAfterExchange)).unwrap();
    let after = contents(&target);
    assert_eq!(after.len(), 5);
    assert_eq!(after["a.csv"].0, b"new a");
    assert!(
        !after.contains_key("b.json"),
        "no file of the old run looks current"
    );
    assert_eq!(others(&parent, "out").len(), 1);
    publish(&target, &old, None).unwrap();
    assert_eq!(contents(&target), before);
    assert!(
        others(&parent, "out").is_empty(),
        "left {:?}",
        others(&parent, "out")
    );
    let _ = std::fs::remove_dir_all(&parent);
}

fn trackdyn_run(out: &Path, speed: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_trackdyn"));
    c.args([
        "run",
        common::analysis("newton-clark-1979").to_str().unwrap(),
        "--quiet",
    ])
    .arg("--out")
    .arg(out)
    .args(["--set", &format!("run.speed_kmh={speed}")])
    .stdout(Stdio::null())
    .stderr(Stdio::piped());
    c
}

/// A complete run directory, and the speed it was run at (from its
/// provenance), checked against its summary's subtitle: never a mix.
fn complete_run(dir: &Path) -> String {
    let c = contents(dir);
    for f in [
        "summary.json",
        "history.csv",
        "scenario.toml",
        "run.json",
        "contact_force.png",
    ] {
        assert!(c.contains_key(f), "{f} missing in {}", dir.display());
    }
    let run: serde_json::Value = serde_json::from_slice(&c["run.json"].0).unwrap();
    let summary: serde_json::Value = serde_json::from_slice(&c["summary.json"].0).unwrap();
    let v = run["speed_m_per_s"].as_f64().unwrap() * 3.6;
    let kmh = format!("{v:.0}");
    assert!(
        summary["subtitle"]
            .as_str()
            .unwrap()
            .starts_with(&format!("{kmh} km/h")),
        "summary of another run: {} vs {kmh}",
        summary["subtitle"]
    );
    kmh
}

#[test]
fn a_killed_run_never_leaves_a_mix_and_the_next_run_cleans_up() {
    let parent = tmp("kill");
    let target = parent.join("out");
    assert!(trackdyn_run(&target, "117").status().unwrap().success());
    assert_eq!(complete_run(&target), "117");
    // Kill at instants spread over the run (about 0.4 s of work), including
    // while it writes and publishes.
    for ms in [5u64, 40, 120, 200, 240, 260, 280, 300, 320, 340, 380, 480] {
        let mut child = trackdyn_run(&target, "80").spawn().unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        let _ = child.kill();
        let _ = child.wait();
        let speed = complete_run(&target);
        eprintln!("killed after {ms} ms: the directory holds the {speed} km/h run, whole");
        assert!(speed == "117" || speed == "80", "{speed}");
        // Back to the old run for the next instant, cleaning up on the way.
        assert!(trackdyn_run(&target, "117").status().unwrap().success());
        assert_eq!(complete_run(&target), "117");
        assert!(
            others(&parent, "out").is_empty(),
            "after {ms} ms: {:?}",
            others(&parent, "out")
        );
    }
    let _ = std::fs::remove_dir_all(&parent);
}

#[test]
fn an_interrupted_run_removes_its_temporaries_and_exits_130() {
    let parent = tmp("sigint");
    let target = parent.join("out");
    assert!(trackdyn_run(&target, "117").status().unwrap().success());
    let mut before = contents(&target);
    for ms in [30u64, 150] {
        let child = trackdyn_run(&target, "80").spawn().unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        // SAFETY: signalling our own child process.
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
        let out = child.wait_with_output().unwrap();
        if out.status.code() == Some(130) {
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains("interrupted"), "{err}");
            assert_eq!(contents(&target), before);
        } else {
            // Finished before the signal arrived.
            assert!(out.status.success());
            assert_eq!(complete_run(&target), "80");
        }
        assert!(
            others(&parent, "out").is_empty(),
            "{:?}",
            others(&parent, "out")
        );
        assert!(trackdyn_run(&target, "117").status().unwrap().success());
        before = contents(&target);
    }
    let _ = std::fs::remove_dir_all(&parent);
}

/// A sweep and a Monte Carlo interrupted by SIGINT or SIGTERM remove their
/// staging directory and lock and exit 130 with a message (they died
/// without one and left `.staging-*` and `.lock` beside `--out`).
#[test]
fn an_interrupted_sweep_or_monte_carlo_leaves_nothing() {
    let parent = tmp("sigint-batch");
    let target = parent.join("out");
    let zhai = common::analysis("zhai-1996");
    let rough = common::analysis("rough-track-fra4");
    let commands: [Vec<&str>; 2] = [
        vec![
            "sweep",
            zhai.to_str().unwrap(),
            "--vary",
            "run.speed_kmh=20:150:2",
        ],
        vec![
            "montecarlo",
            rough.to_str().unwrap(),
            "--runs",
            "200",
            "--set",
            "run.distance_m=20",
        ],
    ];
    for (args, sig) in commands.iter().zip([libc::SIGINT, libc::SIGTERM]) {
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
            .args(args)
            .args(["--quiet", "--out", target.to_str().unwrap()])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        // SAFETY: signalling our own child process.
        unsafe { libc::kill(child.id() as libc::pid_t, sig) };
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "{args:?}: {err}");
        assert!(err.contains("interrupted"), "{err}");
        assert!(!target.exists());
        assert!(
            others(&parent, "out").is_empty(),
            "{:?}",
            others(&parent, "out")
        );
    }
    let _ = std::fs::remove_dir_all(&parent);
}

/// A symlinked `--out` is followed: the directory it names is published
/// (twice, replaced whole) and the link stays a link. It used to be
/// replaced by a real directory, the link's target left stale.
#[cfg(unix)]
#[test]
fn a_symlinked_out_publishes_into_its_target() {
    let parent = tmp("symlink");
    std::fs::create_dir_all(parent.join("real")).unwrap();
    std::os::unix::fs::symlink("real", parent.join("link")).unwrap();
    for _ in 0..2 {
        let mut d = OutputDir::create(&parent.join("link")).unwrap();
        d.write("a.txt", b"x").unwrap();
        d.publish().unwrap();
        let m = std::fs::symlink_metadata(parent.join("link")).unwrap();
        assert!(m.file_type().is_symlink());
        assert_eq!(
            std::fs::read(parent.join("real").join("a.txt")).unwrap(),
            b"x"
        );
    }
    let mut names = others(&parent, "");
    names.sort();
    assert_eq!(names, ["link", "real"]);
    let _ = std::fs::remove_dir_all(&parent);
}

#[test]
fn two_runs_into_one_directory_do_not_mix() {
    let parent = tmp("concurrent");
    let target = parent.join("out");
    for _ in 0..4 {
        let a = trackdyn_run(&target, "117").spawn().unwrap();
        let b = trackdyn_run(&target, "80").spawn().unwrap();
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        // Each run either published whole or was refused at once.
        for o in [&a, &b] {
            if !o.status.success() {
                let err = String::from_utf8_lossy(&o.stderr);
                assert!(err.contains("another trackdyn process is writing"), "{err}");
            }
        }
        assert!(a.status.success() || b.status.success());
        complete_run(&target);
        assert!(
            others(&parent, "out").is_empty(),
            "{:?}",
            others(&parent, "out")
        );
    }
    let _ = std::fs::remove_dir_all(&parent);
}
