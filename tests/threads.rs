//! The same scenario gives the same bytes on 1 and 2 threads, for every
//! command (only `timing.json` and the command line in `run.json` differ).
mod common;

use std::path::Path;
use std::process::Command;

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p.strip_prefix(dir).unwrap().display().to_string();
            let bytes = std::fs::read(&p).unwrap();
            match rel.as_str() {
                "timing.json" => continue,
                // The command line names the output folder.
                "run.json" => {
                    let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                    v["command"] = serde_json::Value::Null;
                    out.push((rel, v.to_string().into_bytes()));
                }
                _ => out.push((rel, bytes)),
            }
        }
    }
    out.sort();
    out
}

fn run_with_threads(threads: &str, args: &[&str], out: &Path) -> Vec<(String, Vec<u8>)> {
    let status = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(args)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .env("RAYON_NUM_THREADS", threads)
        .status()
        .unwrap();
    assert!(status.success(), "{args:?} on {threads} threads");
    files(out)
}

#[test]
fn run_modes_and_receptance_are_byte_identical_on_one_and_two_threads() {
    let ex2 = common::analysis("newton-clark-1979").display().to_string();
    let rough = common::analysis("rough-track-fra4").display().to_string();
    let jobs: [Vec<&str>; 3] = [
        vec!["run", &rough, "--set", "run.distance_m=20"],
        vec![
            "modes",
            &ex2,
            "--set",
            "track.sleepers=60",
            "--set",
            "excitation=[]",
        ],
        vec!["receptance", &ex2, "--points", "300"],
    ];
    for (k, args) in jobs.iter().enumerate() {
        let base =
            std::env::temp_dir().join(format!("trackdyn-threads-{k}-{}", std::process::id()));
        let one = run_with_threads("1", args, &base.join("one"));
        let two = run_with_threads("2", args, &base.join("two"));
        assert_eq!(one.len(), two.len(), "{args:?}");
        for ((na, a), (nb, b)) in one.iter().zip(&two) {
            assert_eq!(na, nb);
            assert!(a == b, "{}: {na} differs between 1 and 2 threads", args[0]);
        }
        eprintln!(
            "{}: {} files identical on 1 and 2 threads",
            args[0],
            one.len()
        );
        let _ = std::fs::remove_dir_all(&base);
    }
}
