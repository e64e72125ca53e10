//! Monte Carlo studies: reproducible from the master seed on any thread
//! count, each run's realisation fixed by its index, the statistics files.
mod common;

use std::process::Command;

use trackdyn::batch::MonteCarlo;

fn study(threads: &str, out: &std::path::Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .env("RAYON_NUM_THREADS", threads)
        .args([
            "montecarlo",
            common::analysis("rough-track-fra4").to_str().unwrap(),
            "--runs",
            "6",
            "--seed",
            "42",
            "--set",
            "run.distance_m=8",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(status.success());
}

#[test]
fn the_same_seed_gives_the_same_bytes_on_one_and_two_threads() {
    let base = std::env::temp_dir().join(format!("trackdyn-mc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (one, two) = (base.join("one"), base.join("two"));
    study("1", &one);
    study("2", &two);
    for f in ["stats.json", "runs.csv"] {
        let (a, b) = (
            std::fs::read(one.join(f)).unwrap(),
            std::fs::read(two.join(f)).unwrap(),
        );
        assert!(!a.is_empty() && a == b, "{f} differs");
    }
    for f in [
        "exceedance.png",
        "histogram.svg",
        "scenario.toml",
        "run.json",
    ] {
        assert!(one.join(f).exists(), "{f}");
    }
    let stats: serde_json::Value =
        serde_json::from_slice(&std::fs::read(one.join("stats.json")).unwrap()).unwrap();
    let m = &stats["max_contact_force_n"];
    assert_eq!(m["n"], 6);
    let (mean, lo, hi) = (
        m["mean"]["value"].as_f64().unwrap(),
        m["mean"]["ci95"][0].as_f64().unwrap(),
        m["mean"]["ci95"][1].as_f64().unwrap(),
    );
    assert!(lo < mean && mean < hi);
    let _ = std::fs::remove_dir_all(&base);
}

/// A run's realisation depends on the master seed and its index only: runs
/// 3–5 done alone equal runs 3–5 of the whole study (what shards rely on),
/// and another master seed gives other profiles.
#[test]
fn a_run_is_fixed_by_its_index() {
    let path = common::analysis("rough-track-fra4");
    let mc = MonteCarlo {
        runs: 6,
        seed: 42,
        set: vec!["run.distance_m=4".into()],
    };
    let all = mc.run(&path, 0..6, &|| {}).unwrap();
    let part = mc.run(&path, 3..6, &|| {}).unwrap();
    assert_eq!(&all[3..], &part[..]);
    assert!(all.windows(2).all(|w| w[0].seeds != w[1].seeds));
    let other = MonteCarlo {
        seed: 43,
        ..mc.clone()
    };
    assert_ne!(other.seed_of(0, 0), mc.seed_of(0, 0));
    assert_ne!(
        all[0].max_contact_force_n,
        other.run(&path, 0..1, &|| {}).unwrap()[0].max_contact_force_n
    );
}
