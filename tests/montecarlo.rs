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
    let stats = monte_carlo_stats(
        mc.seed,
        &mc.sample,
        &[trackdyn::batch::Quantity::MaxContactForce],
        &runs,
    );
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

/// `--quantity p2` on Example 4's joint with a sampled pad stiffness: the
/// statistics in `stats.json` are those of `runs.csv`'s `p2_max_n` column
/// (mean, sample std, min, max, median computed here), `stats.md` gives
/// them, figures `exceedance_p2_max_n` and `histogram_p2_max_n` are
/// written, and P2 correlates with the pad stiffness. A log-normal of
/// mean 44 (N/m: a unit slip for 44 MN/m) and a cov of 1.5 are warned
/// about.
#[test]
fn a_chosen_quantity_has_the_statistics_of_its_column() {
    let out = std::env::temp_dir().join(format!("trackdyn-mc-q-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let run = |sample: &str, out: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_trackdyn"))
            .args([
                "montecarlo",
                common::analysis("zhai-1996").to_str().unwrap(),
                "--runs",
                "5",
                "--sample",
                sample,
                "--quantity",
                "p2",
                "--quantity",
                "max_contact_force_n",
                "--set",
                "run.dt_s=4e-5",
                "--set",
                "run.distance_m=1.5",
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap()
    };
    let o = run("pad.stiffness_n_per_m=lognormal:44e6:0.3", &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "p2_max_n").unwrap();
    let mut p2: Vec<f64> = lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect();
    let n = p2.len() as f64;
    let mean = p2.iter().sum::<f64>() / n;
    let std = (p2.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    p2.sort_by(f64::total_cmp);
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    let q = &stats["quantities"][0];
    assert_eq!(q["quantity"], "p2_max_n");
    assert_eq!(q["runs_with_value"], 5);
    let s = &q["summary"];
    // runs.csv holds 10 significant digits: each value within 5e-10 of
    // its size, and so are the statistics (absolutely).
    let tol = 1e-9 * p2[4];
    for (got, want) in [
        (&s["mean"]["value"], mean),
        (&s["std"], std),
        (&s["min"], p2[0]),
        (&s["max"], p2[4]),
        (&s["percentiles"][0][1]["value"], p2[2]),
    ] {
        assert!(
            (got.as_f64().unwrap() - want).abs() < tol,
            "{got} vs {want}"
        );
    }
    assert!(q["correlations"][0].as_f64().unwrap() > 0.9, "{q}");
    assert_eq!(stats["quantities"][1]["quantity"], "max_contact_force_n");
    let md = std::fs::read_to_string(out.join("stats.md")).unwrap();
    assert!(md.contains("### largest P2 (`p2_max_n`, kN)"), "{md}");
    assert!(
        md.contains(&format!("| mean [95 % CI] | {:.4} [", mean / 1e3)),
        "{md}"
    );
    for f in [
        "exceedance_p2_max_n.png",
        "histogram_p2_max_n.svg",
        "exceedance.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // A unit slip and a wide distribution: warned (stderr, stats.json).
    let slip = out.with_extension("slip");
    let o = run("pad.stiffness_n_per_m=lognormal:44:1.5", &slip);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(
        stderr.contains("coefficient of variation 1.500 above 1")
            && stderr
                .contains("5 of 5 draws lie outside 1e4–1e11, the plausible range of a stiffness"),
        "{stderr}"
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(slip.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["warnings"].as_array().unwrap().len(), 2);
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&slip);
}
