//! What a mode is, from its energy shares: kinds, families, labels, the
//! named modes and the contact band.

use serde::Serialize;

use super::eigen::UndampedModes;
use super::energy::{dof_groups, shares, sleeper_node_ratio, strain_energies};
use super::energy::{KINETIC_GROUPS, STRAIN_GROUPS};
use crate::model::linear::LinearSystem;
use crate::model::system::System;
use crate::numeric::dot;

/// One labelled mode.
#[derive(Debug, Clone, Serialize)]
pub struct ModeInfo {
    /// Index of the mode in ascending frequency (0-based).
    pub mode: usize,
    /// Undamped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Modal (diagonal) damping ratio `φᵀCφ / (2ω)`; the state-space roots
    /// are reported separately.
    pub damping_ratio: f64,
    /// The kind the labelling criteria assign.
    pub kind: ModeKind,
    /// Readable label, e.g. `pinned-pinned` or `car body bounce (v1)`.
    pub label: String,
    /// Kinetic-energy share per [`KINETIC_GROUPS`] entry.
    pub kinetic: Vec<f64>,
    /// Strain-energy share per [`STRAIN_GROUPS`] entry.
    pub strain: Vec<f64>,
    /// Share of the mode's kinetic energy at the contacts (1).
    pub contact_share: f64,
    /// Rail deflection above sleepers over that at mid-span (1): near 0 for a pinned-pinned mode.
    pub sleeper_node_ratio: f64,
    /// A train's vehicles that hold the mode's vehicle kinetic energy:
    /// each with at least `VEHICLE_SHARE_SHOWN` (20 %) of it, with its
    /// share, in vehicle order (numbers from the front); empty for one vehicle or a mode
    /// without vehicle motion.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub vehicles: Vec<(usize, f64)>,
    /// The class of the vehicle holding most of that energy: vehicles of
    /// one class have the same masses, stiffnesses and dampings (two
    /// loaded wagons of one type); None for one vehicle or a mode without
    /// vehicle motion.
    #[serde(skip)]
    pub vehicle_class: Option<usize>,
}

/// Share of a mode's vehicle kinetic energy a vehicle must hold to be
/// named in its label.
pub const VEHICLE_SHARE_SHOWN: f64 = 0.2;

/// Fewest share of the whole kinetic energy in the vehicles for a mode to
/// be attributed to vehicles.
const VEHICLE_MODE_MIN: f64 = 0.05;

/// A train's vehicle of each vehicle DOF (1 = leading), from its tagged
/// name (`v2.body_bounce`); None for one vehicle.
fn vehicle_of_dofs(sys: &System) -> Option<Vec<usize>> {
    if !sys.vehicle.is_train() {
        return None;
    }
    sys.vehicle
        .dof_names
        .iter()
        .map(|n| n.strip_prefix('v')?.split_once('.')?.0.parse().ok())
        .collect()
}

/// The class of each vehicle of a train (indexed by vehicle number − 1):
/// the index of the first vehicle with the same mass vector and the same
/// stiffness and damping blocks, bit for bit (a vertical coupler's terms
/// make its vehicles their own).
fn vehicle_classes(sys: &System, of: &[usize]) -> Vec<usize> {
    let v = &sys.vehicle;
    let count = of.iter().copied().max().unwrap_or(0);
    let dofs: Vec<Vec<usize>> = (1..=count)
        .map(|k| (0..of.len()).filter(|&d| of[d] == k).collect())
        .collect();
    let same = |a: &[usize], b: &[usize]| {
        a.len() == b.len()
            && a.iter().zip(b).all(|(&i, &j)| v.mass[i] == v.mass[j])
            && a.iter().zip(b).all(|(&i, &j)| {
                a.iter().zip(b).all(|(&p, &q)| {
                    v.stiffness[(i, p)] == v.stiffness[(j, q)]
                        && v.damping[(i, p)] == v.damping[(j, q)]
                })
            })
    };
    (0..count)
        .map(|k| (0..=k).find(|&c| same(&dofs[c], &dofs[k])).unwrap_or(k))
        .collect()
}

/// The class of each vehicle of a train, by vehicle number − 1 (the
/// 0-based index of the first vehicle identical to it, as
/// [`ModeInfo::vehicle_class`]); None for one vehicle.
pub fn train_classes(sys: &System) -> Option<Vec<usize>> {
    let of = vehicle_of_dofs(sys)?;
    Some(vehicle_classes(sys, &of))
}

/// Whether a mode kind belongs to a vehicle (named once per class of
/// vehicles in a train) rather than to the track.
pub fn per_vehicle(kind: ModeKind) -> bool {
    !matches!(kind, ModeKind::RailOnPads | ModeKind::PinnedPinned)
}

/// Label of the pinned-pinned mode.
pub const PINNED_PINNED: &str = "pinned-pinned (rail, nodes at sleepers)";

/// What a mode is, from its energy shares (the rules of the user guide, "Natural frequencies and receptance").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    /// Car bodies in phase, vertical.
    CarBodyBounce,
    /// Car body rotation about the lateral axis.
    CarBodyPitch,
    /// Bogie frames vertical on the primary suspension.
    BogieBounce,
    /// Bogie frame rotation about the lateral axis.
    BogiePitch,
    /// The unsprung mass on the track stiffness.
    P2,
    /// Wheelsets bouncing on the primary suspension (wheels and track moving little).
    WheelsetsOnPrimary,
    /// Rail wavelength of twice the sleeper spacing, nodes at the sleepers.
    PinnedPinned,
    /// Rail mass on the pads over nearly still sleepers.
    RailOnPads,
    /// Timoshenko shear-dominated rail mode.
    RailShear,
    /// Rail bending between supports.
    RailBending,
    /// Sleepers moving on the ballast.
    SleepersOnBallast,
    /// Ballast blocks moving.
    Ballast,
    /// Subballast blocks moving.
    Subballast,
    /// Rail and sleepers in phase on the ballast (the P2 mode's family).
    RailAndSleepers,
    /// The two largest bed layers (kinetic group indices).
    TrackBed(usize, usize),
    /// The two largest kinetic groups.
    Mixed(usize, usize),
    /// A real root of the damped system.
    Overdamped,
}

/// The families a chart groups modes into.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeFamily {
    /// Car body and bogie modes.
    Wagon,
    /// Wheelset modes.
    Wheelsets,
    /// Rail modes.
    Rail,
    /// Sleeper, ballast and subballast modes.
    Bed,
}

impl ModeFamily {
    /// Every family, in the order tables list them.
    pub const ALL: [ModeFamily; 4] = [
        ModeFamily::Wagon,
        ModeFamily::Wheelsets,
        ModeFamily::Rail,
        ModeFamily::Bed,
    ];
    /// The family's name as written in tables and figures.
    pub fn name(self) -> &'static str {
        match self {
            ModeFamily::Wagon => "wagon body and bogies",
            ModeFamily::Wheelsets => "wheelsets on track",
            ModeFamily::Rail => "rail",
            ModeFamily::Bed => "track bed",
        }
    }
}

impl ModeKind {
    /// The label text (as in `modes.csv`).
    pub fn label(self) -> String {
        match self {
            ModeKind::CarBodyBounce => "car body bounce".into(),
            ModeKind::CarBodyPitch => "car body pitch".into(),
            ModeKind::BogieBounce => "bogie bounce".into(),
            ModeKind::BogiePitch => "bogie pitch".into(),
            ModeKind::P2 => "P2: wheelset on track".into(),
            ModeKind::WheelsetsOnPrimary => "wheelsets on primary suspension".into(),
            ModeKind::PinnedPinned => PINNED_PINNED.into(),
            ModeKind::RailOnPads => "rail on pads".into(),
            ModeKind::RailShear => "rail shear/rotation".into(),
            ModeKind::RailBending => "rail bending".into(),
            ModeKind::SleepersOnBallast => "sleepers on ballast".into(),
            ModeKind::Ballast => "ballast".into(),
            ModeKind::Subballast => "subballast".into(),
            ModeKind::RailAndSleepers => "rail and sleepers in phase on ballast".into(),
            ModeKind::TrackBed(a, b) => {
                format!("track bed ({} + {})", bed_layer_name(a), bed_layer_name(b))
            }
            ModeKind::Mixed(a, b) => format!(
                "{} + {}",
                KINETIC_GROUPS[a].replace('_', " "),
                KINETIC_GROUPS[b].replace('_', " ")
            ),
            ModeKind::Overdamped => "overdamped".into(),
        }
    }

    /// The chart family of the mode.
    pub fn family(self) -> ModeFamily {
        match self {
            ModeKind::CarBodyBounce
            | ModeKind::CarBodyPitch
            | ModeKind::BogieBounce
            | ModeKind::BogiePitch => ModeFamily::Wagon,
            ModeKind::P2 | ModeKind::WheelsetsOnPrimary => ModeFamily::Wheelsets,
            ModeKind::PinnedPinned
            | ModeKind::RailOnPads
            | ModeKind::RailShear
            | ModeKind::RailBending
            | ModeKind::RailAndSleepers => ModeFamily::Rail,
            _ => ModeFamily::Bed,
        }
    }
}

fn bed_layer_name(group: usize) -> &'static str {
    match group {
        7 => "sleepers",
        8 => "ballast",
        _ => "subballast",
    }
}

/// Classify a mode from its energy shares: the dominant kinetic group,
/// refined by the strain groups and the shape (nodes at the sleepers).
pub fn classify(kin: &[f64], strain: &[f64], node_ratio: f64) -> ModeKind {
    let g = |name: &str| KINETIC_GROUPS.iter().position(|n| *n == name).unwrap_or(0);
    let s = |name: &str| STRAIN_GROUPS.iter().position(|n| *n == name).unwrap_or(0);
    let rail = kin[g("rail_bending")] + kin[g("rail_rotation")];
    let bed = kin[g("sleepers")] + kin[g("ballast")] + kin[g("subballast")];
    if kin[g("body_bounce")] > 0.5 {
        return ModeKind::CarBodyBounce;
    }
    if kin[g("body_pitch")] > 0.5 {
        return ModeKind::CarBodyPitch;
    }
    if kin[g("bogie_bounce")] > 0.5 {
        return ModeKind::BogieBounce;
    }
    if kin[g("bogie_pitch")] > 0.5 {
        return ModeKind::BogiePitch;
    }
    if wheelsets_on_track(kin, 0.25) {
        return ModeKind::P2;
    }
    if kin[g("wheelsets")] > 0.5 {
        return ModeKind::WheelsetsOnPrimary;
    }
    if rail > 0.6 {
        if node_ratio < 0.1 {
            return ModeKind::PinnedPinned;
        }
        if strain[s("pads")] > 0.35 {
            return ModeKind::RailOnPads;
        }
        if kin[g("rail_rotation")] > kin[g("rail_bending")] {
            return ModeKind::RailShear;
        }
        return ModeKind::RailBending;
    }
    if kin[g("sleepers")] > 0.5 {
        return ModeKind::SleepersOnBallast;
    }
    if kin[g("ballast")] > 0.5 {
        return ModeKind::Ballast;
    }
    if kin[g("subballast")] > 0.5 {
        return ModeKind::Subballast;
    }
    if rail + kin[g("sleepers")] > 0.6 && strain[s("pads")] < 0.35 {
        return ModeKind::RailAndSleepers;
    }
    if bed > 0.5 {
        let mut layers = [
            (g("sleepers"), kin[g("sleepers")]),
            (g("ballast"), kin[g("ballast")]),
            (g("subballast"), kin[g("subballast")]),
        ];
        layers.sort_by(|a, b| b.1.total_cmp(&a.1));
        return ModeKind::TrackBed(layers[0].0, layers[1].0);
    }
    let mut idx: Vec<usize> = (0..kin.len()).collect();
    idx.sort_by(|&a, &b| kin[b].total_cmp(&kin[a]));
    ModeKind::Mixed(idx[0], idx[1])
}

/// Smallest wheelset share of the kinetic energy of the P2 mode when it
/// is the lowest with the wheelsets on the track ([`describe`]); any mode
/// above 25 % is P2 ([`classify`]).
pub const P2_WHEELSET_MIN: f64 = 0.1;

/// Whether the wheelsets move on the track in a mode of these kinetic
/// shares: no wagon group above 50 %, the wheelsets above `min_share`,
/// the rail and the bed above 10 %.
pub(super) fn wheelsets_on_track(kin: &[f64], min_share: f64) -> bool {
    let g = |name: &str| KINETIC_GROUPS.iter().position(|n| *n == name).unwrap_or(0);
    let track: f64 = [
        "rail_bending",
        "rail_rotation",
        "sleepers",
        "ballast",
        "subballast",
    ]
    .iter()
    .map(|n| kin[g(n)])
    .sum();
    ["body_bounce", "body_pitch", "bogie_bounce", "bogie_pitch"]
        .iter()
        .all(|n| kin[g(n)] <= 0.5)
        && kin[g("wheelsets")] > min_share
        && track > 0.1
}

/// The label text of [`classify`].
pub fn label(kin: &[f64], strain: &[f64], node_ratio: f64) -> String {
    classify(kin, strain, node_ratio).label()
}

/// Energy shares and labels of the undamped modes up to `max_hz`.
pub fn describe(
    sys: &System,
    lin: &LinearSystem,
    modes: &UndampedModes,
    max_hz: f64,
) -> Vec<ModeInfo> {
    let groups = dof_groups(sys);
    let n = lin.n_dofs();
    let kmax = (0..n)
        .take_while(|&k| modes.frequency_hz(k) <= max_hz)
        .count();
    // C Φ for the modes described, in one product.
    let sub = modes.shapes.as_ref().subcols(0, kmax);
    let cp = &lin.damping * sub;
    let cphi_cols: Vec<Vec<f64>> = (0..kmax)
        .map(|k| (0..n).map(|i| cp[(i, k)]).collect())
        .collect();
    let mut out: Vec<ModeInfo> = Vec::new();
    let mut phi = vec![0.0; n];
    // The global DOF of each hanging sleeper (a non-uniform track).
    let nv = sys.vehicle.n_dofs();
    let vehicle_of = vehicle_of_dofs(sys);
    let classes = vehicle_of.as_deref().map(|of| vehicle_classes(sys, of));
    let hanging: Vec<(usize, usize)> = (0..sys.track.n_sleepers())
        .filter(|&i| sys.track.bed.supports[i].is_hanging())
        .map(|i| (i, nv + sys.track.sleeper_index(i)))
        .collect();
    for k in 0..n {
        let f = modes.frequency_hz(k);
        if f > max_hz {
            break;
        }
        for i in 0..n {
            phi[i] = modes.shapes[(i, k)];
        }
        let kin = shares(&groups, KINETIC_GROUPS.len(), |i| {
            lin.mass[i] * phi[i] * phi[i]
        });
        let se = strain_energies(sys, lin, &phi);
        let total: f64 = se.iter().sum();
        let strain: Vec<f64> = se.iter().map(|e| e / total.max(1e-300)).collect();
        let cphi = dot(&phi, &cphi_cols[k]);
        let omega = modes.omega2[k].max(0.0).sqrt();
        let node = sleeper_node_ratio(sys, &phi);
        let kind = classify(&kin, &strain, node);
        let mut label = kind.label();
        // A mode localised at a hanging sleeper: the sleepers hold at least
        // a quarter of its kinetic energy, and four fifths of theirs is
        // within two sleepers of the hanging one (Example 2 with sleeper 51
        // hanging: 452.8 Hz, 47 % and 96 %; the next candidate 26 %).
        if !hanging.is_empty() {
            let e = |d: usize| lin.mass[d] * phi[d] * phi[d];
            let total: f64 = (0..n).map(e).sum();
            let ns = sys.track.n_sleepers();
            let sleeper_e: Vec<f64> = (0..ns)
                .map(|i| e(nv + sys.track.sleeper_index(i)))
                .collect();
            let sleepers: f64 = sleeper_e.iter().sum();
            if sleepers >= 0.25 * total {
                for &(i, _) in &hanging {
                    let near: f64 = sleeper_e[i.saturating_sub(2)..(i + 3).min(ns)].iter().sum();
                    if near >= 0.8 * sleepers {
                        label = format!("{label}, localised at hanging sleeper {}", i + 1);
                        break;
                    }
                }
            }
        }
        // A train: which vehicles move in it (and the label says so).
        let mut vehicles: Vec<(usize, f64)> = Vec::new();
        if let Some(of) = &vehicle_of {
            let e = |d: usize| lin.mass[d] * phi[d] * phi[d];
            let total: f64 = (0..n).map(e).sum();
            let mut per: Vec<(usize, f64)> = Vec::new();
            for (d, &v) in of.iter().enumerate() {
                match per.iter_mut().find(|(k, _)| *k == v) {
                    Some(p) => p.1 += e(d),
                    None => per.push((v, e(d))),
                }
            }
            let veh: f64 = per.iter().map(|p| p.1).sum();
            if veh >= VEHICLE_MODE_MIN * total && veh > 0.0 {
                vehicles = per
                    .into_iter()
                    .map(|(v, x)| (v, x / veh))
                    .filter(|(_, x)| *x >= VEHICLE_SHARE_SHOWN)
                    .collect();
                // By vehicle number: a pair of identical wagons' two modes
                // read alike (`v2 + v3`), whichever holds more of each.
                vehicles.sort_by_key(|v| v.0);
                let names: Vec<String> = vehicles.iter().map(|(v, _)| format!("v{v}")).collect();
                if !names.is_empty() {
                    label = format!("{label} ({})", names.join(" + "));
                }
            }
        }
        // The class of the vehicle holding the most (the first among equals).
        let vehicle_class = vehicles
            .iter()
            .fold(None::<(usize, f64)>, |best, &(v, x)| match best {
                Some((_, b)) if b >= x => best,
                _ => Some((v, x)),
            })
            .and_then(|(v, _)| classes.as_ref().map(|c| c[v - 1]));
        out.push(ModeInfo {
            vehicles,
            vehicle_class,
            mode: k + 1,
            frequency_hz: f,
            damping_ratio: if omega > 0.0 {
                cphi / (2.0 * omega)
            } else {
                0.0
            },
            kind,
            label,
            contact_share: strain[2],
            kinetic: kin,
            strain,
            sleeper_node_ratio: node,
        });
    }
    // The P2 resonance is the lowest mode in which the wheelsets move on
    // the track. On stiff pads the sleepers carry most of its kinetic
    // energy and the wheelsets' share falls below `classify`'s 25 %
    // (Example 4's track on 400 MN/m pads: 23.4 % at 27.6 Hz) while a
    // 204 Hz bed mode passes it; the P2 read off impacts then took a
    // 394 Hz cut-off for 55 Hz and reported P1 as P2.
    if let Some(first) = out
        .iter_mut()
        .find(|m| wheelsets_on_track(&m.kinetic, P2_WHEELSET_MIN))
    {
        if first.kind != ModeKind::P2 {
            first.kind = ModeKind::P2;
            first.label = ModeKind::P2.label();
        }
    }
    // On realistic (flexible) supports the pinned-pinned mode keeps some
    // motion at the sleepers: it is the rail-dominated mode with the
    // smallest sleeper/mid-span ratio, if that ratio is clearly below 1.
    if !out.iter().any(|m| m.kind == ModeKind::PinnedPinned) {
        let rail = |m: &ModeInfo| m.kinetic[5] + m.kinetic[6] > 0.6;
        if let Some(best) = out
            .iter_mut()
            .filter(|m| rail(m))
            .min_by(|a, b| a.sleeper_node_ratio.total_cmp(&b.sleeper_node_ratio))
        {
            if best.sleeper_node_ratio < 0.5 {
                best.kind = ModeKind::PinnedPinned;
                best.label = PINNED_PINNED.into();
            }
        }
    }
    out
}

/// The named modes a railway engineer looks for: the lowest mode of each
/// named label (body, bogie, P2, rail on pads, pinned-pinned). In a train
/// the vehicle kinds (body, bogie, P2) are named once per class of
/// vehicles (identical vehicles, [`ModeInfo::vehicle_class`], of the one
/// holding most of the mode): a locomotive, a loaded and an empty wagon
/// each have their own `car body bounce (v…)`, two loaded wagons of one
/// type one between them; in kind order and each kind by frequency. The
/// track's kinds once.
pub fn named_modes(modes: &[ModeInfo]) -> Vec<&ModeInfo> {
    let mut out: Vec<&ModeInfo> = Vec::new();
    for k in NAMED {
        let mut seen: Vec<Option<usize>> = Vec::new();
        for m in modes.iter().filter(|m| m.kind == k) {
            let class = if per_vehicle(k) {
                m.vehicle_class
            } else {
                None
            };
            if seen.contains(&class) {
                continue;
            }
            seen.push(class);
            out.push(m);
        }
    }
    // And the lowest mode localised at each hanging sleeper.
    let mut seen: Vec<&str> = Vec::new();
    for m in modes {
        if let Some((_, at)) = m.label.split_once(", localised at ") {
            if !seen.contains(&at) && !out.iter().any(|o| o.mode == m.mode) {
                seen.push(at);
                out.push(m);
            }
        }
    }
    out
}

/// The kinds [`named_modes`] looks for, in order.
pub const NAMED: [ModeKind; 7] = [
    ModeKind::CarBodyBounce,
    ModeKind::CarBodyPitch,
    ModeKind::BogieBounce,
    ModeKind::BogiePitch,
    ModeKind::P2,
    ModeKind::RailOnPads,
    ModeKind::PinnedPinned,
];

/// Frequency band (Hz) that holds the central `fraction` of the summed
/// contact-spring strain shares: where the "P1" contact energy concentrates.
pub fn contact_band(modes: &[ModeInfo], fraction: f64) -> Option<(f64, f64, f64)> {
    let total: f64 = modes.iter().map(|m| m.contact_share).sum();
    if total <= 0.0 {
        return None;
    }
    let lo_t = 0.5 * (1.0 - fraction) * total;
    let hi_t = total - lo_t;
    let (mut acc, mut lo, mut hi) = (0.0, None, None);
    let mut mean = 0.0;
    for m in modes {
        acc += m.contact_share;
        mean += m.contact_share * m.frequency_hz;
        if lo.is_none() && acc >= lo_t {
            lo = Some(m.frequency_hz);
        }
        if hi.is_none() && acc >= hi_t {
            hi = Some(m.frequency_hz);
        }
    }
    Some((lo?, hi?, mean / total))
}

/// A labelled natural frequency.
#[derive(Debug, Clone, Serialize)]
pub struct NamedMode {
    /// Readable label of the mode.
    pub label: String,
    /// Index of the mode in ascending frequency (0-based).
    pub mode: usize,
    /// Undamped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Modal damping ratio (1), from the complex root where computed.
    pub damping_ratio: f64,
}
