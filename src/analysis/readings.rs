//! The values a validation reads off a run, computed from its history so
//! that a report can cite `summary.json` rather than a script: the
//! sleeper-passing period, the settled means, the wheel's displacement rise
//! after its first impact, and how much each suspension force moves.

use serde::Serialize;

use crate::results::{Channel, History};

/// The readings of one run (see [`readings`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Readings {
    /// The settled window starts here (s): `output.settle_s`, by default
    /// half-way through the run (past the settling of the quasi-static
    /// start).
    pub settled_from_s: f64,
    /// Per wheel, over the settled window: the period of the contact
    /// force's dominant frequency above 10 Hz (s; the sleeper passing
    /// `d/V` on a perfect track), and the means over whole such periods of
    /// the contact force (N) and of the wheel's displacement minus the
    /// rail's under it (m; the Hertz compression `(P/C_H)^{2/3}`).
    pub dominant_period_s: Vec<Option<f64>>,
    /// Mean contact force per wheel over the settled part of the run (N); None where nothing settled.
    pub settled_mean_contact_force_n: Vec<Option<f64>>,
    /// Mean wheel-minus-rail displacement per wheel over the settled part (m).
    pub settled_wheel_minus_rail_m: Vec<Option<f64>>,
    /// Per wheel with an impact: the largest wheel displacement after it
    /// meets its first defect over the mean before, minus 1 (-).
    pub wheel_displacement_rise: Vec<Option<f64>>,
    /// Each suspension force: `(max − min)/|F(0)|` over the run (-).
    pub suspension_force_range: Vec<(String, f64)>,
}

/// Read `h` (uniformly sampled); `first_defect_s[j]` is when wheel `j`
/// meets its first defect, if it does; the settled window starts at
/// `settle_s` (default: half-way).
pub fn readings(h: &History, first_defect_s: &[Option<f64>], settle_s: Option<f64>) -> Readings {
    let t = h.column("time_s").unwrap_or_default();
    let n = t.len();
    let end = t.last().copied().unwrap_or(0.0);
    let from = settle_s.unwrap_or(0.5 * (t.first().copied().unwrap_or(0.0) + end));
    let k0 = t.partition_point(|&x| x < from);
    let fs = if n > 1 { 1.0 / (t[1] - t[0]) } else { 0.0 };
    let col = |c: Channel| h.channel(&c).map(|v| v.to_vec());
    let wheels = first_defect_s.len();
    let mut period = Vec::with_capacity(wheels);
    let mut mean_force = Vec::with_capacity(wheels);
    let mut compression = Vec::with_capacity(wheels);
    let mut rise = Vec::with_capacity(wheels);
    for (j, meets) in first_defect_s.iter().enumerate() {
        let p = col(Channel::ContactForce { wheel: j.into() }).unwrap_or_default();
        let w = col(Channel::WheelDisplacement { wheel: j.into() }).unwrap_or_default();
        let r = col(Channel::RailDisplacement { wheel: j.into() }).unwrap_or_default();
        let f = if p.len() == n && k0 < n {
            crate::analysis::spectrum::dominant_frequency(&p[k0..], fs, 10.0)
        } else {
            None
        };
        period.push(f.map(|f| 1.0 / f));
        // Whole periods from the window's start.
        let span = f.map(|f| {
            let per = (fs / f).round().max(1.0) as usize;
            k0..k0 + ((n - k0) / per) * per
        });
        let mean = |x: &[f64]| {
            span.clone()
                .filter(|s| !s.is_empty() && x.len() == n)
                .map(|s| s.clone().map(|i| x[i]).sum::<f64>() / s.len() as f64)
        };
        mean_force.push(mean(&p));
        let diff: Vec<f64> = w.iter().zip(&r).map(|(a, b)| a - b).collect();
        compression.push(mean(&diff));
        rise.push(meets.and_then(|tm| {
            let k = t.partition_point(|&x| x < tm);
            (k >= 10 && w.len() == n).then(|| {
                let before = w[..k].iter().sum::<f64>() / k as f64;
                let after = w[k..].iter().cloned().fold(f64::MIN, f64::max);
                after / before - 1.0
            })
        }));
    }
    let suspension_force_range = h
        .channels
        .iter()
        .filter_map(|c| match c {
            Channel::SuspensionForce { name } => {
                let v = h.channel(c)?;
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                        (a.min(*x), b.max(*x))
                    });
                let f0 = v.first()?.abs();
                (f0 > 0.0).then(|| (name.to_string(), (hi - lo) / f0))
            }
            _ => None,
        })
        .collect();
    Readings {
        settled_from_s: from,
        dominant_period_s: period,
        settled_mean_contact_force_n: mean_force,
        settled_wheel_minus_rail_m: compression,
        wheel_displacement_rise: rise,
        suspension_force_range,
    }
}
