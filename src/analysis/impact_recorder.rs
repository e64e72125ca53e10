//! The impact recorder: every step's contact force, kept only where impacts
//! are read (around each defect span of each wheel, and after each landing
//! from a contact loss), and every contact-loss interval — so P1 is read at
//! the full time resolution of the run without keeping a long run's force
//! history.

use serde::Serialize;

use crate::analysis::impact::{impacts, Impact, ImpactSettings, Span};
use crate::model::system::System;
use crate::solver::observe::{Control, Observer, StepView};

/// Signal recorded on both sides of what is read, in filter time
/// constants `1/f_c`: the zero-phase filter's response has died out within
/// 3/f_c, so a segment's ends (odd-reflection padded) do not reach the
/// impact. With only 1 ms before it, the padding mirrored the impact spike
/// into the filtered force.
const FILTER_MARGINS: f64 = 3.0;

/// The impacts of one wheel, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelImpacts {
    /// 1-based, as in the history's column names.
    pub wheel: usize,
    /// Every impact of this wheel, in time order.
    pub impacts: Vec<Impact>,
    /// Every contact loss: start (s) and duration (s).
    pub contact_losses: Vec<(f64, f64)>,
}

/// A stretch of recorded forces of one wheel.
#[derive(Debug, Clone, Default)]
struct Segment {
    t: Vec<f64>,
    force: Vec<f64>,
    spans: Vec<Span>,
    /// The window it records (None: after a landing outside the windows).
    window: Option<usize>,
}

#[derive(Debug, Clone, Default)]
struct WheelRecord {
    /// Recording windows (s), merged, in time order; `next` the first not
    /// yet passed.
    windows: Vec<(f64, f64, Vec<Span>)>,
    next: usize,
    open: Option<Segment>,
    done: Vec<Segment>,
    loss_start: Option<f64>,
    losses: Vec<(f64, f64)>,
    /// Recording after a landing outside every window, until this time.
    extra_until: f64,
    /// The last `3/f_c` s of forces while not recording, to start such a
    /// segment with.
    recent: std::collections::VecDeque<(f64, f64)>,
}

/// Observer that collects what [`WheelImpacts`] needs.
#[derive(Debug, Clone)]
pub struct ImpactRecorder {
    settings: ImpactSettings,
    wheels: Vec<WheelRecord>,
}

impl ImpactRecorder {
    /// Whether any wheel of `sys` meets a defect within `duration_s`.
    pub fn has_spans(sys: &System, duration_s: f64) -> bool {
        (0..sys.n_wheels()).any(|j| {
            let (x0, x1) = (
                sys.wheel_position(j, 0.0),
                sys.wheel_position(j, duration_s),
            );
            sys.excitations
                .iter()
                .any(|e| !e.impact_spans(j, x0.min(x1), x0.max(x1)).is_empty())
        })
    }

    /// For `sys` run over `duration_s` from t = 0.
    pub fn new(sys: &System, duration_s: f64, settings: ImpactSettings) -> Self {
        let margin = FILTER_MARGINS / settings.cutoff_hz;
        let after = settings.p2_window_s + settings.p1_window_s + margin;
        let v = sys.speed;
        let wheels = (0..sys.n_wheels())
            .map(|j| {
                let (x0, x1) = (
                    sys.wheel_position(j, 0.0),
                    sys.wheel_position(j, duration_s),
                );
                let mut spans: Vec<Span> = Vec::new();
                for (k, e) in sys.excitations.iter().enumerate() {
                    for (a, b) in e.impact_spans(j, x0.min(x1), x0.max(x1)) {
                        if v > 0.0 {
                            spans.push(Span {
                                from_s: (a - x0) / v,
                                to_s: (b - x0) / v,
                                cause: format!("excitation {}", k + 1),
                            });
                        }
                    }
                }
                spans.sort_by(|a, b| a.from_s.total_cmp(&b.from_s));
                let mut windows: Vec<(f64, f64, Vec<Span>)> = Vec::new();
                for s in spans {
                    let (a, b) = (s.from_s - margin, s.to_s + after);
                    match windows.last_mut() {
                        Some(w) if a <= w.1 => {
                            w.1 = w.1.max(b);
                            w.2.push(s);
                        }
                        _ => windows.push((a, b, vec![s])),
                    }
                }
                WheelRecord {
                    windows,
                    ..Default::default()
                }
            })
            .collect();
        ImpactRecorder { settings, wheels }
    }

    /// Everything recorded, read: impacts and contact losses per wheel.
    pub fn finish(mut self, end_s: f64) -> Vec<WheelImpacts> {
        let s = self.settings;
        self.wheels
            .iter_mut()
            .enumerate()
            .map(|(j, w)| {
                if let Some(open) = w.open.take() {
                    w.done.push(open);
                }
                if let Some(a) = w.loss_start.take() {
                    w.losses.push((a, end_s - a));
                }
                let impacts = w
                    .done
                    .iter()
                    .flat_map(|seg| impacts(&seg.t, &seg.force, &seg.spans, &s))
                    .collect();
                WheelImpacts {
                    wheel: j + 1,
                    impacts,
                    contact_losses: w.losses.clone(),
                }
            })
            .collect()
    }
}

impl Observer for ImpactRecorder {
    fn observe(&mut self, view: &StepView<'_>) -> Control {
        let t = view.time();
        let margin = FILTER_MARGINS / self.settings.cutoff_hz;
        let after = self.settings.p2_window_s + self.settings.p1_window_s + margin;
        for (w, &p) in self.wheels.iter_mut().zip(view.contact_forces()) {
            while w.next < w.windows.len() && w.windows[w.next].1 < t {
                w.next += 1;
            }
            let in_window = w
                .windows
                .get(w.next)
                .is_some_and(|(a, b, _)| *a <= t && t <= *b);
            // Contact losses, and a landing outside every window.
            match (p <= 0.0, w.loss_start) {
                (true, None) => w.loss_start = Some(t),
                (false, Some(a)) => {
                    w.losses.push((a, t - a));
                    w.loss_start = None;
                    if !in_window && t > w.extra_until {
                        if let Some(open) = w.open.take() {
                            w.done.push(open);
                        }
                        let (tt, ff) = w.recent.drain(..).unzip();
                        w.open = Some(Segment {
                            t: tt,
                            force: ff,
                            spans: vec![Span {
                                from_s: t,
                                to_s: t,
                                cause: crate::analysis::impact::LANDING.into(),
                            }],
                            window: None,
                        });
                        w.extra_until = t + after;
                    }
                }
                _ => {}
            }
            let recording = in_window || t <= w.extra_until;
            // Entering a window closes a segment of another.
            let current = in_window.then_some(w.next);
            if in_window && w.open.as_ref().is_some_and(|o| o.window != current) {
                let open = w.open.take().unwrap_or_default();
                w.done.push(open);
            }
            if recording {
                let seg = w.open.get_or_insert_with(|| Segment {
                    spans: if in_window {
                        w.windows[w.next].2.clone()
                    } else {
                        Vec::new()
                    },
                    window: current,
                    ..Default::default()
                });
                seg.t.push(t);
                seg.force.push(p);
            } else {
                if let Some(open) = w.open.take() {
                    w.done.push(open);
                }
                w.recent.push_back((t, p));
                while w.recent.front().is_some_and(|(t0, _)| *t0 < t - margin) {
                    w.recent.pop_front();
                }
            }
        }
        Control::Continue
    }
}
