//! Every kind of NPY file trackdyn writes, read back by numpy and compared
//! with the CSV beside it (issue 24): a run's history, a profile, modes and
//! shapes, receptances, spectra with the prediction, sweeps of one and two
//! keys, a Monte Carlo with two sampled keys, merged shards, and every NPY
//! of `figures/`. numpy is found as `$TRACKDYN_PYTHON` (CI sets it to a
//! virtual environment with numpy) or `python3`; without numpy the test
//! says so and checks the headers alone, unless `TRACKDYN_REQUIRE_NUMPY` is
//! set, when it fails.
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{analysis, trackdyn};

fn python() -> Option<String> {
    let exe = std::env::var("TRACKDYN_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&exe)
        .args(["-c", "import numpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some(exe);
    }
    assert!(
        std::env::var_os("TRACKDYN_REQUIRE_NUMPY").is_none(),
        "TRACKDYN_REQUIRE_NUMPY is set but {exe} cannot import numpy"
    );
    eprintln!("numpy not found ({exe}): NPY headers checked without numpy");
    None
}

/// The NPY format's own rules, as numpy's reader applies them: magic,
/// version 1.0 or 2.0, header length aligned to 64 with the dict ending in
/// a newline, unique non-empty field names, and a data size that matches
/// the shape and the item size.
fn check_header(path: &Path) {
    let b = std::fs::read(path).unwrap();
    let shown = path.display();
    assert_eq!(&b[..6], b"\x93NUMPY", "{shown}: magic");
    let (hlen, start) = match b[6] {
        1 => (u16::from_le_bytes([b[8], b[9]]) as usize, 10),
        2 => (u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize, 12),
        v => panic!("{shown}: version {v}"),
    };
    assert_eq!((start + hlen) % 64, 0, "{shown}: header not aligned");
    let dict = std::str::from_utf8(&b[start..start + hlen]).unwrap();
    assert!(dict.ends_with('\n'), "{shown}: header end");
    assert!(dict.contains("'fortran_order': False"), "{shown}: {dict}");
    let shape_at = dict.find("'shape': (").unwrap() + 10;
    let shape: Vec<usize> = dict[shape_at..dict[shape_at..].find(')').unwrap() + shape_at]
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse().unwrap())
        .collect();
    let count: usize = shape.iter().product();
    let descr_at = dict.find("'descr': ").unwrap() + 9;
    let itemsize = if dict[descr_at..].starts_with('[') {
        // Structured: [('name', '<f8'), ...].
        let list = &dict[descr_at..dict.find("]").unwrap()];
        let mut names = std::collections::HashSet::new();
        let mut size = 0;
        for field in list.split("), (") {
            let parts: Vec<&str> = field
                .trim_matches(|c| c == '[' || c == '(' || c == ')')
                .split(", ")
                .collect();
            let name = parts[0].trim_matches('\'');
            assert!(!name.is_empty(), "{shown}: empty field name");
            assert!(names.insert(name.to_string()), "{shown}: {name} twice");
            size += type_size(parts[1].trim_matches('\''));
        }
        size
    } else {
        let t = &dict[descr_at + 1..];
        type_size(&t[..t.find('\'').unwrap()])
    };
    assert_eq!(
        b.len() - start - hlen,
        count * itemsize,
        "{shown}: data size for shape {shape:?}"
    );
}

fn type_size(t: &str) -> usize {
    match &t[1..2] {
        "U" => 4 * t[2..].parse::<usize>().unwrap(),
        "b" => 1,
        _ => t[2..].parse().unwrap(),
    }
}

fn npy_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            npy_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "npy") {
            out.push(p);
        }
    }
}

#[test]
fn every_npy_reads_back_in_numpy() {
    let base = std::env::temp_dir().join(format!("trackdyn-npy-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let out = |name: &str| base.join(name).display().to_string();
    let s = |name: &str| analysis(name).display().to_string();
    let (e2, dong, zhai, rough) = (
        s("newton-clark-1979"),
        s("dong-1994"),
        s("zhai-1996"),
        s("rough-track-fra4"),
    );
    let q = "--quiet";
    trackdyn(&[
        "run",
        &e2,
        "--set",
        "run.duration_s=0.02",
        q,
        "--out",
        &out("run"),
    ]);
    trackdyn(&[
        "roughness",
        "--spectrum",
        "fra4",
        "--length-m",
        "200",
        q,
        "--out",
        &out("rough"),
    ]);
    trackdyn(&["modes", &dong, q, "--out", &out("modes")]);
    trackdyn(&[
        "receptance",
        &dong,
        "--points",
        "50",
        q,
        "--out",
        &out("receptance"),
    ]);
    trackdyn(&[
        "spectrum",
        &rough,
        "--set",
        "run.distance_m=20",
        "--predict",
        "--points",
        "20",
        q,
        "--out",
        &out("spectrum"),
    ]);
    trackdyn(&[
        "sweep",
        &zhai,
        "--vary",
        "run.speed_kmh=40,80",
        "--vary",
        "pad.stiffness_n_per_m=1e8,3e8",
        "--set",
        "run.duration_s=0.02",
        q,
        "--out",
        &out("sweep2"),
    ]);
    trackdyn(&[
        "sweep",
        &dong,
        "--vary",
        "pad.stiffness_n_per_m=1e8,3e8",
        "--analysis",
        "modes",
        q,
        "--out",
        &out("sweep_modes"),
    ]);
    let mc = |extra: &[&str], name: &str| {
        let o = out(name);
        let mut a = vec![
            "montecarlo",
            &rough,
            "--runs",
            "4",
            "--set",
            "run.distance_m=3",
            "--sample",
            "pad.stiffness_n_per_m=lognormal:140e6:0.2",
            "--sample",
            "sleeper.mass_kg=normal:120:5",
            q,
            "--out",
            &o,
        ];
        a.extend_from_slice(extra);
        trackdyn(&a);
    };
    mc(&[], "mc");
    mc(&["--shard", "1/2"], "mc1");
    mc(&["--shard", "2/2"], "mc2");
    trackdyn(&[
        "merge",
        &out("mc1"),
        &out("mc2"),
        q,
        "--out",
        &out("merged"),
    ]);

    let figures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("figures");
    let mut files = Vec::new();
    npy_files(&base, &mut files);
    npy_files(&figures, &mut files);
    for want in [
        "history.npy",
        "profile.npy",
        "sweep.npy",
        "runs.npy",
        "spectrum.npy",
    ] {
        assert!(
            files.iter().any(|f| f.ends_with(want)),
            "no {want} among {files:?}"
        );
    }
    for f in &files {
        check_header(f);
    }
    if let Some(py) = python() {
        let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/python/npy_readback.py");
        let o = Command::new(py)
            .arg(script)
            .arg(&base)
            .arg(&figures)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "numpy refused: {}\n{text}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            text.contains(&format!("{} NPY files read back", files.len())),
            "{text}"
        );
    }
    let _ = std::fs::remove_dir_all(&base);
}
