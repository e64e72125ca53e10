//! Shards: `--shard K/N` parts of a sweep and of a Monte Carlo study,
//! merged, equal the unsharded study to the last byte; parts that do not
//! make one whole study are refused.
mod common;

use std::path::{Path, PathBuf};

use common::trackdyn;

fn dir(base: &Path, name: &str) -> String {
    base.join(name).to_str().unwrap().to_string()
}

fn same(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(!x.is_empty() && x == y, "{f} differs");
    }
}

#[test]
fn three_shards_merged_equal_the_whole_study() {
    let base: PathBuf =
        std::env::temp_dir().join(format!("trackdyn-shards-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let joint = common::analysis("zhai-1996");
    let sweep = |extra: &[&str], out: &str| {
        let mut args = vec![
            "sweep",
            joint.to_str().unwrap(),
            "--vary",
            "run.speed_kmh=20:80:10",
            "--set",
            "run.dt_s=4e-5",
            "--quiet",
            "--out",
            out,
        ];
        args.extend_from_slice(extra);
        trackdyn(&args);
    };
    sweep(&[], &dir(&base, "full"));
    for k in 1..=3 {
        sweep(
            &["--shard", &format!("{k}/3")],
            &dir(&base, &format!("p{k}")),
        );
    }
    trackdyn(&[
        "merge",
        &dir(&base, "p3"),
        &dir(&base, "p1"),
        &dir(&base, "p2"),
        "--quiet",
        "--out",
        &dir(&base, "merged"),
    ]);
    same(
        &base.join("full"),
        &base.join("merged"),
        &["sweep.csv", "sweep.json", "sweep_forces.svg"],
    );

    let rough = common::analysis("rough-track-fra4");
    let mc = |extra: &[&str], out: &str| {
        let mut args = vec![
            "montecarlo",
            rough.to_str().unwrap(),
            "--runs",
            "5",
            "--seed",
            "3",
            "--set",
            "run.distance_m=5",
            "--sample",
            "pad.stiffness_n_per_m=lognormal:140e6:0.2",
            "--quiet",
            "--out",
            out,
        ];
        args.extend_from_slice(extra);
        trackdyn(&args);
    };
    mc(&[], &dir(&base, "mfull"));
    for k in 1..=3 {
        mc(
            &["--shard", &format!("{k}/3")],
            &dir(&base, &format!("m{k}")),
        );
    }
    trackdyn(&[
        "merge",
        &dir(&base, "m1"),
        &dir(&base, "m2"),
        &dir(&base, "m3"),
        "--quiet",
        "--out",
        &dir(&base, "mmerged"),
    ]);
    same(
        &base.join("mfull"),
        &base.join("mmerged"),
        &["stats.json", "runs.csv", "exceedance.svg", "scenario.toml"],
    );

    // A missing part, and parts of two studies, are refused; nothing written.
    for (parts, words) in [
        (vec!["m1", "m3"], "missing or given twice"),
        (vec!["m1", "p2"], "not a part of the same study"),
    ] {
        let mut args = vec!["merge".to_string()];
        args.extend(parts.iter().map(|p| dir(&base, p)));
        args.extend(["--out".into(), dir(&base, "bad")]);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(words), "{err}");
        assert!(!base.join("bad").join("stats.json").exists());
    }
    let _ = std::fs::remove_dir_all(&base);
}
