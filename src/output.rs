//! Output files: written whole or not at all.
//!
//! Every file is first written to a temporary sibling (`.name.tmp.ext`) and
//! renamed into place only when all files of a command are ready, so a failed
//! run leaves no partial or mixed outputs.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// A set of files staged as temporaries and committed together.
#[derive(Debug, Default)]
pub struct Staged {
    files: Vec<(PathBuf, PathBuf)>,
}

impl Staged {
    pub fn new() -> Self {
        Self::default()
    }

    /// Temporary path for `target` (created directory included).
    pub fn temp_for(&mut self, target: &Path) -> Result<PathBuf> {
        if let Some(dir) = target.parent() {
            fs::create_dir_all(dir)
                .with_context(|| format!("cannot create directory {}", dir.display()))?;
        }
        let name = target
            .file_name()
            .context("output path has no file name")?
            .to_string_lossy();
        // Keep the extension last: encoders choose the format by it.
        let tmp = match name.rsplit_once('.') {
            Some((stem, ext)) => target.with_file_name(format!(".{stem}.tmp.{ext}")),
            None => target.with_file_name(format!(".{name}.tmp")),
        };
        self.files.push((tmp.clone(), target.to_path_buf()));
        Ok(tmp)
    }

    /// Stage bytes for `target`.
    pub fn write(&mut self, target: &Path, bytes: &[u8]) -> Result<()> {
        let tmp = self.temp_for(target)?;
        let mut f =
            fs::File::create(&tmp).with_context(|| format!("cannot write {}", tmp.display()))?;
        f.write_all(bytes)?;
        f.sync_all()?;
        Ok(())
    }

    /// Rename every staged file into place.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        let mut out = Vec::new();
        for (tmp, target) in self.files.drain(..) {
            fs::rename(&tmp, &target)
                .with_context(|| format!("cannot move {} into place", target.display()))?;
            out.push(target);
        }
        Ok(out)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        for (tmp, _) in &self.files {
            let _ = fs::remove_file(tmp);
        }
    }
}

/// CSV text of a table with a header row.
pub fn csv_table(names: &[String], rows: impl Iterator<Item = Vec<f64>>) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(names)?;
    for r in rows {
        w.write_record(r.iter().map(|v| format!("{v:.9e}")))?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}
