//! Energy shares of a mode by DOF group, and its sleeper-node ratio.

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

/// Kinetic group of every DOF (index into [`KINETIC_GROUPS`]).
pub fn dof_groups(sys: &System) -> Vec<usize> {
    let veh = &sys.vehicle;
    let mut g: Vec<usize> = veh
        .dof_names
        .iter()
        .map(|n| match crate::model::train::untagged(n) {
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

pub(super) fn shares(groups: &[usize], ngroups: usize, value: impl Fn(usize) -> f64) -> Vec<f64> {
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
        // A coupler between car bodies counts with the secondary
        // suspension: both act on the bodies.
        let name = crate::model::train::untagged(s.name);
        let g = if name.starts_with("secondary") || name.starts_with("coupler") {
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
