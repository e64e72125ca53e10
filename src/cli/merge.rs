//! `trackdyn merge`: the parts written by `sweep --shard` and `montecarlo
//! --shard` combined into the outputs of the unsharded study
//! ([`trackdyn::jobs::Merge`]).

use std::path::PathBuf;

use anyhow::Result;

/// Arguments of `merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The shards' output directories (each with a part.json).
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output folder of the merged study.
    #[arg(long)]
    pub out: PathBuf,
    /// No summary on the console.
    #[arg(long)]
    pub quiet: bool,
    /// Mode families drawn by a modes or receptance sweep (as `sweep
    /// --modes`).
    #[arg(long, value_name = "FAMILIES", value_delimiter = ',')]
    pub modes: Vec<String>,
    #[command(flatten)]
    pub figure: crate::FigureArgs,
}

pub fn main(a: &Args) -> Result<()> {
    // SIGINT/SIGTERM: the staging directory and its lock are removed, exit
    // 130 (they were left beside --out).
    let _ = super::interrupt_flag(false);
    let job = trackdyn::jobs::Merge::new(
        &a.parts,
        a.out.clone(),
        a.figure.style(),
        a.modes.clone(),
        super::command_line(),
    )?;
    let done = job.execute()?;
    super::tell_finished(&done);
    if !a.quiet {
        say!(
            "merged {} results: wrote {} files to {}",
            done.result.count(),
            done.files,
            done.path.display()
        );
    }
    Ok(())
}
