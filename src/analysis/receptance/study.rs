//! The receptances of a scenario: the track alone and the coupled system
//! at the leading wheel, on a grid, with labelled and refined peaks.

use super::*;

/// Receptances of a scenario: the track alone (rail at mid-span, rail above
/// a sleeper, the transfer to that sleeper, at the track centre) and the
/// coupled system at the leading wheel, with labelled peaks.
#[derive(Debug, Clone)]
pub struct ReceptanceAnalysis {
    /// The requested grid: (f_min, f_max, points).
    pub grid: (f64, f64, usize),
    /// Frequencies (Hz).
    pub freqs: Vec<f64>,
    /// `(name, H(f))` per response: `rail_midspan`, `rail_above_sleeper`,
    /// `sleeper_transfer`, `wheel<j>`, `rail_under_wheel<j>` (a train: `wheel_v1a4`, `rail_under_wheel_v1a4`, the leading wheel by its name).
    pub series: Vec<(String, Vec<C64>)>,
    /// Labelled peaks per response (the sleeper transfer has none).
    pub peaks: Vec<(String, Vec<Peak>)>,
    /// Timoshenko pinned-pinned frequency between rigid pins (Hz).
    pub pinned_pinned_estimate_hz: f64,
    /// The leading wheel (0-based).
    pub wheel: usize,
    /// Where the track's responses are: the sleeper (1-based on the
    /// modelled track), its rail seat and the mid-span before it (m).
    pub sleeper: usize,
    /// Position of the above-sleeper point (m).
    pub above_sleeper_m: f64,
    /// Position of the mid-span point (m).
    pub midspan_m: f64,
    /// The coupled system's modes up to 1.2 × f_max, for tracking across a
    /// sweep.
    pub mode_set: crate::analysis::modes::tracking::ModeSet,
    /// Wall times (s).
    pub track_time_s: f64,
    /// Wall time of the coupled solve (s).
    pub coupled_time_s: f64,
}

impl ReceptanceAnalysis {
    /// `grid` = (f_min, f_max, points) of a log-spaced grid (Hz); the
    /// track's responses at its centre.
    pub fn compute(sys: &System, grid: (f64, f64, usize)) -> Result<Self> {
        Self::compute_at(sys, grid, None)
    }

    /// As [`ReceptanceAnalysis::compute`], the track's responses at `at`
    /// (m on the modelled track; `None`: its centre): above the sleeper
    /// nearest it, and at the mid-span before that sleeper (a hanging
    /// sleeper's receptance, say).
    pub fn compute_at(sys: &System, grid: (f64, f64, usize), at: Option<f64>) -> Result<Self> {
        if let Some(x) = at {
            let len = sys.track.rail.length;
            if !(x.is_finite() && x > 0.0 && x < len) {
                return Err(Error::invalid(
                    "--at-m",
                    x,
                    format!("must lie on the modelled track, 0 < x < {len:.3} m"),
                ));
            }
        }
        crate::numeric::sequential(|| Self::compute_imp(sys, grid, at))
    }

    /// Check a grid (f_min, f_max, points): `0 < f_min < f_max ≤`
    /// [`MAX_FREQUENCY_HZ`], at least 2 points.
    pub fn check_grid(grid: (f64, f64, usize)) -> Result<()> {
        let (f0, f1, n) = grid;
        if !(f0.is_finite() && f1.is_finite() && f0 > 0.0 && f1 > f0 && n >= 2) {
            return Err(Error::invalid(
                "--f-min-hz, --f-max-hz, --points",
                format!("{f0:?}, {f1:?}, {n}"),
                "need 0 < f_min < f_max (finite) and at least 2 points",
            ));
        }
        if f1 > MAX_FREQUENCY_HZ {
            return Err(Error::invalid(
                "--f-max-hz",
                f1,
                format!(
                    "must be at most {MAX_FREQUENCY_HZ:e} Hz (the rail's bending wavelength there \
                     is a few millimetres, far outside the beam model; ω² overflows near 1e154 Hz)"
                ),
            ));
        }
        Ok(())
    }

    fn compute_imp(sys: &System, grid: (f64, f64, usize), at: Option<f64>) -> Result<Self> {
        Self::check_grid(grid)?;
        let settled = crate::analysis::settled::about_statics(sys)?;
        let sys = &*settled;
        let (f0, f1, n) = grid;
        let track = &sys.track;
        let freqs = log_grid(f0, f1, n);
        let d = track.sleeper_positions[1] - track.sleeper_positions[0];
        let ns = track.n_sleepers();
        // The sleeper nearest `at` (not the first: the mid-span before it
        // must lie on the track).
        let i_mid = at.map_or(ns / 2, |x| {
            ((x / d - 0.5).round().max(1.0) as usize).min(ns - 1)
        });
        let above = track.sleeper_positions[i_mid];
        let mid = above - d / 2.0;
        let points = vec![
            TrackPoint {
                name: "rail_midspan".into(),
                force_at: mid,
                response: Response::Rail(mid),
            },
            TrackPoint {
                name: "rail_above_sleeper".into(),
                force_at: above,
                response: Response::Rail(above),
            },
            TrackPoint {
                name: "sleeper_transfer".into(),
                force_at: above,
                response: Response::Sleeper(i_mid),
            },
        ];
        let t0 = std::time::Instant::now();
        let h = track_receptance(track, &points, &freqs);
        let track_time = t0.elapsed().as_secs_f64();
        let lin = sys.linearise(0.0);
        let lead = sys.n_wheels() - 1;
        let t1 = std::time::Instant::now();
        let (hw, hr) = coupled_receptance(sys, &lin, lead, &freqs);
        let coupled_time = t1.elapsed().as_secs_f64();
        let modes = crate::analysis::modes::undamped_modes(&lin)?;
        let info = crate::analysis::modes::describe(sys, &lin, &modes, f1 * 1.2);
        let fpp = pinned_pinned_frequency_hz(track.rail.section, d);
        let mut series: Vec<(String, Vec<C64>)> =
            points.iter().map(|p| p.name.clone()).zip(h).collect();
        // One vehicle: `wheel4`; a train: `wheel_v1a4`, as its history names.
        let tag = if sys.vehicle.is_train() {
            format!("_{}", sys.vehicle.wheel_label(lead))
        } else {
            (lead + 1).to_string()
        };
        series.push((format!("wheel{tag}"), hw));
        series.push((format!("rail_under_wheel{tag}"), hr));
        let mut all_peaks = Vec::new();
        for (name, hs) in &series {
            if name == "sleeper_transfer" {
                continue;
            }
            let mag = |f: f64| -> f64 {
                match points.iter().find(|p| &p.name == name) {
                    Some(p) => track_receptance(track, std::slice::from_ref(p), &[f])[0][0].norm(),
                    None => {
                        let (w, r) = coupled_receptance(sys, &lin, lead, &[f]);
                        if name.starts_with("wheel") {
                            w[0].norm()
                        } else {
                            r[0].norm()
                        }
                    }
                }
            };
            let ps: Vec<Peak> = peaks(&freqs, hs, 1.05)
                .into_iter()
                .map(|(k, f_grid)| {
                    let (f, m, width) =
                        refine_peak(&mag, freqs[k - 1], freqs[k + 1], PEAK_RESOLUTION);
                    let (f, m) = if m >= hs[k].norm() {
                        (f, m)
                    } else {
                        (f_grid, hs[k].norm())
                    };
                    let label = if name.starts_with("rail_midspan")
                        || name.starts_with("rail_above")
                    {
                        let ratio_pp = series[0].1[k].norm() / series[1].1[k].norm();
                        let transfer = series[2].1[k].norm() / series[1].1[k].norm();
                        if (f / fpp - 1.0).abs() < 0.05 && ratio_pp > 2.0 {
                            "pinned-pinned (mid-span only)".to_string()
                        } else if transfer > 0.5 {
                            "track on ballast (rail and sleepers in phase)".to_string()
                        } else if f < fpp {
                            "rail on pads (rail against sleepers)".to_string()
                        } else {
                            "rail bending (above pinned-pinned)".to_string()
                        }
                    } else {
                        info.iter()
                            .min_by(|a, b| {
                                (a.frequency_hz - f)
                                    .abs()
                                    .total_cmp(&(b.frequency_hz - f).abs())
                            })
                            .map(|m| {
                                format!("{} (mode {}, {:.1} Hz)", m.label, m.mode, m.frequency_hz)
                            })
                            .unwrap_or_default()
                    };
                    Peak {
                        frequency_hz: f,
                        magnitude_m_per_n: m,
                        label,
                        resolution_hz: width,
                    }
                })
                .collect();
            all_peaks.push((name.clone(), ps));
        }
        Ok(ReceptanceAnalysis {
            grid,
            freqs,
            series,
            peaks: all_peaks,
            pinned_pinned_estimate_hz: fpp,
            wheel: lead,
            sleeper: i_mid + 1,
            above_sleeper_m: above,
            midspan_m: mid,
            mode_set: crate::analysis::modes::tracking::ModeSet::new(
                sys,
                &lin.mass,
                &modes.shapes,
                &info,
            ),
            track_time_s: track_time,
            coupled_time_s: coupled_time,
        })
    }
}
