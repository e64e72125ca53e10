//! Trains: several wagons in one run, coupled only through the track. The
//! scenario's consist (`[vehicle_types]`, `[[train]]`), its assembly
//! into one block-diagonal [`Vehicle`], and the vehicle tags of a train's
//! names (`v2.body_bounce`).

use std::collections::BTreeMap;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::wagon::{intern, Suspension, Vehicle, WagonSpec};
use crate::error::{Error, Result};

/// One vehicle of a train (`[[train]]`, the leading vehicle first): a
/// named type of `[vehicle_types]` (a `[wagon]` table), its length over
/// couplers, and values of the type's keys changed for this vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrainVehicleSpec {
    /// The vehicle type (a key of `[vehicle_types]`).
    #[serde(rename = "type")]
    pub kind: String,
    /// Length over couplers (m): consecutive vehicles' body centres are
    /// half of each one's length apart (the body centre at the middle).
    pub length_m: f64,
    /// Values of the type's `[wagon]` keys for this vehicle, e.g.
    /// `{ static_wheel_load_n = 40000.0 }` (an empty wagon; a type that
    /// gives `static_wheel_load_n` derives its body mass from it, so
    /// `body_mass_kg` alone would change nothing).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub set: BTreeMap<String, f64>,
    /// A vertical spring–damper between this vehicle's body and the one's
    /// ahead of it, at their coupler ends (not on the leading vehicle);
    /// none by default (the paper's vehicles are coupled only through the
    /// track).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupler: Option<CouplerSpec>,
}

/// A vertical coupler between two car bodies: a spring and a damper
/// between the trailing body's front end and the leading body's rear end
/// (each at half its vehicle's length from its body centre). Values of the
/// whole coupler; the one-rail model carries the trailing vehicle's
/// `rail_share` of them, as it does the wagon's masses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CouplerSpec {
    /// Vertical stiffness (N/m), ≥ 0.
    pub stiffness_n_per_m: f64,
    /// Vertical damping (N·s/m), ≥ 0.
    #[serde(default)]
    pub damping_n_s_per_m: f64,
}

impl CouplerSpec {
    /// Both values finite and non-negative (fields `prefix.…`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        for (name, v) in [
            ("stiffness_n_per_m", self.stiffness_n_per_m),
            ("damping_n_s_per_m", self.damping_n_s_per_m),
        ] {
            if !(v.is_finite() && (0.0..=1e12).contains(&v)) {
                return Err(Error::invalid(
                    format!("{prefix}.{name}"),
                    v,
                    "must be finite, at least 0 and at most 1e12",
                ));
            }
        }
        Ok(())
    }
}

/// The reference-point offset of each vehicle of a train from the
/// leading one's (m): its body centre, half of each length apart.
pub(super) fn centres(train: &[(WagonSpec, f64, Option<CouplerSpec>)]) -> Vec<f64> {
    let mut c = vec![0.0];
    for w in train.windows(2) {
        let last = c[c.len() - 1];
        c.push(last - 0.5 * (w[0].1 + w[1].1));
    }
    c
}

impl Vehicle {
    /// A train: `parts[k]` = (its number in the consist, 1 = the leading
    /// vehicle; the vehicle; the longitudinal offset of its reference point
    /// from the leading vehicle's, m, negative behind it), coupled only
    /// through the track (the paper's wagon has no vertical coupling
    /// between cars). The state is the vehicles' one after another in the
    /// order given (block-diagonal mass, stiffness and damping); DOF and
    /// suspension names take the vehicle's number, `v2.body_bounce`,
    /// `v2.primary_3`. Listing the rear vehicle first keeps the leading
    /// wheel last, as for one wagon. One vehicle at offset 0 is that vehicle
    /// unchanged.
    pub fn train(parts: &[(usize, Vehicle, f64)]) -> Vehicle {
        if let [(_, v, off)] = parts {
            if *off == 0.0 {
                return v.clone();
            }
        }
        let n: usize = parts.iter().map(|(_, v, _)| v.n_dofs()).sum();
        let mut out = Vehicle {
            dof_names: Vec::with_capacity(n),
            mass: Vec::with_capacity(n),
            stiffness: DMatrix::zeros(n, n),
            damping: DMatrix::zeros(n, n),
            load: DVector::zeros(n),
            wheel_dofs: Vec::new(),
            wheel_offsets: Vec::new(),
            wheel_labels: Vec::new(),
            suspensions: Vec::new(),
        };
        let mut at = 0;
        for (number, v, off) in parts {
            let m = v.n_dofs();
            let tag = |name: &str| intern(format!("v{number}.{name}"));
            out.dof_names.extend(v.dof_names.iter().map(|d| tag(d)));
            out.mass.extend_from_slice(&v.mass);
            out.stiffness
                .view_mut((at, at), (m, m))
                .copy_from(&v.stiffness);
            out.damping.view_mut((at, at), (m, m)).copy_from(&v.damping);
            out.load.rows_mut(at, m).copy_from(&v.load);
            out.wheel_dofs.extend(v.wheel_dofs.iter().map(|d| d + at));
            out.wheel_labels
                .extend((1..=v.wheel_dofs.len()).map(|axle| intern(format!("v{number}a{axle}"))));
            out.wheel_offsets
                .extend(v.wheel_offsets.iter().map(|x| x + off));
            for s in &v.suspensions {
                let mut g = DVector::zeros(n);
                g.rows_mut(at, m).copy_from(&s.g);
                out.suspensions.push(Suspension {
                    name: tag(s.name),
                    g,
                    stiffness: s.stiffness,
                    damping: s.damping,
                });
            }
            at += m;
        }
        out
    }
}

/// A coupler of an assembled train (see [`Vehicle::couple`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// The vehicles' numbers (1 = leading): the trailing one and the one
    /// ahead of it.
    pub trailing: usize,
    /// Number of the vehicle ahead (1 = leading).
    pub leading: usize,
    /// Coupler ends from each body centre (m, forward positive): the
    /// trailing body's front `+L/2`, the leading body's rear `−L/2`.
    pub trailing_end_m: f64,
    /// The leading body's coupler end from its centre (m).
    pub leading_end_m: f64,
    /// As carried by this rail (N/m, N·s/m).
    pub stiffness: f64,
    /// Damping (N·s/m).
    pub damping: f64,
}

impl Vehicle {
    /// `self` (a [`Vehicle::train`]) with vertical couplers between car
    /// bodies: each adds the element `e = z_t − a_t φ_t − (z_l − a_l φ_l)`
    /// (a body point at `a` forward of its centre moves by `z − aφ`, z down,
    /// as the wagon's secondary suspension takes it) to the stiffness and
    /// damping (`K += k g gᵀ`, `C += c g gᵀ`) and a suspension output
    /// `coupler_<trailing>`: the force on the trailing body's end, downward
    /// positive, `−(k e + c ė)`.
    pub fn couple(mut self, couplings: &[Coupling]) -> Vehicle {
        let n = self.n_dofs();
        let dof = |v: usize, name: &str| {
            let tag = format!("v{v}.{name}");
            self.dof_names.iter().position(|d| *d == tag)
        };
        for c in couplings {
            let (Some(zt), Some(pt), Some(zl), Some(pl)) = (
                dof(c.trailing, "body_bounce"),
                dof(c.trailing, "body_pitch"),
                dof(c.leading, "body_bounce"),
                dof(c.leading, "body_pitch"),
            ) else {
                continue;
            };
            let mut g = DVector::zeros(n);
            g[zt] += 1.0;
            g[pt] -= c.trailing_end_m;
            g[zl] -= 1.0;
            g[pl] += c.leading_end_m;
            self.stiffness += &g * g.transpose() * c.stiffness;
            self.damping += &g * g.transpose() * c.damping;
            self.suspensions.push(Suspension {
                name: intern(format!("coupler_{}", c.trailing)),
                g,
                stiffness: c.stiffness,
                damping: c.damping,
            });
        }
        self
    }
}

/// The name without a train's vehicle tag (`v2.body_bounce` →
/// `body_bounce`).
pub fn untagged(name: &str) -> &str {
    match name.split_once('.') {
        Some((v, rest)) if v.starts_with('v') && v[1..].bytes().all(|b| b.is_ascii_digit()) => rest,
        _ => name,
    }
}
