//! Mode tracking across a sweep: each mode family followed from point to
//! point by the correlation of its shape, not by its label.
//!
//! A point's modes are kept as mass-weighted unit shapes `y = M^{1/2} φ`
//! (for M-orthonormal φ, `|y| = 1`), stored in single precision. Between a
//! point and its neighbour on the grid the modal assurance criterion on
//! the common degrees of freedom,
//!
//! `MAC(a, b) = (y_aᵀ y_b)² / ((y_aᵀ y_a)(y_bᵀ y_b))`  (Allemang 2003),
//!
//! weighted by the mass, is in [0, 1] and is 1 for the same shape; distinct
//! modes of one point have MAC 0 (mass orthogonality), so a MAC is also
//! meaningful inside a cluster of modes a fraction of a hertz apart (the
//! pinned-pinned band of a finite track). Pairs are matched greedily from
//! the highest MAC down, each mode at most once, among modes whose
//! frequencies lie within a factor [`FREQUENCY_RATIO`] of each other
//! (frequency continuity) and with a MAC of at least [`MAC_MIN`]; a mode
//! left unmatched starts a new track. Two modes that cross in frequency
//! keep their identities, where sorting by frequency would swap them.
//!
//! A named family ([`FAMILIES`]) is the track that carries the family's
//! own mode at the most points: at each point, the lowest mode whose label
//! criterion ([`classify`](super::classify) and the P2 rule of
//! [`describe`](super::describe), with no fallback) holds, or for the
//! pinned-pinned the one with the smallest sleeper/mid-span ratio. Each
//! point says whether the criterion holds for the tracked mode there. In a
//! train of several classes of vehicles the vehicle families are followed
//! once per class, each the lowest mode of its kind in that class
//! ([`family_list`]: `car_body_bounce_v1`, `car_body_bounce_v2_v3`).

use serde::{Deserialize, Serialize};

use super::label::{ModeInfo, ModeKind};
use super::{per_vehicle, train_classes};
use crate::model::system::System;

/// Smallest MAC that continues a track.
pub const MAC_MIN: f64 = 0.4;

/// Largest ratio of the frequencies of two modes matched between
/// neighbouring points.
pub const FREQUENCY_RATIO: f64 = 2.0;

/// Which degrees of freedom a point's shapes have, to find the common ones
/// of two points: the vehicle's named DOFs, `rail_modes` rail bending and
/// as many rail rotation coordinates (the same sine basis when the track
/// length is the same), then `bed_dofs` bed DOFs numbered from the first
/// sleeper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// Names of the vehicle's degrees of freedom.
    pub vehicle: Vec<String>,
    /// Number of rail modes.
    pub rail_modes: usize,
    /// Number of bed degrees of freedom (sleepers and blocks).
    pub bed_dofs: usize,
}

impl Layout {
    fn len(&self) -> usize {
        self.vehicle.len() + 2 * self.rail_modes + self.bed_dofs
    }

    /// Index pairs `(in self, in other)` of the common DOFs.
    fn common(&self, o: &Layout) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (i, n) in self.vehicle.iter().enumerate() {
            if let Some(j) = o.vehicle.iter().position(|m| m == n) {
                out.push((i, j));
            }
        }
        let (va, vb) = (self.vehicle.len(), o.vehicle.len());
        let nr = self.rail_modes.min(o.rail_modes);
        for k in 0..nr {
            out.push((va + k, vb + k));
            out.push((va + self.rail_modes + k, vb + o.rail_modes + k));
        }
        let (ba, bb) = (va + 2 * self.rail_modes, vb + 2 * o.rail_modes);
        for k in 0..self.bed_dofs.min(o.bed_dofs) {
            out.push((ba + k, bb + k));
        }
        out
    }
}

/// The modes of one point, as tracking needs them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeSet {
    /// Where each part of a shape vector lives.
    pub layout: Layout,
    /// Ascending (Hz).
    pub frequency_hz: Vec<f64>,
    /// Damping ratio of each mode (1).
    pub damping_ratio: Vec<f64>,
    /// The kind whose criterion holds (no fallback label).
    pub kind: Vec<ModeKind>,
    /// Rail deflection above sleepers over that at mid-span, per mode (1).
    pub sleeper_node_ratio: Vec<f64>,
    /// Mass-weighted unit shapes, mode after mode (`layout.len()` each).
    pub shapes: Vec<f32>,
    /// The Timoshenko pinned-pinned frequency between rigid pins at the
    /// sleeper spacing (Hz), the limit of the pinned-pinned family on
    /// stiff pads.
    #[serde(default)]
    pub pinned_pinned_formula_hz: f64,
    /// The vehicle class of each mode ([`ModeInfo::vehicle_class`]); empty
    /// for one vehicle.
    #[serde(default)]
    pub vehicle_class: Vec<Option<usize>>,
    /// A train's class of each vehicle ([`train_classes`]); empty for one
    /// vehicle.
    #[serde(default)]
    pub classes: Vec<usize>,
}

impl ModeSet {
    /// The modes described by [`describe`](super::describe) (up to its
    /// frequency limit) with their shapes from `shapes` (M-orthonormal
    /// columns). The pinned-pinned fallback of `describe` is undone: here
    /// the kind is that of `classify`'s criterion.
    pub fn new(sys: &System, mass: &[f64], shapes: &faer::Mat<f64>, info: &[ModeInfo]) -> Self {
        let n = mass.len();
        let layout = Layout {
            vehicle: sys
                .vehicle
                .dof_names
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rail_modes: sys.track.n_modes(),
            bed_dofs: sys.track.bed.n_dofs(),
        };
        debug_assert_eq!(layout.len(), n);
        let sq: Vec<f64> = mass.iter().map(|m| m.sqrt()).collect();
        let mut y = Vec::with_capacity(info.len() * n);
        for m in info {
            let k = m.mode - 1;
            let col: Vec<f64> = (0..n).map(|i| sq[i] * shapes[(i, k)]).collect();
            let norm = col.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
            y.extend(col.iter().map(|v| (v / norm) as f32));
        }
        ModeSet {
            layout,
            frequency_hz: info.iter().map(|m| m.frequency_hz).collect(),
            damping_ratio: info.iter().map(|m| m.damping_ratio).collect(),
            kind: info.iter().map(strict_kind).collect(),
            sleeper_node_ratio: info.iter().map(|m| m.sleeper_node_ratio).collect(),
            shapes: y,
            pinned_pinned_formula_hz: crate::model::rail::pinned_pinned_frequency_hz(
                sys.track.rail.section,
                sys.track.sleeper_positions[1] - sys.track.sleeper_positions[0],
            ),
            vehicle_class: if sys.vehicle.is_train() {
                info.iter().map(|m| m.vehicle_class).collect()
            } else {
                Vec::new()
            },
            classes: train_classes(sys).unwrap_or_default(),
        }
    }

    /// The vehicle class of mode `k` (0-based), if it has one.
    fn class_of(&self, k: usize) -> Option<usize> {
        self.vehicle_class.get(k).copied().flatten()
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.frequency_hz.len()
    }

    /// True when the set holds no mode.
    pub fn is_empty(&self) -> bool {
        self.frequency_hz.is_empty()
    }

    fn shape(&self, k: usize) -> &[f32] {
        let n = self.layout.len();
        &self.shapes[k * n..(k + 1) * n]
    }

    /// Bytes one point's set holds for `modes` modes of `dofs` DOFs (for
    /// the resource estimate).
    pub fn bytes(modes: usize, dofs: usize) -> f64 {
        (modes * (dofs * 4 + 40)) as f64
    }
}

/// The kind of a described mode under its own criterion: `describe`'s
/// pinned-pinned fallback (the rail mode with the smallest sleeper/mid-span
/// ratio below 0.5) is not a criterion and is undone.
fn strict_kind(m: &ModeInfo) -> ModeKind {
    if m.kind == ModeKind::PinnedPinned {
        super::label::classify(&m.kinetic, &m.strain, m.sleeper_node_ratio)
    } else {
        m.kind
    }
}

/// MAC between mode `i` of `a` and mode `j` of `b` over `common`.
fn mac(a: &ModeSet, i: usize, b: &ModeSet, j: usize, common: &[(usize, usize)]) -> f64 {
    let (ya, yb) = (a.shape(i), b.shape(j));
    let (mut ab, mut aa, mut bb) = (0.0f64, 0.0f64, 0.0f64);
    for &(p, q) in common {
        let (u, v) = (ya[p] as f64, yb[q] as f64);
        ab += u * v;
        aa += u * u;
        bb += v * v;
    }
    if aa <= 0.0 || bb <= 0.0 {
        0.0
    } else {
        ab * ab / (aa * bb)
    }
}

/// Matched pairs `(mode of a, mode of b, MAC)`: greedy from the highest
/// MAC, each mode once, within the frequency ratio and above [`MAC_MIN`].
pub fn match_modes(a: &ModeSet, b: &ModeSet) -> Vec<(usize, usize, f64)> {
    let common = a.layout.common(&b.layout);
    let mut pairs: Vec<(usize, usize, f64)> = Vec::new();
    let mut lo = 0;
    for i in 0..a.len() {
        let fa = a.frequency_hz[i];
        while lo < b.len() && b.frequency_hz[lo] < fa / FREQUENCY_RATIO {
            lo += 1;
        }
        for j in lo..b.len() {
            if b.frequency_hz[j] > fa * FREQUENCY_RATIO {
                break;
            }
            let m = mac(a, i, b, j, &common);
            if m >= MAC_MIN {
                pairs.push((i, j, m));
            }
        }
    }
    // Highest MAC first; ties by the smaller frequency change, then index
    // (a total order: the result does not depend on the input's order).
    pairs.sort_by(|p, q| {
        q.2.total_cmp(&p.2)
            .then_with(|| {
                let d = |r: &(usize, usize, f64)| {
                    (b.frequency_hz[r.1] / a.frequency_hz[r.0]).ln().abs()
                };
                d(p).total_cmp(&d(q))
            })
            .then((p.0, p.1).cmp(&(q.0, q.1)))
    });
    let (mut used_a, mut used_b) = (vec![false; a.len()], vec![false; b.len()]);
    let mut out = Vec::new();
    for (i, j, m) in pairs {
        if !used_a[i] && !used_b[j] {
            used_a[i] = true;
            used_b[j] = true;
            out.push((i, j, m));
        }
    }
    out.sort_by_key(|p| p.1);
    out
}

/// Tracks over a set of points: `track[p][k]` is the track of mode `k` of
/// point `p`, `mac[p][k]` its MAC with its predecessor on the track (None
/// where the track starts).
#[derive(Debug, Clone, PartialEq)]
pub struct Tracks {
    /// `track[p][k]`: the track of mode `k` of point `p`.
    pub track: Vec<Vec<usize>>,
    /// `mac[p][k]`: MAC of mode `k` of point `p` with its predecessor on its track (None where the track starts).
    pub mac: Vec<Vec<Option<f64>>>,
    /// Number of tracks.
    pub count: usize,
}

/// Follow every mode through `sets`, where `parent[p]` is the point a
/// point's modes are matched to (None for a root) and comes before `p`.
pub fn track(sets: &[&ModeSet], parent: &[Option<usize>]) -> Tracks {
    let mut t = Tracks {
        track: Vec::with_capacity(sets.len()),
        mac: Vec::with_capacity(sets.len()),
        count: 0,
    };
    for (p, s) in sets.iter().enumerate() {
        let mut ids: Vec<Option<usize>> = vec![None; s.len()];
        let mut macs = vec![None; s.len()];
        if let Some(q) = parent[p] {
            assert!(q < p, "a parent comes before its child");
            for (i, j, m) in match_modes(sets[q], s) {
                ids[j] = Some(t.track[q][i]);
                macs[j] = Some(m);
            }
        }
        let ids = ids
            .into_iter()
            .map(|id| {
                id.unwrap_or_else(|| {
                    t.count += 1;
                    t.count - 1
                })
            })
            .collect();
        t.track.push(ids);
        t.mac.push(macs);
    }
    t
}

/// A named family: its column name, the kind whose criterion names it and
/// its words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Family {
    /// Column name of the family in sweep tables.
    pub name: &'static str,
    /// The mode kind whose criterion names the family.
    pub kind: ModeKind,
}

/// The families a modes sweep tracks, in order (names for `--modes` and
/// the columns of `sweep.csv`).
pub const FAMILIES: [Family; 7] = [
    Family {
        name: "car_body_bounce",
        kind: ModeKind::CarBodyBounce,
    },
    Family {
        name: "car_body_pitch",
        kind: ModeKind::CarBodyPitch,
    },
    Family {
        name: "bogie_bounce",
        kind: ModeKind::BogieBounce,
    },
    Family {
        name: "bogie_pitch",
        kind: ModeKind::BogiePitch,
    },
    Family {
        name: "p2",
        kind: ModeKind::P2,
    },
    Family {
        name: "rail_on_pads",
        kind: ModeKind::RailOnPads,
    },
    Family {
        name: "pinned_pinned",
        kind: ModeKind::PinnedPinned,
    },
];

/// A family a sweep tracks: one of [`FAMILIES`] and, in a train whose
/// vehicles are of several classes (a locomotive, loaded and empty
/// wagons), for the vehicle kinds the class of vehicles whose mode it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tracked {
    /// The family.
    pub base: Family,
    /// The class (the 0-based index of its first vehicle, as
    /// [`ModeInfo::vehicle_class`]) and its vehicles' numbers (1 =
    /// leading); None: whatever the vehicle (one vehicle, a train of
    /// identical vehicles, the track's families).
    pub class: Option<(usize, Vec<usize>)>,
}

impl Tracked {
    /// Column name: the family's, with the class's vehicles
    /// (`car_body_bounce_v2_v3`).
    pub fn name(&self) -> String {
        match &self.class {
            None => self.base.name.to_string(),
            Some((_, vs)) => {
                let tags: Vec<String> = vs.iter().map(|v| format!("v{v}")).collect();
                format!("{}_{}", self.base.name, tags.join("_"))
            }
        }
    }

    /// Whether mode `k` of `s` is of this family by its criterion (and, in
    /// a class's family, of that class).
    fn holds(&self, s: &ModeSet, k: usize) -> bool {
        s.kind[k] == self.base.kind
            && self
                .class
                .as_ref()
                .is_none_or(|(c, _)| s.class_of(k) == Some(*c))
    }
}

/// The families a sweep over systems like `set`'s tracks: [`FAMILIES`];
/// in a train of several classes of vehicles, each vehicle kind once per
/// class, in the order of the classes' first vehicles.
pub fn family_list(set: &ModeSet) -> Vec<Tracked> {
    let mut distinct = set.classes.clone();
    distinct.sort_unstable();
    distinct.dedup();
    FAMILIES
        .iter()
        .flat_map(|&base| {
            if distinct.len() < 2 || !per_vehicle(base.kind) {
                return vec![Tracked { base, class: None }];
            }
            distinct
                .iter()
                .map(|&c| {
                    let vs = (0..set.classes.len())
                        .filter(|&k| set.classes[k] == c)
                        .map(|k| k + 1)
                        .collect();
                    Tracked {
                        base,
                        class: Some((c, vs)),
                    }
                })
                .collect()
        })
        .collect()
}

/// A family's member at one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Member {
    /// 1-based mode number at the point.
    pub mode: usize,
    /// Frequency at this point (Hz).
    pub frequency_hz: f64,
    /// Damping ratio at this point (1).
    pub damping_ratio: f64,
    /// MAC with the member at the point it was tracked from (None at the
    /// track's first point).
    pub mac: Option<f64>,
    /// Whether the family's label criterion holds for this mode here.
    pub criterion_holds: bool,
}

/// Each family's member at each point (`out[f][p]` for `fams[f]`, None
/// where the family's track does not reach the point or no track carries
/// its label).
pub fn families(fams: &[Tracked], sets: &[&ModeSet], tracks: &Tracks) -> Vec<Vec<Option<Member>>> {
    fams.iter()
        .map(|fam| {
            // At each point the family's own mode is the lowest mode whose
            // criterion holds (the pinned-pinned: the one with the cleanest
            // nodes, smallest sleeper/mid-span ratio); the family is the
            // track that carries it at the most points (ties: the lower
            // track id, i.e. the one that starts first).
            let mut score = vec![0usize; tracks.count];
            for (p, s) in sets.iter().enumerate() {
                let own = (0..s.len()).filter(|&k| fam.holds(s, k)).min_by(|&a, &b| {
                    if fam.base.kind == ModeKind::PinnedPinned {
                        s.sleeper_node_ratio[a].total_cmp(&s.sleeper_node_ratio[b])
                    } else {
                        s.frequency_hz[a].total_cmp(&s.frequency_hz[b])
                    }
                });
                if let Some(k) = own {
                    score[tracks.track[p][k]] += 1;
                }
            }
            let best = (0..tracks.count)
                .filter(|&id| score[id] > 0)
                .min_by(|&a, &b| score[b].cmp(&score[a]).then(a.cmp(&b)));
            sets.iter()
                .enumerate()
                .map(|(p, s)| {
                    let id = best?;
                    let k = tracks.track[p].iter().position(|&t| t == id)?;
                    Some(Member {
                        mode: k + 1,
                        frequency_hz: s.frequency_hz[k],
                        damping_ratio: s.damping_ratio[k],
                        mac: tracks.mac[p][k],
                        criterion_holds: fam.holds(s, k),
                    })
                })
                .collect()
        })
        .collect()
}

/// Parents of the points of a grid of one or two keys (the last fastest,
/// as [`crate::batch::Sweep::points`]), for [`track`] on the points in the
/// returned order: along each key's values sorted ascending, point
/// `(i, j)` is matched to `(i, j−1)`, and `(i, 0)` to `(i−1, 0)`. Returns
/// the processing order (grid indices) and each one's parent (a position
/// in that order).
pub fn grid_order(values: &[&[f64]]) -> (Vec<usize>, Vec<Option<usize>>) {
    let rank = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]).then(a.cmp(&b)));
        idx
    };
    let (outer, inner): (Vec<usize>, Vec<usize>) = match values {
        [a] => (vec![0], rank(a)),
        [a, b] => (rank(a), rank(b)),
        _ => (vec![0], vec![0]),
    };
    let ny = values.last().map_or(1, |v| v.len());
    let mut order = Vec::new();
    let mut parent = Vec::new();
    for (io, &i) in outer.iter().enumerate() {
        for (jo, &j) in inner.iter().enumerate() {
            let pos = order.len();
            order.push(i * ny + j);
            parent.push(if jo > 0 {
                Some(pos - 1)
            } else if io > 0 {
                Some(pos - inner.len())
            } else {
                None
            });
        }
    }
    (order, parent)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point of two uncoupled oscillators on DOFs "a" and "b" with
    /// stiffnesses `ka`, `kb` (unit masses), and a third fixed mode.
    fn point(ka: f64, kb: f64) -> ModeSet {
        let f = |k: f64| k.sqrt() / (2.0 * std::f64::consts::PI);
        let mut modes = [
            (f(ka), [1.0f32, 0.0, 0.0], ModeKind::P2),
            (f(kb), [0.0, 1.0, 0.0], ModeKind::PinnedPinned),
            (f(400.0), [0.0, 0.0, 1.0], ModeKind::RailBending),
        ];
        modes.sort_by(|x, y| x.0.total_cmp(&y.0));
        ModeSet {
            layout: Layout {
                vehicle: vec!["a".into(), "b".into(), "c".into()],
                rail_modes: 0,
                bed_dofs: 0,
            },
            frequency_hz: modes.iter().map(|m| m.0).collect(),
            damping_ratio: vec![0.01; 3],
            kind: modes.iter().map(|m| m.2).collect(),
            sleeper_node_ratio: vec![1.0; 3],
            shapes: modes.iter().flat_map(|m| m.1).collect(),
            pinned_pinned_formula_hz: 0.0,
            vehicle_class: Vec::new(),
            classes: Vec::new(),
        }
    }

    #[test]
    fn crossing_modes_keep_their_identity() {
        // Mode "a" rises through the fixed mode "b" (k 100): sorted by
        // frequency the lowest mode is a, then b.
        let ks = [50.0, 80.0, 120.0, 160.0];
        let sets: Vec<ModeSet> = ks.iter().map(|&k| point(k, 100.0)).collect();
        let refs: Vec<&ModeSet> = sets.iter().collect();
        let (order, parent) = grid_order(&[&ks]);
        assert_eq!(order, vec![0, 1, 2, 3]);
        let t = track(&refs, &parent);
        assert_eq!(t.count, 3);
        let fam = families(&family_list(&sets[0]), &refs, &t);
        let p2: Vec<f64> = fam[4]
            .iter()
            .map(|m| m.as_ref().unwrap().frequency_hz)
            .collect();
        let pp: Vec<f64> = fam[6]
            .iter()
            .map(|m| m.as_ref().unwrap().frequency_hz)
            .collect();
        let f = |k: f64| k.sqrt() / (2.0 * std::f64::consts::PI);
        for (i, k) in ks.iter().enumerate() {
            assert!((p2[i] - f(*k)).abs() < 1e-12, "P2 follows a");
            assert!((pp[i] - f(100.0)).abs() < 1e-12, "pinned-pinned stays on b");
        }
        // Mode 1 at the first point is a, at the last point it is b.
        assert_eq!(fam[4][0].as_ref().unwrap().mode, 1);
        assert_eq!(fam[4][3].as_ref().unwrap().mode, 2);
        assert!(fam[4].iter().all(|m| m.as_ref().unwrap().criterion_holds));
        assert_eq!(fam[4][1].as_ref().unwrap().mac, Some(1.0));
        assert!(
            fam[0].iter().all(|m| m.is_none()),
            "no body mode, no family"
        );
    }

    #[test]
    fn a_grid_of_two_keys_is_walked_row_by_row_in_ascending_order() {
        let (order, parent) = grid_order(&[&[2.0, 1.0], &[5.0, 3.0, 4.0]]);
        // Grid index i*3 + j; key 1 ascending: i = 1 then 0; key 2: j = 1, 2, 0.
        assert_eq!(order, vec![4, 5, 3, 1, 2, 0]);
        assert_eq!(
            parent,
            vec![None, Some(0), Some(1), Some(0), Some(3), Some(4)]
        );
    }

    #[test]
    fn common_dofs_match_vehicle_names_and_the_shared_rail_basis() {
        let a = Layout {
            vehicle: vec!["x".into(), "y".into()],
            rail_modes: 3,
            bed_dofs: 2,
        };
        let b = Layout {
            vehicle: vec!["y".into()],
            rail_modes: 2,
            bed_dofs: 4,
        };
        assert_eq!(
            a.common(&b),
            vec![(1, 0), (2, 1), (5, 3), (3, 2), (6, 4), (8, 5), (9, 6)]
        );
    }
}
