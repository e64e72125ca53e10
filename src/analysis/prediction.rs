//! Frequency-domain prediction of the response spectra to a random rail
//! roughness, from the linearised coupled model — the counterpart, in one
//! pass over the frequencies, of a long time-domain run.
//!
//! **Model.** The classic moving-irregularity formulation (Grassie et al.
//! 1982; Remington 1987; Thompson, *Railway Noise and Vibration*, 2009,
//! ch. 5): the wheels stand still at their positions on the track and the
//! roughness is pulled between wheel and rail at the speed V. With the Hertz
//! springs linearised at the static loads (`k_H = 1.5 C_H^{2/3} P₀^{1/3}`),
//! an irregularity `r_j e^{iωt}` under wheel j gives contact forces
//! `P = −(K_c⁻¹ + Gᵀ A₀(ω)⁻¹ G)⁻¹ r` — the contact receptances `1/k_H`,
//! the wheel receptances of the vehicle and the rail receptances of the
//! track, including the transfer between wheels through the rail — and the
//! wheel and rail displacements `x = −A₀⁻¹ G P` (the machinery of
//! [`crate::analysis::receptance`]). The same rail lies under every wheel,
//! so wheel j sees the roughness delayed: `r_j = R e^{iω x_j/V}` (x_j its
//! position on the line). At speed V a roughness of one-sided PSD `S(Ω)`
//! (m²/(rad/m)) is the time PSD `G_r(f) = (2π/V) S(2πf/V)` (m²/Hz), times
//! `|sin(Ωa/2)/(Ωa/2)|²` with a contact filter of length a; every response
//! PSD is `|T(f)|² G_r(f)` with T the response to `R = 1`. Accelerations
//! are `−ω²` × displacements: for the wheel its acceleration; for the rail
//! under the wheel the acceleration of the contact point along the wheel's
//! path, which is not the acceleration of the rail section under the wheel
//! that a run records (that one lacks the convective terms
//! `2V ∂²w/∂x∂t + V² ∂²w/∂x²`, which move the quasi-static deflection bowl's
//! curvature into the signal): the comparison uses the rail displacement.
//!
//! **What it leaves out.** The contact stays closed and linear (no loss of
//! contact, no Hertz nonlinearity: valid while the dynamic force is small
//! against the static one); the wheels do not move over the discrete
//! supports, so the parametric excitation at the sleeper-passing frequency
//! `V/d` and its harmonics, and the sidebands it makes with the roughness,
//! are absent; the track is the finite modelled track (or window) with its
//! ends far from the wheels. Because the receptance of the rail depends on
//! where between two sleepers the wheel stands (most near the pinned-pinned
//! frequency), `|T|²` is averaged over `positions` wheel positions evenly
//! spread over one sleeper bay.

use std::f64::consts::PI;

use num_complex::Complex64 as C64;
use rayon::prelude::*;
use serde::Serialize;

use super::receptance::{sleeper_shapes, track_at, CoupledAt};
use crate::error::{Error, Result};
use crate::model::excitation::roughness::Spectrum;
use crate::model::system::System;

/// The roughness the prediction is for.
#[derive(Debug, Clone)]
pub struct RoughnessInput {
    /// One-sided PSD over wavenumber (m²/(rad/m)), band-limited.
    pub spectrum: Spectrum,
    /// Contact-filter length (m), if the run used one.
    pub contact_filter_m: Option<f64>,
}

impl RoughnessInput {
    /// Time PSD of the irregularity at speed `v` (m²/Hz) at `f` (Hz).
    pub fn time_psd(&self, f: f64, v: f64) -> f64 {
        let omega_k = 2.0 * PI * f / v;
        let filter = match self.contact_filter_m {
            Some(a) if a > 0.0 => {
                let x = omega_k * a / 2.0;
                if x.abs() < 1e-12 {
                    1.0
                } else {
                    (x.sin() / x).powi(2)
                }
            }
            _ => 1.0,
        };
        2.0 * PI / v * self.spectrum.psd(omega_k) * filter
    }
}

/// Predicted one-sided PSDs (per Hz) at each wheel.
#[derive(Debug, Clone, Serialize)]
pub struct Prediction {
    /// Frequencies of the prediction (Hz).
    pub frequency_hz: Vec<f64>,
    /// Irregularity at the contact, m²/Hz.
    pub roughness_m2_per_hz: Vec<f64>,
    /// Per wheel: contact force (N²/Hz).
    pub contact_force: Vec<Vec<f64>>,
    /// Per wheel: wheel displacement (m²/Hz) and acceleration ((m/s²)²/Hz).
    pub wheel_displacement: Vec<Vec<f64>>,
    /// Wheel acceleration PSD per wheel ((m/s²)²/Hz).
    pub wheel_acceleration: Vec<Vec<f64>>,
    /// Per wheel: rail displacement under the wheel, and its second
    /// derivative along the wheel's path (the acceleration of the contact
    /// point, not of a rail section: see the module docs).
    pub rail_displacement: Vec<Vec<f64>>,
    /// Rail acceleration PSD under each wheel ((m/s²)²/Hz).
    pub rail_acceleration: Vec<Vec<f64>>,
    /// The wheels, in the order of the per-wheel rows (for their names).
    #[serde(skip)]
    pub wheels: Vec<crate::results::channel::Wheel>,
    /// Wheel positions within a bay the receptances were averaged over.
    pub positions: usize,
    /// Speed the spatial spectrum was converted at (m/s).
    pub speed_m_per_s: f64,
}

impl Prediction {
    /// rms (units) of a predicted PSD between `f_lo` and `f_hi` (Hz), by the
    /// trapezoidal rule on the frequency grid.
    pub fn rms(&self, psd: &[f64], f_lo: f64, f_hi: f64) -> f64 {
        let f = &self.frequency_hz;
        let mut s = 0.0;
        for k in 1..f.len() {
            let (a, b) = (f[k - 1].max(f_lo), f[k].min(f_hi));
            if b > a {
                // Linear interpolation of the PSD over [a, b].
                let at = |x: f64| {
                    let t = (x - f[k - 1]) / (f[k] - f[k - 1]);
                    psd[k - 1] + t * (psd[k] - psd[k - 1])
                };
                s += 0.5 * (at(a) + at(b)) * (b - a);
            }
        }
        s.sqrt()
    }

    /// Mean of a predicted PSD at the frequencies `at` (Hz), interpolated
    /// linearly on the grid (for band averages over chosen bins).
    pub fn mean_at(&self, psd: &[f64], at: &[f64]) -> f64 {
        let f = &self.frequency_hz;
        let value = |x: f64| {
            let k = f.partition_point(|&v| v < x).clamp(1, f.len() - 1);
            let t = (x - f[k - 1]) / (f[k] - f[k - 1]);
            psd[k - 1] + t * (psd[k] - psd[k - 1])
        };
        at.iter().map(|&x| value(x)).sum::<f64>() / at.len().max(1) as f64
    }
}

/// `|T(f)|²` of the responses to a unit irregularity amplitude (the same
/// rail under every wheel), per wheel, averaged over the wheel positions in
/// a bay: contact force (N²/m²), wheel and rail displacement (m²/m²).
#[derive(Debug, Clone, Serialize)]
pub struct Transfer {
    /// Frequencies (Hz).
    pub frequency_hz: Vec<f64>,
    /// Contact-force transfer per wheel, |H| (N/m of roughness).
    pub contact_force: Vec<Vec<f64>>,
    /// Wheel-displacement transfer per wheel, |H| (m/m).
    pub wheel_displacement: Vec<Vec<f64>>,
    /// Rail-displacement transfer under each wheel, |H| (m/m).
    pub rail_displacement: Vec<Vec<f64>>,
    /// Number of positions in a bay averaged over.
    pub positions: usize,
}

/// The transfer of `sys` at speed `v` (m/s) at `freqs` (Hz), averaged over
/// `positions` wheel positions per sleeper bay.
pub fn transfer(sys: &System, v: f64, freqs: &[f64], positions: usize) -> Result<Transfer> {
    if !(v > 0.0 && v.is_finite()) {
        return Err(Error::invalid(
            "run.speed_kmh",
            v * 3.6,
            "the prediction needs a moving wagon (positive speed)",
        ));
    }
    if freqs.iter().any(|f| !(f.is_finite() && *f > 0.0)) {
        return Err(Error::invalid(
            "frequencies",
            "-",
            "must be positive and finite",
        ));
    }
    let positions = positions.max(1);
    let out = crate::numeric::sequential(|| transfer_imp(sys, v, freqs, positions));
    for (name, rows) in [
        ("contact force", &out.contact_force),
        ("wheel displacement", &out.wheel_displacement),
        ("rail displacement", &out.rail_displacement),
    ] {
        if let Some((j, k)) = rows
            .iter()
            .enumerate()
            .find_map(|(j, r)| r.iter().position(|v| !v.is_finite()).map(|k| (j, k)))
        {
            return Err(Error::Derived {
                quantity: format!("{name} response of wheel {} to the roughness", j + 1),
                value: "non-finite".into(),
                inputs: format!("the linearised model at {:.3} Hz", freqs[k]),
                rule: "must be finite".into(),
            });
        }
    }
    Ok(out)
}

fn transfer_imp(sys: &System, v: f64, freqs: &[f64], positions: usize) -> Transfer {
    let track = &sys.track;
    let shapes = sleeper_shapes(track);
    let nw = sys.n_wheels();
    let d = track.rail.length / track.n_sleepers() as f64;
    let base = sys.contact_springs(0.0);
    // The contacts with every wheel moved on by δ = k d / positions.
    let shifted: Vec<Vec<crate::model::linear::ContactSpring>> = (0..positions)
        .map(|k| {
            let delta = k as f64 * d / positions as f64;
            base.iter()
                .map(|c| {
                    let mut c = c.clone();
                    c.position += delta;
                    track.rail.deflection_shapes(c.position, &mut c.shapes);
                    c
                })
                .collect()
        })
        .collect();
    let line: Vec<f64> = (0..nw).map(|j| sys.wheel_position(j, 0.0)).collect();
    let per_freq: Vec<[Vec<f64>; 3]> = freqs
        .par_iter()
        .map(|&f| {
            let omega = 2.0 * PI * f;
            let op = track_at(track, &shapes, omega);
            let r: Vec<C64> = line
                .iter()
                .map(|x| C64::from_polar(1.0, omega * x / v))
                .collect();
            let mut acc = [vec![0.0; nw], vec![0.0; nw], vec![0.0; nw]];
            for contacts in &shifted {
                let res = CoupledAt::new(sys, contacts, &op, omega).irregularity_response(&r);
                for j in 0..nw {
                    acc[0][j] += res.force[j].norm_sqr() / positions as f64;
                    acc[1][j] += res.wheel[j].norm_sqr() / positions as f64;
                    acc[2][j] += res.rail[j].norm_sqr() / positions as f64;
                }
            }
            acc
        })
        .collect();
    let column = |q: usize, j: usize| -> Vec<f64> { per_freq.iter().map(|t| t[q][j]).collect() };
    Transfer {
        frequency_hz: freqs.to_vec(),
        contact_force: (0..nw).map(|j| column(0, j)).collect(),
        wheel_displacement: (0..nw).map(|j| column(1, j)).collect(),
        rail_displacement: (0..nw).map(|j| column(2, j)).collect(),
        positions,
    }
}

/// The response PSDs of `sys` at speed `v` (m/s) to the rail roughness
/// `input`, at `freqs` (Hz), averaged over `positions` wheel positions per
/// sleeper bay.
pub fn predict(
    sys: &System,
    input: &RoughnessInput,
    v: f64,
    freqs: &[f64],
    positions: usize,
) -> Result<Prediction> {
    let t = transfer(sys, v, freqs, positions)?;
    let g: Vec<f64> = freqs.iter().map(|&f| input.time_psd(f, v)).collect();
    let scale = |rows: &[Vec<f64>], acc: bool| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|r| {
                r.iter()
                    .zip(freqs)
                    .zip(&g)
                    .map(|((t, &f), gr)| {
                        let w4 = if acc { (2.0 * PI * f).powi(4) } else { 1.0 };
                        t * gr * w4
                    })
                    .collect()
            })
            .collect()
    };
    Ok(Prediction {
        frequency_hz: freqs.to_vec(),
        contact_force: scale(&t.contact_force, false),
        wheel_displacement: scale(&t.wheel_displacement, false),
        wheel_acceleration: scale(&t.wheel_displacement, true),
        rail_displacement: scale(&t.rail_displacement, false),
        rail_acceleration: scale(&t.rail_displacement, true),
        roughness_m2_per_hz: g,
        wheels: (0..sys.n_wheels())
            .map(|j| crate::results::channel::Wheel::of(sys, j))
            .collect(),
        positions: t.positions,
        speed_m_per_s: v,
    })
}
