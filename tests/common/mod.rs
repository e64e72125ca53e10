//! Shared helpers for the integration tests.
#![allow(dead_code)]
use std::path::PathBuf;

use trackdyn::scenario::Scenario;
use trackdyn::simulation::RunOutput;

/// Every example scenario of `analyses/`.
pub const EXAMPLES: [&str; 5] = [
    "dong-1994",
    "newton-clark-1979",
    "fermer-nielsen-1995",
    "zhai-1996",
    "rough-track-fra4",
];

pub fn analysis(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("analyses")
        .join(format!("{name}.toml"))
}

pub fn load(name: &str, set: &[&str]) -> Scenario {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Scenario::load(&analysis(name), &set).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Run `trackdyn <command> <analysis> <extra…> --quiet --out <temp dir>`
/// (which must succeed); the output directory.
pub fn cli_into(command: &str, name: &str, extra: &[&str], tag: &str) -> PathBuf {
    cli_output(command, name, extra, tag).0
}

/// As [`cli_into`], with the command's output (stdout, stderr).
pub fn cli_output(
    command: &str,
    name: &str,
    extra: &[&str],
    tag: &str,
) -> (PathBuf, std::process::Output) {
    let out = std::env::temp_dir().join(format!("trackdyn-{tag}-{}", std::process::id()));
    let scenario = analysis(name);
    let mut args = vec![command, scenario.to_str().unwrap()];
    args.extend_from_slice(extra);
    args.extend(["--quiet", "--out", out.to_str().unwrap()]);
    let o = trackdyn(&args);
    (out, o)
}

/// The error message of loading `name` with `set` (which must fail).
pub fn load_err(name: &str, set: &[&str]) -> String {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    match Scenario::load(&analysis(name), &set) {
        Ok(_) => panic!("{name} with {set:?} loaded"),
        Err(e) => e.to_string(),
    }
}

/// The error message of building `name` with `set` (which loads, and must
/// fail to build).
#[allow(dead_code)]
pub fn build_err(name: &str, set: &[&str]) -> String {
    match load(name, set).build() {
        Ok(_) => panic!("{name} with {set:?} built"),
        Err(e) => e.to_string(),
    }
}

pub fn run(name: &str, set: &[&str]) -> RunOutput {
    load(name, set).build().unwrap().run(&mut []).unwrap()
}

/// Relative difference |a/b − 1|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// Overrides that remove every damper of the Table 4 scenario.
#[allow(unused_imports)]
pub use trackdyn::jobs::validate::cases::UNDAMPED;

/// Roots λ = ω² of det(K − λ M) = 0 for a 2-DOF system with diagonal M.
pub fn two_dof(m1: f64, m2: f64, k11: f64, k12: f64, k22: f64) -> [f64; 2] {
    let (a, b, c) = (m1 * m2, -(k11 * m2 + k22 * m1), k11 * k22 - k12 * k12);
    let hi = (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    [c / (a * hi), hi]
}

/// Closed-form ω² (ascending) of the wagon with its wheels held: body
/// bounce with the bogies in phase, body pitch with the bogies in antiphase
/// (two 2-DOF systems) and the two bogie pitch modes.
pub fn rigid_track_omega2(w: &trackdyn::model::wagon::WagonSpec) -> [f64; 6] {
    let s = w.rail_share;
    // The body mass the model carries (set by `static_wheel_load_n` where
    // the scenario gives it, tests/static_load.rs), the pitch inertia
    // scaled with it; g = 9.81 m/s², the scenarios' default.
    let body = w.body_mass_for(9.81).unwrap();
    let (mc, jc, mb, jb) = (
        s * body,
        s * w.body_pitch_inertia_kg_m2 * body / w.body_mass_kg,
        s * w.bogie_mass_kg,
        s * w.bogie_pitch_inertia_kg_m2,
    );
    let (ksc, kpr) = (w.secondary_stiffness_n_per_m, w.primary_stiffness_n_per_m);
    let (lc, lw) = (w.bogie_centre_distance_m / 2.0, w.wheelset_base_m / 2.0);
    let bounce = two_dof(mc, 2.0 * mb, 2.0 * ksc, -2.0 * ksc, 2.0 * ksc + 4.0 * kpr);
    let pitch = two_dof(
        jc,
        2.0 * mb,
        2.0 * ksc * lc * lc,
        -2.0 * ksc * lc,
        2.0 * ksc + 4.0 * kpr,
    );
    let bogie_pitch = 2.0 * kpr * lw * lw / jb;
    let mut e = [
        bounce[0],
        bounce[1],
        pitch[0],
        pitch[1],
        bogie_pitch,
        bogie_pitch,
    ];
    e.sort_by(f64::total_cmp);
    e
}

/// Run the `trackdyn` binary; panics with its stderr unless it succeeds.
pub fn trackdyn(args: &[&str]) -> std::process::Output {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "trackdyn {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}
