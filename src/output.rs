//! Output directories, published whole or not at all, and the provenance
//! written into each.
//!
//! Design. All files of a command are written into a staging directory
//! beside the target (`.<name>.staging-<pid>-<n>`, unique per process and
//! call). When everything is written (and synced), the staging directory is
//! published with one atomic step:
//!
//! * target absent: `rename(staging, target)`;
//! * target present: `renameat2(staging, target, RENAME_EXCHANGE)` swaps the
//!   two directories atomically (Linux), then the old one, now at the
//!   staging path, is removed.
//!
//! So at every instant the target is either the old complete directory or
//! the new complete one — under a kill, a failed write or a concurrent run
//! into the same directory (the last publisher wins, whole). A run that fails
//! or is interrupted removes its staging directory; one killed outright
//! leaves it (hidden, beside the target), and the next run into the same
//! target removes staging directories whose process is gone. A target that
//! exists but is not a trackdyn output (no [`MARKER`] file) and is not empty
//! is never replaced: that is an error before any work.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use crate::error::{Error, Result};

/// File that marks a directory as written by trackdyn (and so replaceable).
pub const MARKER: &str = ".trackdyn-output";

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Staging directories of this process that are not yet published; the
/// lock also serialises publishing against [`abandon_all`].
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn active() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    ACTIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Remove every staging directory of this process and its lock file (for a
/// signal handler that is about to exit). Waits for a publish in progress
/// to finish.
pub fn abandon_all() {
    let mut a = active();
    for p in a.drain(..) {
        let _ = fs::remove_dir_all(&p);
        if let Some(lock) = lock_of_staging(&p) {
            let _ = fs::remove_file(lock);
        }
    }
}

/// The lock file beside a staging directory `.<name>.staging-<pid>-<n>`.
fn lock_of_staging(staging: &Path) -> Option<PathBuf> {
    let f = staging.file_name()?.to_string_lossy().to_string();
    let name = f.strip_prefix('.')?.rsplit_once(".staging-")?.0.to_string();
    Some(staging.parent()?.join(format!(".{name}.lock")))
}

/// An output directory being written.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    files: Vec<PathBuf>,
    published: bool,
    /// Held from creation to publishing or abandoning.
    _lock: Lock,
    #[cfg(feature = "testing")]
    fault: Option<Fault>,
    /// How figures written here are drawn.
    /// What the figure check found in the figures written here
    /// (`figure: defect`).
    figure_defects: Vec<String>,
}

#[cfg(feature = "testing")]
pub use fault::Fault;
#[cfg(not(feature = "testing"))]
use fault::Fault;

mod fault {
    /// A failure injected into publishing, for the fault tests (the
    /// `testing` feature): each stage of writing and publishing a directory
    /// can be made to fail.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    #[cfg_attr(not(feature = "testing"), allow(dead_code))]
    pub enum Fault {
        /// The n-th file (0-based, after the marker) cannot be created.
        File(usize),
        /// Syncing the staged files fails.
        Sync,
        /// The rename or exchange into place fails.
        Publish,
        /// The process "dies" right after the exchange: the old directory is
        /// left at the staging path, nothing is cleaned up.
        DieAfterExchange,
    }
}

/// An exclusive advisory lock (`flock`) on `.<name>.lock` beside the
/// target: a second process writing the same target fails at once with a
/// clear message instead of racing. The lock file is removed when the lock is
/// released (a process killed outright leaves it, unlocked, to be reused).
#[derive(Debug)]
struct Lock {
    path: PathBuf,
    /// The open lock file: the lock lives as long as it.
    _file: fs::File,
}

impl Lock {
    fn acquire(parent: &Path, name: &str, target: &Path) -> Result<Self> {
        let path = parent.join(format!(".{name}.lock"));
        for _ in 0..8 {
            let file = fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&path)
                .map_err(|e| io_err(&path, e))?;
            if !try_lock(&file) {
                return Err(io_err(
                    target,
                    "another trackdyn process is writing this directory; wait for it to finish or choose another --out",
                ));
            }
            // The holder before us may have removed the file after we
            // opened it: then our lock is on a stale inode; try again.
            if same_file(&file, &path) {
                return Ok(Lock { path, _file: file });
            }
        }
        Err(io_err(&path, "the lock file keeps changing"))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Removed while still held, so that no other process can lock the
        // same inode and believe it is alone.
        let _ = fs::remove_file(&self.path);
    }
}

#[cfg(unix)]
fn try_lock(f: &fs::File) -> bool {
    use std::os::unix::io::AsRawFd;
    // SAFETY: flock on a valid open descriptor; no memory is involved.
    unsafe { libc::flock(f.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) == 0 }
}

#[cfg(not(unix))]
fn try_lock(_: &fs::File) -> bool {
    true
}

#[cfg(unix)]
fn same_file(f: &fs::File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (f.metadata(), fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.ino() == b.ino() && a.dev() == b.dev(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &fs::File, _: &Path) -> bool {
    true
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::write(path, e)
}

impl OutputDir {
    /// Check that `target` can be published and start staging beside it.
    /// Fails at once (before any work) if the parent cannot be written, the
    /// target is a file, or it is a non-empty directory trackdyn did not write.
    pub fn create(target: &Path) -> Result<Self> {
        // A symbolic link is followed: the directory it names is the one
        // published (replaced whole), the link is kept. Published at the
        // link's own path, the link was replaced by a real directory and
        // its target left stale.
        let resolved;
        let target = match fs::symlink_metadata(target) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(target).map_err(|e| io_err(target, e))?;
                resolved = match target.parent() {
                    Some(p) if link.is_relative() => p.join(link),
                    _ => link,
                };
                resolved.as_path()
            }
            _ => target,
        };
        let name = target
            .file_name()
            .ok_or_else(|| io_err(target, "the output path has no directory name"))?
            .to_string_lossy()
            .to_string();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent).map_err(|e| {
            match parent.ancestors().find(|a| a.exists() && !a.is_dir()) {
                Some(file) => io_err(
                    target,
                    format!("{} is a file, not a directory", file.display()),
                ),
                None => io_err(&parent, e),
            }
        })?;
        if target.exists() {
            if !target.is_dir() {
                return Err(io_err(target, "exists and is not a directory"));
            }
            if !replaceable(target) {
                return Err(io_err(
                    target,
                    format!(
                        "exists, is not empty and was not written by trackdyn (no {MARKER} file): choose another --out or remove it"
                    ),
                ));
            }
        }
        let lock = Lock::acquire(&parent, &name, target)?;
        remove_stale_staging(&parent, &name);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let staging = parent.join(format!(".{name}.staging-{}-{n}", std::process::id()));
        fs::create_dir(&staging).map_err(|e| io_err(&staging, e))?;
        active().push(staging.clone());
        let mut dir = OutputDir {
            target: target.to_path_buf(),
            staging,
            files: Vec::new(),
            published: false,
            _lock: lock,
            #[cfg(feature = "testing")]
            fault: None,
            figure_defects: Vec::new(),
        };
        dir.write(
            MARKER,
            b"Written by trackdyn. The whole directory is replaced by the next run into it.\n",
        )?;
        Ok(dir)
    }

    /// The final location of the directory.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// What the figure check found in the figures
    /// written so far, each `path: defect`; a command reports them as
    /// warnings.
    pub fn figure_defects(&self) -> &[String] {
        &self.figure_defects
    }

    /// Files written so far.
    pub fn file_count(&self) -> usize {
        self.files.len()
    }

    /// A view that writes below `prefix` (a relative directory).
    pub fn subdir(&mut self, prefix: &str) -> SubDir<'_> {
        SubDir {
            dir: self,
            prefix: prefix.trim_end_matches('/').to_string(),
        }
    }

    /// Make a later stage fail (fault tests; the `testing` feature).
    #[cfg(feature = "testing")]
    pub fn inject(&mut self, fault: Fault) {
        self.fault = Some(fault);
    }

    /// The injected failure, if any (never without the `testing` feature).
    fn fault(&self) -> Option<Fault> {
        #[cfg(feature = "testing")]
        return self.fault;
        #[cfg(not(feature = "testing"))]
        None
    }

    /// Publish the staged directory as the target, atomically.
    pub fn publish(mut self) -> Result<PathBuf> {
        let injected = |f: Fault| io_err(&self.target, format!("injected failure ({f:?})"));
        if self.fault() == Some(Fault::Sync) {
            return Err(injected(Fault::Sync));
        }
        sync_tree(&self.staging).map_err(|e| io_err(&self.target, e))?;
        let mut a = active();
        if !a.contains(&self.staging) {
            return Err(io_err(
                &self.target,
                "abandoned (interrupted) before publishing",
            ));
        }
        if self.fault() == Some(Fault::Publish) {
            return Err(injected(Fault::Publish));
        }
        let die = self.fault() == Some(Fault::DieAfterExchange);
        publish_dir(&self.staging, &self.target, die)?;
        a.retain(|p| p != &self.staging);
        self.published = true;
        Ok(self.target.clone())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.published {
            let mut a = active();
            a.retain(|p| p != &self.staging);
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

impl Files for OutputDir {
    fn path_for(&mut self, rel: &str) -> Result<PathBuf> {
        if let Some(Fault::File(n)) = self.fault() {
            // The marker is file 0 of the list; user files count from 1.
            if self.files.len() == n + 1 {
                return Err(io_err(&self.target.join(rel), "injected failure (File)"));
            }
        }
        let p = self.staging.join(rel);
        if let Some(d) = p.parent() {
            fs::create_dir_all(d).map_err(|e| io_err(d, e))?;
        }
        if !self.files.contains(&p) {
            self.files.push(p.clone());
        }
        Ok(p)
    }

    fn shown(&self, rel: &str) -> PathBuf {
        self.target.join(rel)
    }

    fn figure_defect(&mut self, rel: &str, defect: String) {
        let shown = self.shown(rel);
        self.figure_defects
            .push(format!("{}: {defect}", shown.display()));
    }
}

/// Files of an [`OutputDir`] below a relative directory.
#[derive(Debug)]
pub struct SubDir<'a> {
    dir: &'a mut OutputDir,
    prefix: String,
}

impl Files for SubDir<'_> {
    fn path_for(&mut self, rel: &str) -> Result<PathBuf> {
        let r = format!("{}/{rel}", self.prefix);
        self.dir.path_for(&r)
    }
    fn shown(&self, rel: &str) -> PathBuf {
        self.dir.shown(&format!("{}/{rel}", self.prefix))
    }

    fn figure_defect(&mut self, rel: &str, defect: String) {
        self.dir
            .figure_defect(&format!("{}/{rel}", self.prefix), defect);
    }
}

/// Where report files go: an [`OutputDir`] or a [`SubDir`] of one.
pub trait Files {
    /// Writable path of `rel` (a relative file path), its directories created.
    fn path_for(&mut self, rel: &str) -> Result<PathBuf>;
    /// The path `rel` will have once published (for messages).
    fn shown(&self, rel: &str) -> PathBuf;
    /// Note a defect the figure check found in the figure `rel` (default:
    /// dropped).
    fn figure_defect(&mut self, rel: &str, defect: String) {
        let _ = (rel, defect);
    }

    /// Write a whole file.
    fn write(&mut self, rel: &str, bytes: &[u8]) -> Result<()> {
        let p = self.path_for(rel)?;
        let shown = self.shown(rel);
        let mut f = fs::File::create(&p).map_err(|e| io_err(&shown, e))?;
        f.write_all(bytes).map_err(|e| io_err(&shown, e))?;
        // Unbuffered: written through to the file system (publishing syncs
        // it); its size on disk checked against what was meant.
        check_size(&f, bytes.len() as u64, &shown)
    }

    /// Pretty JSON of `value`, with a final newline. Every number in it
    /// must be finite (JSON would write NaN and ±∞ as `null`, silently).
    fn write_json(&mut self, rel: &str, value: &dyn erased::Json) -> Result<()> {
        let shown = self.shown(rel);
        if let Some((path, v)) = value.first_non_finite() {
            return Err(Error::Derived {
                quantity: format!("{}: {path}", shown.display()),
                value: format!("{v}"),
                inputs: "the results of this command".into(),
                rule: "every number written must be finite; nothing was written".into(),
            });
        }
        let text = value.to_json().map_err(|e| io_err(&shown, e))?;
        self.write(rel, format!("{text}\n").as_bytes())
    }
}

/// Object-safe JSON serialisation for [`Files::write_json`].
pub mod erased {
    /// Anything serde can write as pretty JSON.
    pub trait Json {
        /// Pretty JSON.
        fn to_json(&self) -> serde_json::Result<String>;
        /// The path and value of the first non-finite number, if any.
        fn first_non_finite(&self) -> Option<(String, f64)>;
    }
    impl<T: serde::Serialize> Json for T {
        fn to_json(&self) -> serde_json::Result<String> {
            serde_json::to_string_pretty(self)
        }
        fn first_non_finite(&self) -> Option<(String, f64)> {
            // serde-value keeps floats as they are (serde_json's own Value
            // would already have turned NaN into null).
            let v = serde_value::to_value(self).ok()?;
            find(&v, String::new())
        }
    }

    fn find(v: &serde_value::Value, path: String) -> Option<(String, f64)> {
        use serde_value::Value as V;
        let join = |k: &str| {
            if path.is_empty() {
                k.to_string()
            } else {
                format!("{path}.{k}")
            }
        };
        match v {
            V::F64(x) if !x.is_finite() => Some((path, *x)),
            V::F32(x) if !x.is_finite() => Some((path, *x as f64)),
            V::Option(Some(b)) | V::Newtype(b) => find(b, path),
            V::Seq(items) => items
                .iter()
                .enumerate()
                .find_map(|(i, x)| find(x, format!("{path}[{i}]"))),
            V::Map(m) => m.iter().find_map(|(k, x)| {
                let key = match k {
                    V::String(s) => s.clone(),
                    other => format!("{other:?}"),
                };
                find(x, join(&key))
            }),
            _ => None,
        }
    }
}

/// Fail unless the file `f` holds `expected` bytes (a write that the file
/// system cut short, as a full quota can, is caught before publishing).
pub fn check_size(f: &fs::File, expected: u64, shown: &Path) -> Result<()> {
    let len = f.metadata().map_err(|e| io_err(shown, e))?.len();
    if len != expected {
        return Err(io_err(
            shown,
            format!("written short: {len} bytes on disk of {expected} (disk full or quota?)"),
        ));
    }
    Ok(())
}

/// A directory trackdyn may replace: it holds the marker, or nothing.
fn replaceable(dir: &Path) -> bool {
    dir.join(MARKER).is_file()
        || fs::read_dir(dir)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false)
}

fn sync_tree(dir: &Path) -> std::io::Result<()> {
    for e in fs::read_dir(dir)? {
        let e = e?;
        let p = e.path();
        if e.file_type()?.is_dir() {
            sync_tree(&p)?;
        } else {
            fs::File::open(&p)?.sync_all()?;
        }
    }
    fs::File::open(dir)?.sync_all()
}

/// Staging directories of processes that no longer run (killed mid-write).
fn remove_stale_staging(parent: &Path, name: &str) {
    let prefix = format!(".{name}.staging-");
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let f = e.file_name().to_string_lossy().to_string();
        let Some(rest) = f.strip_prefix(&prefix) else {
            continue;
        };
        let pid = rest.split('-').next().and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid {
            // Stale: its process is gone, or it is ours and not in progress.
            let stale = if pid == std::process::id() {
                !active().contains(&e.path())
            } else {
                !Path::new(&format!("/proc/{pid}")).exists()
            };
            if stale {
                let _ = fs::remove_dir_all(e.path());
            }
        }
    }
}

fn publish_dir(staging: &Path, target: &Path, die_after_exchange: bool) -> Result<()> {
    for _attempt in 0..3 {
        if !target.exists() {
            match fs::rename(staging, target) {
                Ok(()) => return Ok(()),
                // A concurrent run published first: swap with it instead.
                Err(e) if target.exists() => {
                    let _ = e;
                }
                Err(e) => return Err(io_err(target, e)),
            }
        }
        if !replaceable(target) {
            return Err(io_err(
                target,
                format!(
                    "is no longer a trackdyn output directory (no {MARKER} file); not replaced"
                ),
            ));
        }
        match exchange(staging, target) {
            Ok(()) => {
                // `staging` now holds the previous output.
                if !die_after_exchange {
                    let _ = fs::remove_dir_all(staging);
                }
                return Ok(());
            }
            Err(e) if e.raw_os_error() == Some(libc::ENOENT) => continue,
            Err(e) => return Err(io_err(target, e)),
        }
    }
    Err(io_err(
        target,
        "could not be published (changed concurrently 3 times)",
    ))
}

/// Swap two paths atomically (Linux `renameat2(RENAME_EXCHANGE)`); elsewhere
/// a rename of the old directory aside, then of the new one into place.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let ca = CString::new(a.as_os_str().as_bytes())?;
    let cb = CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: both paths are valid NUL-terminated strings; AT_FDCWD makes
    // them relative to the working directory, as std's rename does.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        let e = std::io::Error::last_os_error();
        match e.raw_os_error() {
            // Filesystems without RENAME_EXCHANGE.
            Some(libc::EINVAL) | Some(libc::ENOSYS) => swap_by_renames(a, b),
            _ => Err(e),
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    swap_by_renames(a, b)
}

/// Not atomic: between the two renames the target is briefly absent.
fn swap_by_renames(new: &Path, target: &Path) -> std::io::Result<()> {
    let aside = new.with_extension("old");
    fs::rename(target, &aside)?;
    if let Err(e) = fs::rename(new, target) {
        let _ = fs::rename(&aside, target);
        return Err(e);
    }
    fs::rename(&aside, new)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("trackdyn-out-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_second_publish_replaces_the_whole_directory() {
        let root = tmp("replace");
        let target = root.join("run");
        let mut a = OutputDir::create(&target).unwrap();
        a.write("one.txt", b"1").unwrap();
        a.write("sub/two.txt", b"2").unwrap();
        a.publish().unwrap();
        assert_eq!(listing(&target), vec![MARKER, "one.txt", "sub"]);
        let mut b = OutputDir::create(&target).unwrap();
        b.write("three.txt", b"3").unwrap();
        b.publish().unwrap();
        // No stale file of the first run, no staging left beside it.
        assert_eq!(listing(&target), vec![MARKER, "three.txt"]);
        assert_eq!(listing(&root), vec!["run"]);
        // A dropped (failed) output leaves the old one and no staging.
        let mut c = OutputDir::create(&target).unwrap();
        c.write("four.txt", b"4").unwrap();
        drop(c);
        assert_eq!(listing(&target), vec![MARKER, "three.txt"]);
        assert_eq!(listing(&root), vec!["run"]);
        let _ = fs::remove_dir_all(&root);
    }

    #[test]
    fn foreign_directories_and_files_are_not_replaced() {
        let root = tmp("foreign");
        let target = root.join("mine");
        fs::create_dir_all(&target).unwrap();
        fs::write(target.join("thesis.tex"), b"x").unwrap();
        let e = OutputDir::create(&target).unwrap_err().to_string();
        assert!(e.contains("not written by trackdyn"), "{e}");
        fs::write(root.join("file"), b"x").unwrap();
        let e = OutputDir::create(&root.join("file"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a directory"), "{e}");
        // An empty directory may be used.
        fs::create_dir_all(root.join("empty")).unwrap();
        OutputDir::create(&root.join("empty"))
            .unwrap()
            .publish()
            .unwrap();
        let _ = fs::remove_dir_all(&root);
    }
}
