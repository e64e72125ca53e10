//! Time histories: one column per [`Channel`], one row per recorded step,
//! with the sample interval; and the recorder that fills them.

use ndarray::{Array2, ArrayView1};

use super::channel::Channel;
use crate::solver::observe::{Control, Observer, StepView};

/// A table of time histories.
#[derive(Debug, Clone)]
pub struct History {
    pub channels: Vec<Channel>,
    /// Time between two rows (s).
    pub sample_interval_s: f64,
    /// Rows = samples, columns = channels.
    pub data: Array2<f64>,
}

impl History {
    /// Column names (SI units in the names).
    pub fn names(&self) -> Vec<String> {
        self.channels.iter().map(|c| c.name()).collect()
    }
    /// The samples of a channel.
    pub fn channel(&self, c: &Channel) -> Option<ArrayView1<'_, f64>> {
        let k = self.channels.iter().position(|x| x == c)?;
        Some(self.data.column(k))
    }
    /// Column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.channels.iter().position(|c| c.name() == name)?;
        Some(self.data.column(k).to_vec())
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.data.nrows()
    }
    pub fn is_empty(&self) -> bool {
        self.data.nrows() == 0
    }
}

/// Records `channels` every `every` steps (step 0 included).
#[derive(Debug)]
pub struct HistoryRecorder {
    channels: Vec<Channel>,
    every: usize,
    monitor: usize,
    dt: f64,
    rows: Vec<f64>,
}

impl HistoryRecorder {
    /// `monitor_sleeper` (0-based) is where the bed channels are taken;
    /// `dt` is the time step (s).
    pub fn new(channels: Vec<Channel>, every: usize, monitor_sleeper: usize, dt: f64) -> Self {
        HistoryRecorder {
            channels,
            every: every.max(1),
            monitor: monitor_sleeper,
            dt,
            rows: Vec::new(),
        }
    }

    pub fn finish(self) -> History {
        let ncol = self.channels.len();
        let nrow = self.rows.len().checked_div(ncol).unwrap_or(0);
        let data = Array2::from_shape_vec((nrow, ncol), self.rows)
            .unwrap_or_else(|_| Array2::zeros((0, ncol)));
        History {
            channels: self.channels,
            sample_interval_s: self.every as f64 * self.dt,
            data,
        }
    }
}

impl Observer for HistoryRecorder {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        if v.step().is_multiple_of(self.every) {
            for c in &self.channels {
                self.rows.push(c.value(v, self.monitor));
            }
        }
        Control::Continue
    }
}
