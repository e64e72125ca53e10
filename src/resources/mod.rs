//! Memory, work and disk estimated before they are spent, and the limits
//! they are checked against.
//!
//! Every command estimates, from the sizes of the planned job alone (before
//! anything of system size is allocated), its peak memory, its work (time
//! steps of a run; floating-point operations of a dense eigen or frequency
//! analysis) and the bytes it will write, and fails at once with the
//! estimate if a limit is exceeded. The limits have defaults ([`Limits`])
//! that a user raises (`--max-memory`, `--max-steps`, `--max-gflop`).
//!
//! **The memory model** (bytes; n DOFs, N_c rail modes, N_s sleepers), fitted
//! to the peak resident memory of `trackdyn` on this project's reference
//! machine and rounded up; `tests/resources.rs` checks each estimate against
//! the measured peak of the real command (within a factor of two, and never
//! below it by more than 20 %):
//!
//! | job | memory |
//! |---|---|
//! | any | 10 MB (program) + 28 MB (figures, single column; more for larger presets) |
//! | run | `20 N_c N_s + 32 N_s² + 64 n` (track, shapes at the sleepers, modal operator, state), `+ 16 N_c²` for a moving window (the two shift matrices), `+ 8 R C` for the in-memory history (R ≤ 2¹⁷ rows of C columns), `+ 8 W S` for the kept contact samples (S ≤ 2²⁰ per wheel), `+ 40 P` per generated profile of P samples (the profile and its FFT buffers) |
//! | modes | `72 n²` undamped (M, C, K dense, the normalised matrix, its eigenvectors and faer's workspace); `+ 240 n²` with the state-space problem (2n states, complex vectors) |
//! | receptance | `64 n²` (the linearised matrices) `+ threads × (100 N_s² + 130 MB)` (per-frequency capacitance matrices and the dense kernels' thread-local workspace) `+ 48 F R` (F frequencies, R responses) |
//!
//! **Work**: a run's time steps are counted exactly; its wall time is
//! estimated as `steps × (1 µs + 9 ns × n)` (one core; measured 3 µs at 235
//! DOF, 8.4 µs at 910, 64 µs at 7210), plus for a moving window
//! `200 N_c² + 4 N_c²` per shift flops (its shift matrices and their
//! products), counted against the flop limit. A dense symmetric eigenproblem with
//! vectors costs about `9 n³` flops, a non-symmetric one `25 N³` (N = 2n
//! states); a receptance `≈ 2000 n` flops per frequency and response.
//!
//! What the machine offers (memory limits, free disk) is in [`machine`];
//! sizes and durations in words, and `--max-memory`'s parsing, in [`units`].

use crate::error::{Error, Result};

pub mod machine;
pub mod units;
pub use machine::{
    free_disk_bytes, peak_rss_bytes, physical_memory_bytes, process_memory_limit_bytes,
    PROCESS_LIMIT_SHARE,
};
pub use units::{bytes, duration, parse_bytes};

/// One gibibyte (bytes).
pub const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// Limits a job must fit in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Peak memory (bytes). Default: half the machine's physical memory
    /// (at least 1 GiB), 8 GiB where it cannot be read, and at most what
    /// the process may take ([`process_memory_limit_bytes`]: its address
    /// space limit and its cgroup's memory limit).
    pub max_memory_bytes: f64,
    /// Time steps of one run (or of all repetitions of a benchmark).
    /// Default 2·10⁸ (an hour of simulated time at the default Δt).
    pub max_steps: f64,
    /// Floating-point operations of a dense analysis (modes, receptance).
    /// Default 5·10¹² (about two minutes on this machine: the eigenanalysis
    /// of 910 DOF with the state-space problem is 1.6·10¹¹ in 3 s).
    pub max_flops: f64,
}

impl Default for Limits {
    fn default() -> Self {
        let mem = physical_memory_bytes()
            .map(|m| (m / 2.0).max(GIB))
            .unwrap_or(8.0 * GIB);
        // The process's own limits come first: under `prlimit --as=4e9` a
        // 6.0 GiB job passed the 11.8 GiB default and died with "memory
        // allocation of 3200000000 bytes failed".
        let mem = process_memory_limit_bytes().map_or(mem, |l| mem.min(l));
        Limits {
            max_memory_bytes: mem,
            max_steps: 2e8,
            max_flops: 5e12,
        }
    }
}

impl Limits {
    /// The defaults with the command line's `--max-memory` (a size, e.g.
    /// `8GiB`), `--max-steps` (a count ≥ 1) and `--max-gflop` (> 0, in
    /// 10⁹ flops) over them; each checked, naming the option.
    pub fn with(
        max_memory: Option<&str>,
        max_steps: Option<f64>,
        max_gflop: Option<f64>,
    ) -> Result<Limits> {
        let mut l = Limits::default();
        if let Some(m) = max_memory {
            l.max_memory_bytes =
                parse_bytes(m).map_err(|e| Error::invalid("--max-memory", m, e))?;
            // Above what the process may allocate, a job that fits the
            // flag would abort in the allocator.
            if let Some(p) = process_memory_limit_bytes() {
                if l.max_memory_bytes > p {
                    return Err(Error::invalid(
                        "--max-memory",
                        m,
                        format!(
                            "exceeds what this process may allocate, {:.1} GiB (its address-space limit, ulimit -v, or its cgroup's memory limit)",
                            p / GIB
                        ),
                    ));
                }
            }
        }
        if let Some(n) = max_steps {
            if !(n.is_finite() && n >= 1.0) {
                return Err(Error::invalid(
                    "--max-steps",
                    n,
                    "must be a finite count of at least 1",
                ));
            }
            l.max_steps = n;
        }
        if let Some(g) = max_gflop {
            if !(g.is_finite() && g > 0.0) {
                return Err(Error::invalid(
                    "--max-gflop",
                    g,
                    "must be positive and finite",
                ));
            }
            l.max_flops = g * 1e9;
        }
        Ok(l)
    }
}

/// What a job will need.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Estimate {
    /// What the job is (for messages), e.g. "trackdyn run of 910 DOF".
    pub job: String,
    /// Peak memory (bytes).
    pub memory_bytes: f64,
    /// Time steps (runs).
    pub steps: f64,
    /// Floating-point operations (dense analyses).
    pub flops: f64,
    /// Bytes written to the output directory.
    pub output_bytes: f64,
    /// Wall time (s) on one core of the reference machine, for messages.
    pub seconds: f64,
    /// What to change when the flops exceed the limit (`; …`); default the
    /// dense analyses' advice.
    pub flops_hint: Option<String>,
}

impl Estimate {
    /// Nothing yet, for `job`.
    pub fn new(job: impl Into<String>) -> Self {
        Estimate {
            job: job.into(),
            memory_bytes: base_bytes(),
            steps: 0.0,
            flops: 0.0,
            output_bytes: 0.0,
            seconds: 0.0,
            flops_hint: None,
        }
    }

    /// This job, then `next` (the same memory freed and reused): the larger
    /// peak memory, the sums of the rest.
    pub fn then(mut self, next: Estimate) -> Estimate {
        self.memory_bytes = self.memory_bytes.max(next.memory_bytes);
        self.steps += next.steps;
        self.flops += next.flops;
        self.output_bytes += next.output_bytes;
        self.seconds += next.seconds;
        self.flops_hint = self.flops_hint.or(next.flops_hint);
        self
    }

    /// Jobs estimated to take longer than this (s of wall time) say so
    /// before they start.
    pub const ANNOUNCE_S: f64 = 20.0;

    /// "`job`: about 3 min" when the estimated wall time (`seconds`, over
    /// the threads the job uses) exceeds [`Self::ANNOUNCE_S`]: a long study
    /// says how long it will take before it starts.
    pub fn announcement(&self) -> Option<String> {
        (self.seconds > Self::ANNOUNCE_S).then(|| {
            if self.steps > 0.0 {
                format!(
                    "{}: about {} (estimated; {:.2e} time steps)",
                    self.job,
                    duration(self.seconds),
                    self.steps
                )
            } else {
                format!(
                    "{}: about {} (estimated; {:.2e} floating-point operations)",
                    self.job,
                    duration(self.seconds),
                    self.flops
                )
            }
        })
    }

    /// Fail with the estimate if a limit is exceeded; `free_disk_bytes` is
    /// the space left where the outputs go, if known.
    pub fn check(&self, limits: &Limits, free_disk_bytes: Option<f64>) -> Result<()> {
        // `within` is false for NaN: an estimate that is not a number fails.
        let within = |v: f64, limit: f64| v.partial_cmp(&limit).is_some_and(|o| o.is_le());
        let time = if self.seconds > 0.0 {
            format!(" (about {} on one core)", duration(self.seconds))
        } else {
            String::new()
        };
        if !within(self.memory_bytes, limits.max_memory_bytes) {
            return Err(Error::Capacity {
                what: self.job.clone(),
                requested: format!("about {} of memory", bytes(self.memory_bytes)),
                limit: bytes(limits.max_memory_bytes),
                hint: "; reduce the model (track.sleepers, track.modes_per_bay, the points or the run) or raise --max-memory".into(),
            });
        }
        if !within(self.steps, limits.max_steps) {
            return Err(Error::Capacity {
                what: self.job.clone(),
                requested: format!("{:.3e} time steps{time}", self.steps),
                limit: format!("{:.3e}", limits.max_steps),
                hint: "; lengthen run.dt_s, shorten the run (run.duration_s, run.distance_m) or raise --max-steps".into(),
            });
        }
        if !within(self.flops, limits.max_flops) {
            return Err(Error::Capacity {
                what: self.job.clone(),
                requested: format!("about {:.3e} floating-point operations{time}", self.flops),
                limit: format!("{:.3e} (--max-gflop {})", limits.max_flops, limits.max_flops / 1e9),
                hint: self.flops_hint.clone().unwrap_or_else(|| "; reduce the model (track.sleepers, track.modes_per_bay), skip the state-space problem (--no-damped), use fewer points, or raise --max-gflop".into()),
            });
        }
        if let Some(free) = free_disk_bytes {
            if !within(self.output_bytes, free) {
                return Err(Error::Capacity {
                    what: self.job.clone(),
                    requested: format!("about {} of output", bytes(self.output_bytes)),
                    limit: format!("{} free on the output's file system", bytes(free)),
                    hint: "; record fewer rows (output.record_every) or write elsewhere (--out)"
                        .into(),
                });
            }
        }
        Ok(())
    }
}

/// Memory of the program itself (bytes).
pub const PROGRAM_BYTES: f64 = 10e6;

/// Memory of the program and of rendering figures in the default style
/// (single column, 600 dpi: 28 MB); [`extra_figure_bytes`] adds what a
/// larger style needs.
pub fn base_bytes() -> f64 {
    PROGRAM_BYTES + crate::plot::FigureStyle::default().render_bytes()
}

/// What figures in `style` need beyond the default's (bytes, ≥ 0).
pub fn extra_figure_bytes(style: &crate::plot::FigureStyle) -> f64 {
    (style.render_bytes() - crate::plot::FigureStyle::default().render_bytes()).max(0.0)
}

/// Sizes of a time-domain run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSizes {
    /// Number of DOFs.
    pub dofs: usize,
    /// Number of rail modes.
    pub rail_modes: usize,
    /// Number of sleepers.
    pub sleepers: usize,
    /// Whether the moving window is used.
    pub window: bool,
    /// Number of wheels.
    pub wheels: usize,
    /// Number of time steps.
    pub steps: usize,
    /// Steps between recorded rows.
    pub record_every: usize,
    /// Columns of the history.
    pub channels: usize,
    /// Samples of the generated or resampled profiles.
    pub profile_samples: usize,
    /// Cosines × samples of the profiles generated by the direct sum
    /// (costed as in [`profile`]).
    pub profile_cosine_terms: f64,
    /// Bays the window moves over the run (0 for a fixed track).
    pub window_shifts: usize,
    /// The run has discrete defects: its set-up solves the full eigenproblem
    /// for the P2 mode (the impacts' filter and the Jenkins reference).
    pub impacts: bool,
    /// The track varies along the line (`[[track.variation]]`,
    /// `[[track.field]]`): a step may take the pad-coupled form, whose
    /// N_s × N_s products cost about `3.5 ns · N_s²` more (Example 2 with
    /// fields on all 100 sleepers: 44 µs against 10 µs a step, measured).
    pub varied_track: bool,
}

/// Set-up of one run (s, one core): the model, the rail's shapes at the
/// sleepers and the static equilibrium, `3 ms + 0.75 µs · N_c · N_s`
/// (measured, rough-track study with 1 step: 6.9 ms at 117 modes and 39
/// sleepers, 93 ms at 600 and 200; a Monte Carlo of 100 000 short runs
/// was estimated at 5.9 min without it and takes about 18), and with
/// impacts the targeted solve for the P2 mode (`analysis::modes::lowest`):
/// about 100 Lanczos steps, each a solve of about a time step's cost and an
/// orthogonalisation of 4·k·n flops (Example 2, 910 DOF: 5.8 ms measured,
/// 4.6 ms estimated).
pub fn setup_seconds(s: &RunSizes) -> f64 {
    let mut t = 3e-3 + 7.5e-7 * s.rail_modes as f64 * s.sleepers as f64;
    if s.impacts {
        let lanczos = 100.0;
        t += lanczos * step_seconds(s.dofs) + 4e-10 * lanczos * lanczos * s.dofs as f64;
    }
    t
}

/// Memory of a run's model, state and bounded records (bytes).
pub fn run_memory(s: &RunSizes) -> f64 {
    let (n, nc, ns) = (s.dofs as f64, s.rail_modes as f64, s.sleepers as f64);
    let mut m = 20.0 * nc * ns + 32.0 * ns * ns + 64.0 * n;
    if s.window {
        m += 16.0 * nc * nc;
    }
    let rows = (s.steps / s.record_every.max(1) + 1) as f64;
    m += 8.0 * rows.min(crate::results::history::MAX_ROWS as f64) * s.channels as f64;
    m += 8.0 * s.wheels as f64 * rows.min(crate::results::stats::MAX_SAMPLES as f64);
    m += 40.0 * s.profile_samples as f64;
    m
}

/// The estimate of `trackdyn run` (with its history written).
pub fn run(s: &RunSizes) -> Estimate {
    let mut e = Estimate::new(format!("the run of {} DOF over {} steps", s.dofs, s.steps));
    e.memory_bytes += run_memory(s);
    e.steps = s.steps as f64;
    // Recording: about 7 µs a 45-column row (0.15 µs a value: the channels
    // evaluated once, `numeric::sci`; `trackdyn bench` at record_every = 1
    // on Example 2, issue 21).
    let recorded = (s.steps / s.record_every.max(1) + 1) as f64 * s.channels as f64;
    e.seconds = setup_seconds(s) + run_step_seconds(s) * s.steps as f64 + 1.5e-7 * recorded;
    if s.profile_cosine_terms > 0.0 {
        e.flops += 7.0 * s.profile_cosine_terms;
        e.seconds += 2.75e-9 * s.profile_cosine_terms;
        e.flops_hint = Some(
            "; use fewer cosines (excitation.N.cosines), the fft method, a shorter run, or raise --max-gflop"
                .into(),
        );
    }
    if s.window {
        // Set-up: two N_c × N_c shift matrices, four sines an entry (about
        // 100 flops); each shift: two N_c × N_c products.
        let nc2 = (s.rail_modes as f64).powi(2);
        let window_flops = 200.0 * nc2 + 4.0 * nc2 * s.window_shifts as f64;
        e.flops += window_flops;
        e.seconds += window_flops / 1e9;
    }
    let rows = (s.steps / s.record_every.max(1) + 1) as f64;
    // history.csv: `{:.9e}` values, 16 characters and a separator each;
    // history.npy: 8 bytes each.
    e.output_bytes = rows * (17.0 + 8.0) * s.channels as f64 + 4e6;
    e
}

/// Output of a report's figures beyond its tables: up to a dozen PNG/SVG
/// pairs of 100–400 kB each at the default style (bytes).
pub const REPORT_FIGURES_BYTES: f64 = 4e6;

/// One row of a batch table (`runs.csv`, `sweep.csv`) with its JSON copy:
/// about ten values of 17 characters, twice (bytes).
pub const TABLE_ROW_BYTES: f64 = 300.0;

/// The estimate of a batch of independent jobs `each` (the points of a
/// sweep, the runs of a Monte Carlo) run `threads` at a time: the memory of
/// the largest `threads` at once plus `kept` (results held until the batch
/// is done), the sum of the steps and the work, the wall time shared over
/// the threads, and the report: [`REPORT_FIGURES_BYTES`] and `row_bytes`
/// per job.
pub fn batch(
    job: String,
    each: impl IntoIterator<Item = Estimate>,
    threads: usize,
    kept: f64,
    row_bytes: f64,
) -> Estimate {
    let mut total = Estimate {
        job,
        ..Default::default()
    };
    let threads = threads.max(1) as f64;
    let mut count = 0.0;
    for e in each {
        total.memory_bytes = total.memory_bytes.max(e.memory_bytes * threads);
        total.steps += e.steps;
        total.flops += e.flops;
        total.seconds += e.seconds / threads;
        if total.flops_hint.is_none() {
            total.flops_hint = e.flops_hint;
        }
        count += 1.0;
    }
    total.memory_bytes += kept;
    total.output_bytes = REPORT_FIGURES_BYTES + row_bytes * count;
    total
}

/// [`batch`] of `count` jobs like `one` (the runs of a Monte Carlo), in
/// closed form.
pub fn batch_of(
    job: String,
    one: Estimate,
    count: usize,
    threads: usize,
    row_bytes: f64,
) -> Estimate {
    let n = count as f64;
    let threads = threads.max(1) as f64;
    Estimate {
        job,
        memory_bytes: one.memory_bytes * threads,
        steps: one.steps * n,
        flops: one.flops * n,
        output_bytes: REPORT_FIGURES_BYTES + row_bytes * n,
        seconds: one.seconds * n / threads,
        flops_hint: one.flops_hint,
    }
}

/// The estimate of `trackdyn bench`: `repeats` times the bare loop and the
/// whole run beside it (its history streamed to a scratch directory, one
/// run's files at a time).
pub fn bench(s: &RunSizes, repeats: usize) -> Estimate {
    let mut e = run(s);
    e.job = format!(
        "the benchmark of {} DOF over 2 x {} x {} steps",
        s.dofs, repeats, s.steps
    );
    e.steps *= 2.0 * repeats as f64;
    e.seconds = repeats as f64 * (e.seconds + run_step_seconds(s) * s.steps as f64);
    e
}

/// Wall time of one time step (s) of the run `s`, one core: [`step_seconds`]
/// and, on a varied track, the pad-coupled form's `N_s²` products.
pub fn run_step_seconds(s: &RunSizes) -> f64 {
    let ns = s.sleepers as f64;
    step_seconds(s.dofs)
        + if s.varied_track {
            3.5e-9 * ns * ns
        } else {
            0.0
        }
}

/// Wall time of one time step (s) of a model of `dofs` DOFs, one core.
pub fn step_seconds(dofs: usize) -> f64 {
    1e-6 + 9e-9 * dofs as f64
}

/// The estimate of `trackdyn modes`.
pub fn modes(dofs: usize, damped: bool) -> Estimate {
    let n = dofs as f64;
    let mut e = Estimate::new(format!(
        "the eigenanalysis of {dofs} DOF{}",
        if damped {
            " (with the state-space problem)"
        } else {
            ""
        }
    ));
    e.memory_bytes += 72.0 * n * n;
    e.flops = 9.0 * n.powi(3);
    if damped {
        e.memory_bytes += 240.0 * n * n;
        e.flops += 25.0 * (2.0 * n).powi(3);
    }
    // About 1 GFLOP/s effective for these dense kernels on one core.
    e.seconds = e.flops / 1e9;
    e.output_bytes = 20e6 + 400.0 * n;
    e
}

/// The estimate of `trackdyn receptance` over `frequencies` points and
/// `responses` responses, on `threads` threads.
pub fn receptance(
    dofs: usize,
    sleepers: usize,
    frequencies: usize,
    responses: usize,
    threads: usize,
) -> Estimate {
    let (n, ns, f, r) = (
        dofs as f64,
        sleepers as f64,
        frequencies as f64,
        responses as f64,
    );
    let mut e = Estimate::new(format!(
        "the receptance of {dofs} DOF at {frequencies} frequencies"
    ));
    // Each worker thread's dense products touch about 130 MB of the gemm
    // kernels' thread-local workspace (private-gemm-x86, measured).
    e.memory_bytes +=
        64.0 * n * n + threads.max(1) as f64 * (100.0 * ns * ns + 130e6) + 48.0 * f * r;
    e.flops = 2000.0 * n * f * r + 2.0 * ns.powi(3) * f;
    e.seconds = e.flops / 1e9;
    e.output_bytes = 10e6 + f * r * 40.0;
    e
}

/// The estimate of `trackdyn roughness` for a profile of `samples` samples
/// made by `method` (`cosines` cosines for the direct sum).
///
/// Work: the direct sum costs about 7 flops and 2.75 ns per cosine and
/// sample (the rotation recurrence, measured: 20 000 and 40 000 cosines
/// over 20 001 samples, 1.24 s and 2.34 s); the inverse FFT 5 N log₂ N.
/// Writing: 0.15 µs a value as a run's history (two columns), figures
/// 0.2 s.
pub fn profile(
    samples: usize,
    method: crate::model::excitation::profile::Method,
    cosines: usize,
) -> Estimate {
    use crate::model::excitation::profile::Method;
    let n = samples as f64;
    let mut e = Estimate::new(match method {
        Method::Fft => format!("the profile of {samples} samples"),
        Method::Cosines => format!("the profile of {samples} samples from {cosines} cosines"),
    });
    e.memory_bytes += 40.0 * n + 36.0 * n;
    e.output_bytes = 36.0 * n + 4e6;
    let (flops, compute_s) = match method {
        Method::Fft => {
            let f = 5.0 * n * n.max(2.0).log2();
            (f, f / 1e9)
        }
        Method::Cosines => {
            let pairs = n * cosines as f64;
            (7.0 * pairs, 2.75e-9 * pairs)
        }
    };
    e.flops = flops;
    e.seconds = compute_s + 2.0 * 1.5e-7 * n + 0.2;
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_jobs_announce_their_time_and_set_up_counts() {
        let mut e = Estimate::new("Monte Carlo of 100000 runs".to_string());
        e.seconds = 800.0;
        e.steps = 1e8;
        assert_eq!(
            e.announcement().unwrap(),
            format!(
                "Monte Carlo of 100000 runs: about {} (estimated; 1.00e8 time steps)",
                duration(800.0)
            )
        );
        e.seconds = 5.0;
        assert_eq!(e.announcement(), None);
        // The rough-track study's set-up at 117 modes and 39 sleepers was
        // measured at 6.9 ms, at 600 and 200 at 93 ms.
        let sizes = |nc: usize, ns: usize| RunSizes {
            dofs: 361,
            rail_modes: nc,
            sleepers: ns,
            window: true,
            wheels: 4,
            steps: 1,
            record_every: 10,
            channels: 45,
            profile_samples: 0,
            profile_cosine_terms: 0.0,
            window_shifts: 0,
            impacts: false,
            varied_track: false,
        };
        let (a, b) = (
            setup_seconds(&sizes(117, 39)),
            setup_seconds(&sizes(600, 200)),
        );
        assert!(
            (a / 6.9e-3 - 1.0).abs() < 0.5 && (b / 93e-3 - 1.0).abs() < 0.2,
            "{a} {b}"
        );
    }

    #[test]
    fn limits_name_the_estimate_and_the_flag() {
        let l = Limits {
            max_memory_bytes: GIB,
            max_steps: 1e6,
            max_flops: 1e12,
        };
        let mut e = Estimate::new("job");
        e.steps = 4.5e11;
        e.seconds = 4.5e11 * 9e-6;
        let msg = e.check(&l, None).unwrap_err().to_string();
        assert!(
            msg.contains("4.500e11 time steps") && msg.contains("--max-steps"),
            "{msg}"
        );
        assert!(msg.contains("days"), "{msg}");
        let mut e = Estimate::new("job");
        e.memory_bytes = 3.0 * GIB;
        let msg = e.check(&l, None).unwrap_err().to_string();
        assert!(
            msg.contains("3.0 GiB") && msg.contains("--max-memory"),
            "{msg}"
        );
        let mut e = Estimate::new("job");
        e.output_bytes = 2e9;
        assert!(e
            .check(&l, Some(1e9))
            .unwrap_err()
            .to_string()
            .contains("free"));
        // NaN never passes.
        let mut e = Estimate::new("job");
        e.flops = f64::NAN;
        assert!(e.check(&l, None).is_err());
    }
}
