//! `trackdyn` command line: a thin layer over the library. See the user guide (docs/).
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

/// `println!` that never panics: a closed or full stdout (`trackdyn schema
/// | head`, ENOSPC, EIO) loses the text, not the run.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// `eprintln!` that never panics: a failing stderr (ENOSPC, EIO) must not
/// turn a finished run into a crash (it panicked with "failed printing to
/// stderr", exit 101).
macro_rules! tell {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

mod cli;

#[derive(Parser)]
#[command(
    name = "trackdyn",
    version,
    about = "Vertical wagon–track dynamic interaction (Sun & Dhanasekar 2002)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Arguments every scenario command takes.
#[derive(Args, Debug, Clone)]
pub struct Common {
    /// Scenario file (TOML), e.g. analyses/newton-clark-1979.toml.
    pub scenario: PathBuf,
    /// Output folder (default out/<scenario-stem>/). Replaced whole by the
    /// run; an existing folder not written by trackdyn is never replaced.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario value by its dotted path, e.g. run.speed_kmh=80,
    /// excitation.0.depth_m=1e-3, 'excitation=[]'. Repeatable. Setting
    /// run.duration_s drops the file's run.distance_m, and the reverse.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// No progress bar and no summary on the console.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub limits: LimitArgs,
    #[command(flatten)]
    pub figure: FigureArgs,
}

/// How figures are drawn.
#[derive(Args, Debug, Clone, Default)]
pub struct FigureArgs {
    /// Figure size: single (an 85 mm journal column), double (175 mm) or
    /// slide (16:9, 254 mm); type sizes and line widths follow.
    #[arg(long = "figure", value_name = "PRESET", default_value = "single")]
    pub preset: trackdyn::plot::Preset,
    /// Leave the titles out of the figures (captions go in the paper).
    #[arg(long)]
    pub no_titles: bool,
    /// Tick labels beyond 1e-3..1e5: power (2.5×10⁻⁸) or engineering
    /// (25×10⁻⁹).
    #[arg(long, value_name = "FORMAT", default_value = "power")]
    pub ticks: trackdyn::plot::TickFormat,
}

impl FigureArgs {
    pub fn style(&self) -> trackdyn::plot::FigureStyle {
        trackdyn::plot::FigureStyle {
            titles: !self.no_titles,
            ticks: self.ticks,
            ..trackdyn::plot::FigureStyle::preset(self.preset)
        }
    }
}

/// Resource limits, checked against the job's estimate before any work.
#[derive(Args, Debug, Clone, Default)]
pub struct LimitArgs {
    /// Largest peak memory allowed, e.g. 8GiB, 500MB [default: half the
    /// physical memory].
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
    /// Most time steps of a run (of all repetitions for bench) [default: 2e8].
    #[arg(long, value_name = "N")]
    pub max_steps: Option<f64>,
    /// Most floating-point operations of a dense analysis (modes,
    /// receptance), in 1e9 [default: 5000].
    #[arg(long, value_name = "GFLOP")]
    pub max_gflop: Option<f64>,
}

#[derive(Subcommand)]
enum Command {
    /// Time-domain run: summary.json, history.csv, figures, scenario.toml, run.json.
    Run(Common),
    /// Eigenanalysis of the linearised coupled system: labelled modes.
    Modes {
        #[command(flatten)]
        common: Common,
        /// Highest frequency listed (Hz).
        #[arg(long, default_value_t = 2000.0)]
        max_frequency_hz: f64,
        /// Skip the state-space (damped) eigenproblem.
        #[arg(long)]
        no_damped: bool,
    },
    /// Receptances of the track and of the coupled system at the leading wheel.
    Receptance {
        #[command(flatten)]
        common: Common,
        /// Lowest frequency of the log-spaced grid (Hz).
        #[arg(long, default_value_t = 1.0)]
        f_min_hz: f64,
        /// Highest frequency of the grid (Hz) [default: 5000 Hz or 80 % of
        /// the highest rail mode kept, whichever is lower].
        #[arg(long)]
        f_max_hz: Option<f64>,
        /// Number of log-spaced frequencies.
        #[arg(long, default_value_t = 2000)]
        points: usize,
        /// Where the track's receptances are taken (m on the modelled
        /// track): above the sleeper nearest and at the mid-span before it
        /// [default: the track's centre].
        #[arg(long)]
        at_m: Option<f64>,
        /// Where the EN 15461 decay rate's excitation acts (m on the
        /// modelled rail) [default: the mid-span nearest the rail's centre].
        #[arg(long)]
        decay_from_m: Option<f64>,
    },
    /// Generate a random profile from a roughness spectrum: profile.csv,
    /// summary.json, figures of the profile and its PSD over the target.
    Roughness(cli::roughness::Args),
    /// Spectra of a run's responses: PSDs with named peaks, one-third-octave
    /// bands, and with --predict the frequency-domain prediction from the
    /// roughness spectrum; report.md.
    Spectrum(cli::spectrum::Args),
    /// Rebuild the figure folders of the paper's four examples and of the
    /// rough-track study in analyses/ (each folder replaced whole).
    Figures {
        /// Folder holding the figure folders (others in it are left alone).
        #[arg(long, default_value = "figures")]
        out: PathBuf,
        /// Folder holding the example scenarios.
        #[arg(long, default_value = "analyses")]
        analyses: PathBuf,
        /// No progress and no console summary.
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        figure: FigureArgs,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// A grid of one or two scenario values, every point run (or its modes
    /// computed) in parallel: sweep.csv, sweep.json, figures.
    Sweep(cli::sweep::Args),
    /// N realisations of the scenario's random roughness in parallel:
    /// runs.csv, stats.json (percentiles, intervals, fits), figures.
    Montecarlo(cli::montecarlo::Args),
    /// Combine the parts written by `sweep --shard` or `montecarlo --shard`
    /// into the outputs of the whole study.
    Merge(cli::merge::Args),
    /// Print the fully resolved scenario: every key with its value, its
    /// unit, `default` where the file and the overrides left it out (or
    /// what it is derived from), and the rule its value must keep.
    Config {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Override a scenario value, as for `run`. Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Every key a scenario file may hold: type, unit, default and
    /// description, from the scenario types themselves; with --json the
    /// JSON Schema, for editors that check TOML against one.
    Schema {
        /// Print the JSON Schema (draft 2020-12) instead of the listing.
        #[arg(long)]
        json: bool,
        /// Print the user guide's chapter of keys (Markdown tables).
        #[arg(long, conflicts_with = "json")]
        markdown: bool,
    },
    /// Run the figure check on every figure of a folder (and its
    /// subfolders): drawing outside a frame, data under a legend,
    /// overlapping text, text off or at the canvas's edge, three-line
    /// titles, markers on a frame, labels over markers, leader lines
    /// through text, ink at the PNG's edges; and every Markdown report's
    /// images that are not there. Exit status 1 when a defect is found.
    CheckFigures {
        /// The folder (any output directory).
        dir: PathBuf,
    },
    /// Run the validation suite (the paper's examples, closed forms,
    /// convergence, spectra, energy, determinism) and write its report:
    /// report.md with figures and validation.json. Exit status 1 when a
    /// check fails.
    Validate {
        /// Output folder (replaced whole).
        #[arg(long, default_value = "out/validation")]
        out: PathBuf,
        /// The quick suite (shorter runs; under 2 minutes on 2 cores).
        #[arg(long)]
        quick: bool,
        /// Folder holding the paper's scenarios.
        #[arg(long, default_value = "analyses")]
        analyses: PathBuf,
        /// Only this group of checks (paper, "closed forms", convergence,
        /// roughness, spectra, energy, determinism). Repeatable.
        #[arg(long, value_name = "GROUP")]
        only: Vec<String>,
        /// No progress and no console summary.
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        figure: FigureArgs,
    },
    /// Time the core on a scenario: time per step, real-time factor, memory.
    Bench {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Override a scenario value, as for `run`. Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Timed repetitions (the median is reported); at least 1.
        #[arg(long, default_value_t = 3)]
        repeats: usize,
        #[command(flatten)]
        limits: LimitArgs,
    },
}

fn main() -> ExitCode {
    // A file-size limit (RLIMIT_FSIZE) reached by a write: the write fails
    // with EFBIG and the command reports it and publishes nothing, instead
    // of the process dying of SIGXFSZ with its staging directory left.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_IGN before any thread
    // starts; no handler code runs.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    let args = Cli::parse();
    let result = match args.command {
        Command::Run(c) => cli::run::main(&c),
        Command::Modes {
            common,
            max_frequency_hz,
            no_damped,
        } => cli::modes::main(&common, max_frequency_hz, !no_damped),
        Command::Receptance {
            common,
            f_min_hz,
            f_max_hz,
            points,
            at_m,
            decay_from_m,
        } => cli::receptance::main(&common, (f_min_hz, f_max_hz, points), (at_m, decay_from_m)),
        Command::Roughness(a) => cli::roughness::main(&a),
        Command::Spectrum(a) => cli::spectrum::main(&a),
        Command::Sweep(a) => cli::sweep::main(&a),
        Command::Montecarlo(a) => cli::montecarlo::main(&a),
        Command::Merge(a) => cli::merge::main(&a),
        Command::Figures {
            out,
            analyses,
            quiet,
            figure,
            limits,
        } => cli::figures::main(&analyses, &out, quiet, figure.style(), &limits),
        Command::Config { scenario, set } => cli::config(&scenario, &set),
        Command::Schema { json, markdown } => cli::schema(json, markdown),
        Command::CheckFigures { dir } => cli::check_figures(&dir),
        Command::Validate {
            out,
            quick,
            analyses,
            only,
            quiet,
            figure,
        } => cli::validate::main(&analyses, &out, quick, &only, quiet, figure.style()),
        Command::Bench {
            scenario,
            set,
            repeats,
            limits,
        } => cli::bench::main(&scenario, &set, repeats, &limits),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tell!("error: {e:#}");
            let interrupted = e
                .downcast_ref::<trackdyn::Error>()
                .is_some_and(|e| matches!(e, trackdyn::Error::Interrupted { .. }));
            ExitCode::from(if interrupted { 130 } else { 1 })
        }
    }
}
