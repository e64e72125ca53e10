//! Time histories: one column per [`Channel`], one row per recorded step,
//! with the sample interval; and the recorder that fills them.

use ndarray::{Array2, ArrayView1};

use super::channel::{Channel, RowCache};
use crate::solver::observe::{Control, Observer, StepView};

/// A table of time histories.
#[derive(Debug, Clone)]
pub struct History {
    /// The recorded channels, in column order.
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
    /// True when no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.data.nrows() == 0
    }
}

/// Rows an in-memory history holds at most: beyond, it keeps every other
/// row and doubles its sample interval (memory stays bounded on long runs;
/// the full-rate history goes to disk through a streaming writer).
pub const MAX_ROWS: usize = 1 << 17;

/// Where a [`HistoryRecorder`] streams its rows besides memory: a file
/// writer (`report::run::HistoryWriter`), a socket, a notebook.
pub trait RowSink {
    /// The sink takes every step's row (an anti-alias filter before its own
    /// decimation), not only the recorded ones.
    fn every_step(&self) -> bool {
        false
    }
    /// One row, in the recorder's channel order; [`Control::Stop`] ends the
    /// run (a failed write, a non-finite value).
    fn row(&mut self, view: &StepView<'_>, values: &[f64]) -> Control;
}

/// Records `channels` every `every` steps (step 0 included), in memory, at
/// most `max_rows` rows, and streams them to a [`RowSink`] if given: the
/// channels of a step are evaluated once for both.
pub struct HistoryRecorder<'s> {
    channels: Vec<Channel>,
    every: usize,
    dt: f64,
    rows: Vec<f64>,
    max_rows: usize,
    sink: Option<&'s mut dyn RowSink>,
    /// The sink's interval (the memory's doubles when it halves).
    sink_every: usize,
    cache: RowCache,
    row: Vec<f64>,
}

impl std::fmt::Debug for HistoryRecorder<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HistoryRecorder")
            .field("channels", &self.channels.len())
            .field("every", &self.every)
            .field("rows", &(self.rows.len() / self.channels.len().max(1)))
            .field("sink", &self.sink.is_some())
            .finish()
    }
}

impl<'s> HistoryRecorder<'s> {
    /// `dt` is the time step (s).
    pub fn new(channels: Vec<Channel>, every: usize, dt: f64) -> Self {
        let every = every.max(1);
        HistoryRecorder {
            channels,
            every,
            dt,
            rows: Vec::new(),
            max_rows: MAX_ROWS,
            sink: None,
            sink_every: every,
            cache: RowCache::default(),
            row: Vec::new(),
        }
    }

    /// Keep at most `rows` rows (at least 2).
    pub fn with_max_rows(mut self, rows: usize) -> Self {
        self.max_rows = rows.max(2);
        self
    }

    /// Stream every recorded row (every row, if the sink asks) to `sink`.
    pub fn with_sink(mut self, sink: &'s mut dyn RowSink) -> Self {
        self.sink = Some(sink);
        self
    }

    /// Every other row, at twice the interval.
    fn halve(&mut self) {
        let ncol = self.channels.len();
        let nrow = self.rows.len() / ncol.max(1);
        let mut w = 0;
        for r in (0..nrow).step_by(2) {
            for c in 0..ncol {
                self.rows[w * ncol + c] = self.rows[r * ncol + c];
            }
            w += 1;
        }
        self.rows.truncate(w * ncol);
        self.every *= 2;
    }

    /// The recorded history.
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

impl Observer for HistoryRecorder<'_> {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        let step = v.step();
        let to_sink = self
            .sink
            .as_ref()
            .is_some_and(|s| s.every_step() || step.is_multiple_of(self.sink_every));
        let mut to_memory = step.is_multiple_of(self.every);
        if to_memory && self.rows.len() >= self.max_rows * self.channels.len() {
            self.halve();
            to_memory = step.is_multiple_of(self.every);
        }
        if !to_sink && !to_memory {
            return Control::Continue;
        }
        Channel::row(&self.channels, v, &mut self.cache, &mut self.row);
        if to_memory {
            self.rows.extend_from_slice(&self.row);
        }
        match self.sink.as_mut() {
            Some(s) if to_sink => s.row(v, &self.row),
            _ => Control::Continue,
        }
    }
}

/// The CSV text of a history row: `{:.9e}` per value, as `history.csv`.
pub fn csv_row(values: impl Iterator<Item = f64>) -> String {
    let mut s = Vec::new();
    push_csv_row(&mut s, values);
    String::from_utf8(s).unwrap_or_default()
}

/// [`csv_row`] appended to `out` (no allocation once `out` has grown).
pub fn push_csv_row(out: &mut Vec<u8>, values: impl Iterator<Item = f64>) {
    for (k, v) in values.enumerate() {
        if k > 0 {
            out.push(b',');
        }
        crate::numeric::push_sci(out, v, 9);
    }
    out.push(b'\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halving_keeps_every_other_row_and_doubles_the_interval() {
        let mut h = HistoryRecorder::new(vec![Channel::Time], 1, 0.5).with_max_rows(4);
        for k in 0..4 {
            h.rows.push(k as f64);
        }
        h.halve();
        assert_eq!(h.rows, vec![0.0, 2.0]);
        let hist = h.finish();
        assert_eq!(hist.sample_interval_s, 1.0);
        assert_eq!(
            csv_row([1.0, -2.5].into_iter()),
            "1.000000000e0,-2.500000000e0\n"
        );
    }
}
