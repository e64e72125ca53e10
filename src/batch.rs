//! Parameter sweeps: a grid of one or two scenario values, every point run
//! (or analysed) in parallel, one row of results per point, in grid order
//! whatever the thread count.
//!
//! A point is the scenario with the point's values as `--set` overrides
//! after the sweep's own; its results are those of a single `run` (or
//! `modes`) of that scenario. One rule on top: when `run.speed_kmh` is
//! varied on a scenario with discrete defects, a `run.duration_s` or
//! `run.distance_m` of the file is dropped, so that the default rule
//! (until the rear wheel is 0.05 s past the last defect, from 0.05 s of
//! travel before the first) lets every wheel pass every defect at every
//! speed — a fixed duration set for one speed leaves wheels short of the
//! defect at lower speeds.

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::modes::ModalAnalysis;
use crate::error::{Error, Result};
use crate::results::channel::Channel;
use crate::scenario::Scenario;

/// Most points of one sweep.
pub const MAX_POINTS: usize = 100_000;

/// One varied value: a dotted scenario key and its values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vary {
    pub key: String,
    pub values: Vec<f64>,
}

impl Vary {
    /// `key=a:b:step` (a, a+step, …, up to b within 1e-9 of a step) or
    /// `key=v1,v2,…`.
    pub fn parse(arg: &str) -> Result<Self> {
        let bad = |rule: &str| Error::invalid("--vary", arg, rule.to_string());
        let (key, spec) = arg
            .split_once('=')
            .ok_or_else(|| bad("must be KEY=FROM:TO:STEP or KEY=V1,V2,..."))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("needs a dotted scenario key before '='"));
        }
        let num = |s: &str| -> Result<f64> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("'{}' is not a finite number", s.trim())))
        };
        let values = if spec.contains(':') {
            let parts: Vec<&str> = spec.split(':').collect();
            if parts.len() != 3 {
                return Err(bad("a range is FROM:TO:STEP"));
            }
            let (a, b, step) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
            if step <= 0.0 || b < a {
                return Err(bad("a range needs FROM <= TO and STEP > 0"));
            }
            let n = ((b - a) / step + 1e-9).floor();
            if n >= MAX_POINTS as f64 {
                return Err(bad(&format!("more than {MAX_POINTS} values")));
            }
            (0..=n as usize).map(|k| a + k as f64 * step).collect()
        } else {
            spec.split(',').map(num).collect::<Result<Vec<_>>>()?
        };
        if values.is_empty() {
            return Err(bad("needs at least one value"));
        }
        Ok(Vary {
            key: key.to_string(),
            values,
        })
    }
}

/// What each point computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Analysis {
    /// A time-domain run: impact forces, extremes, suspension forces.
    Run,
    /// The named natural frequencies and damping ratios.
    Modes,
}

/// The results of one time-domain point (N, s).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRow {
    /// Largest P1 and P2 over the wheels and impacts (None without impact).
    pub p1_max_n: Option<f64>,
    pub p2_max_n: Option<f64>,
    pub jenkins_p2_n: Option<f64>,
    pub max_contact_force_n: f64,
    pub min_contact_force_n: f64,
    /// Longest total contact loss of a wheel (s).
    pub contact_loss_max_s: f64,
    /// Largest compression of a secondary and of a primary suspension (N).
    pub secondary_force_max_n: Option<f64>,
    pub primary_force_max_n: Option<f64>,
}

/// A named mode of one point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeRow {
    pub label: String,
    pub frequency_hz: f64,
    pub damping_ratio: f64,
}

/// One grid point and its results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Point {
    /// The varied values, in the order of the `Vary`s.
    pub values: Vec<f64>,
    pub run: Option<RunRow>,
    pub modes: Vec<ModeRow>,
}

/// A sweep: the scenario, the grid, the analysis.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub vary: Vec<Vary>,
    pub analysis: Analysis,
    /// `--set` overrides applied before each point's values.
    pub set: Vec<String>,
}

impl Sweep {
    /// The grid points in order (the last key varies fastest).
    pub fn points(&self) -> Result<Vec<Vec<f64>>> {
        if self.vary.is_empty() || self.vary.len() > 2 {
            return Err(Error::invalid(
                "--vary",
                self.vary.len(),
                "give one or two varied keys",
            ));
        }
        let mut pts: Vec<Vec<f64>> = vec![Vec::new()];
        for v in &self.vary {
            pts = pts
                .into_iter()
                .flat_map(|p| {
                    v.values.iter().map(move |x| {
                        let mut q = p.clone();
                        q.push(*x);
                        q
                    })
                })
                .collect();
        }
        if pts.len() > MAX_POINTS {
            return Err(Error::invalid(
                "--vary",
                pts.len(),
                format!("a sweep has at most {MAX_POINTS} points"),
            ));
        }
        Ok(pts)
    }

    /// The scenario of one point: the sweep's overrides, then the point's
    /// values (printed in full precision), then the speed rule above.
    pub fn scenario(&self, path: &Path, values: &[f64]) -> Result<Scenario> {
        let mut set = self.set.clone();
        set.extend(
            self.vary
                .iter()
                .zip(values)
                .map(|(v, x)| format!("{}={x:?}", v.key)),
        );
        let mut sc = Scenario::load(path, &set)?;
        let speed_varied = self.vary.iter().any(|v| v.key == "run.speed_kmh");
        let discrete = sc.model.excitations.iter().any(|e| e.is_discrete());
        if speed_varied && discrete && (sc.run.duration_s.is_some() || sc.run.distance_m.is_some())
        {
            sc.run.duration_s = None;
            sc.run.distance_m = None;
            sc.validate()?;
        }
        Ok(sc)
    }

    /// Every point of the grid, in parallel; `done` is called after each.
    /// Points are independent and come back in grid order, so the results
    /// do not depend on the thread count.
    pub fn run(&self, path: &Path, done: &(dyn Fn() + Sync)) -> Result<Vec<Point>> {
        let pts = self.points()?;
        // Every point is checked before any is run.
        for p in &pts {
            self.scenario(path, p)?;
        }
        pts.par_iter()
            .map(|values| {
                let r = self.point(path, values);
                done();
                r
            })
            .collect()
    }

    fn point(&self, path: &Path, values: &[f64]) -> Result<Point> {
        let sc = self.scenario(path, values)?;
        let sim = sc.build()?;
        let at = |e: Error| {
            Error::invalid(
                "sweep point",
                self.vary
                    .iter()
                    .zip(values)
                    .map(|(v, x)| format!("{}={x}", v.key))
                    .collect::<Vec<_>>()
                    .join(", "),
                e.to_string(),
            )
        };
        match self.analysis {
            Analysis::Run => {
                let out = sim.run(&mut []).map_err(at)?;
                Ok(Point {
                    values: values.to_vec(),
                    run: Some(run_row(&out)),
                    modes: Vec::new(),
                })
            }
            Analysis::Modes => {
                let modal = ModalAnalysis::compute(&sim.system, 2000.0, false).map_err(at)?;
                Ok(Point {
                    values: values.to_vec(),
                    run: None,
                    modes: modal
                        .named()
                        .into_iter()
                        .map(|m| ModeRow {
                            label: m.label,
                            frequency_hz: m.frequency_hz,
                            damping_ratio: m.damping_ratio,
                        })
                        .collect(),
                })
            }
        }
    }
}

/// A run reduced to one sweep row.
pub fn run_row(out: &crate::simulation::RunOutput) -> RunRow {
    let s = &out.summary;
    let all = || s.impacts.iter().flat_map(|w| w.impacts.iter());
    let max = |v: &mut dyn Iterator<Item = f64>| {
        v.fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
    };
    let suspension = |prefix: &str| {
        let h = &out.history;
        let mut it = h
            .channels
            .iter()
            .filter(|c| matches!(c, Channel::SuspensionForce { name } if name.starts_with(prefix)))
            .filter_map(|c| h.channel(c))
            .flat_map(|col| col.to_vec());
        max(&mut it)
    };
    RunRow {
        p1_max_n: max(&mut all().map(|i| i.p1_n)),
        p2_max_n: max(&mut all().map(|i| i.p2_n)),
        jenkins_p2_n: s.jenkins.as_ref().map(|j| j.p2_n),
        max_contact_force_n: s
            .max_contact_force_n
            .iter()
            .cloned()
            .fold(f64::MIN, f64::max),
        min_contact_force_n: s
            .min_contact_force_n
            .iter()
            .cloned()
            .fold(f64::MAX, f64::min),
        contact_loss_max_s: s
            .contact_loss_duration_s
            .iter()
            .cloned()
            .fold(0.0, f64::max),
        secondary_force_max_n: suspension("secondary"),
        primary_force_max_n: suspension("primary"),
    }
}
