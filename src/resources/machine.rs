//! What the machine offers a job: the process's peak resident memory, the
//! memory it may still allocate (address-space and cgroup limits), the
//! physical memory and the free disk space (Linux; `None` elsewhere).

/// Peak resident memory of this process (bytes), from `/proc` (Linux).
pub fn peak_rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Share of a process limit a job's estimate may take: the estimate
/// counts the job's arrays, not the allocator's arenas, thread stacks and
/// code that share the address space.
pub const PROCESS_LIMIT_SHARE: f64 = 0.8;

/// What this process may still allocate (bytes), where it is limited:
/// [`PROCESS_LIMIT_SHARE`] of the address-space limit (`RLIMIT_AS`, soft)
/// less the address space already mapped (`VmSize`), and of the cgroup's
/// memory limit (v2 `memory.max`, v1 `memory.limit_in_bytes`) less what
/// the cgroup uses; `None` where neither is set (Linux; elsewhere `None`).
pub fn process_memory_limit_bytes() -> Option<f64> {
    let mut out: Option<f64> = None;
    let mut take = |v: f64| out = Some(out.map_or(v, |o: f64| o.min(v)));
    #[cfg(target_os = "linux")]
    {
        let mut r = libc::rlimit {
            rlim_cur: 0,
            rlim_max: 0,
        };
        // SAFETY: getrlimit writes the struct it is given.
        if unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut r) } == 0
            && r.rlim_cur != libc::RLIM_INFINITY
        {
            let used = std::fs::read_to_string("/proc/self/status")
                .ok()
                .and_then(|s| status_kib(&s, "VmSize:"))
                .map_or(0.0, |k| k * 1024.0);
            take(PROCESS_LIMIT_SHARE * (r.rlim_cur as f64 - used).max(0.0));
        }
    }
    let read = |p: &str| std::fs::read_to_string(p).ok();
    let cgroup = read("/sys/fs/cgroup/memory.max")
        .and_then(|m| cgroup_bytes(&m))
        .map(|m| {
            (
                m,
                read("/sys/fs/cgroup/memory.current").and_then(|c| cgroup_bytes(&c)),
            )
        })
        .or_else(|| {
            read("/sys/fs/cgroup/memory/memory.limit_in_bytes")
                .and_then(|m| cgroup_bytes(&m))
                .map(|m| {
                    (
                        m,
                        read("/sys/fs/cgroup/memory/memory.usage_in_bytes")
                            .and_then(|c| cgroup_bytes(&c)),
                    )
                })
        });
    if let Some((max, used)) = cgroup {
        take(PROCESS_LIMIT_SHARE * (max - used.unwrap_or(0.0)).max(0.0));
    }
    out
}

/// A cgroup memory file's value: bytes, or None for `max` (no limit) and
/// the v1 "unlimited" value (above 2⁶⁰).
fn cgroup_bytes(text: &str) -> Option<f64> {
    let v: f64 = text.trim().parse().ok()?;
    (v < 2f64.powi(60)).then_some(v)
}

/// A `/proc/self/status` line's value in KiB (`VmSize:  123 kB`).
fn status_kib(status: &str, key: &str) -> Option<f64> {
    status
        .lines()
        .find(|l| l.starts_with(key))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// Physical memory of the machine (bytes), from `/proc/meminfo` (Linux).
pub fn physical_memory_bytes() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = s.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Space left for an unprivileged writer on the file system holding `path`
/// (or its nearest existing ancestor), bytes; `None` where unknown.
pub fn free_disk_bytes(path: &std::path::Path) -> Option<f64> {
    let mut p = path.to_path_buf();
    while !p.exists() {
        if !p.pop() {
            p = std::path::PathBuf::from(".");
            break;
        }
    }
    if p.as_os_str().is_empty() {
        p = std::path::PathBuf::from(".");
    }
    statvfs_free(&p)
}

#[cfg(unix)]
fn statvfs_free(p: &std::path::Path) -> Option<f64> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let c = CString::new(p.as_os_str().as_bytes()).ok()?;
    // SAFETY: `c` is a valid NUL-terminated path and `st` a plain struct the
    // call fills in; nothing is kept beyond the call.
    unsafe {
        let mut st: libc::statvfs = std::mem::zeroed();
        if libc::statvfs(c.as_ptr(), &mut st) == 0 {
            // A read-only file system reports no free blocks: judged by its
            // space, it would be refused as full. Unknown instead, so that
            // creating the output says what is wrong (read-only).
            // So is a file system of no blocks at all (/proc, /sys).
            if st.f_flag & libc::ST_RDONLY != 0 || st.f_blocks == 0 {
                return None;
            }
            Some(st.f_bavail as f64 * st.f_frsize as f64)
        } else {
            None
        }
    }
}

#[cfg(not(unix))]
fn statvfs_free(_: &std::path::Path) -> Option<f64> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cgroup_and_status_values_parse() {
        assert_eq!(cgroup_bytes("max\n"), None);
        assert_eq!(cgroup_bytes("4294967296\n"), Some(4294967296.0));
        assert_eq!(cgroup_bytes("9223372036854771712"), None);
        assert_eq!(
            status_kib("Name:\ttrackdyn\nVmSize:\t  204800 kB\n", "VmSize:"),
            Some(204800.0)
        );
    }
}
