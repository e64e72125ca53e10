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

/// Under an address-space limit (`prlimit --as=4e9`), a job estimated above
/// what the process may take is refused before it starts, with the
/// estimate in the message: 20 000 rail modes on the rough-track study
/// (6.1 GiB) passed the default limit (half the physical memory) and died
/// after 25–33 s with "memory allocation of 3200000000 bytes failed". A
/// `--max-memory` above the process's limit is refused too.
#[cfg(target_os = "linux")]
#[test]
fn the_process_address_space_limit_bounds_the_default() {
    use std::os::unix::process::CommandExt;
    let run = |extra: &[&str]| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"));
        cmd.args([
            "run",
            common::analysis("rough-track-fra4").to_str().unwrap(),
            "--set",
            "track.rail_modes=20000",
            "--quiet",
            "--out",
            &out("aslimit"),
        ])
        .args(extra);
        // SAFETY: setrlimit is async-signal-safe; it runs in the child
        // between fork and exec.
        unsafe {
            cmd.pre_exec(|| {
                let r = libc::rlimit {
                    rlim_cur: 4_000_000_000,
                    rlim_max: 4_000_000_000,
                };
                if libc::setrlimit(libc::RLIMIT_AS, &r) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let o = cmd.output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).to_string(),
        )
    };
    let (code, err) = run(&[]);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("6.1 GiB") && err.contains("more than the limit"),
        "{err}"
    );
    let (code, err) = run(&["--max-memory", "10GiB"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("--max-memory") && err.contains("address-space limit"),
        "{err}"
    );
}
