//! Eigenanalysis of the linearised coupled system: natural frequencies,
//! damping ratios, mode shapes, energy shares by group and labels.
//!
//! Undamped: `K φ = ω² M φ` with M diagonal, reduced to the symmetric
//! `M^{-1/2} K M^{-1/2} y = ω² y` (faer `self_adjoint_eigen`), `φ = M^{-1/2} y`
//! (M-orthonormal: `ΦᵀMΦ = I`, `ΦᵀKΦ = diag(ω²)`).
//! Damped: the first-order form `ẋ = A x`, `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`
//! (faer non-symmetric eigen): frequency `|λ|/2π`, damping ratio `−Re λ/|λ|`.

use std::time::Instant;

use faer::{Mat, Side};
use num_complex::Complex64;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::linear::LinearSystem;
use crate::model::system::System;
use crate::numeric::dot;

/// Kinetic-energy groups (DOF sets).
pub const KINETIC_GROUPS: [&str; 10] = [
    "body_bounce",
    "body_pitch",
    "bogie_bounce",
    "bogie_pitch",
    "wheelsets",
    "rail_bending",
    "rail_rotation",
    "sleepers",
    "ballast",
    "subballast",
];

/// Strain-energy groups (element sets).
pub const STRAIN_GROUPS: [&str; 12] = [
    "secondary",
    "primary",
    "contact",
    "rail_bending",
    "rail_shear",
    "pads",
    "sleeper_ballast",
    "ballast_subballast",
    "subgrade",
    "ballast_shear",
    "subballast_shear",
    "ballast_support",
];

/// Undamped modes, ascending.
#[derive(Debug, Clone)]
pub struct UndampedModes {
    /// ω² (rad²/s²).
    pub omega2: Vec<f64>,
    /// M-orthonormal shapes, one column per mode.
    pub shapes: Mat<f64>,
}

impl UndampedModes {
    pub fn frequency_hz(&self, i: usize) -> f64 {
        self.omega2[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
    }
}

/// All undamped modes of the linear system.
///
/// Solved with faer's `self_adjoint_eigen` on `M^{-1/2} K M^{-1/2}` divided by
/// its largest entry (the eigenvalues are scaled back). The normalisation is
/// needed: faer 0.24.4 is not scale-invariant here: on the unnormalised
/// matrix (entries up to 1e11: rail rotation DOFs have small masses and large
/// stiffness) its eigenvectors of the 1110-DOF Example 2 model have residuals
/// `‖Ay − λy‖/λ` up to 0.84, on the normalised one 1.5e-8 (nalgebra's
/// `SymmetricEigen` agrees, 4× slower). The test
/// `mode_shapes_are_mass_orthonormal_and_diagonalise_stiffness` guards it.
pub fn undamped_modes(lin: &LinearSystem) -> Result<UndampedModes> {
    let n = lin.n_dofs();
    let s: Vec<f64> = lin.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let mut scale = 0.0f64;
    for j in 0..n {
        for i in j..n {
            scale = scale.max((s[i] * lin.stiffness[(i, j)] * s[j]).abs());
        }
    }
    let scale = if scale > 0.0 { scale } else { 1.0 };
    let a = Mat::from_fn(n, n, |i, j| s[i] * lin.stiffness[(i, j)] * s[j] / scale);
    let evd = crate::numeric::sequential(|| a.self_adjoint_eigen(Side::Lower))
        .map_err(|e| Error::Eigen(format!("symmetric eigensolver: {e:?}")))?;
    let omega2: Vec<f64> = (0..n).map(|i| evd.S()[i] * scale).collect();
    let u = evd.U();
    let shapes = Mat::from_fn(n, n, |i, j| s[i] * u[(i, j)]);
    Ok(UndampedModes { omega2, shapes })
}

/// A root of the damped system.
#[derive(Debug, Clone, Serialize)]
pub struct DampedRoot {
    /// |λ|/2π (Hz); for an overdamped (real) root, |λ|/2π as well.
    pub frequency_hz: f64,
    /// −Re λ / |λ| (1 for a real root).
    pub damping_ratio: f64,
    /// Damped frequency Im λ / 2π (Hz).
    pub damped_frequency_hz: f64,
    pub overdamped: bool,
    /// Kinetic-energy shares of the displacement part (|φ_i|² m_i), by group.
    pub kinetic: Vec<f64>,
}

/// Damped roots from the state-space eigenproblem: conjugate pairs once
/// (Im λ > 0), real roots as overdamped; sorted by frequency.
pub fn damped_roots(
    sys: &System,
    lin: &LinearSystem,
    with_shapes: bool,
) -> Result<Vec<DampedRoot>> {
    // Balanced first-order form in y = [M^{1/2} x ; M^{1/2} v / σ]:
    // A = [[0, σ I], [−K̃/σ, −C̃]], K̃ = M^{-1/2} K M^{-1/2}, C̃ likewise,
    // σ = sqrt(max K̃_ii) so both block rows have comparable norms
    // (eigenvalues unchanged; displacement part of a vector = M^{-1/2} y₁).
    let n = lin.n_dofs();
    let sm: Vec<f64> = lin.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let sigma = (0..n)
        .map(|i| lin.stiffness[(i, i)] * sm[i] * sm[i])
        .fold(1.0, f64::max)
        .sqrt();
    let a = Mat::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            if j == n + i {
                sigma
            } else {
                0.0
            }
        } else {
            let r = i - n;
            if j < n {
                -sm[r] * lin.stiffness[(r, j)] * sm[j] / sigma
            } else {
                -sm[r] * lin.damping[(r, j - n)] * sm[j - n]
            }
        }
    });
    let groups = dof_groups(sys);
    let mut roots = Vec::new();
    let tol = 1e-9;
    let push = |lam: Complex64, shape: Option<Vec<f64>>, roots: &mut Vec<DampedRoot>| {
        let mag = lam.norm();
        if mag == 0.0 {
            return;
        }
        let overdamped = lam.im.abs() <= tol * mag;
        if !overdamped && lam.im < 0.0 {
            return;
        }
        let kinetic = shape
            .map(|p| shares(&groups, KINETIC_GROUPS.len(), |i| lin.mass[i] * p[i]))
            .unwrap_or_default();
        roots.push(DampedRoot {
            frequency_hz: mag / (2.0 * std::f64::consts::PI),
            damping_ratio: -lam.re / mag,
            damped_frequency_hz: lam.im.abs() / (2.0 * std::f64::consts::PI),
            overdamped,
            kinetic,
        });
    };
    if with_shapes {
        let evd = crate::numeric::sequential(|| a.eigen())
            .map_err(|e| Error::Eigen(format!("state-space eigensolver: {e:?}")))?;
        let s = evd.S();
        let u = evd.U();
        for k in 0..2 * n {
            let lam: Complex64 = s[k];
            // Displacement part: x_i = y_i / sqrt(m_i), so m_i |x_i|² = |y_i|².
            let p: Vec<f64> = (0..n).map(|i| u[(i, k)].norm_sqr() / lin.mass[i]).collect();
            push(lam, Some(p), &mut roots);
        }
    } else {
        for lam in a
            .eigenvalues()
            .map_err(|e| Error::Eigen(format!("state-space eigenvalues: {e:?}")))?
        {
            push(lam, None, &mut roots);
        }
    }
    roots.sort_by(|x, y| x.frequency_hz.total_cmp(&y.frequency_hz));
    Ok(roots)
}

/// Kinetic group of every DOF (index into [`KINETIC_GROUPS`]).
pub fn dof_groups(sys: &System) -> Vec<usize> {
    let veh = &sys.vehicle;
    let mut g: Vec<usize> = veh
        .dof_names
        .iter()
        .map(|n| match *n {
            "body_bounce" => 0,
            "body_pitch" => 1,
            "bogie1_bounce" | "bogie2_bounce" => 2,
            "bogie1_pitch" | "bogie2_pitch" => 3,
            _ => 4,
        })
        .collect();
    let nc = sys.track.n_modes();
    g.extend(std::iter::repeat_n(5, nc));
    g.extend(std::iter::repeat_n(6, nc));
    let layers = sys.track.bed.layers;
    for k in 0..sys.track.bed.n_dofs() {
        g.push(7 + k % layers);
    }
    g
}

fn shares(groups: &[usize], ngroups: usize, value: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut s = vec![0.0; ngroups];
    for (i, &g) in groups.iter().enumerate() {
        s[g] += value(i);
    }
    let total: f64 = s.iter().sum();
    if total > 0.0 {
        s.iter_mut().for_each(|v| *v /= total);
    }
    s
}

/// Strain energy (J) of a displacement shape in each element group of
/// [`STRAIN_GROUPS`], computed element by element (their sum is `½ φᵀKφ`).
pub fn strain_energies(sys: &System, lin: &LinearSystem, phi: &[f64]) -> Vec<f64> {
    let veh = &sys.vehicle;
    let track = &sys.track;
    let nv = veh.n_dofs();
    let nc = track.n_modes();
    let mut e = vec![0.0; STRAIN_GROUPS.len()];
    for s in &veh.suspensions {
        let ext: f64 = s.g.iter().zip(&phi[..nv]).map(|(a, b)| a * b).sum();
        let g = if s.name.starts_with("secondary") {
            0
        } else {
            1
        };
        e[g] += 0.5 * s.stiffness * ext * ext;
    }
    for c in &lin.contacts {
        let rel = phi[c.wheel_dof] - dot(&c.shapes, &phi[nv..nv + nc]);
        e[2] += 0.5 * c.stiffness * rel * rel;
    }
    let half = track.rail.length / 2.0;
    let (ei, kga) = (
        track.rail.section.bending_stiffness(),
        track.rail.section.shear_stiffness(),
    );
    for h in 0..nc {
        let k = track.rail.wavenumber[h];
        let (w, u) = (phi[nv + h], phi[nv + nc + h]);
        e[3] += 0.5 * half * ei * k * k * u * u;
        e[4] += 0.5 * half * kga * (k * w - u) * (k * w - u);
    }
    let xt = &phi[nv..];
    let mut pads = vec![0.0; track.n_sleepers()];
    track.pad_compressions(xt, &mut pads);
    for (i, d) in pads.iter().enumerate() {
        e[5] += 0.5 * track.pad_stiffness[i] * d * d;
    }
    let off = track.bed_offset();
    let layers = track.bed.layers;
    for el in &track.bed.elements {
        let ext = xt[off + el.a] - el.b.map_or(0.0, |b| xt[off + b]);
        let g = match (
            el.a % layers,
            el.b.map(|b| (b % layers, b / layers == el.a / layers)),
            layers,
        ) {
            (0, None, 1) => 11,
            (0, Some((1, true)), _) => 6,
            (1, Some((2, true)), _) => 7,
            (2, None, _) => 8,
            (1, Some((1, false)), _) => 9,
            (2, Some((2, false)), _) => 10,
            _ => 11,
        };
        e[g] += 0.5 * el.stiffness * ext * ext;
    }
    e
}

/// Rail deflection at the sleepers relative to mid-span (RMS ratio) over the
/// central half of the track: small for a pinned-pinned shape.
pub fn sleeper_node_ratio(sys: &System, phi: &[f64]) -> f64 {
    let track = &sys.track;
    let nv = sys.vehicle.n_dofs();
    let nc = track.n_modes();
    let ns = track.n_sleepers();
    let w = &phi[nv..nv + nc];
    let d = track.sleeper_positions[1] - track.sleeper_positions[0];
    let mut sh = vec![0.0; nc];
    let (mut at, mut mid) = (0.0, 0.0);
    for i in ns / 4..3 * ns / 4 {
        at += dot(track.shapes_at(i), w).powi(2);
        track
            .rail
            .deflection_shapes(track.sleeper_positions[i] + d / 2.0, &mut sh);
        mid += dot(&sh, w).powi(2);
    }
    (at / mid.max(1e-300)).sqrt()
}

/// One labelled mode.
#[derive(Debug, Clone, Serialize)]
pub struct ModeInfo {
    pub mode: usize,
    pub frequency_hz: f64,
    /// Modal (diagonal) damping ratio `φᵀCφ / (2ω)`; the state-space roots
    /// are reported separately.
    pub damping_ratio: f64,
    pub kind: ModeKind,
    pub label: String,
    /// Kinetic-energy share per [`KINETIC_GROUPS`] entry.
    pub kinetic: Vec<f64>,
    /// Strain-energy share per [`STRAIN_GROUPS`] entry.
    pub strain: Vec<f64>,
    pub contact_share: f64,
    pub sleeper_node_ratio: f64,
}

/// Label of the pinned-pinned mode.
pub const PINNED_PINNED: &str = "pinned-pinned (rail, nodes at sleepers)";

/// What a mode is, from its energy shares (the rules of README, "Labels").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    CarBodyBounce,
    CarBodyPitch,
    BogieBounce,
    BogiePitch,
    /// The unsprung mass on the track stiffness.
    P2,
    WheelsetsOnPrimary,
    PinnedPinned,
    RailOnPads,
    RailShear,
    RailBending,
    SleepersOnBallast,
    Ballast,
    Subballast,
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
    Wagon,
    Wheelsets,
    Rail,
    Bed,
}

impl ModeFamily {
    pub const ALL: [ModeFamily; 4] = [
        ModeFamily::Wagon,
        ModeFamily::Wheelsets,
        ModeFamily::Rail,
        ModeFamily::Bed,
    ];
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
    if kin[g("wheelsets")] > 0.25 && rail + bed > 0.1 {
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
        out.push(ModeInfo {
            mode: k + 1,
            frequency_hz: f,
            damping_ratio: if omega > 0.0 {
                cphi / (2.0 * omega)
            } else {
                0.0
            },
            kind: classify(&kin, &strain, node),
            label: classify(&kin, &strain, node).label(),
            contact_share: strain[2],
            kinetic: kin,
            strain,
            sleeper_node_ratio: node,
        });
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
/// named label (body, bogie, P2, rail on pads, pinned-pinned).
pub fn named_modes(modes: &[ModeInfo]) -> Vec<&ModeInfo> {
    NAMED
        .iter()
        .filter_map(|k| modes.iter().find(|m| m.kind == *k))
        .collect()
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
    pub label: String,
    pub mode: usize,
    pub frequency_hz: f64,
    pub damping_ratio: f64,
}

/// Everything `modes` computes for one system.
#[derive(Debug, Clone)]
pub struct ModalAnalysis {
    pub modes: UndampedModes,
    /// Labelled undamped modes up to `max_frequency_hz`.
    pub info: Vec<ModeInfo>,
    /// State-space roots up to `max_frequency_hz`, with their kinds.
    pub damped: Option<Vec<(DampedRoot, ModeKind)>>,
    pub max_frequency_hz: f64,
    /// Tangent stiffness of each wheel's contact spring (N/m).
    pub contact_tangent_stiffness_n_per_m: Vec<f64>,
    pub dof_count: usize,
    /// Wall times (s): undamped (linearisation, eigen, labels) and damped.
    pub undamped_time_s: f64,
    pub damped_time_s: Option<f64>,
}

impl ModalAnalysis {
    /// Linearise `sys` about its static equilibrium (wheels at t = 0), solve
    /// the undamped eigenproblem and, if `damped`, the state-space one; label
    /// the modes up to `max_hz`.
    pub fn compute(sys: &System, max_hz: f64, damped: bool) -> Result<Self> {
        if !(max_hz.is_finite() && max_hz > 0.0) {
            return Err(Error::invalid(
                "--max-frequency-hz",
                max_hz,
                "must be a positive finite frequency",
            ));
        }
        let t0 = Instant::now();
        let lin = sys.linearise(0.0);
        let modes = undamped_modes(&lin)?;
        let info = describe(sys, &lin, &modes, max_hz);
        if info.is_empty() {
            return Err(Error::invalid(
                "--max-frequency-hz",
                max_hz,
                format!(
                    "no mode lies below it (the lowest is at {:.3} Hz)",
                    modes.frequency_hz(0)
                ),
            ));
        }
        let undamped_time = t0.elapsed().as_secs_f64();
        let (damped_roots_out, damped_time) = if damped {
            let t1 = Instant::now();
            let r = damped_roots(sys, &lin, true)?;
            let kinds = r
                .into_iter()
                .filter(|r| r.frequency_hz <= max_hz)
                .map(|r| {
                    let k = if r.overdamped {
                        ModeKind::Overdamped
                    } else {
                        classify(&r.kinetic, &[0.0; STRAIN_GROUPS.len()], 1.0)
                    };
                    (r, k)
                })
                .collect();
            (Some(kinds), Some(t1.elapsed().as_secs_f64()))
        } else {
            (None, None)
        };
        Ok(ModalAnalysis {
            contact_tangent_stiffness_n_per_m: lin.contacts.iter().map(|c| c.stiffness).collect(),
            dof_count: lin.n_dofs(),
            modes,
            info,
            damped: damped_roots_out,
            max_frequency_hz: max_hz,
            undamped_time_s: undamped_time,
            damped_time_s: damped_time,
        })
    }

    /// The named modes with their frequencies and modal damping.
    pub fn named(&self) -> Vec<NamedMode> {
        named_modes(&self.info)
            .into_iter()
            .map(|m| NamedMode {
                label: m.label.clone(),
                mode: m.mode,
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
            })
            .collect()
    }
}
