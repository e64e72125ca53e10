//! `trackdyn` command line. See README.md.
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;

#[derive(Parser)]
#[command(
    name = "trackdyn",
    version,
    about = "Vertical wagon–track dynamic interaction (Sun & Dhanasekar 2002)"
)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Time-domain run: summary.json, history.csv and figures.
    Run {
        scenario: PathBuf,
        /// Output folder (default out/<scenario-stem>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scenario value by its dotted path, e.g. run.speed_kmh=80.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long)]
        quiet: bool,
    },
    /// Eigenanalysis of the linearised coupled system: labelled modes.
    Modes {
        scenario: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Highest frequency listed.
        #[arg(long, default_value_t = 2000.0)]
        max_frequency_hz: f64,
        /// Skip the state-space (damped) eigenproblem.
        #[arg(long)]
        no_damped: bool,
        #[arg(long)]
        quiet: bool,
    },
    /// Receptances of the track and of the coupled system at a wheel.
    Receptance {
        scenario: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long, default_value_t = 1.0)]
        f_min_hz: f64,
        #[arg(long, default_value_t = 5000.0)]
        f_max_hz: f64,
        /// Number of log-spaced frequencies.
        #[arg(long, default_value_t = 2000)]
        points: usize,
        #[arg(long)]
        quiet: bool,
    },
    /// Rebuild figures/ from the paper's four examples in analyses/.
    Figures {
        #[arg(long, default_value = "figures")]
        out: PathBuf,
        #[arg(long, default_value = "analyses")]
        analyses: PathBuf,
        #[arg(long)]
        quiet: bool,
    },
    /// Time the core on a scenario: time per step, real-time factor, memory.
    Bench {
        scenario: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long, default_value_t = 3)]
        repeats: usize,
    },
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match args.command {
        Command::Run {
            scenario,
            out,
            set,
            quiet,
        } => cli::run::main(&scenario, out, &set, quiet),
        Command::Modes {
            scenario,
            out,
            set,
            max_frequency_hz,
            no_damped,
            quiet,
        } => cli::modes::main(&scenario, out, &set, max_frequency_hz, !no_damped, quiet),
        Command::Receptance {
            scenario,
            out,
            set,
            f_min_hz,
            f_max_hz,
            points,
            quiet,
        } => cli::receptance::main(&scenario, out, &set, (f_min_hz, f_max_hz, points), quiet),
        Command::Figures {
            out,
            analyses,
            quiet,
        } => cli::figures::main(&analyses, &out, quiet),
        Command::Bench {
            scenario,
            set,
            repeats,
        } => cli::bench::main(&scenario, &set, repeats),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
