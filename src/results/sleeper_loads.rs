//! The loads of every sleeper during a passage (`summary.json`
//! `sleeper_loads`): per line sleeper the largest and smallest rail-seat
//! force (pads and fasteners, Eq. 4), the largest force of the element
//! below it (Eq. 12, sleeper element and ballast in series; the gap force
//! over a gap), and the number of rail-seat load cycles above a threshold
//! (a rainflow count, [`crate::signal::rainflow`]). On a moving window a
//! sleeper is recorded while it is on the window's track.
//!
//! The forces are those of the channels `pad_force_n` and
//! `sleeper_support_force_n` at each sleeper, computed for all sleepers at
//! once (O(N_c + N_s²) per sample, [`StepView::sleeper_forces`]) every
//! `every` steps: the history's rate by default. A passing axle loads a
//! rail seat over a few sleeper spacings (tens of ms at 30 m/s), which
//! that rate resolves; an impact's peak of a few hundred µs is read at the
//! monitored sleeper's full-rate history and in `impacts`.

use serde::Serialize;

use crate::signal::rainflow::{count_above, rainflow, Reversals};
use crate::solver::observe::{Control, Observer, SleeperForces, StepView};

/// How the sleeper loads are sampled and counted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeperLoadSettings {
    /// Sample every n-th step (≥ 1).
    pub every: usize,
    /// A rail-seat cycle counts when its range exceeds this (N); None:
    /// [`DEFAULT_THRESHOLD`] of the mean static wheel load.
    pub cycle_threshold_n: Option<f64>,
}

/// The default cycle threshold as a fraction of the mean static wheel
/// load: a passing axle loads a rail seat by about 40–50 % of its wheel
/// load (Eq. 4's pad share), a roughness ripple by a few per cent.
pub const DEFAULT_THRESHOLD: f64 = 0.1;

/// Bins of the range histogram per threshold.
const BINS_PER_THRESHOLD: f64 = 2.0;

/// Fraction of the threshold below which a reversal is noise (the
/// rainflow gate).
const GATE_FRACTION: f64 = 0.05;

#[derive(Debug, Clone)]
struct Record {
    max_pad: f64,
    t_max_pad: f64,
    min_pad: f64,
    max_support: f64,
    reversals: Reversals,
}

/// Statistics over the sleepers that every axle passed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct LoadStatistics {
    /// Mean, standard deviation, 95th percentile and largest value over
    /// the sleepers (N or cycles).
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
}

/// The sleeper loads of a run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SleeperLoads {
    /// Time between samples (s).
    pub sample_interval_s: f64,
    /// Rail-seat cycles are counted above this range (N).
    pub cycle_threshold_n: f64,
    /// Line sleepers recorded (1-based, counted from x = 0) and their
    /// positions (m).
    pub sleeper: Vec<usize>,
    /// Position of each recorded sleeper (m).
    pub position_m: Vec<f64>,
    /// Wheels that passed over each sleeper during the run.
    pub axles_passed: Vec<usize>,
    /// Largest rail-seat force of each sleeper (N).
    pub max_rail_seat_force_n: Vec<f64>,
    /// Its time (s).
    pub time_of_max_rail_seat_force_s: Vec<f64>,
    /// Most negative is the largest pull on the fastening (N).
    pub min_rail_seat_force_n: Vec<f64>,
    /// Largest force of each sleeper on its support (N).
    pub max_support_force_n: Vec<f64>,
    /// Rainflow cycles of the rail-seat force with a range above the
    /// threshold (half cycles count ½).
    pub cycles_above_threshold: Vec<f64>,
    /// The sleepers every axle passed, and over them: the largest
    /// rail-seat force, the largest support force and the cycle count.
    pub passed_by_all_axles: usize,
    /// Statistics of the largest rail-seat force (N).
    pub rail_seat_statistics_n: Option<LoadStatistics>,
    /// Statistics of the largest support force (N).
    pub support_statistics_n: Option<LoadStatistics>,
    /// Statistics of the cycle count.
    pub cycle_statistics: Option<LoadStatistics>,
    /// Rainflow cycles of all those sleepers by range: bin `k` holds the
    /// ranges in `[k w, (k+1) w)` (w = `range_bin_width_n`).
    pub range_bin_width_n: f64,
    /// Cycles per bin.
    pub range_histogram: Vec<f64>,
}

/// Records the sleeper loads during a run (see the module).
#[derive(Debug, Clone)]
pub struct SleeperLoadRecorder {
    every: usize,
    threshold_n: f64,
    forces: SleeperForces,
    /// By line sleeper (0-based).
    records: Vec<Option<Record>>,
    start_positions: Option<Vec<f64>>,
    end_positions: Vec<f64>,
    dt: f64,
}

impl SleeperLoadRecorder {
    /// For a run whose wheels carry `static_loads` (N).
    pub fn new(settings: SleeperLoadSettings, static_loads: &[f64]) -> Self {
        let mean = static_loads.iter().sum::<f64>() / static_loads.len().max(1) as f64;
        SleeperLoadRecorder {
            every: settings.every.max(1),
            threshold_n: settings
                .cycle_threshold_n
                .unwrap_or(DEFAULT_THRESHOLD * mean),
            forces: SleeperForces::default(),
            records: Vec::new(),
            start_positions: None,
            end_positions: Vec::new(),
            dt: 0.0,
        }
    }

    /// What was recorded; `spacing_m` the sleeper spacing.
    pub fn finish(self, spacing_m: f64) -> SleeperLoads {
        let threshold = self.threshold_n;
        let bin = threshold / BINS_PER_THRESHOLD;
        let start = self.start_positions.unwrap_or_default();
        let mut out = SleeperLoads {
            sample_interval_s: self.dt * self.every as f64,
            cycle_threshold_n: threshold,
            sleeper: Vec::new(),
            position_m: Vec::new(),
            axles_passed: Vec::new(),
            max_rail_seat_force_n: Vec::new(),
            time_of_max_rail_seat_force_s: Vec::new(),
            min_rail_seat_force_n: Vec::new(),
            max_support_force_n: Vec::new(),
            cycles_above_threshold: Vec::new(),
            passed_by_all_axles: 0,
            rail_seat_statistics_n: None,
            support_statistics_n: None,
            cycle_statistics: None,
            range_bin_width_n: bin,
            range_histogram: Vec::new(),
        };
        let nw = start.len();
        let (mut seat, mut support, mut cycles) = (Vec::new(), Vec::new(), Vec::new());
        for (g, r) in self.records.iter().enumerate() {
            let Some(r) = r else { continue };
            let x = (g as f64 + 0.5) * spacing_m;
            let passed = start
                .iter()
                .zip(&self.end_positions)
                .filter(|(a, b)| a.min(**b) < x && x <= a.max(**b))
                .count();
            let c = rainflow(&r.reversals.points());
            let above = count_above(&c, threshold);
            out.sleeper.push(g + 1);
            out.position_m.push(x);
            out.axles_passed.push(passed);
            out.max_rail_seat_force_n.push(r.max_pad);
            out.time_of_max_rail_seat_force_s.push(r.t_max_pad);
            out.min_rail_seat_force_n.push(r.min_pad);
            out.max_support_force_n.push(r.max_support);
            out.cycles_above_threshold.push(above);
            if nw > 0 && passed == nw {
                seat.push(r.max_pad);
                support.push(r.max_support);
                cycles.push(above);
                for c in &c {
                    let k = (c.range / bin).floor() as usize;
                    if out.range_histogram.len() <= k {
                        out.range_histogram.resize(k + 1, 0.0);
                    }
                    out.range_histogram[k] += c.count;
                }
            }
        }
        out.passed_by_all_axles = seat.len();
        out.rail_seat_statistics_n = statistics(&seat);
        out.support_statistics_n = statistics(&support);
        out.cycle_statistics = statistics(&cycles);
        out
    }
}

/// Mean, sample standard deviation, 95th percentile
/// ([`crate::signal::order::percentile`]) and maximum; None for no values.
fn statistics(x: &[f64]) -> Option<LoadStatistics> {
    if x.is_empty() {
        return None;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let std = if x.len() > 1 {
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let p95 = crate::signal::order::percentile(&s, 95.0);
    Some(LoadStatistics {
        mean,
        std,
        p95,
        max: s[s.len() - 1],
    })
}

impl Observer for SleeperLoadRecorder {
    fn observe(&mut self, view: &StepView<'_>) -> Control {
        self.dt = view.dt();
        if self.start_positions.is_none() {
            self.start_positions = Some(view.wheel_positions().to_vec());
        }
        self.end_positions.clear();
        self.end_positions.extend_from_slice(view.wheel_positions());
        if !view.step().is_multiple_of(self.every) {
            return Control::Continue;
        }
        view.sleeper_forces(&mut self.forces);
        let sys = view.system();
        let ns = sys.track.n_sleepers();
        let d = sys.track.rail.length / ns as f64;
        let base = (sys.track_origin / d).round() as i64;
        let t = view.time();
        let gate = GATE_FRACTION * self.threshold_n;
        for i in 0..ns {
            let g = base + i as i64;
            if g < 0 {
                continue;
            }
            let g = g as usize;
            if self.records.len() <= g {
                self.records.resize(g + 1, None);
            }
            let (p, q) = (self.forces.pad_n[i], self.forces.support_n[i]);
            let r = self.records[g].get_or_insert_with(|| Record {
                max_pad: f64::NEG_INFINITY,
                t_max_pad: t,
                min_pad: f64::INFINITY,
                max_support: f64::NEG_INFINITY,
                reversals: Reversals::new(gate),
            });
            if p > r.max_pad {
                r.max_pad = p;
                r.t_max_pad = t;
            }
            r.min_pad = r.min_pad.min(p);
            r.max_support = r.max_support.max(q);
            r.reversals.push(p);
        }
        Control::Continue
    }
}
