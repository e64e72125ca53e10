//! The time step compiled for AVX2 (chosen at run time on a processor that
//! has it) gives the same bytes as the baseline x86-64 copy, selected with
//! `TRACKDYN_NO_AVX2`: the five examples' `history.csv`, `history.npy` and
//! `summary.json` at `record_every = 1`, every step recorded. (On a
//! processor without AVX2 both runs take the baseline copy.)
mod common;

use std::path::PathBuf;

fn run(name: &str, set: &[&str], no_avx2: bool) -> PathBuf {
    let out = std::env::temp_dir().join(format!(
        "trackdyn-simd-{name}-{}-{}",
        no_avx2,
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"));
    cmd.arg("run")
        .arg(common::analysis(name))
        .args(["--set", "output.record_every=1", "--quiet", "--out"])
        .arg(&out);
    for s in set {
        cmd.args(["--set", s]);
    }
    if no_avx2 {
        cmd.env("TRACKDYN_NO_AVX2", "1");
    } else {
        cmd.env_remove("TRACKDYN_NO_AVX2");
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn the_avx2_step_gives_the_baseline_bytes() {
    #[cfg(target_arch = "x86_64")]
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("no AVX2 on this processor: both runs take the baseline copy");
    }
    for (name, set) in [
        ("dong-1994", &[][..]),
        ("newton-clark-1979", &[][..]),
        ("fermer-nielsen-1995", &[][..]),
        ("zhai-1996", &[][..]),
        ("rough-track-fra4", &["run.distance_m=20"][..]),
    ] {
        let (a, b) = (run(name, set, false), run(name, set, true));
        for f in ["history.csv", "history.npy", "summary.json"] {
            let (x, y) = (
                std::fs::read(a.join(f)).unwrap(),
                std::fs::read(b.join(f)).unwrap(),
            );
            assert!(x.len() > 100, "{name}: {f} is {} bytes", x.len());
            assert!(
                x == y,
                "{name}: {f} differs between the AVX2 and the baseline step"
            );
        }
        let _ = std::fs::remove_dir_all(a);
        let _ = std::fs::remove_dir_all(b);
    }
}
