//! The vehicle of a model: the paper's wagon, Example 1's single wheel or a
//! train, as the scenario gives it ([`VehicleSpec`]), checked and assembled
//! into the [`Vehicle`] the solver integrates.

use std::collections::BTreeMap;

use super::defaults as d;
use super::train::{centres, CouplerSpec, Coupling, TrainVehicleSpec};
use super::wagon::{SingleWheelSpec, Vehicle, WagonSpec};
use crate::error::{Error, Result};

/// The vehicle of a model.
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleSpec {
    /// The paper's 10-DOF wagon.
    Wagon(WagonSpec),
    /// A single wheel (Example 1).
    SingleWheel(SingleWheelSpec),
    /// A train: each vehicle's wagon (its type with its values set), its
    /// length over couplers (m) and its coupler to the vehicle ahead, the
    /// leading vehicle first.
    Train(Vec<(WagonSpec, f64, Option<CouplerSpec>)>),
}

impl VehicleSpec {
    /// Check every value; fields are named as in a scenario file.
    pub fn validate(&self) -> Result<()> {
        match self {
            VehicleSpec::Wagon(w) => w.validate("wagon"),
            VehicleSpec::SingleWheel(s) => s.validate("single_wheel"),
            VehicleSpec::Train(t) => {
                if t.is_empty() {
                    return Err(Error::invalid(
                        "train",
                        "no vehicle",
                        "give at least one [[train]] vehicle",
                    ));
                }
                for (k, (w, len, _)) in t.iter().enumerate() {
                    let prefix = format!("train[{k}]");
                    w.validate(&prefix)?;
                    let span = w.bogie_centre_distance_m + w.wheelset_base_m;
                    if !(len.is_finite() && *len > span && *len <= 100.0) {
                        return Err(Error::invalid(
                            format!("{prefix}.length_m"),
                            len,
                            format!("must exceed the vehicle's axles' span {span:.3} m (bogie centres plus a wheelbase) and be at most 100 m"),
                        ));
                    }
                    if w.wheel_radius_m != t[0].0.wheel_radius_m {
                        return Err(Error::invalid(
                            format!("{prefix}.wheel_radius_m"),
                            w.wheel_radius_m,
                            format!("must equal the leading vehicle's {} m (one Hertz constant for every wheel)", t[0].0.wheel_radius_m),
                        ));
                    }
                }
                Ok(())
            }
        }
    }
    /// Wheel rolling radius (m).
    pub fn wheel_radius_m(&self) -> f64 {
        match self {
            VehicleSpec::Wagon(w) => w.wheel_radius_m,
            VehicleSpec::SingleWheel(s) => s.wheel_radius_m,
            VehicleSpec::Train(t) => t.first().map_or(d::WHEEL_RADIUS_M, |v| v.0.wheel_radius_m),
        }
    }
    /// Wheel offsets from the vehicle reference point (m), rear first (a
    /// train's: the rear vehicle's wheels first, the leading one's last).
    pub fn wheel_offsets(&self) -> Vec<f64> {
        match self {
            VehicleSpec::Wagon(w) => w.wheel_offsets(),
            VehicleSpec::SingleWheel(_) => vec![0.0],
            VehicleSpec::Train(t) => {
                let c = centres(t);
                (0..t.len())
                    .rev()
                    .flat_map(|k| {
                        let ck = c[k];
                        t[k].0.wheel_offsets().into_iter().map(move |o| o + ck)
                    })
                    .collect()
            }
        }
    }
    /// Distance from the rear to the leading wheel (m).
    pub fn wheel_span_m(&self) -> f64 {
        let o = self.wheel_offsets();
        o[o.len() - 1] - o[0]
    }
    /// Build the vehicle under gravity `g` (m/s²).
    pub fn build(&self, g: f64) -> Result<Vehicle> {
        Ok(match self {
            VehicleSpec::Wagon(w) => Vehicle::wagon(&w.params(g)?, g),
            VehicleSpec::SingleWheel(s) => {
                // The static load includes the wheel's own weight: below it
                // the rail would pull the wheel down.
                let weight = s.wheel_mass_kg * g;
                if s.static_wheel_load_n < weight {
                    return Err(Error::invalid(
                        "single_wheel.static_wheel_load_n",
                        s.static_wheel_load_n,
                        format!(
                            "is the total static contact force (load plus the wheel's weight): \
                             must be at least the weight single_wheel.wheel_mass_kg × \
                             run.gravity_m_per_s2 = {} kg × {g} m/s² = {weight:.1} N",
                            s.wheel_mass_kg
                        ),
                    ));
                }
                Vehicle::single_wheel(s.wheel_mass_kg, s.static_wheel_load_n)
            }
            VehicleSpec::Train(t) => {
                let c = centres(t);
                let mut parts = Vec::with_capacity(t.len());
                for k in (0..t.len()).rev() {
                    parts.push((k + 1, Vehicle::wagon(&t[k].0.params(g)?, g), c[k]));
                }
                let couplings: Vec<Coupling> = (1..t.len())
                    .filter_map(|k| {
                        let s = t[k].2?;
                        let share = t[k].0.rail_share;
                        Some(Coupling {
                            trailing: k + 1,
                            leading: k,
                            trailing_end_m: 0.5 * t[k].1,
                            leading_end_m: -0.5 * t[k - 1].1,
                            stiffness: share * s.stiffness_n_per_m,
                            damping: share * s.damping_n_s_per_m,
                        })
                    })
                    .collect();
                Vehicle::train(&parts).couple(&couplings)
            }
        })
    }
}

/// `[wagon]` keys that may be absent from a type's table (defaults apply)
/// and can still be set per vehicle.
const WAGON_OPTIONAL_KEYS: [&str; 1] = ["static_wheel_load_n"];

impl VehicleSpec {
    /// The train of `train` from the `types` (field names
    /// `train[k].…`): each vehicle's type with its `set` values applied.
    pub fn train(
        train: &[TrainVehicleSpec],
        types: &BTreeMap<String, WagonSpec>,
    ) -> Result<VehicleSpec> {
        let mut out = Vec::with_capacity(train.len());
        for (k, t) in train.iter().enumerate() {
            let prefix = format!("train[{k}]");
            let base = types.get(&t.kind).ok_or_else(|| {
                Error::invalid(
                    format!("{prefix}.type"),
                    &t.kind,
                    format!(
                        "must name a table of [vehicle_types] (given: {})",
                        types.keys().cloned().collect::<Vec<_>>().join(", ")
                    ),
                )
            })?;
            let mut value = serde_json::to_value(base)
                .map_err(|e| Error::invalid(&prefix, &t.kind, e.to_string()))?;
            for (key, v) in &t.set {
                let obj = value.as_object_mut().expect("a wagon table is an object");
                if !obj.contains_key(key) && !WAGON_OPTIONAL_KEYS.contains(&key.as_str()) {
                    return Err(Error::invalid(
                        format!("{prefix}.set"),
                        key,
                        format!(
                            "is not a [wagon] key; one of: {}",
                            obj.keys().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    ));
                }
                obj.insert(key.clone(), serde_json::json!(v));
            }
            let w: WagonSpec = serde_json::from_value(value)
                .map_err(|e| Error::invalid(format!("{prefix}.set"), "-", e.to_string()))?;
            if let Some(c) = &t.coupler {
                if k == 0 {
                    return Err(Error::invalid(
                        format!("{prefix}.coupler"),
                        "a coupler",
                        "the leading vehicle has none ahead: give a coupler on a trailing vehicle (it couples it to the one before it)",
                    ));
                }
                c.validate(&format!("{prefix}.coupler"))?;
            }
            out.push((w, t.length_m, t.coupler));
        }
        Ok(VehicleSpec::Train(out))
    }
}
