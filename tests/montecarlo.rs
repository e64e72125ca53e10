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
        sample: Vec::new(),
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

/// Parameters drawn per run (`--sample`): Example 4's dipped joint (no
/// roughness) with a log-normal pad stiffness (mean 44 MN/m, cov 0.3). A
/// run's value is fixed by the seed and its index, is the scenario's pad
/// stiffness, and a stiffer pad gives a larger P1 (the run's largest
/// force): its correlation with the draw over 6 runs exceeds 0.9, as
/// `stats.json` reports it. P2, read after the P1 pulse, rises with the
/// pad too (correlation above 0.9; before December 2026 it was read on
/// the P1 pulse and stayed at 114.4–114.5 kN). On rough
/// track the roughness seeds do not change when a parameter is sampled.
#[test]
fn sampled_parameters() {
    use trackdyn::batch::{monte_carlo_stats, Sample};
    let joint = common::analysis("zhai-1996");
    let sample = vec![Sample::parse("pad.stiffness_n_per_m=lognormal:44e6:0.3").unwrap()];
    let mc = MonteCarlo {
        runs: 6,
        seed: 7,
        set: vec!["run.dt_s=4e-5".into()],
        sample: sample.clone(),
    };
    let runs = mc.run(&joint, 0..6, &|| {}).unwrap();
    for r in &runs {
        assert!(r.seeds.is_empty());
        assert_eq!(r.parameters, vec![mc.parameter_of(r.run, 0)]);
        let (sc, _, _) = mc.scenario(&joint, r.run).unwrap();
        let text = sc.resolved().to_toml().unwrap();
        let value: toml::Value = toml::from_str(&text).unwrap();
        assert_eq!(
            value["pad"]["stiffness_n_per_m"].as_float().unwrap(),
            r.parameters[0]
        );
    }
    let stats = monte_carlo_stats(mc.seed, &mc.sample, &runs);
    let p = &stats.parameters[0];
    let p1: Vec<f64> = runs.iter().map(|r| r.max_contact_force_n).collect();
    let k: Vec<f64> = runs.iter().map(|r| r.parameters[0]).collect();
    let c = trackdyn::batch::sample::correlation(&k, &p1);
    let p2: Vec<f64> = runs.iter().filter_map(|r| r.p2_max_n).collect();
    eprintln!(
        "pad stiffness {:?} MN/m; largest force {:?} kN; correlation {c:.3}; P2 {:?} kN",
        k.iter().map(|v| (v / 1e6).round()).collect::<Vec<_>>(),
        p1.iter()
            .map(|v| (v / 1e2).round() / 10.0)
            .collect::<Vec<_>>(),
        p2.iter()
            .map(|v| (v / 1e2).round() / 10.0)
            .collect::<Vec<_>>(),
    );
    assert!(c > 0.9, "{c}");
    assert_eq!(p2.len(), k.len());
    let c2 = trackdyn::batch::sample::correlation(&k, &p2);
    assert!(c2 > 0.9, "P2 against the pad stiffness: {c2}");
    assert_eq!(p.correlation_with_max_contact_force, Some(c));
    assert_eq!(p.sample.as_ref().unwrap().n, 6);

    let rough = common::analysis("rough-track-fra4");
    let plain = MonteCarlo {
        runs: 2,
        seed: 42,
        set: vec!["run.distance_m=4".into()],
        sample: Vec::new(),
    };
    let with = MonteCarlo {
        sample,
        ..plain.clone()
    };
    assert_eq!(
        plain.scenario(&rough, 1).unwrap().1,
        with.scenario(&rough, 1).unwrap().1
    );
    // A sampled value that breaks a rule names the run and the rule.
    let bad = MonteCarlo {
        sample: vec![Sample::parse("pad.stiffness_n_per_m=normal:1e6:1e8").unwrap()],
        ..plain
    };
    let errors: Vec<String> = (0..20)
        .filter_map(|i| bad.scenario(&rough, i).err().map(|e| e.to_string()))
        .collect();
    assert!(!errors.is_empty());
    assert!(
        errors[0].contains("Monte Carlo run") && errors[0].contains("pad.stiffness_n_per_m"),
        "{}",
        errors[0]
    );
}
