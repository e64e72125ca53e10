//! Inputs that are valid but probably not what was meant: the run goes on,
//! and the warning is printed and kept in `summary.json`.

use super::Scenario;
use crate::model::excitation::ExcitationSpec;

/// Total dip angles above this (rad) are far beyond measured joints
/// (Jenkins et al. 1974 and Table 2 use 0.005–0.02 rad; the impulse model
/// assumes small angles).
pub const MAX_PLAUSIBLE_DIP_RAD: f64 = 0.1;

pub use crate::solver::newmark::{time_step_warning, MIN_STEPS_PER_PERIOD};

impl Scenario {
    /// Inputs that run but are probably not what was meant, one sentence
    /// each naming the field and the value.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.run.speed_kmh == 0.0 {
            w.push(
                "run.speed_kmh = 0: the wagon stands still; the run is its settling on the track"
                    .to_string(),
            );
        }
        let pad = &self.model.support.pad;
        if pad.stiffness_n_per_m == 0.0 {
            w.push(format!(
                "pad.stiffness_n_per_m = 0: the rail rests on the fastener alone ({:.3e} N/m)",
                self.model.support.fastener.stiffness_n_per_m
            ));
        }
        let ctx = self.excitation_context();
        let offsets = self.wheel_offsets();
        let lead = offsets.last().copied().unwrap_or(0.0);
        let travel = self.speed_m_per_s() * self.duration_s();
        let x0 = self.start_position_m();
        for (k, e) in self.model.excitations.iter().enumerate() {
            if let ExcitationSpec::DippedJoint {
                total_angle_rad, ..
            } = e
            {
                if *total_angle_rad > MAX_PLAUSIBLE_DIP_RAD {
                    w.push(format!(
                        "excitation.{k}.total_angle_rad = {total_angle_rad} rad is above {MAX_PLAUSIBLE_DIP_RAD} rad ({:.1}°): measured joints dip 0.005–0.02 rad",
                        total_angle_rad.to_degrees()
                    ));
                }
            }
            w.extend(
                e.profile_warnings(&ctx)
                    .into_iter()
                    .map(|m| format!("excitation.{k}: {m}")),
            );
            // Rail defects only: a wheel flat travels with its wheel.
            if !e.is_discrete() || e.kind() == "wheel_flat" {
                continue;
            }
            let (a, b) = e.extent(&ctx);
            let names = self.wheel_names();
            // Per case: the wheels and the position that tells (the end of
            // the run of the last to miss it, or the start of the first).
            let mut per_wheel: Vec<(usize, usize, f64)> = Vec::new();
            let mut cases: [(Vec<&str>, f64); 3] = [
                (Vec::new(), f64::NEG_INFINITY),
                (Vec::new(), f64::INFINITY),
                (Vec::new(), f64::NEG_INFINITY),
            ];
            for (j, o) in offsets.iter().enumerate() {
                let from = x0 + o - lead;
                let to = from + travel;
                let name = names.get(j).map_or("?", |n| n.as_str());
                if to < a {
                    cases[0].0.push(name);
                    cases[0].1 = cases[0].1.max(to);
                    per_wheel.push((0, j, to));
                } else if from > b {
                    cases[1].0.push(name);
                    cases[1].1 = cases[1].1.min(from);
                    per_wheel.push((1, j, from));
                } else if to < b {
                    cases[2].0.push(name);
                    cases[2].1 = cases[2].1.max(to);
                    per_wheel.push((2, j, to));
                }
            }
            let n = offsets.len();
            // One line per wheel of one vehicle; a train's wheels in one
            // line per case (twenty lines would bury the rest).
            let lines: Vec<(usize, Vec<&str>, f64)> = if self.model.train.len() > 1 {
                cases
                    .iter()
                    .enumerate()
                    .map(|(c, (who, at))| (c, who.clone(), *at))
                    .collect()
            } else {
                per_wheel
                    .iter()
                    .map(|&(c, j, at)| (c, vec![names[j].as_str()], at))
                    .collect()
            };
            for (case, who, at) in &lines {
                let (case, at) = (*case, *at);
                let what = match who.as_slice() {
                    [] => continue,
                    [one] => format!("{one} never passes"),
                    many if many.len() == n => format!("no wheel ({n}) passes"),
                    many => format!("{} ({} of {n}) never pass", many.join(", "), many.len()),
                };
                let what = format!("{what} excitation.{k} ({}, {a:.3}–{b:.3} m)", e.kind());
                let it = if who.len() == 1 {
                    "it"
                } else {
                    "the last of them"
                };
                w.push(match case {
                    0 => format!(
                        "{what}: the run ends with {it} at {at:.3} m; lengthen run.duration_s or run.distance_m"
                    ),
                    1 => format!(
                        "{what}: {} past it at {at:.3} m; see run.start_position_m",
                        if who.len() == 1 { "it starts" } else { "the first of them starts" }
                    ),
                    _ => format!("{what} whole: the run ends with {it} at {at:.3} m"),
                });
            }
        }
        w
    }

    /// The wheels' names in warnings, rear wheel first: `wheel 3` on one
    /// vehicle, `v2a4` in a train (vehicle 2 from the front, axle 4).
    pub fn wheel_names(&self) -> Vec<String> {
        let n = self.wheel_offsets().len();
        let vehicles = self.model.train.len();
        if vehicles > 1 && n == 4 * vehicles {
            (0..n)
                .map(|j| format!("v{}a{}", vehicles - j / 4, j % 4 + 1))
                .collect()
        } else {
            (1..=n).map(|j| format!("wheel {j}")).collect()
        }
    }
}
