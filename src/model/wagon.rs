//! The vehicle: the 10-DOF wagon of Eqs. (15)–(24), or the single loaded wheel
//! of the paper's Example 1.
//!
//! DOF order (as Eq. 25a): `[w_c, φ_c, w_b1, φ_b1, w_b2, φ_b2, w_w1, w_w2, w_w3, w_w4]`;
//! bogie 1 and wheelsets 1, 2 are at the rear, wheelset 4 leads. Downward
//! displacement is positive; a point at longitudinal offset ξ (forward positive)
//! from a body's centre moves `w − ξ φ` (so positive pitch lowers the rear:
//! Eq. (21) has `w_b1 + L_w φ_b1` for the rearmost wheelset).
//!
//! The matrices are assembled from spring *connection vectors* `g` (the
//! spring's extension is `gᵀx`, stiffness `k g gᵀ`), which reproduces every
//! term of Eqs. (15)–(24) by construction; a test checks them term by term.
//!
//! Inputs: [`WagonSpec`] (the tables' whole-wagon values) or
//! [`SingleWheelSpec`]; [`WagonSpec::params`] gives the one-rail
//! [`WagonParams`] the equations use.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::defaults as d;
use super::rules::{
    between, field, non_negative, note, positive, MAX_DAMPING_N_S_PER_M, MAX_INERTIA_KG_M2,
    MAX_LENGTH_M, MAX_MASS_KG, MAX_STIFFNESS_N_PER_M, MIN_INERTIA_KG_M2, MIN_MASS_KG,
    MIN_SPRING_N_PER_M,
};
use crate::error::{Error, Result};

/// The full wagon as the paper's tables list it (whole-wagon masses, full
/// distances). SI units, in the names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WagonSpec {
    /// Car body mass, whole wagon (kg).
    pub body_mass_kg: f64,
    /// Car body pitch inertia, whole wagon (kg·m²).
    pub body_pitch_inertia_kg_m2: f64,
    /// Mass of one bogie (both side frames) (kg).
    pub bogie_mass_kg: f64,
    /// Pitch inertia of one bogie (kg·m²).
    pub bogie_pitch_inertia_kg_m2: f64,
    /// Wheelset mass (kg). Default [`d::WHEELSET_MASS_KG`]: not in Tables 4–6.
    #[serde(default = "d::wheelset_mass_kg")]
    pub wheelset_mass_kg: f64,
    /// Secondary suspension stiffness per bogie side (N/m).
    pub secondary_stiffness_n_per_m: f64,
    /// Secondary suspension damping per bogie side (N·s/m).
    pub secondary_damping_n_s_per_m: f64,
    /// Primary suspension stiffness per wheel (axle box) (N/m).
    pub primary_stiffness_n_per_m: f64,
    /// Primary suspension damping per wheel (N·s/m).
    pub primary_damping_n_s_per_m: f64,
    /// Full distance between bogie centres (m); the equations use half of it.
    pub bogie_centre_distance_m: f64,
    /// Full wheelset base (m); the equations use half of it.
    pub wheelset_base_m: f64,
    /// Wheel rolling radius (m).
    pub wheel_radius_m: f64,
    /// Share of body, bogie and wheelset masses and inertias carried by the
    /// modelled rail. Default [`d::RAIL_SHARE`] (one of two rails).
    #[serde(default = "d::rail_share")]
    pub rail_share: f64,
    /// The static wheel load the body mass is set to give (N), as the
    /// paper's footnotes adjust it ("body mass adjusted to have a static
    /// wheel force of 82 kN"): with it, `body_mass_kg` and
    /// `body_pitch_inertia_kg_m2` are the tabulated values, and the model
    /// uses `M_c = 4 (P/(s g) − M_b/2 − M_w)` (each wheel carries a quarter
    /// of the body, half a bogie and its wheelset; `s` the rail share) and
    /// the pitch inertia scaled by `M_c/body_mass_kg`. Default: none (the
    /// tabulated body mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_wheel_load_n: Option<f64>,
}

impl WagonSpec {
    /// The body mass (kg) the model uses under gravity `g` (m/s²): the
    /// tabulated one, or the one giving `static_wheel_load_n`.
    pub fn body_mass_for(&self, g: f64) -> Result<f64> {
        let Some(p) = self.static_wheel_load_n else {
            return Ok(self.body_mass_kg);
        };
        let rest = self.rail_share * g * (self.bogie_mass_kg / 2.0 + self.wheelset_mass_kg);
        let m =
            4.0 * (p / (self.rail_share * g) - self.bogie_mass_kg / 2.0 - self.wheelset_mass_kg);
        if !(m.is_finite() && m >= MIN_MASS_KG) {
            return Err(Error::invalid(
                "wagon.static_wheel_load_n",
                p,
                format!(
                    "must exceed what half a bogie and a wheelset carry alone ({rest:.1} N at g = {g} m/s²), so that the body has a mass"
                ),
            ));
        }
        Ok(m)
    }

    /// Check every value (fields named `prefix.<name>`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| field(prefix, n);
        between(
            &f("body_mass_kg"),
            self.body_mass_kg,
            MIN_MASS_KG,
            MAX_MASS_KG,
        )?;
        between(
            &f("body_pitch_inertia_kg_m2"),
            self.body_pitch_inertia_kg_m2,
            MIN_INERTIA_KG_M2,
            MAX_INERTIA_KG_M2,
        )?;
        between(
            &f("bogie_mass_kg"),
            self.bogie_mass_kg,
            MIN_MASS_KG,
            MAX_MASS_KG,
        )?;
        between(
            &f("bogie_pitch_inertia_kg_m2"),
            self.bogie_pitch_inertia_kg_m2,
            MIN_INERTIA_KG_M2,
            MAX_INERTIA_KG_M2,
        )?;
        between(
            &f("wheelset_mass_kg"),
            self.wheelset_mass_kg,
            MIN_MASS_KG,
            MAX_MASS_KG,
        )?;
        between(
            &f("secondary_stiffness_n_per_m"),
            self.secondary_stiffness_n_per_m,
            MIN_SPRING_N_PER_M,
            MAX_STIFFNESS_N_PER_M,
        )?;
        non_negative(
            &f("secondary_damping_n_s_per_m"),
            self.secondary_damping_n_s_per_m,
            MAX_DAMPING_N_S_PER_M,
        )?;
        between(
            &f("primary_stiffness_n_per_m"),
            self.primary_stiffness_n_per_m,
            MIN_SPRING_N_PER_M,
            MAX_STIFFNESS_N_PER_M,
        )?;
        non_negative(
            &f("primary_damping_n_s_per_m"),
            self.primary_damping_n_s_per_m,
            MAX_DAMPING_N_S_PER_M,
        )?;
        between(
            &f("bogie_centre_distance_m"),
            self.bogie_centre_distance_m,
            0.1,
            MAX_LENGTH_M,
        )?;
        positive(&f("wheelset_base_m"), self.wheelset_base_m, MAX_LENGTH_M)?;
        note(&f("wheelset_base_m"), || {
            format!("1e-3 x {0} <= x < {0}", f("bogie_centre_distance_m"))
        });
        if self.wheelset_base_m >= self.bogie_centre_distance_m {
            return Err(Error::invalid(
                f("wheelset_base_m"),
                self.wheelset_base_m,
                format!("must be less than {}", f("bogie_centre_distance_m")),
            ));
        }
        // Pitch stiffnesses k L² must stay far from overflow and from the
        // round-off of the bounce terms (the statically determinate solve).
        if self.wheelset_base_m < 1e-3 * self.bogie_centre_distance_m {
            return Err(Error::invalid(
                f("wheelset_base_m"),
                self.wheelset_base_m,
                format!(
                    "must be at least 1e-3 x {} (a bogie needs a wheelbase)",
                    f("bogie_centre_distance_m")
                ),
            ));
        }
        between(&f("wheel_radius_m"), self.wheel_radius_m, 0.05, 10.0)?;
        between(&f("rail_share"), self.rail_share, 0.01, 1.0)?;
        if let Some(p) = self.static_wheel_load_n {
            positive(&f("static_wheel_load_n"), p, 1e7)?;
            note(&f("static_wheel_load_n"), || {
                "above what half a bogie and a wheelset carry alone".into()
            });
        }
        Ok(())
    }

    /// The one-rail parameters of Eqs. (15)–(24) under gravity `g`: masses
    /// and inertias times the rail share, half distances (the body mass
    /// from [`WagonSpec::body_mass_for`]).
    pub fn params(&self, g: f64) -> Result<WagonParams> {
        let s = self.rail_share;
        let body = self.body_mass_for(g)?;
        Ok(WagonParams {
            body_mass: s * body,
            body_pitch_inertia: s * self.body_pitch_inertia_kg_m2 * body / self.body_mass_kg,
            bogie_mass: s * self.bogie_mass_kg,
            bogie_pitch_inertia: s * self.bogie_pitch_inertia_kg_m2,
            wheel_mass: s * self.wheelset_mass_kg,
            secondary_stiffness: self.secondary_stiffness_n_per_m,
            secondary_damping: self.secondary_damping_n_s_per_m,
            primary_stiffness: self.primary_stiffness_n_per_m,
            primary_damping: self.primary_damping_n_s_per_m,
            half_bogie_distance: self.bogie_centre_distance_m / 2.0,
            half_wheelbase: self.wheelset_base_m / 2.0,
        })
    }

    /// Wheel offsets from the body centre (m),
    /// rear first: `[−L_c−L_w, −L_c+L_w, L_c−L_w, L_c+L_w]`.
    pub fn wheel_offsets(&self) -> Vec<f64> {
        let (lc, lw) = (
            self.bogie_centre_distance_m / 2.0,
            self.wheelset_base_m / 2.0,
        );
        vec![-lc - lw, -lc + lw, lc - lw, lc + lw]
    }
}

/// One wheel carrying a static load (the paper's Example 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SingleWheelSpec {
    /// Unsprung mass of the wheel (kg).
    pub wheel_mass_kg: f64,
    /// Total static contact force (load plus the wheel's weight) (N).
    pub static_wheel_load_n: f64,
    /// Rolling radius (m). Default [`d::WHEEL_RADIUS_M`].
    #[serde(default = "d::wheel_radius_m")]
    pub wheel_radius_m: f64,
}

impl SingleWheelSpec {
    /// Check every value (fields named `prefix.<name>`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| field(prefix, n);
        between(
            &f("wheel_mass_kg"),
            self.wheel_mass_kg,
            MIN_MASS_KG,
            MAX_MASS_KG,
        )?;
        between(
            &f("static_wheel_load_n"),
            self.static_wheel_load_n,
            1.0,
            MAX_MASS_KG * 100.0,
        )?;
        between(&f("wheel_radius_m"), self.wheel_radius_m, 0.05, 10.0)
    }
}

/// Wagon parameters as carried by the one-rail model (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WagonParams {
    /// Body mass carried by this rail (kg).
    pub body_mass: f64,
    /// Body pitch inertia carried by this rail (kg·m²).
    pub body_pitch_inertia: f64,
    /// Mass of one bogie side frame carried by this rail (kg).
    pub bogie_mass: f64,
    /// Pitch inertia of one bogie carried by this rail (kg·m²).
    pub bogie_pitch_inertia: f64,
    /// Unsprung mass of one wheel (kg).
    pub wheel_mass: f64,
    /// Secondary suspension per bogie side: K_sc (N/m), C_sc (N·s/m).
    pub secondary_stiffness: f64,
    /// Secondary damping C_sc (N·s/m).
    pub secondary_damping: f64,
    /// Primary suspension per wheel: K_pr (N/m), C_pr (N·s/m).
    pub primary_stiffness: f64,
    /// Primary damping C_pr (N·s/m).
    pub primary_damping: f64,
    /// Half the distance between bogie centres, L_c (m).
    pub half_bogie_distance: f64,
    /// Half the wheelbase, L_w (m).
    pub half_wheelbase: f64,
}

/// A spring-damper of the vehicle, between DOF combinations.
#[derive(Debug, Clone)]
pub struct Suspension {
    /// Name of the suspension element (`primary 1`).
    pub name: &'static str,
    /// Connection vector: extension = gᵀx (m).
    pub g: DVector<f64>,
    /// Stiffness (N/m).
    pub stiffness: f64,
    /// Damping (N·s/m).
    pub damping: f64,
}

impl Suspension {
    /// Force (N, compression positive) for vehicle state `x`, `v`.
    pub fn force(&self, x: &[f64], v: &[f64]) -> f64 {
        let ext: f64 = self.g.iter().zip(x).map(|(a, b)| a * b).sum();
        let rate: f64 = self.g.iter().zip(v).map(|(a, b)| a * b).sum();
        -(self.stiffness * ext + self.damping * rate)
    }
}

/// The vehicle subsystem, linear (the contact is added by the coupled system).
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Names of the DOFs, in order.
    pub dof_names: Vec<&'static str>,
    /// Diagonal mass matrix (kg or kg·m²).
    pub mass: Vec<f64>,
    /// Stiffness matrix (N/m, N·m).
    pub stiffness: DMatrix<f64>,
    /// Damping matrix (N·s/m, N·m·s).
    pub damping: DMatrix<f64>,
    /// Constant applied loads (N, N·m): gravity and, for the single wheel, the
    /// static load.
    pub load: DVector<f64>,
    /// Vehicle DOF of each wheel.
    pub wheel_dofs: Vec<usize>,
    /// Longitudinal offset of each wheel from the vehicle reference point (m).
    pub wheel_offsets: Vec<f64>,
    /// Suspension elements (for force outputs); empty for the single wheel.
    pub suspensions: Vec<Suspension>,
    /// Each wheel's name in outputs: `w1`… on one vehicle, `v2a4` in a
    /// train (see `results::channel::Wheel`).
    pub wheel_labels: Vec<&'static str>,
}

impl Vehicle {
    /// The 10-DOF wagon, Eqs. (15)–(24), under gravity `g` (m/s²).
    pub fn wagon(p: &WagonParams, g: f64) -> Self {
        let n = 10;
        let unit = |i: usize| DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 });
        let (lc, lw) = (p.half_bogie_distance, p.half_wheelbase);
        let mut suspensions = Vec::new();
        // Secondary: bogie i minus the body point above it (rear at +L_c φ_c).
        for (bogie, sign, name) in [(2usize, 1.0, "secondary_1"), (4, -1.0, "secondary_2")] {
            let g = unit(bogie) - unit(0) - unit(1) * (sign * lc);
            suspensions.push(Suspension {
                name,
                g,
                stiffness: p.secondary_stiffness,
                damping: p.secondary_damping,
            });
        }
        // Primary: wheel minus the bogie point above it.
        let names = ["primary_1", "primary_2", "primary_3", "primary_4"];
        for (j, name) in names.iter().enumerate() {
            let (bogie, sign) = match j {
                0 => (2usize, 1.0),
                1 => (2, -1.0),
                2 => (4, 1.0),
                _ => (4, -1.0),
            };
            let g = unit(6 + j) - unit(bogie) - unit(bogie + 1) * (sign * lw);
            suspensions.push(Suspension {
                name,
                g,
                stiffness: p.primary_stiffness,
                damping: p.primary_damping,
            });
        }
        let mut k = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        for s in &suspensions {
            let ggt = &s.g * s.g.transpose();
            k += &ggt * s.stiffness;
            c += &ggt * s.damping;
        }
        let mass = vec![
            p.body_mass,
            p.body_pitch_inertia,
            p.bogie_mass,
            p.bogie_pitch_inertia,
            p.bogie_mass,
            p.bogie_pitch_inertia,
            p.wheel_mass,
            p.wheel_mass,
            p.wheel_mass,
            p.wheel_mass,
        ];
        let load = DVector::from_fn(n, |i, _| {
            if i % 2 == 0 || i >= 6 {
                mass[i] * g
            } else {
                0.0
            }
        });
        Vehicle {
            dof_names: vec![
                "body_bounce",
                "body_pitch",
                "bogie1_bounce",
                "bogie1_pitch",
                "bogie2_bounce",
                "bogie2_pitch",
                "wheel1",
                "wheel2",
                "wheel3",
                "wheel4",
            ],
            mass,
            stiffness: k,
            damping: c,
            load,
            wheel_dofs: vec![6, 7, 8, 9],
            wheel_offsets: vec![-lc - lw, -lc + lw, lc - lw, lc + lw],
            suspensions,
            wheel_labels: (0..4).map(plain_wheel_label).collect(),
        }
    }

    /// One wheel of mass `wheel_mass` carrying `static_load` (N) in total: a
    /// constant force `static_load − wheel_mass g` plus its own weight.
    pub fn single_wheel(wheel_mass: f64, static_load: f64) -> Self {
        Vehicle {
            dof_names: vec!["wheel1"],
            mass: vec![wheel_mass],
            stiffness: DMatrix::zeros(1, 1),
            damping: DMatrix::zeros(1, 1),
            load: DVector::from_element(1, static_load),
            wheel_dofs: vec![0],
            wheel_offsets: vec![0.0],
            suspensions: Vec::new(),
            wheel_labels: vec![plain_wheel_label(0)],
        }
    }

    /// The name of wheel `j` (0-based) in outputs.
    pub fn wheel_label(&self, j: usize) -> &'static str {
        self.wheel_labels
            .get(j)
            .copied()
            .unwrap_or_else(|| plain_wheel_label(j))
    }

    /// Wheel `j` (0-based) in messages: its number from 1 for one vehicle
    /// ("wheel 4"), its name in a train ("wheel v1a4"), as the outputs
    /// name it.
    pub fn wheel_name(&self, j: usize) -> String {
        if self.is_train() {
            self.wheel_label(j).to_string()
        } else {
            (j + 1).to_string()
        }
    }

    /// Whether the wheels carry a train's names (`v2a4`).
    pub fn is_train(&self) -> bool {
        self.wheel_labels
            .first()
            .is_some_and(|l| l.starts_with('v'))
    }

    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.mass.len()
    }

    /// Number of wheels.
    pub fn n_wheels(&self) -> usize {
        self.wheel_dofs.len()
    }

    /// DOFs that are not wheels (body and bogies).
    pub fn sprung_dofs(&self) -> Vec<usize> {
        (0..self.n_dofs())
            .filter(|d| !self.wheel_dofs.contains(d))
            .collect()
    }

    /// Static contact force of each wheel (N). The wagon is statically
    /// determinate (body on two bogies, each bogie on two wheels), so the
    /// wheel loads follow from equilibrium alone: with the wheels held at zero,
    /// the reactions are `P = F_w − K_ws x_s` with `K_ss x_s = F_s`.
    pub fn static_wheel_loads(&self) -> Vec<f64> {
        let xs = self.sprung_static(&vec![0.0; self.n_wheels()], true);
        let x = self.assemble(&xs, &vec![0.0; self.n_wheels()]);
        let kx = &self.stiffness * &x;
        self.wheel_dofs
            .iter()
            .map(|&d| self.load[d] - kx[d])
            .collect()
    }

    /// Check that the sprung stiffness (wheels held) is positive definite,
    /// which [`Vehicle::sprung_static`] relies on.
    pub fn check(&self) -> Result<()> {
        let sprung = self.sprung_dofs();
        if sprung.is_empty() {
            return Ok(());
        }
        let n = sprung.len();
        let kss = DMatrix::from_fn(n, n, |i, j| self.stiffness[(sprung[i], sprung[j])]);
        if kss.cholesky().is_none() {
            return Err(Error::Factorisation {
                matrix: "sprung stiffness of the wagon (wheels held)".into(),
                pivot:
                    "one of the body/bogie DOFs (they hang on wagon.secondary_stiffness_n_per_m \
                        and wagon.primary_stiffness_n_per_m: one of them is too soft for the other)"
                        .into(),
            });
        }
        Ok(())
    }

    /// Displacements (or, with `with_load = false`, velocities) of the sprung
    /// DOFs for given wheel displacements: `K_ss x_s = F_s − K_sw x_w`.
    pub fn sprung_static(&self, wheels: &[f64], with_load: bool) -> Vec<f64> {
        let sprung = self.sprung_dofs();
        if sprung.is_empty() {
            return Vec::new();
        }
        let n = sprung.len();
        let kss = DMatrix::from_fn(n, n, |i, j| self.stiffness[(sprung[i], sprung[j])]);
        let rhs = DVector::from_fn(n, |i, _| {
            let d = sprung[i];
            let mut r = if with_load { self.load[d] } else { 0.0 };
            for (w, &wd) in self.wheel_dofs.iter().enumerate() {
                r -= self.stiffness[(d, wd)] * wheels[w];
            }
            r
        });
        // Positive definite for every vehicle that passed `check` (springs
        // positive, wheelbase shorter than the bogie distance): Cholesky
        // cannot fail; the zero fallback is unreachable in practice.
        match kss.lu().solve(&rhs) {
            Some(sol) => sol.iter().copied().collect(),
            None => vec![0.0; n],
        }
    }

    /// Full vehicle vector from sprung and wheel parts.
    pub fn assemble(&self, sprung: &[f64], wheels: &[f64]) -> DVector<f64> {
        let mut x = DVector::zeros(self.n_dofs());
        for (i, d) in self.sprung_dofs().into_iter().enumerate() {
            x[d] = sprung[i];
        }
        for (w, &d) in self.wheel_dofs.iter().enumerate() {
            x[d] = wheels[w];
        }
        x
    }

    /// Force in each suspension element (N, compression positive: the element
    /// pushes the upper body up), for state `x`, `v`. The connection vector
    /// measures `lower − upper` displacement, which is negative in compression.
    pub fn suspension_forces(&self, x: &[f64], v: &[f64]) -> Vec<f64> {
        self.suspensions.iter().map(|s| s.force(x, v)).collect()
    }
}

/// `w<j+1>`: the name of wheel `j` (0-based) of one vehicle.
pub fn plain_wheel_label(j: usize) -> &'static str {
    intern(format!("w{}", j + 1))
}

/// A name made once and kept for the process (a train's `v2.primary_3`):
/// names are `&'static str` throughout the outputs, and a train has a few
/// per vehicle, so the interned set stays small however many runs.
pub(crate) fn intern(name: String) -> &'static str {
    use std::collections::HashSet;
    use std::sync::{Mutex, OnceLock};
    static NAMES: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut set = NAMES
        .get_or_init(|| Mutex::new(HashSet::new()))
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(s) = set.get(name.as_str()) {
        return s;
    }
    let s: &'static str = Box::leak(name.into_boxed_str());
    set.insert(s);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> WagonParams {
        WagonParams {
            body_mass: 29200.0,
            body_pitch_inertia: 308641.0,
            bogie_mass: 1800.0,
            bogie_pitch_inertia: 900.5,
            wheel_mass: 500.0,
            secondary_stiffness: 2.555e6,
            secondary_damping: 30e3,
            primary_stiffness: 6.5e6,
            primary_damping: 10e3,
            half_bogie_distance: 5.18,
            half_wheelbase: 0.8375,
        }
    }

    /// Every stiffness term of Eqs. (15)–(24), written out as printed (with the
    /// `L_c φ` typo of Eqs. 17/19 read as `L_c φ_c`).
    #[test]
    fn stiffness_matches_printed_equations() {
        let p = params();
        let v = Vehicle::wagon(&p, 9.81);
        let (ksc, kpr, lc, lw) = (
            p.secondary_stiffness,
            p.primary_stiffness,
            p.half_bogie_distance,
            p.half_wheelbase,
        );
        let mut e = DMatrix::<f64>::zeros(10, 10);
        // (15)
        e[(0, 0)] = 2.0 * ksc;
        e[(0, 2)] = -ksc;
        e[(0, 4)] = -ksc;
        // (16)
        e[(1, 1)] = 2.0 * ksc * lc * lc;
        e[(1, 2)] = -ksc * lc;
        e[(1, 4)] = ksc * lc;
        // (17)
        e[(2, 2)] = ksc + 2.0 * kpr;
        e[(2, 0)] = -ksc;
        e[(2, 1)] = -ksc * lc;
        e[(2, 6)] = -kpr;
        e[(2, 7)] = -kpr;
        // (18)
        e[(3, 3)] = 2.0 * kpr * lw * lw;
        e[(3, 6)] = -kpr * lw;
        e[(3, 7)] = kpr * lw;
        // (19)
        e[(4, 4)] = ksc + 2.0 * kpr;
        e[(4, 0)] = -ksc;
        e[(4, 1)] = ksc * lc;
        e[(4, 8)] = -kpr;
        e[(4, 9)] = -kpr;
        // (20)
        e[(5, 5)] = 2.0 * kpr * lw * lw;
        e[(5, 8)] = -kpr * lw;
        e[(5, 9)] = kpr * lw;
        // (21)-(24)
        for (j, (b, s)) in [(2usize, 1.0), (2, -1.0), (4, 1.0), (4, -1.0)]
            .iter()
            .enumerate()
        {
            e[(6 + j, 6 + j)] = kpr;
            e[(6 + j, *b)] = -kpr;
            e[(6 + j, b + 1)] = -kpr * lw * s;
        }
        for i in 0..10 {
            for j in 0..10 {
                assert!(
                    (v.stiffness[(i, j)] - e[(i, j)]).abs() < 1e-6,
                    "K[{i},{j}] = {} vs printed {}",
                    v.stiffness[(i, j)],
                    e[(i, j)]
                );
            }
        }
        // Damping has the same pattern with C in place of K.
        let ratio = p.secondary_damping / p.secondary_stiffness;
        assert!((v.damping[(0, 0)] - 2.0 * ksc * ratio).abs() < 1e-9);
    }

    #[test]
    fn static_wheel_loads_by_hand() {
        let p = params();
        let g = 9.81;
        let v = Vehicle::wagon(&p, g);
        let loads = v.static_wheel_loads();
        let hand = (p.body_mass / 4.0 + p.bogie_mass / 2.0 + p.wheel_mass) * g;
        for l in loads {
            assert!((l / hand - 1.0).abs() < 1e-12, "{l} vs {hand}");
        }
        let single = Vehicle::single_wheel(500.0, 82e3);
        assert!((single.static_wheel_loads()[0] - 82e3).abs() < 1e-9);
    }
}
