//! The tracked mode families of a modes or receptance sweep, and the
//! receptance peak of each family at each point.
//!
//! The points' modes are followed across the grid by their shapes
//! ([`tracking`]); a family's column in `sweep.csv` is the frequency of
//! the mode on the family's track at each point, whether or not the
//! family's label criterion holds there (a column says which). A
//! receptance sweep names, per family and coupled response, the refined
//! peak nearest the family's modal frequency within [`peak_window`], and
//! the track alone's peaks by their own labels ([`TRACK_PEAKS`]).

use super::{ModeRow, PeakRow, Point, Vary};
use crate::analysis::modes::tracking::{self, ModeSet, Tracked, FAMILIES};

/// Whether a response is the track alone's (rail at mid-span, rail above
/// a sleeper), not the coupled system's (wheel, rail under the wheel).
fn track_alone(response: &str) -> bool {
    response.starts_with("rail_midspan") || response.starts_with("rail_above")
}

/// The track alone's named peaks: (column name, the start of the label
/// `receptance` gives the peak by its own criteria).
pub const TRACK_PEAKS: [(&str, &str); 3] = [
    ("track_on_ballast", "track on ballast"),
    ("rail_on_pads", "rail on pads"),
    ("pinned_pinned", "pinned-pinned"),
];

/// The families the points' sweep tracks ([`tracking::family_list`] of
/// the first point's modes; [`FAMILIES`] for a sweep without modes).
pub fn family_list(points: &[Point]) -> Vec<Tracked> {
    points.iter().find_map(|p| p.mode_set.as_ref()).map_or_else(
        || {
            FAMILIES
                .iter()
                .map(|&base| Tracked { base, class: None })
                .collect()
        },
        tracking::family_list,
    )
}

/// The named peaks a response reports: the track alone's responses their
/// own ([`TRACK_PEAKS`]: the track has no wagon, so the coupled families
/// do not apply); the coupled responses (wheel, rail under the wheel)
/// every tracked family of `fams`.
pub fn families_of_response(response: &str, fams: &[Tracked]) -> Vec<String> {
    if track_alone(response) {
        TRACK_PEAKS.iter().map(|t| t.0.to_string()).collect()
    } else {
        fams.iter().map(Tracked::name).collect()
    }
}

/// Relative half-width of the window around a family's modal frequency in
/// which its receptance peak is looked for: twice the damping ratio (the
/// half-power band is ±ζ; a damped peak lies below f_n by at most
/// f_n(1 − sqrt(1 − 2ζ²)) ≈ ζ² f_n), at least 3 % and at most 25 %.
pub fn peak_window(damping_ratio: f64) -> f64 {
    (2.0 * damping_ratio).clamp(0.03, 0.25)
}

/// Track the families over `points` (the whole grid of `vary`, in grid
/// order) and fill each point's `modes` and, for a receptance sweep, its
/// `peaks`. Returns warnings: families tracked at part of the grid only,
/// or whose criterion fails at some points. Points without modes (a run
/// sweep) are left as they are.
pub fn track(vary: &[Vary], points: &mut [Point]) -> Vec<String> {
    if points.is_empty() || points.iter().any(|p| p.mode_set.is_none()) {
        return Vec::new();
    }
    let values: Vec<&[f64]> = vary.iter().map(|v| v.values.as_slice()).collect();
    let (order, parent) = tracking::grid_order(&values);
    assert_eq!(order.len(), points.len(), "the whole grid is tracked");
    let sets: Vec<&ModeSet> = order
        .iter()
        .map(|&i| points[i].mode_set.as_ref().expect("checked above"))
        .collect();
    let tracks = tracking::track(&sets, &parent);
    let list = family_list(points);
    let fams = tracking::families(&list, &sets, &tracks);
    let n = points.len();
    let mut warnings = Vec::new();
    for (f, members) in list.iter().zip(&fams) {
        let name = f.name();
        let found = members.iter().filter(|m| m.is_some()).count();
        let holds = members
            .iter()
            .filter(|m| m.as_ref().is_some_and(|m| m.criterion_holds))
            .count();
        if found == 0 {
            continue;
        }
        if found < n {
            warnings.push(format!(
                "mode family {name}: tracked at {found} of {n} points (its shape changes beyond a MAC of {} between neighbours, or leaves the frequency range); the other cells are empty",
                tracking::MAC_MIN
            ));
        }
        if holds < found {
            warnings.push(format!(
                "mode family {name}: its label criterion holds at {holds} of the {found} points it is tracked at (column {name}_criterion)"
            ));
        }
    }
    let mut rows: Vec<Vec<ModeRow>> = vec![Vec::new(); n];
    for (f, members) in list.iter().zip(&fams) {
        for (pos, m) in members.iter().enumerate() {
            if let Some(m) = m {
                rows[order[pos]].push(ModeRow {
                    family: f.name(),
                    mode: m.mode,
                    frequency_hz: m.frequency_hz,
                    damping_ratio: m.damping_ratio,
                    mac: m.mac,
                    criterion_holds: m.criterion_holds,
                });
            }
        }
    }
    for (p, modes) in points.iter_mut().zip(rows) {
        p.peaks = family_peaks(&modes, &p.all_peaks, &list);
        p.modes = modes;
    }
    warnings
}

/// Per response and family, the refined peak nearest the family's modal
/// frequency within the window.
fn family_peaks(modes: &[ModeRow], all: &[PeakRow], fams: &[Tracked]) -> Vec<PeakRow> {
    let mut responses: Vec<&str> = Vec::new();
    for p in all {
        if !responses.contains(&p.response.as_str()) {
            responses.push(&p.response);
        }
    }
    let mut out = Vec::new();
    for r in responses {
        if track_alone(r) {
            // The lowest peak with the label.
            for (name, words) in TRACK_PEAKS {
                if let Some(p) = all
                    .iter()
                    .find(|p| p.response == r && p.label.starts_with(words))
                {
                    out.push(PeakRow {
                        label: name.to_string(),
                        ..p.clone()
                    });
                }
            }
            continue;
        }
        for fam in families_of_response(r, fams) {
            let Some(m) = modes.iter().find(|m| m.family == fam) else {
                continue;
            };
            let w = peak_window(m.damping_ratio) * m.frequency_hz;
            let best = all
                .iter()
                .filter(|p| p.response == r && (p.frequency_hz - m.frequency_hz).abs() <= w)
                .min_by(|a, b| {
                    (a.frequency_hz - m.frequency_hz)
                        .abs()
                        .total_cmp(&(b.frequency_hz - m.frequency_hz).abs())
                });
            if let Some(p) = best {
                out.push(PeakRow {
                    response: r.to_string(),
                    label: fam.to_string(),
                    ..p.clone()
                });
            }
        }
    }
    out
}

/// The responses of a receptance sweep's points (those with peaks: all
/// but the sleeper transfer), in first appearance.
pub fn responses(points: &[Point]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for p in points.iter().filter_map(|p| p.receptance.as_ref()) {
        for (r, _) in &p.responses {
            if !out.contains(r) {
                out.push(r.clone());
            }
        }
    }
    out
}
