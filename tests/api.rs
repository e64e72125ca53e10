//! The library API: a model built in Rust equals the scenario file's; the
//! caller drives the loop; observers stop runs; outputs are reproducible
//! from their provenance and identical run to run.
mod common;

#[path = "../examples/example2.rs"]
mod example2;

use trackdyn::solver::newmark::Newmark;
use trackdyn::solver::observe::{Control, StepView, StopAt};
use trackdyn::solver::statics::static_equilibrium;

#[test]
fn a_model_built_in_rust_equals_the_scenario_file() {
    let from_file = common::run("newton-clark-1979", &[]);
    let from_code = example2::example2().unwrap().run(&mut []).unwrap();
    // Same summary to the last bit (titles aside: the file's has no values).
    let a = serde_json::to_value(&from_file.summary).unwrap();
    let b = serde_json::to_value(&from_code.summary).unwrap();
    for (k, v) in a.as_object().unwrap() {
        assert_eq!(v, &b[k], "summary field {k} differs");
    }
    assert_eq!(from_file.history.data, from_code.history.data);
    assert_eq!(
        from_file.history.sample_interval_s,
        from_code.history.sample_interval_s
    );
    assert_eq!(from_code.history.sample_interval_s, 1e-4);
}

#[test]
fn the_caller_drives_the_loop_and_observers_stop_it() {
    let sim = common::load("dong-1994", &["run.duration_s=0.02"])
        .build()
        .unwrap();
    // A StopAt observer ends the run at the step at 7 ms (Δt = 2e-5 s).
    let out = sim.run(&mut [&mut StopAt { time_s: 7e-3 }]).unwrap();
    assert!(out.summary.stopped_early);
    assert_eq!(out.summary.steps, 350);
    assert!((out.final_state.t - 7e-3).abs() < 1e-12);
    // Progress is an observer too: a closure counting steps.
    let mut seen = Vec::new();
    let mut count = |v: &StepView<'_>| {
        if v.step().is_multiple_of(250) {
            seen.push(v.step());
        }
        Control::Continue
    };
    let full = sim.run(&mut [&mut count]).unwrap();
    assert!(!full.summary.stopped_early);
    assert_eq!(seen, vec![0, 250, 500, 750, 1000]);
    // The same loop by hand: step() by step() gives the same state as run().
    let sys = &sim.system;
    let mut a = Newmark::new(
        sys.clone(),
        sim.settings.newmark,
        static_equilibrium(sys).unwrap(),
    )
    .unwrap();
    for _ in 0..300 {
        a.step().unwrap();
    }
    let mut b = Newmark::new(
        sys.clone(),
        sim.settings.newmark,
        static_equilibrium(sys).unwrap(),
    )
    .unwrap();
    let o = b.run(300, &mut []).unwrap();
    assert_eq!(o.steps, 300);
    assert_eq!(a.state(), b.state());
    assert_eq!(a.steps_done(), 300);
}

use common::trackdyn;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("trackdyn-api-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn files(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn rerunning_the_resolved_scenario_reproduces_the_run() {
    let a = tmp("first");
    let b = tmp("again");
    trackdyn(&[
        "run",
        common::analysis("fermer-nielsen-1995").to_str().unwrap(),
        "--quiet",
        "--out",
        a.to_str().unwrap(),
        "--set",
        "run.speed_kmh=60",
        "--set",
        "run.duration_s=0.06",
    ]);
    let resolved = std::fs::read_to_string(a.join("scenario.toml")).unwrap();
    assert!(resolved.contains("speed_kmh = 60"), "{resolved}");
    assert!(resolved.contains("start_position_m ="));
    trackdyn(&[
        "run",
        a.join("scenario.toml").to_str().unwrap(),
        "--quiet",
        "--out",
        b.to_str().unwrap(),
    ]);
    for f in ["summary.json", "history.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    // Provenance: the resolved values, overrides, positions.
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["overrides"][0], "run.speed_kmh=60");
    assert_eq!(run["leading_wheel"], 4);
    assert!(run["monitored_sleeper"]["index"].as_u64().is_some());
    assert!(run["excitations"][0]["position_m"].as_f64().is_some());
    assert!(run["version"].as_str().is_some());
    // Titles come from the resolved values, not from the file's text.
    let summary = std::fs::read_to_string(a.join("summary.json")).unwrap();
    assert!(
        summary.contains("60 km/h") && !summary.contains("70 km/h"),
        "{summary}"
    );
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn two_identical_runs_give_identical_bytes() {
    let dir = tmp("twice");
    let copy = tmp("twice-copy");
    let scenario = common::analysis("newton-clark-1979");
    let args = [
        "run",
        scenario.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "run.duration_s=0.03",
    ];
    trackdyn(&args);
    std::fs::create_dir_all(&copy).unwrap();
    for f in files(&dir) {
        std::fs::copy(dir.join(&f), copy.join(&f)).unwrap();
    }
    trackdyn(&args);
    assert_eq!(files(&dir), files(&copy));
    for f in files(&dir) {
        if f == "timing.json" {
            continue;
        }
        assert_eq!(
            std::fs::read(dir.join(&f)).unwrap(),
            std::fs::read(copy.join(&f)).unwrap(),
            "{f} differs between two identical runs"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&copy);
}

/// A sweep point two ways: the TOML route (`trackdyn sweep` loads the file
/// with the point's value as an override) and a program's route (the base
/// scenario's `ModelSpec` varied in Rust and planned by the library's
/// planner, as a study that builds its models in code would). The two
/// runs agree to the last bit.
#[test]
fn a_sweep_point_from_a_varied_model_spec_equals_the_toml_route() {
    use trackdyn::batch::{Analysis, Sweep, Vary};
    use trackdyn::simulation::{Plan, RunSettings, Simulation};
    let path = common::analysis("zhai-1996");
    let sweep = Sweep {
        vary: vec![Vary::parse("pad.stiffness_n_per_m=90e6,300e6").unwrap()],
        analysis: Analysis::Run,
        set: vec!["run.duration_s=0.05".into()],
    };
    let by_toml = sweep.scenario(&path, &[300e6]).unwrap().build().unwrap();
    let base = trackdyn::scenario::Scenario::load(&path, &sweep.set).unwrap();
    let mut spec = base.model.clone();
    assert_ne!(spec.support.pad.stiffness_n_per_m, 300e6);
    spec.support.pad.stiffness_n_per_m = 300e6;
    let plan = Plan::new(&spec, &base.run_request());
    let dt = base.run.dt_s;
    let by_spec = Simulation {
        title: base.title.clone(),
        subtitle: base.subtitle(),
        system: spec.build(&plan.operation).unwrap(),
        settings: RunSettings {
            steps: plan.steps(dt),
            monitor_sleeper: plan.monitor_sleeper,
            ..base.settings()
        },
    };
    assert_eq!(by_spec.settings.steps, 2500);
    let (a, b) = (by_toml.run(&mut []).unwrap(), by_spec.run(&mut []).unwrap());
    assert_eq!(a.history.data, b.history.data);
    assert_eq!(
        serde_json::to_value(&a.summary).unwrap(),
        serde_json::to_value(&b.summary).unwrap()
    );
    // The stiffer pads changed the run (the comparison is not of two
    // copies of the base).
    let soft = sweep.scenario(&path, &[90e6]).unwrap().build().unwrap();
    let c = soft.run(&mut []).unwrap();
    assert_ne!(c.summary.max_contact_force_n, a.summary.max_contact_force_n);
}
