//! The resource estimates against the measured peak memory of the real
//! commands (the child's own `ru_maxrss`, from `wait4`), and the limits
//! refusing a job before any work.
mod common;

use std::process::Command;

use trackdyn::scenario::Scenario;

/// Peak resident memory (bytes) of `trackdyn args`, which must succeed.
// The child is reaped by `wait4`, which also gives its own peak memory.
#[allow(clippy::zombie_processes)]
fn peak_rss(args: &[&str]) -> f64 {
    let child = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: a zeroed rusage is valid; wait4 fills it for our own child.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut ru) };
    assert_eq!(r, pid);
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{args:?} failed"
    );
    ru.ru_maxrss as f64 * 1024.0
}

fn out(name: &str) -> String {
    std::env::temp_dir()
        .join(format!("trackdyn-res-{name}-{}", std::process::id()))
        .display()
        .to_string()
}

#[test]
fn estimates_bound_the_measured_peak_memory() {
    let ex2 = common::analysis("newton-clark-1979").display().to_string();
    let rough = common::analysis("rough-track-fra4").display().to_string();
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "run, 400 sleepers",
            "run",
            &["track.sleepers=400", "run.duration_s=0.01", "excitation=[]"],
        ),
        (
            "run, 1000 sleepers",
            "run",
            &[
                "track.sleepers=1000",
                "run.duration_s=0.005",
                "excitation=[]",
            ],
        ),
        (
            "window, 400 sleepers x 10 modes",
            "run",
            &[
                "track.sleepers=400",
                "track.modes_per_bay=10",
                "run.distance_m=1",
            ],
        ),
        (
            "modes, 200 sleepers, undamped",
            "modes",
            &["track.sleepers=200", "excitation=[]"],
        ),
        ("modes, 100 sleepers, damped", "modes", &["excitation=[]"]),
        ("receptance, 2000 points", "receptance", &["excitation=[]"]),
    ];
    for (k, (name, cmd, set)) in cases.iter().enumerate() {
        let scenario = if name.starts_with("window") {
            &rough
        } else {
            &ex2
        };
        let owned: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let sc = Scenario::load(std::path::Path::new(scenario), &owned).unwrap();
        let undamped = name.ends_with("undamped");
        let est = match *cmd {
            "modes" => sc.estimate_modes(!undamped),
            "receptance" => sc.estimate_receptance(2000),
            _ => sc.estimate_run(),
        }
        .memory_bytes;
        let dir = out(&k.to_string());
        let mut args = vec![cmd, scenario.as_str(), "--quiet", "--out", &dir];
        for s in set.iter() {
            args.extend(["--set", s]);
        }
        if undamped {
            args.push("--no-damped");
        }
        let peak = peak_rss(&args);
        let _ = std::fs::remove_dir_all(&dir);
        eprintln!(
            "{name}: estimate {:.1} MB, measured peak {:.1} MB ({:.2}x)",
            est / 1e6,
            peak / 1e6,
            est / peak
        );
        assert!(
            est >= 0.8 * peak,
            "{name}: estimate {est} below the peak {peak}"
        );
        assert!(
            est <= 2.0 * peak,
            "{name}: estimate {est} above twice the peak {peak}"
        );
    }
}
