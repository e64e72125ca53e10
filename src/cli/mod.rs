//! Command-line front end: parse, load, call the library, write outputs.
pub mod bench;
pub mod figures;
pub mod modes;
pub mod receptance;
pub mod run;

use indicatif::{ProgressBar, ProgressStyle};

/// A progress bar over `total` steps, hidden when `quiet`.
pub fn progress(total: usize, quiet: bool, label: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total as u64);
    pb.set_style(
        ProgressStyle::with_template("{msg:>24} [{bar:40}] {pos}/{len} steps ({eta} left)")
            .unwrap()
            .progress_chars("=> "),
    );
    pb.set_message(label.to_string());
    pb
}
