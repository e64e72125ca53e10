//! The outputs of a time-domain run: `summary.json`, `history.csv`,
//! `timing.json` and the counterparts of the paper's Figs. 5–8.

use std::io::Write;

use crate::error::{Error, Result};
use crate::output::Files;
use crate::plot::{render, Chart};
use crate::results::history::csv_row;
use crate::results::{BedLayer, Channel};
use crate::simulation::{RunOutput, Simulation};
use crate::solver::observe::{Control, Observer, StepView};

/// Write `summary.json`, `timing.json` and the figures of a run into `dir`
/// (`history.csv` is streamed during the run by a [`HistoryWriter`]).
pub fn write(out: &RunOutput, dir: &mut dyn Files) -> Result<()> {
    dir.write_json("summary.json", &out.summary)?;
    dir.write_json("timing.json", &out.timing)?;
    for (name, chart) in charts(out) {
        render(&chart, name, dir)?;
    }
    Ok(())
}

/// Streams `history.csv` while the run goes: the standard channels every
/// `output.record_every` steps, so that a long run never holds its full
/// history in memory. An I/O error stops the run and is returned by
/// [`HistoryWriter::finish`].
pub struct HistoryWriter {
    channels: Vec<Channel>,
    every: usize,
    monitor: usize,
    out: std::io::BufWriter<std::fs::File>,
    shown: std::path::PathBuf,
    error: Option<Error>,
}

impl HistoryWriter {
    /// Create `history.csv` in `dir` for the run of `sim`.
    pub fn create(dir: &mut dyn Files, sim: &Simulation) -> Result<Self> {
        let path = dir.path_for("history.csv")?;
        let shown = dir.shown("history.csv");
        let file = std::fs::File::create(&path).map_err(|e| Error::write(&shown, e))?;
        let channels = Channel::standard(&sim.system);
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        let header: Vec<String> = channels.iter().map(|c| c.name()).collect();
        writeln!(out, "{}", header.join(",")).map_err(|e| Error::write(&shown, e))?;
        Ok(HistoryWriter {
            channels,
            every: sim.settings.record_every.max(1),
            monitor: sim.settings.monitor_sleeper,
            out,
            shown,
            error: None,
        })
    }

    /// Flush and report the first error, if any.
    pub fn finish(mut self) -> Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush().map_err(|e| Error::write(&self.shown, e))
    }
}

impl Observer for HistoryWriter {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        if self.error.is_some() || !v.step().is_multiple_of(self.every) {
            return Control::Continue;
        }
        let values: Vec<f64> = self
            .channels
            .iter()
            .map(|c| c.value(v, self.monitor))
            .collect();
        if let Some(k) = values.iter().position(|x| !x.is_finite()) {
            self.error = Some(Error::Unstable {
                time: v.time(),
                quantity: self.channels[k].name(),
                value: values[k],
            });
            return Control::Stop;
        }
        let row = csv_row(values.into_iter());
        if let Err(e) = self.out.write_all(row.as_bytes()) {
            self.error = Some(Error::write(&self.shown, e));
            return Control::Stop;
        }
        Control::Continue
    }
}

/// Index range of the samples within [t0, t1].
fn window(t: &[f64], t0: f64, t1: f64) -> std::ops::Range<usize> {
    let a = t.iter().position(|&x| x >= t0).unwrap_or(0);
    let b = t.iter().rposition(|&x| x <= t1).map_or(t.len(), |i| i + 1);
    a..b.max(a)
}

/// The counterparts of the paper's Figs. 5–8 for one run: the contact force
/// of every wheel over the whole run, and, around the largest impact (when
/// the peak exceeds 1.1 × static), the contact force, the displacements at
/// the contact, the track bed and the suspension forces of that wheel.
pub fn charts(out: &RunOutput) -> Vec<(&'static str, Chart)> {
    let h = &out.history;
    let s = &out.summary;
    let t: Vec<f64> = h
        .channel(&Channel::Time)
        .map(|c| c.to_vec())
        .unwrap_or_default();
    let nw = s.static_wheel_load_n.len();
    let p0 = s.static_wheel_load_n[0];
    let col = |c: Channel| {
        h.channel(&c)
            .map(|v| v.to_vec())
            .unwrap_or_else(|| vec![f64::NAN; t.len()])
    };
    let mut charts = Vec::new();
    let mut cf = Chart::new(
        &format!("{}: contact force", super::heading(&s.title, &s.subtitle)),
        "Time (s)",
        "Contact force factor P / P_static (-)",
    );
    for j in 1..=nw {
        let p: Vec<f64> = col(Channel::ContactForce { wheel: j - 1 })
            .iter()
            .map(|v| v / s.static_wheel_load_n[j - 1])
            .collect();
        cf = cf.with(&format!("wheel {j}"), &t, &p);
    }
    charts.push(("contact_force", cf));
    let j = (0..nw)
        .max_by(|&a, &b| s.peak_factor[a].total_cmp(&s.peak_factor[b]))
        .unwrap_or(0)
        + 1;
    let impact = s.peak_factor[j - 1] > 1.1;
    let r = if impact {
        let tm = s.time_of_max_contact_force_s[j - 1];
        window(&t, tm - 0.012, tm + 0.038)
    } else {
        0..t.len()
    };
    let tw = &t[r.clone()];
    let scaled =
        |c: Channel, f: f64| -> Vec<f64> { col(c)[r.clone()].iter().map(|v| v * f).collect() };
    let suffix = if impact {
        format!(" (wheel {j}, around the impact)")
    } else {
        format!(" (wheel {j})")
    };
    if impact {
        let cfi = Chart::new(
            &format!("Contact force factor{suffix}"),
            "Time (s)",
            "P / P_static (-)",
        )
        .with(
            &format!("wheel {j}"),
            tw,
            &scaled(
                Channel::ContactForce { wheel: j - 1 },
                1.0 / s.static_wheel_load_n[j - 1],
            ),
        );
        charts.push(("contact_force_impact", cfi));
    }
    // P1/P2: the first impact of the wheel with the most, the raw force,
    // the force low-passed for P2 (the same filter, on the history's
    // samples) and the picked points.
    if let Some(w) = s
        .impacts
        .iter()
        .filter(|w| !w.impacts.is_empty())
        .max_by_key(|w| w.impacts.len())
    {
        let i = &w.impacts[0];
        let raw = col(Channel::ContactForce { wheel: w.wheel - 1 });
        let set = &s.impact_settings;
        let fs = if t.len() > 1 {
            1.0 / (t[1] - t[0])
        } else {
            1.0
        };
        let low = crate::analysis::impact::low_pass_zero_phase(&raw, fs, set.cutoff_hz);
        let (a, b) = (
            i.impact_s - 0.25 * set.p2_window_s,
            i.impact_s + 1.5 * set.p2_window_s,
        );
        let k: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= a && t[k] <= b).collect();
        let ms = |k: &usize| (t[*k] - i.impact_s) * 1e3;
        let xs: Vec<f64> = k.iter().map(ms).collect();
        let kn = |v: &[f64]| -> Vec<f64> { k.iter().map(|&k| v[k] / 1e3).collect() };
        let chart = Chart::new(
            &format!(
                "{}: P1 and P2, wheel {} ({})",
                super::heading(&s.title, &s.subtitle),
                w.wheel,
                i.cause
            ),
            "Time after the impact (ms)",
            "Contact force (kN)",
        )
        .with("contact force", &xs, &kn(&raw))
        .with(
            &format!("low-passed at {:.0} Hz (zero phase)", set.cutoff_hz),
            &xs,
            &kn(&low),
        )
        .with_points(
            "P1, P2",
            &[i.p1_after_s * 1e3, i.p2_after_s * 1e3],
            &[i.p1_n / 1e3, i.p2_n / 1e3],
        )
        .annotate(
            i.p1_after_s * 1e3,
            i.p1_n / 1e3,
            &format!(" P1 {:.1} kN", i.p1_n / 1e3),
        )
        .annotate(
            i.p2_after_s * 1e3,
            i.p2_n / 1e3,
            &format!(" P2 {:.1} kN", i.p2_n / 1e3),
        );
        charts.push(("impact_p1_p2", chart));
    }
    let disp = Chart::new(
        &format!("Displacements at the contact point{suffix}"),
        "Time (s)",
        "Displacement, downward (mm)",
    )
    .with(
        "wheel",
        tw,
        &scaled(Channel::WheelDisplacement { wheel: j - 1 }, 1e3),
    )
    .with(
        "rail under wheel",
        tw,
        &scaled(Channel::RailDisplacement { wheel: j - 1 }, 1e3),
    )
    .with(
        "irregularity depth",
        tw,
        &scaled(Channel::Irregularity { wheel: j - 1 }, 1e3),
    );
    charts.push(("displacement", disp));
    let mut layers = Chart::new(
        "Track bed at the monitored sleeper",
        "Time (s)",
        "Displacement, downward (mm)",
    );
    for layer in BedLayer::ALL {
        let c = Channel::BedDisplacement { layer };
        if h.channel(&c).is_some() {
            layers = layers.with(layer.name(), tw, &scaled(c, 1e3));
        }
    }
    charts.push(("track_layers", layers));
    if nw > 1 {
        let mut susp = Chart::new(
            &format!("Suspension force factors{suffix}"),
            "Time (s)",
            "Force / P_static (-), compression positive",
        );
        for c in &h.channels {
            if let Channel::SuspensionForce { name } = c {
                susp = susp.with(&name.replace('_', " "), tw, &scaled(*c, 1.0 / p0));
            }
        }
        charts.push(("suspension", susp));
    }
    charts
}
