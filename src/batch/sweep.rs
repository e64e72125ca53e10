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

use super::MAX_POINTS;

/// One varied value: a dotted scenario key and its values.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Vary {
    /// Dotted scenario key, e.g. `track.sleeper_spacing_m`.
    pub key: String,
    /// Its values, in order.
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Analysis {
    /// A time-domain run: impact forces, extremes, suspension forces.
    Run,
    /// The named natural frequencies and damping ratios.
    Modes,
    /// The labelled receptance peaks (track and coupled, as `receptance`
    /// on its default grid, 1–5000 Hz, 2000 points).
    Receptance,
}

impl Analysis {
    /// Every analysis by its name (`--analysis`).
    pub const NAMES: [(&'static str, Analysis); 3] = [
        ("run", Analysis::Run),
        ("modes", Analysis::Modes),
        ("receptance", Analysis::Receptance),
    ];
}

impl std::str::FromStr for Analysis {
    type Err = Error;
    fn from_str(s: &str) -> Result<Analysis> {
        Analysis::NAMES
            .iter()
            .find(|(n, _)| *n == s)
            .map(|(_, a)| *a)
            .ok_or_else(|| Error::invalid("--analysis", s, "must be run, modes or receptance"))
    }
}

/// The grid of a receptance sweep point (lowest frequency in Hz, points):
/// the defaults of `trackdyn receptance`, whose top is the point's own
/// [`default_max_frequency_hz`](crate::analysis::receptance::default_max_frequency_hz).
pub const RECEPTANCE_GRID: (f64, usize) = (1.0, 2000);

/// A receptance peak of one point: all refined peaks of a response
/// (`Point::all_peaks`, labelled as by `receptance`) or a tracked family's
/// peak (`Point::peaks`, labelled by the family's name).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct PeakRow {
    /// Which receptance (`rail above sleeper`, `coupled`).
    pub response: String,
    /// Name of the peak.
    pub label: String,
    /// Frequency of the peak (Hz).
    pub frequency_hz: f64,
    /// Magnitude of the peak (m/N).
    pub magnitude_m_per_n: f64,
    /// The width of the refined bracket (Hz).
    #[serde(default)]
    pub resolution_hz: f64,
}

/// The results of one time-domain point (N, s).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct RunRow {
    /// Largest P1 and P2 over the wheels and impacts (None without impact).
    pub p1_max_n: Option<f64>,
    /// Largest P2 over the wheels (N), where a defect was passed.
    pub p2_max_n: Option<f64>,
    /// Jenkins P2 of the dipped joint (N), where one is modelled.
    pub jenkins_p2_n: Option<f64>,
    /// Largest contact force over the wheels (N).
    pub max_contact_force_n: f64,
    /// Smallest contact force over the wheels (N).
    pub min_contact_force_n: f64,
    /// Longest total contact loss of a wheel (s).
    pub contact_loss_max_s: f64,
    /// Largest compression of a secondary and of a primary suspension (N).
    pub secondary_force_max_n: Option<f64>,
    /// Largest primary suspension force (N), for a wagon.
    pub primary_force_max_n: Option<f64>,
    /// Largest force below the monitored sleeper (N): the sleeper element
    /// on the ballast (Eq. 12), or its gap element.
    #[serde(default)]
    pub support_force_max_n: Option<f64>,
    /// Largest sleeper–ballast impact force over the gaps under sleepers
    /// (N); None without gaps.
    #[serde(default)]
    pub gap_force_max_n: Option<f64>,
}

/// A tracked mode family at one point ([`super::tracked`]).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ModeRow {
    /// The family's name ([`FAMILIES`](crate::analysis::modes::tracking::FAMILIES)).
    pub family: String,
    /// 1-based mode number at the point.
    pub mode: usize,
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Damping ratio (1).
    pub damping_ratio: f64,
    /// MAC with the family's mode at the neighbouring point it was tracked
    /// from (None at the first point of its track).
    pub mac: Option<f64>,
    /// Whether the family's label criterion holds for the mode here.
    pub criterion_holds: bool,
}

/// The highest frequency of the modes a modes sweep tracks (Hz).
pub const MODES_MAX_FREQUENCY_HZ: f64 = 2000.0;

/// One grid point and its results.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Point {
    /// The varied values, in the order of the `Vary`s.
    pub values: Vec<f64>,
    /// The run's readings, for a run sweep.
    pub run: Option<RunRow>,
    /// The tracked families (after [`super::tracked::track`]).
    pub modes: Vec<ModeRow>,
    /// The tracked families' receptance peaks (after [`super::tracked::track`]).
    #[serde(default)]
    pub peaks: Vec<PeakRow>,
    /// Every refined receptance peak of the point.
    #[serde(default)]
    pub all_peaks: Vec<PeakRow>,
    /// The point's modes and shapes, for tracking (kept in shards' parts,
    /// left out of `sweep.json`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode_set: Option<crate::analysis::modes::tracking::ModeSet>,
    /// A receptance point's |H| on its grid (for the heat maps; kept in
    /// parts, left out of `sweep.json`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub receptance: Option<Curves>,
}

/// Receptance magnitudes of one point: per response with peaks, |H| (m/N)
/// at `frequencies_hz`.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Curves {
    /// Frequencies of the curves (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Named receptance magnitudes (m/N).
    pub responses: Vec<(String, Vec<f64>)>,
}

impl Point {
    /// The point as `sweep.json` holds it: without the shapes and curves.
    pub fn light(&self) -> Point {
        Point {
            mode_set: None,
            receptance: None,
            ..self.clone()
        }
    }
}

/// A sweep: the scenario, the grid, the analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The varied keys: one or two.
    pub vary: Vec<Vary>,
    /// What each point computes.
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
        // The same key twice: its second values overrode the first at
        // every point, a grid of identical rows under two labels.
        if self.vary.len() == 2 && self.vary[0].key == self.vary[1].key {
            return Err(Error::invalid(
                "--vary",
                &self.vary[1].key,
                "is varied twice: give each key once (a list KEY=V1,V2,... holds all its values)",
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
        let n = self.points()?.len();
        self.run_range(path, 0..n, done)
    }

    /// The points with grid indices in `range` (a shard), in grid order.
    pub fn run_range(
        &self,
        path: &Path,
        range: std::ops::Range<usize>,
        done: &(dyn Fn() + Sync),
    ) -> Result<Vec<Point>> {
        let all = self.points()?;
        if range.end > all.len() || range.start > range.end {
            return Err(Error::invalid(
                "--shard",
                format!("{}..{}", range.start, range.end),
                format!("must lie within the {} points", all.len()),
            ));
        }
        let pts = &all[range];
        // Every point is checked before any is run.
        for p in pts {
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
                    peaks: Vec::new(),
                    all_peaks: Vec::new(),
                    mode_set: None,
                    receptance: None,
                })
            }
            Analysis::Modes => {
                let modal = ModalAnalysis::compute(&sim.system, MODES_MAX_FREQUENCY_HZ, false)
                    .map_err(at)?;
                Ok(Point {
                    values: values.to_vec(),
                    run: None,
                    modes: Vec::new(),
                    peaks: Vec::new(),
                    all_peaks: Vec::new(),
                    mode_set: Some(modal.mode_set(&sim.system)),
                    receptance: None,
                })
            }
            Analysis::Receptance => {
                let top = crate::analysis::receptance::default_max_frequency_hz(&sim.system);
                let r = crate::analysis::receptance::ReceptanceAnalysis::compute(
                    &sim.system,
                    (RECEPTANCE_GRID.0, top, RECEPTANCE_GRID.1),
                )
                .map_err(at)?;
                Ok(Point {
                    values: values.to_vec(),
                    run: None,
                    modes: Vec::new(),
                    peaks: Vec::new(),
                    all_peaks: r
                        .peaks
                        .iter()
                        .flat_map(|(resp, ps)| {
                            ps.iter().map(move |p| PeakRow {
                                response: resp.clone(),
                                label: p.label.clone(),
                                frequency_hz: p.frequency_hz,
                                magnitude_m_per_n: p.magnitude_m_per_n,
                                resolution_hz: p.resolution_hz,
                            })
                        })
                        .collect(),
                    receptance: Some(Curves {
                        frequencies_hz: r.freqs.clone(),
                        responses: r
                            .peaks
                            .iter()
                            .filter_map(|(name, _)| {
                                r.series
                                    .iter()
                                    .find(|s| &s.0 == name)
                                    .map(|s| (name.clone(), s.1.iter().map(|h| h.norm()).collect()))
                            })
                            .collect(),
                    }),
                    mode_set: Some(r.mode_set),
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
            .filter(|c| matches!(c, Channel::SuspensionForce { name } if crate::model::train::untagged(name).starts_with(prefix)))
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
        support_force_max_n: out
            .history
            .channels
            .iter()
            .find(|c| matches!(c, Channel::SleeperSupportForce { .. }))
            .and_then(|c| out.history.channel(c))
            .and_then(|col| max(&mut col.iter().copied())),
        gap_force_max_n: max(&mut s.gaps.iter().map(|g| g.peak_force_n)),
    }
}
