//! The outputs of a time-domain run: `summary.json`, `history.csv`,
//! `timing.json` and the counterparts of the paper's Figs. 5–8.

use std::io::Write;

use crate::error::{Error, Result};

mod charts;
pub use charts::charts;

use crate::output::Files;
use crate::plot::render_figure;
use crate::plot::FigureFiles;
use crate::results::history::push_csv_row;
use crate::results::{Channel, RowSink};
use crate::simulation::{RunOutput, Simulation};
use crate::solver::observe::{Control, StepView};

/// The time shown before and after the impact in the impact charts (s).
pub const IMPACT_WINDOW_S: [f64; 2] = [0.012, 0.038];

/// Write `summary.json`, `timing.json` and the figures of a run into `dir`
/// (`history.csv` is streamed during the run by a [`HistoryWriter`]);
/// `impact_window` as [`charts`].
pub fn write(
    out: &RunOutput,
    impact_window: Option<[f64; 2]>,
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    dir.write_json("timing.json", &out.timing)?;
    write_results(out, impact_window, dir)
}

/// `summary.json` and the figures of a run: what [`write()`] writes but the
/// timing (which differs from run to run; the committed `figures/` leave it
/// out).
pub fn write_results(
    out: &RunOutput,
    impact_window: Option<[f64; 2]>,
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    dir.write_json("summary.json", &out.summary)?;
    for (name, fig) in charts(out, impact_window) {
        render_figure(&fig, name, dir)?;
    }
    Ok(())
}

/// The name of wheel `index` (0-based, rear first) in the history's
/// contact-force column: `w4`, or `v2a4` in a train.
fn wheel_label(h: &crate::results::History, index: usize) -> Option<&'static str> {
    h.channels.iter().find_map(|c| match c {
        Channel::ContactForce { wheel } if wheel.index == index => Some(wheel.label),
        _ => None,
    })
}

/// The per-wheel lines of a run's console report: static and extreme
/// contact forces and the contact loss of each wheel. One vehicle: `wheel
/// 1` (the rearmost) to the leading wheel, as the per-wheel vectors of
/// `summary.json`. A train: its axles by name, the leading vehicle first
/// and each vehicle's leading axle first, as `summary.json` `axles`
/// (`v1a4 (leading)`, …), so that the console and the legends agree.
pub fn wheel_lines(out: &RunOutput) -> Vec<String> {
    let s = &out.summary;
    let nw = s.static_wheel_load_n.len();
    let label = |j: usize| wheel_label(&out.history, j);
    let train = !s.axles.is_empty();
    let order: Vec<usize> = if train {
        (0..nw).rev().collect()
    } else {
        (0..nw).collect()
    };
    order
        .into_iter()
        .map(|j| {
            let name = match label(j) {
                Some(l) if train => {
                    let lead = if j + 1 == nw { " (leading)" } else { "" };
                    format!("{l}{lead}")
                }
                _ => format!("wheel {}", j + 1),
            };
            format!(
                "{name}: static {:.1} kN, max {:.1} kN ({:.3} x static), min {:.1} kN, contact lost {:.2} ms",
                s.static_wheel_load_n[j] / 1e3,
                s.max_contact_force_n[j] / 1e3,
                s.peak_factor[j],
                s.min_contact_force_n[j] / 1e3,
                s.contact_loss_duration_s[j] * 1e3
            )
        })
        .collect()
}

/// Streams `history.csv` while the run goes: the standard channels every
/// `output.record_every` steps, so that a long run never holds its full
/// history in memory. An I/O error stops the run and is returned by
/// [`HistoryWriter::finish`].
pub struct HistoryWriter {
    channels: Vec<Channel>,
    out: std::io::BufWriter<std::fs::File>,
    shown: std::path::PathBuf,
    /// The same values at full precision, for numpy (`history.npy`; the
    /// columns are those of `history.csv`'s header).
    npy: super::npy::NpyRows,
    npy_shown: std::path::PathBuf,
    error: Option<Error>,
    /// The CSV text of the row being written (kept to spare an allocation).
    line: Vec<u8>,
    /// Bytes of `history.csv` written so far (checked against the file's
    /// size at the end).
    csv_bytes: u64,
    /// With `output.anti_alias` (and `record_every` > 1): every step's row
    /// goes through the low-pass, which hands back the rows to write.
    filter: Option<crate::results::decimate::AntiAlias>,
}

impl HistoryWriter {
    /// Create `history.csv` in `dir` for the run of `sim`.
    pub fn create(dir: &mut dyn Files, sim: &Simulation) -> Result<Self> {
        let path = dir.path_for("history.csv")?;
        let shown = dir.shown("history.csv");
        let file = std::fs::File::create(&path).map_err(|e| Error::write(&shown, e))?;
        let channels = Channel::standard(&sim.system, sim.settings.monitor_sleeper);
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        let header: Vec<String> = channels.iter().map(|c| c.name()).collect();
        let header = format!("{}\n", header.join(","));
        out.write_all(header.as_bytes())
            .map_err(|e| Error::write(&shown, e))?;
        let npy_path = dir.path_for("history.npy")?;
        let npy_shown = dir.shown("history.npy");
        let npy = std::fs::File::create(&npy_path)
            .and_then(|f| super::npy::NpyRows::create(f, channels.len()))
            .map_err(|e| Error::write(&npy_shown, e))?;
        let every = sim.settings.record_every.max(1);
        let filter = (sim.settings.anti_alias && every > 1).then(|| {
            let time: Vec<usize> = channels
                .iter()
                .position(|c| *c == Channel::Time)
                .into_iter()
                .collect();
            crate::results::decimate::AntiAlias::new(every, time)
        });
        Ok(HistoryWriter {
            filter,
            npy,
            npy_shown,
            channels,
            out,
            shown,
            error: None,
            line: Vec::new(),
            csv_bytes: header.len() as u64,
        })
    }

    /// Write one row (to both files).
    fn write_row(&mut self, values: &[f64]) -> Control {
        if let Err(e) = self.npy.push(values) {
            self.error = Some(Error::write(&self.npy_shown, e));
            return Control::Stop;
        }
        self.line.clear();
        push_csv_row(&mut self.line, values.iter().copied());
        if let Err(e) = self.out.write_all(&self.line) {
            self.error = Some(Error::write(&self.shown, e));
            return Control::Stop;
        }
        self.csv_bytes += self.line.len() as u64;
        Control::Continue
    }

    /// Flush and report the first error, if any.
    pub fn finish(mut self) -> Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if let Some(f) = self.filter.take() {
            for row in f.finish() {
                self.write_row(&row);
            }
            if let Some(e) = self.error.take() {
                return Err(e);
            }
        }
        self.out.flush().map_err(|e| Error::write(&self.shown, e))?;
        crate::output::check_size(self.out.get_ref(), self.csv_bytes, &self.shown)?;
        let shown = self.npy_shown.clone();
        self.npy.finish().map_err(|e| Error::write(&shown, e))
    }
}

impl RowSink for HistoryWriter {
    fn every_step(&self) -> bool {
        self.filter.is_some()
    }

    fn row(&mut self, v: &StepView<'_>, values: &[f64]) -> Control {
        if self.error.is_some() {
            return Control::Stop;
        }
        if let Some(k) = values.iter().position(|x| !x.is_finite()) {
            self.error = Some(Error::Unstable {
                time: v.time(),
                quantity: self.channels[k].name(),
                value: values[k],
            });
            return Control::Stop;
        }
        match self.filter.as_mut() {
            None => self.write_row(values),
            Some(f) => match f.push(values) {
                Some(row) => self.write_row(&row),
                None => Control::Continue,
            },
        }
    }
}
