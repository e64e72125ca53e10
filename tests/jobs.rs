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

/// `sweep`, `montecarlo` (whole, and as two shards merged) and `roughness`
/// through the jobs write the command line's bytes.
#[test]
fn the_batch_jobs_write_the_clis_bytes() {
    use trackdyn::batch::{Analysis, Vary};
    use trackdyn::jobs::{Merge, MonteCarlo, Roughness, Sweep};
    let dir = |d: &Path| d.to_str().unwrap().to_string();
    // sweep: two pad stiffnesses of the dipped joint, 20 ms each.
    let (cli, lib) = (tmp("sweep-cli"), tmp("sweep-lib"));
    let zhai = common::analysis("zhai-1996");
    common::trackdyn(&[
        "sweep",
        zhai.to_str().unwrap(),
        "--set",
        "run.duration_s=0.02",
        "--vary",
        "pad.stiffness_n_per_m=100e6,300e6",
        "--quiet",
        "--out",
        &dir(&cli),
    ]);
    let vary = vec![Vary::parse("pad.stiffness_n_per_m=100e6,300e6").unwrap()];
    let req = request("zhai-1996", &["run.duration_s=0.02"], &lib);
    let job = Sweep::new(req, vary, Analysis::Run, Vec::new(), None).unwrap();
    assert_eq!(job.estimate().steps, 2.0 * 1000.0);
    let done = job.execute(&|| {}).unwrap();
    assert_eq!(done.result.points.len(), 2);
    same_files(&cli, &lib);
    // montecarlo: three runs of 2 m of rough track, whole through the CLI;
    // through the jobs as shards 1/2 and 2/2 merged.
    let (cli, lib) = (tmp("mc-cli"), tmp("mc-lib"));
    let (p1, p2) = (tmp("mc-part1"), tmp("mc-part2"));
    let set = ["run.distance_m=2"];
    common::trackdyn(&[
        "montecarlo",
        common::analysis("rough-track-fra4").to_str().unwrap(),
        "--set",
        set[0],
        "--runs",
        "3",
        "--quiet",
        "--out",
        &dir(&cli),
    ]);
    for (shard, out) in [("1/2", &p1), ("2/2", &p2)] {
        let req = request("rough-track-fra4", &set, out);
        let done = MonteCarlo::new(req, 3, 1, Vec::new(), Vec::new(), Some(shard))
            .unwrap()
            .execute(&|| {})
            .unwrap();
        assert!(done.result.stats.is_none() && done.result.shard.is_some());
    }
    let merge = Merge::new(
        &[p2.clone(), p1.clone()],
        lib.clone(),
        FigureStyle::default(),
        Vec::new(),
        vec!["trackdyn".into()],
    )
    .unwrap();
    let done = merge.execute().unwrap();
    assert_eq!(done.result.count(), 3);
    same_files(&cli, &lib);
    // roughness
    let (cli, lib) = (tmp("rough-cli"), tmp("rough-lib"));
    common::trackdyn(&[
        "roughness",
        "--spectrum",
        "fra4",
        "--length-m",
        "50",
        "--quiet",
        "--out",
        &dir(&cli),
    ]);
    let spectrum = trackdyn::jobs::roughness::spectrum_of("fra4").unwrap();
    let (lo, hi) = trackdyn::jobs::roughness::band_of(None, &spectrum).unwrap();
    let generation = trackdyn::model::excitation::profile::Generation {
        spectrum,
        min_wavelength_m: lo,
        max_wavelength_m: hi,
        spacing_m: (lo / 10.0).min(0.05),
        length_m: 50.0,
        start_m: 0.0,
        seed: 1,
        stream: 0,
        method: trackdyn::jobs::roughness::method_of("fft").unwrap(),
        cosines: 1000,
        random_amplitudes: false,
    };
    let job = Roughness::new(
        "fra4",
        generation,
        lib.clone(),
        FigureStyle::default(),
        Limits::default(),
        vec!["trackdyn".into()],
    )
    .unwrap();
    job.check().unwrap();
    job.execute().unwrap();
    same_files(&cli, &lib);
    for d in [
        "sweep-cli",
        "sweep-lib",
        "mc-cli",
        "mc-lib",
        "mc-part1",
        "mc-part2",
        "rough-cli",
        "rough-lib",
    ] {
        let _ = std::fs::remove_dir_all(tmp(d));
    }
}
