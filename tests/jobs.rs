//! The job layer gives the CLI's bytes (issue 21): `run`, `modes` and
//! `receptance` executed in-process through `trackdyn::jobs` write the same
//! files as the command line, byte for byte (`timing.json` holds wall
//! times; `run.json` the command line, compared without it).
mod common;

use std::path::{Path, PathBuf};

use trackdyn::jobs::{Modes, Receptance, Request, Run, Watch};
use trackdyn::plot::FigureStyle;
use trackdyn::resources::Limits;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackdyn-jobs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn request(name: &str, set: &[&str], out: &Path) -> Request {
    Request {
        scenario: common::analysis(name),
        set: set.iter().map(|s| s.to_string()).collect(),
        out: out.to_path_buf(),
        style: FigureStyle::default(),
        limits: Limits::default(),
        command: vec!["trackdyn".into()],
    }
}

/// Every file of `a` equals `b`'s, and both hold the same files.
fn same_files(a: &Path, b: &Path) {
    let list = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        v.sort();
        v
    };
    assert_eq!(list(a), list(b));
    for f in list(a) {
        if f == "timing.json" || a.join(&f).is_dir() {
            continue;
        }
        let (x, y) = (
            std::fs::read(a.join(&f)).unwrap(),
            std::fs::read(b.join(&f)).unwrap(),
        );
        if f == "run.json" {
            let strip = |v: &[u8]| {
                let mut j: serde_json::Value = serde_json::from_slice(v).unwrap();
                j.as_object_mut().unwrap().remove("command");
                j
            };
            assert_eq!(strip(&x), strip(&y), "run.json");
        } else {
            assert!(x == y, "{f} differs");
        }
    }
}

#[test]
fn the_jobs_write_the_clis_bytes() {
    let set = ["run.duration_s=0.02"];
    // run
    let (cli, lib) = (tmp("run-cli"), tmp("run-lib"));
    common::trackdyn(&[
        "run",
        common::analysis("newton-clark-1979").to_str().unwrap(),
        "--set",
        set[0],
        "--quiet",
        "--out",
        cli.to_str().unwrap(),
    ]);
    let job = Run::new(request("newton-clark-1979", &set, &lib)).unwrap();
    let done = job.execute(Watch::default()).unwrap();
    assert_eq!(done.path, lib);
    assert!(done.files >= 15, "{}", done.files);
    assert_eq!(done.warnings, done.result.summary.warnings);
    same_files(&cli, &lib);
    // modes
    let (cli, lib) = (tmp("modes-cli"), tmp("modes-lib"));
    common::trackdyn(&[
        "modes",
        common::analysis("dong-1994").to_str().unwrap(),
        "--quiet",
        "--out",
        cli.to_str().unwrap(),
    ]);
    let done = Modes::new(request("dong-1994", &[], &lib), 2000.0, true)
        .unwrap()
        .execute()
        .unwrap();
    assert!(!done.result.0.info.is_empty());
    same_files(&cli, &lib);
    // receptance
    let (cli, lib) = (tmp("rec-cli"), tmp("rec-lib"));
    common::trackdyn(&[
        "receptance",
        common::analysis("dong-1994").to_str().unwrap(),
        "--points",
        "200",
        "--quiet",
        "--out",
        cli.to_str().unwrap(),
    ]);
    let done = Receptance::new(request("dong-1994", &[], &lib), 1.0, None, 200)
        .unwrap()
        .execute()
        .unwrap();
    assert_eq!(done.result.1.frequencies, 200);
    same_files(&cli, &lib);
    for d in [
        "run-cli",
        "run-lib",
        "modes-cli",
        "modes-lib",
        "rec-cli",
        "rec-lib",
    ] {
        let _ = std::fs::remove_dir_all(tmp(d));
    }
}

/// The estimate is known before any work, and a limit refuses the job
/// before its output directory exists.
#[test]
fn a_job_is_refused_by_its_estimate_before_any_work() {
    let out = tmp("refused");
    let mut req = request("newton-clark-1979", &[], &out);
    req.limits.max_steps = 10.0;
    let job = Run::new(req).unwrap();
    assert!(job.estimate().steps > 10.0);
    let e = job.execute(Watch::default()).unwrap_err().to_string();
    assert!(e.contains("time steps") && e.contains("limit"), "{e}");
    assert!(!out.exists());
}
