//! The figures of a run: the counterparts of the paper's Figs. 5–8, the
//! sleeper loads of a passage and the properties of a varied track.

use crate::plot::{Chart, Figure};
use crate::results::{BedLayer, Channel};
use crate::simulation::RunOutput;

use super::IMPACT_WINDOW_S;

/// Index range of the samples within [t0, t1].
fn window(t: &[f64], t0: f64, t1: f64) -> std::ops::Range<usize> {
    let a = t.iter().position(|&x| x >= t0).unwrap_or(0);
    let b = t.iter().rposition(|&x| x <= t1).map_or(t.len(), |i| i + 1);
    a..b.max(a)
}

/// The counterparts of the paper's Figs. 5–8 for one run: the contact
/// force of every wheel over the whole run (its largest peak annotated,
/// contact losses shaded); around the first impact (or, without one, the
/// largest peak when it exceeds 1.1 × static) the contact force of that
/// wheel with its peak and losses, P1/P2, the displacements at the
/// contact (the irregularity in a panel of its own), the track bed at the
/// monitored sleeper, and the suspension forces (secondary and primary in
/// panels of their own).
/// `impact_window`: the time before and after the impact shown (s),
/// default [`IMPACT_WINDOW_S`].
pub fn charts(out: &RunOutput, impact_window: Option<[f64; 2]>) -> Vec<(&'static str, Figure)> {
    let [before, after] = impact_window.unwrap_or(IMPACT_WINDOW_S);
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
    // Wheels are numbered from the rear: the highest number leads. A
    // train's wheels carry their vehicle and axle (`v2a4`).
    let label = |j: usize| super::wheel_label(h, j - 1);
    let train = label(1).is_some_and(|l| l.starts_with('v'));
    let name = |j: usize| {
        let base = match label(j) {
            Some(l) if train => l.to_string(),
            _ => format!("wheel {j}"),
        };
        if j == nw && nw > 1 {
            format!("{base} (leading)")
        } else {
            base
        }
    };
    let one = |c: Chart| Figure::new(&c.title.clone(), vec![c]);
    let mut charts = Vec::new();
    // One panel for a vehicle; a train's, one per vehicle (the leading
    // first), each of its axles.
    let vehicle_of = |j: usize| -> usize {
        label(j)
            .and_then(|l| l.strip_prefix('v')?.split_once('a')?.0.parse().ok())
            .unwrap_or(1)
    };
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for j in (1..=nw).rev() {
        let v = if train { vehicle_of(j) } else { 1 };
        match groups.iter_mut().find(|(k, _)| *k == v) {
            Some((_, g)) => g.push(j),
            None => groups.push((v, vec![j])),
        }
    }
    groups.sort_by_key(|(v, _)| *v);
    let jmax = (0..nw)
        .max_by(|&a, &b| s.peak_factor[a].total_cmp(&s.peak_factor[b]))
        .unwrap_or(0);
    let heading = format!(
        "{}: contact force",
        crate::report::heading(&s.title, &s.subtitle)
    );
    let mut panels: Vec<Chart> = Vec::new();
    for (v, wheels) in &groups {
        let title = if train {
            format!("vehicle {v}")
        } else {
            heading.clone()
        };
        let y = if train {
            "P/P₀ (-)"
        } else {
            "Contact force factor P/P₀ (-)"
        };
        let mut cf = Chart::new(&title, "Time (s)", y);
        for &j in wheels.iter().rev() {
            let p: Vec<f64> = col(Channel::ContactForce {
                wheel: (j - 1).into(),
            })
            .iter()
            .map(|v| v / s.static_wheel_load_n[j - 1])
            .collect();
            cf = cf.with(&name(j), &t, &p);
        }
        if wheels.contains(&(jmax + 1)) {
            cf = cf.annotate(
                s.time_of_max_contact_force_s[jmax],
                s.peak_factor[jmax],
                &format!(
                    "peak {:.3} at {:.4} s",
                    s.peak_factor[jmax], s.time_of_max_contact_force_s[jmax]
                ),
            );
        }
        panels.push(cf);
    }
    // The losses of `wheels` within [from, to] shaded; one label: their
    // durations when three or fewer (at the last), else their count and
    // the longest (at the longest: "10 losses, longest 2.28 ms").
    let loss_bands = |mut c: Chart, wheels: &[usize], from: f64, to: f64| {
        let shown: Vec<(f64, f64)> = wheels
            .iter()
            .flat_map(|&j| s.impacts[j].contact_losses.iter().copied())
            .filter(|(a, d)| a + d >= from && *a <= to)
            .collect();
        let longest = (0..shown.len()).max_by(|&a, &b| shown[a].1.total_cmp(&shown[b].1));
        let at = if shown.len() <= 3 {
            shown.len().checked_sub(1)
        } else {
            longest
        };
        let label = match shown.len() {
            0 => String::new(),
            1..=3 => format!(
                "contact loss {} ms",
                shown
                    .iter()
                    .map(|(_, d)| format!("{:.2}", d * 1e3))
                    .collect::<Vec<_>>()
                    .join(" + ")
            ),
            n => format!(
                "{n} losses, longest {:.2} ms",
                shown[longest.unwrap_or(0)].1 * 1e3
            ),
        };
        for (k, (a, d)) in shown.iter().enumerate() {
            let text = if Some(k) == at { label.as_str() } else { "" };
            c = c.band(*a, a + d, text);
        }
        c
    };
    let (t_first, t_last) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    );
    let panels: Vec<Chart> = panels
        .into_iter()
        .zip(&groups)
        .map(|(c, (_, wheels))| {
            // Rear wheel first, as the wagon's figure has always listed them.
            let mut idx: Vec<usize> = wheels.iter().map(|j| j - 1).collect();
            idx.sort_unstable();
            loss_bands(c, &idx, t_first, t_last)
        })
        .collect();
    charts.push((
        "contact_force",
        if train {
            Figure::new(&heading, panels)
        } else {
            one(panels.into_iter().next().expect("one vehicle, one panel"))
        },
    ));
    // The wheel and instant shown around "the impact": the first impact
    // of any wheel; without one the largest peak.
    let first_impact = s
        .impacts
        .iter()
        .filter_map(|w| w.impacts.first().map(|i| (w.wheel, i.impact_s)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let (j, t_at, impact) = match first_impact {
        Some((w, ti)) => (w, ti, true),
        None => (
            jmax + 1,
            s.time_of_max_contact_force_s[jmax],
            s.peak_factor[jmax] > 1.1,
        ),
    };
    let r = if impact {
        window(&t, t_at - before, t_at + after)
    } else {
        0..t.len()
    };
    let tw = &t[r.clone()];
    let scaled =
        |c: Channel, f: f64| -> Vec<f64> { col(c)[r.clone()].iter().map(|v| v * f).collect() };
    let suffix = if impact {
        format!(": {}, first impact", name(j))
    } else {
        format!(": {}", name(j))
    };
    if impact {
        let p = scaled(
            Channel::ContactForce {
                wheel: (j - 1).into(),
            },
            1.0 / s.static_wheel_load_n[j - 1],
        );
        // The peak from the history's samples, or a P1 in the window taken
        // at every step (the impact recorder's) when that is higher: the
        // label agrees with `summary.json` and `impacts.csv`, not with
        // every `record_every`-th step (Ex2: 4.345, the samples 4.317).
        let sampled = p
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, v)| (tw[k], *v));
        let (a, b) = (
            tw.first().copied().unwrap_or(0.0),
            tw.last().copied().unwrap_or(0.0),
        );
        let stepped = s.impacts[j - 1]
            .impacts
            .iter()
            .map(|i| {
                (
                    i.impact_s + i.p1_after_s,
                    i.p1_n / s.static_wheel_load_n[j - 1],
                )
            })
            .filter(|(tk, pk)| (a..=b).contains(tk) && pk.is_finite());
        let peak = sampled
            .into_iter()
            .chain(stepped)
            .max_by(|x, y| x.1.total_cmp(&y.1));
        let mut cfi = Chart::new(
            &format!("Contact force factor{suffix}"),
            "Time (s)",
            "P/P₀ (-)",
        )
        .with(&name(j), tw, &p);
        if let Some((tk, pk)) = peak {
            cfi = cfi.annotate(tk, pk, &format!("peak {pk:.3} at {tk:.4} s"));
        }
        charts.push(("contact_force_impact", one(loss_bands(cfi, &[j - 1], a, b))));
    }
    // P1/P2 of the run's first impact on a defect (a landing after a
    // loss only when there is none; a trailing wheel's landing while the
    // leading one strikes is not what the chart is for): the raw force,
    // the force after the P1 pulse low-passed for P2 (the same filter on
    // the same segment, on the history's samples) and the picked points.
    let on_defect =
        |i: &&crate::analysis::impact::Impact| i.cause != crate::analysis::impact::LANDING;
    let pick = |strike: bool| {
        s.impacts
            .iter()
            .flat_map(|w| w.impacts.iter().map(move |i| (w, i)))
            .filter(|(_, i)| !strike || on_defect(i))
            .min_by(|a, b| a.1.impact_s.total_cmp(&b.1.impact_s))
    };
    if let Some((w, i)) = pick(true).or_else(|| pick(false)) {
        use crate::analysis::impact::{low_pass_zero_phase_from, p1_end_smoothing};
        let raw = col(Channel::ContactForce {
            wheel: (w.wheel - 1).into(),
        });
        let set = &s.impact_settings;
        let fs = if t.len() > 1 {
            1.0 / (t[1] - t[0])
        } else {
            1.0
        };
        let (a, b) = (
            i.impact_s - 0.25 * set.p2_window_s,
            i.impact_s + 1.5 * set.p2_window_s,
        );
        let k: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= a && t[k] <= b).collect();
        let ms = |k: &usize| (t[*k] - i.impact_s) * 1e3;
        let xs: Vec<f64> = k.iter().map(ms).collect();
        let kn = |v: &[f64]| -> Vec<f64> { k.iter().map(|&k| v[k] / 1e3).collect() };
        // After the P1 pulse: the segment P2 is read from.
        let after: Vec<usize> = k
            .iter()
            .copied()
            .filter(|&k| t[k] >= i.impact_s + i.p1_end_after_s - 0.5 / fs)
            .collect();
        let segment: Vec<f64> = after.iter().map(|&k| raw[k]).collect();
        let smooth = p1_end_smoothing(&raw, fs, set.cutoff_hz);
        let level = after.first().map_or(0.0, |&k| smooth[k]);
        let low = low_pass_zero_phase_from(&segment, fs, set.cutoff_hz, level);
        let chart = Chart::new(
            &format!(
                "{}: P1 and P2, {} ({})",
                crate::report::heading(&s.title, &s.subtitle),
                if train {
                    label(w.wheel).unwrap_or_default().to_string()
                } else {
                    format!("wheel {}", w.wheel)
                },
                i.cause
            ),
            "Time after the impact (ms)",
            "Contact force (kN)",
        )
        .with("contact force", &xs, &kn(&raw))
        .with(
            &format!("after P1, low-passed at {:.0} Hz", set.cutoff_hz),
            &after.iter().map(ms).collect::<Vec<_>>(),
            &low.iter().map(|v| v / 1e3).collect::<Vec<_>>(),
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
        charts.push(("impact_p1_p2", one(chart)));
    }
    let irregularity = scaled(
        Channel::Irregularity {
            wheel: (j - 1).into(),
        },
        1e3,
    );
    let mut disp = Figure::new(
        &format!("Displacements at the contact point{suffix}"),
        vec![
            Chart::new("", "Time (s)", "Displacement, down (mm)")
                .with(
                    "wheel",
                    tw,
                    &scaled(
                        Channel::WheelDisplacement {
                            wheel: (j - 1).into(),
                        },
                        1e3,
                    ),
                )
                .with(
                    "rail under wheel",
                    tw,
                    &scaled(
                        Channel::RailDisplacement {
                            wheel: (j - 1).into(),
                        },
                        1e3,
                    ),
                ),
            Chart::new("", "Time (s)", "Irregularity depth (mm)").with(
                "irregularity depth",
                tw,
                &irregularity,
            ),
        ],
    );
    // A perfect track: no irregularity panel.
    if irregularity.iter().all(|v| *v == 0.0 || v.is_nan()) {
        disp.panels.pop();
    }
    charts.push(("displacement", disp));
    let mut layers = Chart::new(
        &format!(
            "Track bed at sleeper {} (x = {:.2} m)",
            s.monitored_sleeper, s.monitored_sleeper_position_m
        ),
        "Time (s)",
        "Displacement, down (mm)",
    );
    // The summary's sleeper is 1-based (an output); the channel's 0-based.
    let sleeper = s.monitored_sleeper.saturating_sub(1);
    for layer in BedLayer::ALL {
        let c = Channel::BedDisplacement { layer, sleeper };
        if h.channel(&c).is_some() {
            layers = layers.with(layer.name(), tw, &scaled(c, 1e3));
        }
    }
    charts.push(("track_layers", one(layers)));
    if let Some(p) = &s.track_profile {
        charts.push(("track_properties", track_properties(p, &s.title)));
    }
    if let Some(l) = &s.sleeper_loads {
        if let Some(f) = sleeper_loads(l, &s.title) {
            charts.push(("sleeper_loads", f));
        }
    }
    if nw > 1 {
        // Secondary and primary forces differ by about 2×: a panel each. A
        // train's figure shows its leading vehicle (`v1.…`; six curves
        // per vehicle would crowd it), the history holds every vehicle's.
        let train = h
            .channels
            .iter()
            .any(|c| matches!(c, Channel::SuspensionForce { name } if name.starts_with("v1.")));
        let mut panels = Vec::new();
        for level in ["secondary", "primary"] {
            let mut c = Chart::new("", "Time (s)", &format!("{level} / P₀ (-)"));
            for ch in &h.channels {
                if let Channel::SuspensionForce { name } = ch {
                    let shown = !train || name.starts_with("v1.");
                    if shown && crate::model::train::untagged(name).starts_with(level) {
                        let label = crate::model::train::untagged(name).replace('_', " ");
                        c = c.with(&label, tw, &scaled(*ch, 1.0 / p0));
                    }
                }
            }
            if !c.series.is_empty() {
                panels.push(c);
            }
        }
        let whose = if train { ", leading vehicle" } else { "" };
        charts.push((
            "suspension",
            Figure::new(
                &format!("Suspension force factors, compression positive{whose}{suffix}"),
                panels,
            ),
        ));
    }
    charts
}

/// Every sleeper's loads during the passage (`summary.json`
/// `sleeper_loads`): the largest rail-seat and support forces along the
/// line, the rail-seat cycles above the threshold, and the rainflow ranges
/// of the sleepers every axle passed. None when no axle passed a sleeper.
fn sleeper_loads(l: &crate::results::SleeperLoads, title: &str) -> Option<Figure> {
    let shown: Vec<usize> = (0..l.sleeper.len())
        .filter(|&k| l.axles_passed[k] > 0)
        .collect();
    if shown.is_empty() {
        return None;
    }
    let x: Vec<f64> = shown.iter().map(|&k| l.position_m[k]).collect();
    let kn = |v: &[f64]| -> Vec<f64> { shown.iter().map(|&k| v[k] / 1e3).collect() };
    let forces = Chart::new("", "Position on the line (m)", "Largest force (kN)")
        .with("rail seat", &x, &kn(&l.max_rail_seat_force_n))
        .with("sleeper support", &x, &kn(&l.max_support_force_n));
    let cycles = Chart::new(
        "",
        "Position on the line (m)",
        &format!("Rail-seat cycles > {:.1} kN (-)", l.cycle_threshold_n / 1e3),
    )
    .with_markers(
        "rainflow count",
        &x,
        &shown
            .iter()
            .map(|&k| l.cycles_above_threshold[k])
            .collect::<Vec<_>>(),
    );
    let mut panels = vec![forces, cycles];
    if l.passed_by_all_axles > 0 && !l.range_histogram.is_empty() {
        let w = l.range_bin_width_n;
        let (bx, by): (Vec<f64>, Vec<f64>) = l
            .range_histogram
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0.0)
            .map(|(k, c)| ((k as f64 + 0.5) * w / 1e3, c / l.passed_by_all_axles as f64))
            .unzip();
        panels.push(
            Chart::new(
                "",
                &format!("Rail-seat force range, {:.1} kN bins (kN)", w / 1e3),
                "Cycles per sleeper (-)",
            )
            .with_markers(
                &format!("{} sleepers, every axle", l.passed_by_all_axles),
                &bx,
                &by,
            )
            .log(false, true),
        );
    }
    Some(Figure::new(
        &format!("{title}: sleeper loads during the passage"),
        panels,
    ))
}

/// The support along a non-uniform track: each sleeper's pad, foundation
/// (springs in series) and mass over the nominal, hanging sleepers at 0.
fn track_properties(p: &crate::model::track::TrackProfile, title: &str) -> Figure {
    let x = &p.position_m;
    let mut c = Chart::new(
        &format!(
            "{title}: support along the {} ({} varied sleepers, {} hanging)",
            if p.first_sleeper == 1 {
                "track"
            } else {
                "line"
            },
            p.varied_sleepers.len(),
            p.hanging_sleepers.len()
        ),
        if p.first_sleeper == 1 {
            "Position on the track (m)"
        } else {
            "Position on the line (m)"
        },
        "Over the nominal (-)",
    );
    // Only what varies (a constant series would hide the others at 1).
    for (label, values, nominal) in [
        (
            "rail pad stiffness",
            &p.pad_stiffness_n_per_m,
            p.nominal_pad_stiffness_n_per_m,
        ),
        (
            "foundation stiffness (in series)",
            &p.foundation_stiffness_n_per_m,
            p.nominal_foundation_stiffness_n_per_m,
        ),
        (
            "sleeper mass",
            &p.sleeper_mass_kg,
            p.nominal_sleeper_mass_kg,
        ),
    ] {
        if values.iter().any(|v| *v != nominal) {
            let r: Vec<f64> = values.iter().map(|v| v / nominal).collect();
            c = c.with_markers(label, x, &r);
        }
    }
    c = c.hline(1.0, "nominal");
    // A few hanging sleepers are named where their foundation drops to 0,
    // a few gaps at their (closed) foundation.
    let at = |i: i64| x[(i - p.first_sleeper) as usize];
    if p.hanging_sleepers.len() <= 3 {
        for &i in &p.hanging_sleepers {
            c = c.annotate(at(i), 0.0, &format!("hanging sleeper {i}"));
        }
    }
    if p.gap_sleepers.len() <= 3 {
        for &(i, g) in &p.gap_sleepers {
            let k = (i - p.first_sleeper) as usize;
            c = c.annotate(
                at(i),
                p.foundation_stiffness_n_per_m[k] / p.nominal_foundation_stiffness_n_per_m,
                &format!("{:.1} mm gap under sleeper {i}", g * 1e3),
            );
        }
    }
    Figure::new(&c.title.clone(), vec![c])
}
