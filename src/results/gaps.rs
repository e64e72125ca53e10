//! The closures of the gaps under sleepers during a run (`summary.json`
//! `gaps`): when each gap closed, for how long, and the sleeper–ballast
//! impact force (the gap element's force, Eq. 12's sleeper element and
//! ballast block in series).

use serde::Serialize;

use crate::model::track::Gap;
use crate::solver::observe::{Control, Observer, StepView};

/// Most closures listed per sleeper (the count goes on).
pub const MAX_LISTED_CLOSURES: usize = 200;

/// One closure of a gap: from the first step with a force to the first
/// step without.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Closure {
    /// Time of the first step with the gap closed (s).
    pub start_s: f64,
    /// Time of the first step with it open again (s); `None`: closed at
    /// the end of the run.
    pub end_s: Option<f64>,
    /// How long it stayed closed (s).
    pub duration_s: f64,
    /// Largest force during the closure (N) and its time (s).
    pub peak_force_n: f64,
    /// Time of that force (s).
    pub time_of_peak_s: f64,
}

/// The closures of one sleeper's gap.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct GapClosures {
    /// The sleeper (1-based, as in the scenario).
    pub sleeper: usize,
    /// The gap (m).
    pub gap_m: f64,
    /// Closed in the initial static state (under the self-weight and the
    /// wagon).
    pub closed_at_start: bool,
    /// Number of closures, including one at the start.
    pub closures: usize,
    /// Time closed in total (s).
    pub closed_s: f64,
    /// Largest force of the run (N) and its time (s).
    pub peak_force_n: f64,
    /// Time of that force (s).
    pub time_of_peak_s: f64,
    /// The first [`MAX_LISTED_CLOSURES`] closures.
    pub list: Vec<Closure>,
}

/// Records every step's gap forces into [`GapClosures`].
#[derive(Debug, Clone)]
pub struct GapRecorder {
    out: Vec<GapClosures>,
    open: Vec<Option<Closure>>,
    started: bool,
}

impl GapRecorder {
    /// A recorder of the gaps `gaps`.
    pub fn new(gaps: &[Gap]) -> Self {
        GapRecorder {
            out: gaps
                .iter()
                .map(|g| GapClosures {
                    sleeper: g.sleeper + 1,
                    gap_m: g.gap_m,
                    closed_at_start: false,
                    closures: 0,
                    closed_s: 0.0,
                    peak_force_n: 0.0,
                    time_of_peak_s: 0.0,
                    list: Vec::new(),
                })
                .collect(),
            open: vec![None; gaps.len()],
            started: false,
        }
    }

    /// The closures, those still closed ending at `end_s`.
    pub fn finish(mut self, end_s: f64) -> Vec<GapClosures> {
        for (k, c) in self.open.iter_mut().enumerate() {
            if let Some(mut c) = c.take() {
                c.duration_s = end_s - c.start_s;
                self.out[k].closed_s += c.duration_s;
                if self.out[k].list.len() < MAX_LISTED_CLOSURES {
                    self.out[k].list.push(c);
                }
            }
        }
        self.out
    }
}

impl Observer for GapRecorder {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        let t = v.time();
        for (k, &f) in v.gap_forces().iter().enumerate() {
            let o = &mut self.out[k];
            if f > o.peak_force_n {
                o.peak_force_n = f;
                o.time_of_peak_s = t;
            }
            match (&mut self.open[k], f > 0.0) {
                (None, true) => {
                    if !self.started {
                        o.closed_at_start = true;
                    }
                    o.closures += 1;
                    self.open[k] = Some(Closure {
                        start_s: t,
                        end_s: None,
                        duration_s: 0.0,
                        peak_force_n: f,
                        time_of_peak_s: t,
                    });
                }
                (Some(c), true) => {
                    if f > c.peak_force_n {
                        c.peak_force_n = f;
                        c.time_of_peak_s = t;
                    }
                }
                (Some(_), false) => {
                    let mut c = self.open[k].take().expect("open");
                    c.end_s = Some(t);
                    c.duration_s = t - c.start_s;
                    o.closed_s += c.duration_s;
                    if o.list.len() < MAX_LISTED_CLOSURES {
                        o.list.push(c);
                    }
                }
                (None, false) => {}
            }
        }
        self.started = true;
        Control::Continue
    }
}
