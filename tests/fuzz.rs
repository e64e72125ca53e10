//! Hostile scenarios (proptest): the example scenarios mutated — values set
//! to 0, negative, NaN, ±∞, ±1e300, 1e-300, scaled, strings, arrays, tables,
//! booleans; keys deleted or added; whole tables replaced; the text
//! truncated; the same mutations given as `--set` overrides — must never
//! panic. Each case ends in a clean error, or passes parsing, validation,
//! the resource estimate and the model build; a sample of the accepted
//! ones also runs a few hundred steps and every number it reports is finite.
mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use trackdyn::resources::{Limits, GIB};
use trackdyn::scenario::Scenario;

use common::EXAMPLES;

/// Dotted paths (array elements by index) of every value in a table.
fn leaves(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                out.push(p.clone());
                leaves(&p, x, out);
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let p = format!("{prefix}.{i}");
                out.push(p.clone());
                leaves(&p, x, out);
            }
        }
        _ => {}
    }
}

/// The hostile values, as TOML text (for `--set`) and as values.
const HOSTILE: [&str; 22] = [
    "0",
    "-1",
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e-300",
    "0.5",
    "3",
    "1000000",
    "9223372036854775807",
    "-9223372036854775808",
    "\"x\"",
    "\"\"",
    "[1, 2]",
    "[]",
    "true",
    "{}",
    "{ kind = \"roughness\", spectrum = \"fra4\" }",
    "[{ kind = \"rail_indentation\", length_m = 0.1, depth_m = 1e-3 }]",
    "2e-5",
];

#[derive(Debug, Clone)]
enum Mutation {
    /// Set the leaf (index into the leaf list) to a hostile value.
    Set(usize, usize),
    /// Scale a numeric leaf (keeps it physical more often, so that builds
    /// and runs are exercised too).
    Scale(usize, f64),
    /// Delete a key.
    Delete(usize),
    /// Add an unknown key below a leaf's table.
    Add(usize),
}

#[derive(Debug, Clone)]
struct Case {
    example: usize,
    mutations: Vec<Mutation>,
    /// Give the mutations as `--set` overrides instead of editing the file.
    as_overrides: bool,
    /// Truncate the text at this fraction of its length (1 = whole).
    truncate: f64,
    /// Run a few hundred steps if accepted.
    run: bool,
}

fn case() -> impl Strategy<Value = Case> {
    let mutation = prop_oneof![
        4 => (any::<usize>(), 0..HOSTILE.len()).prop_map(|(p, v)| Mutation::Set(p, v)),
        3 => (any::<usize>(), prop_oneof![Just(0.1), Just(0.5), Just(2.0), Just(10.0), Just(1e3), Just(-1.0)])
            .prop_map(|(p, f)| Mutation::Scale(p, f)),
        2 => any::<usize>().prop_map(Mutation::Delete),
        1 => any::<usize>().prop_map(Mutation::Add),
    ];
    (
        0..EXAMPLES.len(),
        prop::collection::vec(mutation, 1..4),
        any::<bool>(),
        prop_oneof![8 => Just(1.0), 1 => 0.0f64..1.0],
        prop::bool::weighted(0.3),
    )
        .prop_map(|(example, mutations, as_overrides, truncate, run)| Case {
            example,
            mutations,
            as_overrides,
            truncate,
            run,
        })
}

fn get_mut<'a>(root: &'a mut toml::Value, path: &str) -> Option<&'a mut toml::Value> {
    let mut v = root;
    for seg in path.split('.') {
        v = match v {
            toml::Value::Table(t) => t.get_mut(seg)?,
            toml::Value::Array(a) => a.get_mut(seg.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(v)
}

fn parse_value(text: &str) -> toml::Value {
    let t: toml::Table = format!("v = {text}").parse().unwrap();
    t["v"].clone()
}

/// The case as scenario text and overrides.
fn materialise(c: &Case, texts: &[String]) -> (String, Vec<String>) {
    let mut root = toml::Value::Table(texts[c.example].parse::<toml::Table>().unwrap());
    let mut paths = Vec::new();
    leaves("", &root, &mut paths);
    let mut overrides = Vec::new();
    for m in &c.mutations {
        let pick = |i: usize| paths[i % paths.len()].clone();
        match m {
            Mutation::Set(p, v) => {
                let path = pick(*p);
                if c.as_overrides {
                    overrides.push(format!("{path}={}", HOSTILE[*v]));
                } else if let Some(x) = get_mut(&mut root, &path) {
                    *x = parse_value(HOSTILE[*v]);
                }
            }
            Mutation::Scale(p, f) => {
                let path = pick(*p);
                if let Some(x) = get_mut(&mut root, &path) {
                    let scaled = match x {
                        toml::Value::Float(v) => Some(toml::Value::Float(*v * f)),
                        toml::Value::Integer(v) => Some(toml::Value::Integer(
                            (*v as f64 * f).round().clamp(-1e18, 1e18) as i64,
                        )),
                        _ => None,
                    };
                    if let Some(s) = scaled {
                        if c.as_overrides {
                            overrides.push(format!("{path}={s}"));
                        } else {
                            *x = s;
                        }
                    }
                }
            }
            Mutation::Delete(p) => {
                let path = pick(*p);
                let (parent, key) = path.rsplit_once('.').unwrap_or(("", &path));
                let target = if parent.is_empty() {
                    Some(&mut root)
                } else {
                    get_mut(&mut root, parent)
                };
                match target {
                    Some(toml::Value::Table(t)) => {
                        t.remove(key);
                    }
                    Some(toml::Value::Array(a)) => {
                        if let Ok(i) = key.parse::<usize>() {
                            if i < a.len() {
                                a.remove(i);
                            }
                        }
                    }
                    _ => {}
                }
            }
            Mutation::Add(p) => {
                let path = pick(*p);
                if c.as_overrides {
                    overrides.push(format!("{path}.bogus_key=1"));
                } else if let Some(toml::Value::Table(t)) = get_mut(&mut root, &path) {
                    t.insert("bogus_key".into(), toml::Value::Integer(1));
                }
            }
        }
    }
    let mut text = toml::to_string(&root).unwrap();
    if c.truncate < 1.0 {
        let mut cut = (text.len() as f64 * c.truncate) as usize;
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        text.truncate(cut);
    }
    (text, overrides)
}

static PARSE_ERRORS: AtomicUsize = AtomicUsize::new(0);
static ACCEPTED: AtomicUsize = AtomicUsize::new(0);
static REFUSED_BY_ESTIMATE: AtomicUsize = AtomicUsize::new(0);
static BUILD_ERRORS: AtomicUsize = AtomicUsize::new(0);
static BUILT: AtomicUsize = AtomicUsize::new(0);
static RUN_ERRORS: AtomicUsize = AtomicUsize::new(0);
static RUN_FINITE: AtomicUsize = AtomicUsize::new(0);

fn all_finite(s: &trackdyn::simulation::summary::RunSummary) -> Result<(), String> {
    let v = serde_value::to_value(s).map_err(|e| e.to_string())?;
    fn walk(v: &serde_value::Value, path: &str) -> Result<(), String> {
        use serde_value::Value as V;
        match v {
            V::F64(x) if !x.is_finite() => Err(format!("{path} = {x}")),
            V::Option(Some(b)) | V::Newtype(b) => walk(b, path),
            V::Seq(a) => a
                .iter()
                .enumerate()
                .try_for_each(|(i, x)| walk(x, &format!("{path}[{i}]"))),
            V::Map(m) => m
                .iter()
                .try_for_each(|(k, x)| walk(x, &format!("{path}.{k:?}"))),
            _ => Ok(()),
        }
    }
    walk(&v, "summary")
}

fn check(c: &Case, texts: &[String]) -> Result<(), TestCaseError> {
    let (text, overrides) = materialise(c, texts);
    let sc = match Scenario::from_toml_str(&text, &overrides, "fuzzed scenario") {
        Ok(sc) => sc,
        Err(e) => {
            // A clean error: one line naming something.
            let msg = e.to_string();
            prop_assert!(!msg.is_empty() && msg.len() < 2000, "message: {msg}");
            PARSE_ERRORS.fetch_add(1, Ordering::Relaxed);
            return Ok(());
        }
    };
    ACCEPTED.fetch_add(1, Ordering::Relaxed);
    // Tests run with tight limits, so that an accepted case builds quickly.
    let limits = Limits {
        max_memory_bytes: 0.25 * GIB,
        max_steps: 5e7,
        max_flops: 1e12,
    };
    if sc.estimate_run().check(&limits, None).is_err() {
        REFUSED_BY_ESTIMATE.fetch_add(1, Ordering::Relaxed);
        return Ok(());
    }
    let mut sim = match sc.build() {
        Ok(sim) => sim,
        Err(e) => {
            if std::env::var("TRACKDYN_FUZZ_VERBOSE").is_ok() {
                eprintln!("build error: {e}");
            }
            BUILD_ERRORS.fetch_add(1, Ordering::Relaxed);
            return Ok(());
        }
    };
    BUILT.fetch_add(1, Ordering::Relaxed);
    if c.run && sim.system.n_dofs() < 4000 {
        sim.settings.steps = sim.settings.steps.min(300);
        match sim.run(&mut []) {
            Ok(out) => {
                prop_assert!(
                    all_finite(&out.summary).is_ok(),
                    "{:?}",
                    all_finite(&out.summary)
                );
                prop_assert!(out.history.data.iter().all(|x| x.is_finite()));
                RUN_FINITE.fetch_add(1, Ordering::Relaxed);
            }
            Err(e) => {
                if std::env::var("TRACKDYN_FUZZ_VERBOSE").is_ok() {
                    eprintln!("run error: {e}\n    {:?} {overrides:?}", c.mutations);
                    if std::env::var("TRACKDYN_FUZZ_VERBOSE").as_deref() == Ok("2") {
                        eprintln!("{}", sc.resolved().to_toml().unwrap_or_default());
                    }
                }
                RUN_ERRORS.fetch_add(1, Ordering::Relaxed);
            }
        }
    }
    Ok(())
}

#[test]
fn mutated_scenarios_never_panic_and_never_give_a_non_finite_result() {
    let texts: Vec<String> = EXAMPLES
        .iter()
        .map(|n| std::fs::read_to_string(common::analysis(n)).unwrap())
        .collect();
    let cases: u32 = std::env::var("TRACKDYN_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    // A fixed seed, so that a failure in CI reproduces: printed, and
    // overridden by TRACKDYN_FUZZ_SEED (a failure also prints the minimal
    // failing case).
    let seed: u64 = std::env::var("TRACKDYN_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_261_217);
    eprintln!("fuzz seed {seed} (TRACKDYN_FUZZ_SEED), {cases} cases (TRACKDYN_FUZZ_CASES)");
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &bytes),
    );
    let result = runner.run(&case(), |c| check(&c, &texts));
    let n = |a: &AtomicUsize| a.load(Ordering::Relaxed);
    eprintln!(
        "{cases} cases: {} clean errors in parsing or validation, {} accepted; of these {} refused by the resource estimate, {} failed to build with a clean error, {} built; runs: {} finite results, {} clean errors",
        n(&PARSE_ERRORS),
        n(&ACCEPTED),
        n(&REFUSED_BY_ESTIMATE),
        n(&BUILD_ERRORS),
        n(&BUILT),
        n(&RUN_FINITE),
        n(&RUN_ERRORS)
    );
    if let Err(e) = result {
        panic!("seed {seed}: {e}");
    }
}

/// Hostile values of the numeric options of the new commands, as text.
const HOSTILE_ARGS: [&str; 18] = [
    "0",
    "-1",
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e-300",
    "0.5",
    "3",
    "1e6",
    "18446744073709551615",
    "-0",
    "x",
    "",
    "1:0",
    "0:0:0",
    "1e-9",
];

/// Hostile values of the integer options (`--cosines`, `--seed`,
/// `--points`, `--runs`): clap refuses the others before trackdyn sees them.
const HOSTILE_COUNTS: [&str; 7] = [
    "0",
    "1",
    "2",
    "3",
    "100000",
    "1000000000",
    "18446744073709551615",
];

/// Whether an option takes an integer.
fn integer_option(name: &str) -> bool {
    matches!(name, "--cosines" | "--seed" | "--points" | "--runs")
}

/// One command line of `roughness`, `spectrum`, `sweep`, `montecarlo` or
/// `merge` with hostile argument values (in `dir` for outputs).
fn command_case(pick: &[usize], dir: &std::path::Path) -> Vec<String> {
    let h = |i: usize| HOSTILE_ARGS[pick[i] % HOSTILE_ARGS.len()].to_string();
    let value = |opt: &str, i: usize| {
        if integer_option(opt) {
            HOSTILE_COUNTS[pick[i] % HOSTILE_COUNTS.len()].to_string()
        } else {
            h(i)
        }
    };
    let a = |n: &str| common::analysis(n).display().to_string();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<String>>();
    let out = dir.join("out").display().to_string();
    // Two of `opts`, drawn, each with a hostile value.
    let two_options = |c: &mut Vec<String>, opts: &[&str]| {
        for k in 0..2 {
            let opt = opts[pick[3 + k] % opts.len()];
            c.push(opt.into());
            c.push(value(opt, 5 + k));
        }
    };
    let mut c = match pick[0] % 5 {
        0 => {
            let opts = [
                "--length-m",
                "--start-m",
                "--dx-m",
                "--band-m",
                "--cosines",
                "--seed",
            ];
            let mut c = s(&[
                "roughness",
                "--spectrum",
                ["fra4", "german_high", "iso3095", "fra1+x"][pick[1] % 4],
            ]);
            c.extend(s(&["--method", ["fft", "cosines", "x"][pick[2] % 3]]));
            two_options(&mut c, &opts);
            c
        }
        1 => {
            let opts = [
                "--segment-s",
                "--settle-s",
                "--f-min-hz",
                "--f-max-hz",
                "--prominence-db",
                "--points",
            ];
            let mut c = s(&[
                "spectrum",
                &a("rough-track-fra4"),
                "--set",
                "run.distance_m=3",
            ]);
            if pick[1].is_multiple_of(2) {
                c.push("--predict".into());
            }
            two_options(&mut c, &opts);
            c
        }
        2 => {
            let keys = [
                "run.speed_kmh",
                "pad.stiffness_n_per_m",
                "track.sleepers",
                "x.y",
                "run.speed_kmh\u{a}",
            ];
            let values = [
                "40:80:20",
                "1:2:1e-300",
                "1e300:1e301:1",
                "nan,1",
                "40,,80",
                "a,b",
                "80:40:10",
                "40",
            ];
            let mut c = s(&["sweep", &a("zhai-1996"), "--set", "run.duration_s=0.005"]);
            c.push("--vary".into());
            c.push(format!(
                "{}={}",
                keys[pick[1] % keys.len()],
                values[pick[2] % values.len()]
            ));
            if pick[3].is_multiple_of(2) {
                c.push("--vary".into());
                c.push(format!(
                    "{}={}",
                    keys[pick[4] % keys.len()],
                    values[pick[5] % values.len()]
                ));
            }
            c.extend(s(&["--analysis", ["run", "modes", "x"][pick[6] % 3]]));
            c
        }
        3 => {
            let dists = [
                "lognormal:140e6:0.2",
                "normal:nan:1",
                "uniform:2:1",
                "x:1:2",
                "lognormal:0:0",
                "normal:1e300:1e300",
                "uniform:0:1e-300",
            ];
            let mut c = s(&[
                "montecarlo",
                &a("rough-track-fra4"),
                "--set",
                "run.distance_m=1",
            ]);
            c.extend(s(&["--runs", &value("--runs", 1)]));
            c.extend(s(&["--seed", &value("--seed", 2)]));
            c.push("--sample".into());
            c.push(format!(
                "pad.stiffness_n_per_m={}",
                dists[pick[3] % dists.len()]
            ));
            if pick[4].is_multiple_of(3) {
                c.extend(s(&[
                    "--shard",
                    ["1/2", "0/2", "3/2", "1/0", "x"][pick[5] % 5],
                ]));
            }
            c
        }
        _ => {
            // Parts that do not make a study: none, a run, a missing
            // directory, the same part twice.
            let run = dir.join("run").display().to_string();
            let missing = dir.join("missing").display().to_string();
            let parts: Vec<String> = match pick[1] % 4 {
                0 => vec![],
                1 => vec![run.clone()],
                2 => vec![missing],
                _ => vec![run.clone(), run],
            };
            let mut c = s(&["merge"]);
            c.extend(parts);
            c
        }
    };
    // Legitimate long work is refused by the estimate, so that each case
    // takes seconds: 2e6 steps, 20 GFLOP.
    match c[0].as_str() {
        "spectrum" | "sweep" | "montecarlo" => c.extend(s(&["--max-steps", "2e6"])),
        "roughness" => c.extend(s(&["--max-gflop", "20"])),
        _ => {}
    }
    c.extend(s(&["--quiet", "--out", &out]));
    c
}

/// What a command line may end in: exit 0 with a published, parseable,
/// finite output; or exit 1 (or clap's 2) with one `error:` line. Never a
/// panic, a signal, a hang, or staging files left beside `--out`.
fn run_case(args: &[String], dir: &std::path::Path) -> Result<&'static str, String> {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if start.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            return Err(format!("{args:?}: still running after 60 s"));
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    let mut err = String::new();
    use std::io::Read as _;
    let _ = child.stderr.take().unwrap().read_to_string(&mut err);
    let out = dir.join("out");
    let left: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| e.to_string())?
        .filter_map(|e| {
            let n = e.ok()?.file_name().to_string_lossy().to_string();
            (n.contains("staging") || n.ends_with(".lock")).then_some(n)
        })
        .collect();
    if !left.is_empty() {
        return Err(format!("{args:?}: left {left:?}"));
    }
    if err.contains("panicked") || err.contains("RUST_BACKTRACE") {
        return Err(format!("{args:?}: panic «{err}»"));
    }
    match status.code() {
        Some(0) => {
            let json = [
                "summary.json",
                "stats.json",
                "sweep.json",
                "spectrum.json",
                "part.json",
            ]
            .iter()
            .map(|f| out.join(f))
            .find(|p| p.exists())
            .ok_or_else(|| format!("{args:?}: exit 0 without a summary in {}", out.display()))?;
            let text = std::fs::read_to_string(&json).map_err(|e| e.to_string())?;
            serde_json::from_str::<serde_json::Value>(&text)
                .map_err(|e| format!("{args:?}: {} does not parse: {e}", json.display()))?;
            let toml_path = out.join("scenario.toml");
            if toml_path.exists() {
                let t = std::fs::read_to_string(&toml_path).map_err(|e| e.to_string())?;
                t.parse::<toml::Table>()
                    .map_err(|e| format!("{args:?}: scenario.toml does not parse: {e}"))?;
            }
            let _ = std::fs::remove_dir_all(&out);
            Ok("accepted")
        }
        Some(1) => {
            let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error: ")).collect();
            if errors.len() != 1 {
                return Err(format!(
                    "{args:?}: exit 1 with {} error lines «{err}»",
                    errors.len()
                ));
            }
            if out.exists() {
                return Err(format!("{args:?}: failed but published {}", out.display()));
            }
            Ok("refused")
        }
        Some(2) => {
            if std::env::var_os("TRACKDYN_FUZZ_SHOW").is_some() {
                eprintln!("{args:?}: {}", err.lines().next().unwrap_or(""));
            }
            Ok("refused by clap")
        }
        c => Err(format!("{args:?}: exit {c:?} «{err}»")),
    }
}

#[test]
fn hostile_command_arguments_end_cleanly() {
    let cases: u32 = std::env::var("TRACKDYN_FUZZ_COMMANDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let seed: u64 = std::env::var("TRACKDYN_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_261_217);
    eprintln!(
        "command fuzz seed {seed} (TRACKDYN_FUZZ_SEED), {cases} cases (TRACKDYN_FUZZ_COMMANDS)"
    );
    let dir = std::env::temp_dir().join(format!("trackdyn-fuzz-cmd-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // A finished run, for merge to be given as a part.
    common::trackdyn(&[
        "run",
        common::analysis("dong-1994").to_str().unwrap(),
        "--set",
        "run.duration_s=0.005",
        "--quiet",
        "--out",
        dir.join("run").to_str().unwrap(),
    ]);
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    bytes[8] = 1; // a stream of its own, apart from the scenario fuzz
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            // A failing command line is reported as drawn: shrinking would
            // rerun hundreds of processes.
            max_shrink_iters: 0,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &bytes),
    );
    let counts = std::sync::Mutex::new(std::collections::BTreeMap::<String, usize>::new());
    let result = runner.run(&proptest::collection::vec(0usize..1000, 8), |pick| {
        let args = command_case(&pick, &dir);
        let class = run_case(&args, &dir).map_err(TestCaseError::fail)?;
        *counts
            .lock()
            .unwrap()
            .entry(format!("{} {class}", args[0]))
            .or_default() += 1;
        Ok(())
    });
    eprintln!("{cases} command lines: {:?}", counts.lock().unwrap());
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(e) = result {
        panic!("seed {seed}: {e}");
    }
}
