//! Shared helpers for the integration tests.
#![allow(dead_code)]
use std::path::PathBuf;

use trackdyn::scenario::Scenario;
use trackdyn::simulation::{simulate, RunOutput};

pub fn analysis(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("analyses")
        .join(format!("{name}.toml"))
}

pub fn load(name: &str, set: &[&str]) -> Scenario {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Scenario::load(&analysis(name), &set).unwrap_or_else(|e| panic!("{name}: {e}"))
}

pub fn run(name: &str, set: &[&str]) -> RunOutput {
    let sc = load(name, set);
    let model = sc.build().unwrap();
    simulate(&model, &sc.title, &mut |_| {}).unwrap()
}

/// Relative difference |a/b − 1|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}
