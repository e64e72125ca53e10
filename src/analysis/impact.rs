//! Impact forces from contact-force histories: the P1 and P2 forces of
//! each impact (Jenkins et al. 1974), the first positive peak, the contact
//! loss intervals, and the Jenkins P2 formula for a dipped joint.
//!
//! **P1 and P2.** A wheel meeting a dipped joint, an indentation or a weld,
//! or a flat striking the rail, is loaded twice (Jenkins et al. 1974): P1,
//! a sharp peak within about a millisecond (the wheel and the rail mass
//! against the Hertz spring, 500–1500 Hz), then P2, a slower peak a few
//! milliseconds later (the unsprung mass and the rail moving together on
//! the pads and the ballast, 30–100 Hz). From the history of one wheel:
//!
//! 1. *Events*: each time the wheel meets a defect (the span `[t_a, t_b]` it
//!    takes to cross it, from [`crate::model::excitation::Excitation::impact_spans`]);
//!    the impact instant `t_i` is the end of the first contact loss that
//!    starts within `[t_a, t_b + p1_window]` (the wheel lands), else `t_a`.
//!    Contact restored after a loss outside every defect span is an event
//!    of its own (`t_a = t_b = t_i`).
//! 2. *P1* = the largest raw force in `[t_i, max(t_i, t_b) + p1_window]`.
//! 3. *The end of the P1 pulse* `t_e`: from the P1 peak, uphill and then
//!    downhill on the force low-passed at [`P1_END_CUTOFF_RATIO`]` ×
//!    cutoff_hz` (the P1 ringing, 500–1500 Hz, removed) to its first local
//!    minimum within the P2 window. Where the force has no such minimum
//!    (the P1 and P2 responses merge) there is no pulse to cut out and
//!    `t_e = t_i`.
//! 4. *P2* = the largest force of the P2 window after the P1 pulse,
//!    `[t_e, max(t_i, t_b) + p2_window]`, low-passed at `cutoff_hz` by a
//!    4th-order Butterworth filter run forward and backward over that
//!    segment alone (zero phase, so the time of the peak is right; the gain
//!    is `1/(1 + (f/f_c)^8)`; the segment's ends are extended by their odd
//!    reflection, as `scipy.signal.filtfilt` does, the start's about the
//!    step-3 force at `t_e`). P2 is thus the
//!    low-frequency peak of the response *after* P1, as Jenkins et al.
//!    (1974) define it: "P2 … occurs a few milliseconds after P1, when the
//!    unsprung mass and the track move together". Filtering the whole
//!    window instead (as before 2026-12) carried the P1 pulse's own low
//!    frequencies into the window: on Example 4 "P2" was read 1.8 ms after
//!    the impact, on the P1 pulse's flank, and hardly depended on the pads
//!    (114.2–114.5 kN over 20–200 MN/m). Its time is the nearest local
//!    maximum of the same segment low-passed at [`P2_TIME_CUTOFF_RATIO`]` ×
//!    cutoff_hz`, if that lies within a quarter period of the finer cut-off
//!    (else the P2 peak's own): the filter smooths the abrupt start of the
//!    P2 response and delays its peak.
//!
//! The P2 time is counted from the impact instant like P1's. A force pulse
//! short against the P2 period excites the P2 mode as an impulse at the
//! pulse's centroid (the first-moment expansion of the convolution
//! `∫F(s) h(t − s) ds = I h(t − t_c) + O(width²)`), so the P2 peak comes
//! `atan(ω_d/σ)/ω_d` after the P1 pulse's centroid
//! ([`p2_peak_time_s`]); `tests/impact.rs` checks that on Example 4.
//!
//! Defaults ([`ImpactOptions`] resolved by [`ImpactOptions::resolve`]):
//! `p1_window` 2 ms (two periods of a 1 kHz P1); from the model's coupled
//! P2 mode of frequency `f_P2` (the unsprung mass on the track, from
//! [`p2_mode`]), `cutoff = 4 f_P2` ([`CUTOFF_PER_P2_MODE`]: a response at
//! f_P2 keeps 99.998 % of its amplitude, one at 2 f_P2 99.6 %, the P1 band
//! at 500 Hz and more under 10⁻⁴ on the 27 Hz Example 4 track; the P2
//! response of a discretely supported track is not a single mode, and on
//! stiff pads its hump carries 100–200 Hz, which `2 f_P2` cut to half)
//! and `p2_window = 1/f_P2` (one period: the P2 peak comes a quarter to a
//! half period after the impact). Without a P2 mode (or a defect): 100 Hz
//! and 20 ms.

use serde::Serialize;
use std::f64::consts::PI;

/// How impacts are read from a history (resolved values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactSettings {
    /// P1 is searched up to this long after the impact (or the defect's
    /// end) (s).
    pub p1_window_s: f64,
    /// P2 likewise (s).
    pub p2_window_s: f64,
    /// Low-pass cut-off of the P2 force (Hz).
    pub cutoff_hz: f64,
    /// The model's P2 mode the defaults came from (Hz), if computed.
    pub p2_mode_hz: Option<f64>,
}

/// What a user sets: a scenario's `[impact]`, windows and cut-off of the
/// P1/P2 extraction; each left out (`None`) takes its default.
#[derive(
    Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(deny_unknown_fields)]
// The schema keeps the name and words of the scenario's `[impact]` table.
#[schemars(
    rename = "ImpactSpec",
    description = "`[impact]`: windows and cut-off of the P1/P2 extraction (see\n[`crate::analysis::impact`]; each left out takes its default)."
)]
pub struct ImpactOptions {
    /// P1 search window after the impact (s), default 2e-3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p1_window_s: Option<f64>,
    /// P2 search window (s), default one period of the model's P2 mode.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p2_window_s: Option<f64>,
    /// Low-pass cut-off of the P2 force (Hz), default twice the P2 mode.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cutoff_hz: Option<f64>,
}

/// Default P1 window (s).
pub const P1_WINDOW_S: f64 = 2e-3;
/// Cut-off and P2 window without a P2 mode (Hz, s).
pub const FALLBACK_CUTOFF_HZ: f64 = 100.0;
/// P2 window (s) used where the model has no P2 mode to derive it from.
pub const FALLBACK_P2_WINDOW_S: f64 = 20e-3;
/// The default P2 cut-off as a multiple of the P2 mode's frequency.
pub const CUTOFF_PER_P2_MODE: f64 = 4.0;
/// The end of the P1 pulse is found on the force low-passed at this
/// multiple of the P2 cut-off (see the module's step 3).
pub const P1_END_CUTOFF_RATIO: f64 = 4.0;

impl ImpactOptions {
    /// Resolved with the model's P2 mode frequency `f_p2` (Hz), if known.
    pub fn resolve(&self, f_p2: Option<f64>) -> ImpactSettings {
        let f = f_p2.filter(|f| f.is_finite() && *f > 0.0);
        ImpactSettings {
            p1_window_s: self.p1_window_s.unwrap_or(P1_WINDOW_S),
            p2_window_s: self
                .p2_window_s
                .unwrap_or_else(|| f.map_or(FALLBACK_P2_WINDOW_S, |f| 1.0 / f)),
            cutoff_hz: self
                .cutoff_hz
                .unwrap_or_else(|| f.map_or(FALLBACK_CUTOFF_HZ, |f| CUTOFF_PER_P2_MODE * f)),
            p2_mode_hz: f,
        }
    }

    /// Whether resolving needs the P2 mode.
    pub fn needs_p2_mode(&self) -> bool {
        self.p2_window_s.is_none() || self.cutoff_hz.is_none()
    }
}

/// The coupled mode labelled P2 (the unsprung mass on the track) of `sys`:
/// the lowest undamped mode up to [`P2_MAX_HZ`] in which the wheelsets move
/// on the track, with the modal damping ratio `φᵀCφ/(2ω)`.
///
/// By the targeted solve of [`super::modes::lowest`] (Example 2: 5.8 ms
/// against 0.37 s for all modes, which was almost all of a run's set-up);
/// by the dense eigenproblem ([`dense_p2_mode`]) where that does not
/// converge.
pub fn p2_mode(
    sys: &crate::model::system::System,
) -> crate::error::Result<Option<super::modes::NamedMode>> {
    match super::modes::lowest::p2_mode(sys, P2_MAX_HZ) {
        Ok(p2) => Ok(p2),
        // Not converged, or a shifted operator that cannot be factored.
        Err(_) => dense_p2_mode(sys),
    }
}

/// The highest frequency searched for the P2 mode (Hz).
pub const P2_MAX_HZ: f64 = 300.0;

/// [`p2_mode`] by the dense eigenproblem of all modes
/// ([`super::modes::ModalAnalysis`], as `trackdyn modes` labels them).
pub fn dense_p2_mode(
    sys: &crate::model::system::System,
) -> crate::error::Result<Option<super::modes::NamedMode>> {
    let modal = super::modes::ModalAnalysis::compute(sys, P2_MAX_HZ, false)?;
    Ok(modal
        .named()
        .into_iter()
        .find(|m| m.label.starts_with("P2")))
}

/// The closed-form time of the peak of a damped oscillator's impulse
/// response `e^{−σt} sin(ω_d t)`: `atan(ω_d/σ)/ω_d` (s), with `ω = 2πf`,
/// `σ = ζω`, `ω_d = ω√(1 − ζ²)`; the P2 mode's peak after an impulse.
pub fn p2_peak_time_s(f_hz: f64, zeta: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    let (sigma, wd) = (zeta * w, w * (1.0 - zeta * zeta).sqrt());
    (wd / sigma).atan() / wd
}

/// The cause of an impact that is a wheel landing after a contact loss
/// rather than a strike on a defect.
pub const LANDING: &str = "contact restored";

/// One impact of one wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Impact {
    /// What caused it (`"excitation 2"`, `"contact restored"`).
    pub cause: String,
    /// The instant the wheel met the defect, and the impact instant (s).
    pub meets_defect_s: f64,
    /// The impact instant (s).
    pub impact_s: f64,
    /// P1 (N) and its time after the impact (s).
    pub p1_n: f64,
    /// Time of P1 after the impact (s).
    pub p1_after_s: f64,
    /// The end of the P1 pulse after the impact (s): P2 is read after it
    /// (0 where the P1 and P2 responses merge; module step 3).
    pub p1_end_after_s: f64,
    /// P2 (N, from the low-passed force) and its time after the impact (s).
    pub p2_n: f64,
    /// Time of P2 after the impact (s).
    pub p2_after_s: f64,
}

/// A defect span of one wheel: the times it meets and leaves the defect
/// (s), and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    /// When the wheel meets the defect (s).
    pub from_s: f64,
    /// When the wheel leaves the defect (s).
    pub to_s: f64,
    /// What the defect is (`"excitation 2"`).
    pub cause: String,
}

/// Contact-loss intervals `(start, duration)` (s) of a force history: where
/// the force is zero (the Hertz law gives exactly 0 without contact).
pub fn contact_losses(t: &[f64], force: &[f64]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for k in 0..force.len() {
        let lost = force[k] <= 0.0;
        match (lost, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push((t[s], t[k] - t[s]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((t[s], t[force.len() - 1] - t[s]));
    }
    out
}

/// Second-order sections `[b0, b1, b2, a1, a2]` of a 4th-order Butterworth
/// low-pass at `fc` for sampling rate `fs` (bilinear transform, pre-warped
/// so the −3 dB point is exactly `fc`). Written here: the two biquads are a
/// few lines, and no maintained crate offers the forward–backward filter.
pub fn butterworth4(fc: f64, fs: f64) -> [[f64; 5]; 2] {
    let k = (PI * fc / fs).tan();
    let section = |q: f64| {
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        [
            b0,
            2.0 * b0,
            b0,
            2.0 * (k * k - 1.0) * norm,
            (1.0 - k / q + k * k) * norm,
        ]
    };
    // The poles of the 4th-order prototype: Q = 1/(2 cos(π/8)), 1/(2 cos(3π/8)).
    [
        section(1.0 / (2.0 * (PI / 8.0).cos())),
        section(1.0 / (2.0 * (3.0 * PI / 8.0).cos())),
    ]
}

fn run_sections(sos: &[[f64; 5]; 2], x: &mut [f64]) {
    for s in sos {
        // Transposed direct form II, started at the steady state of the
        // first value (a step of that level settles instantly).
        let x0 = x.first().copied().unwrap_or(0.0);
        let gain = (s[0] + s[1] + s[2]) / (1.0 + s[3] + s[4]);
        let y0 = gain * x0;
        let mut z1 = y0 - s[0] * x0;
        let mut z2 = s[2] * x0 - s[4] * y0;
        for v in x.iter_mut() {
            let xin = *v;
            let y = s[0] * xin + z1;
            z1 = s[1] * xin - s[3] * y + z2;
            z2 = s[2] * xin - s[4] * y;
            *v = y;
        }
    }
}

/// Zero-phase low-pass of `x` sampled at `fs` (Hz): [`butterworth4`] run
/// forward and backward over `x` extended at both ends by its odd
/// reflection (as `scipy.signal.filtfilt`), `3 fs/fc` samples long (at
/// most the signal's length − 1).
pub fn low_pass_zero_phase(x: &[f64], fs: f64, fc: f64) -> Vec<f64> {
    low_pass_zero_phase_from(x, fs, fc, x.first().copied().unwrap_or(0.0))
}

/// [`low_pass_zero_phase`] with the start's odd reflection taken about
/// `start_level` instead of `x[0]`: for a segment cut out of a longer
/// signal at a point where a smoother version of it is known (the P2
/// segment starts where the P1 ringing may still put a sample kilonewtons
/// off the trend; reflecting about that sample puts a kink into the
/// extension whose ringing moved the flat P2 peak of a ζ = 0.3 response by
/// 2.6 %, against 0.6 % reflected about the smoothed force).
pub fn low_pass_zero_phase_from(x: &[f64], fs: f64, fc: f64, start_level: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 || !(fc > 0.0 && fc < 0.5 * fs) {
        return x.to_vec();
    }
    let pad = ((3.0 * fs / fc).ceil() as usize).min(n - 1);
    let mut y = Vec::with_capacity(n + 2 * pad);
    y.extend((1..=pad).rev().map(|k| 2.0 * start_level - x[k]));
    y.extend_from_slice(x);
    y.extend((1..=pad).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
    let sos = butterworth4(fc, fs);
    run_sections(&sos, &mut y);
    y.reverse();
    run_sections(&sos, &mut y);
    y.reverse();
    y[pad..pad + n].to_vec()
}

/// The impacts of one wheel: `t` (s, uniform), `force` (N), its defect
/// `spans` (time order). Steps 1–4 of the module's description.
pub fn impacts(t: &[f64], force: &[f64], spans: &[Span], s: &ImpactSettings) -> Vec<Impact> {
    if t.len() < 3 {
        return Vec::new();
    }
    let fs = 1.0 / (t[1] - t[0]);
    let smooth = p1_end_smoothing(force, fs, s.cutoff_hz);
    let losses = contact_losses(t, force);
    let ends: Vec<f64> = losses.iter().map(|(a, d)| a + d).collect();
    let mut used = vec![false; losses.len()];
    let mut events: Vec<(f64, f64, f64, String)> = Vec::new();
    for sp in spans {
        if sp.to_s < t[0] || sp.from_s > t[t.len() - 1] {
            continue;
        }
        // The first landing: the wheel drops into the defect, lands (P1),
        // and may bounce; later landings within the span belong to it. A
        // loss that began before the span and ends inside it (a wheel
        // already in the air; the landing that opens a "contact restored"
        // span) is that span's landing too, not an event of its own.
        let mut landing = None;
        for (k, (a, _)) in losses.iter().enumerate() {
            if ends[k] >= sp.from_s && *a <= sp.to_s + s.p1_window_s {
                landing.get_or_insert(ends[k]);
                used[k] = true;
            }
        }
        events.push((
            sp.from_s,
            landing.unwrap_or(sp.from_s),
            sp.to_s,
            sp.cause.clone(),
        ));
    }
    for (k, e) in ends.iter().enumerate() {
        if !used[k] && *e < t[t.len() - 1] {
            events.push((*e, *e, *e, LANDING.into()));
        }
    }
    events.sort_by(|a, b| a.1.total_cmp(&b.1));
    let index = |time: f64| t.partition_point(|&v| v < time).min(t.len() - 1);
    let peak = |y: &[f64], from: f64, to: f64| {
        let (i0, i1) = (index(from), index(to).max(index(from)));
        (i0..=i1)
            .max_by(|&a, &b| y[a].total_cmp(&y[b]))
            .map(|k| (t[k], y[k]))
    };
    events
        .into_iter()
        .filter_map(|(meet, ti, tb, cause)| {
            let end = ti.max(tb);
            let (t1, p1) = peak(force, ti, end + s.p1_window_s)?;
            let (i_start, i_stop) = (index(ti), index(end + s.p2_window_s));
            let (i_end, level) = match p1_pulse_end(&smooth, index(t1), i_stop) {
                Some(k) => (k, smooth[k]),
                None => (i_start, force[i_start]),
            };
            let segment = &force[i_end..=i_stop.max(i_end)];
            let (k2, p2) = p2_peak(segment, level, fs, s.cutoff_hz)?;
            Some(Impact {
                cause,
                meets_defect_s: meet,
                impact_s: ti,
                p1_n: p1,
                p1_after_s: t1 - ti,
                p1_end_after_s: t[i_end] - ti,
                p2_n: p2,
                p2_after_s: t[i_end + k2] - ti,
            })
        })
        .collect()
}

/// The force smoothed for finding the end of the P1 pulse (module step 3):
/// low-passed at [`P1_END_CUTOFF_RATIO`]` × cutoff_hz`. Its value where the
/// pulse ends is the level the P2 segment's start is reflected about.
pub fn p1_end_smoothing(force: &[f64], fs: f64, cutoff_hz: f64) -> Vec<f64> {
    low_pass_zero_phase(force, fs, P1_END_CUTOFF_RATIO * cutoff_hz)
}

/// The end of the P1 pulse (module step 3): from sample `k1` (the P1
/// peak) uphill on `smooth` to its local maximum, then downhill to the
/// next local minimum, which must come before `stop` (else None: the
/// pulse does not end within the window).
fn p1_pulse_end(smooth: &[f64], k1: usize, stop: usize) -> Option<usize> {
    let stop = stop.min(smooth.len() - 1);
    let mut k = k1.min(stop);
    while k < stop && smooth[k + 1] >= smooth[k] {
        k += 1;
    }
    while k < stop && smooth[k + 1] < smooth[k] {
        k += 1;
    }
    (k < stop).then_some(k)
}

/// P2 of one segment `x` sampled at `fs` (module step 4), its start
/// reflected about `level`: the index and value of the largest sample of
/// `x` low-passed at `cutoff`, the index
/// moved to the nearest local maximum of `x` low-passed at
/// [`P2_TIME_CUTOFF_RATIO`]` × cutoff` if that lies within a quarter period
/// of the finer cut-off.
fn p2_peak(x: &[f64], level: f64, fs: f64, cutoff: f64) -> Option<(usize, f64)> {
    let filtered = low_pass_zero_phase_from(x, fs, cutoff, level);
    let k = (0..filtered.len()).max_by(|&a, &b| filtered[a].total_cmp(&filtered[b]))?;
    let fine = low_pass_zero_phase_from(x, fs, P2_TIME_CUTOFF_RATIO * cutoff, level);
    let k_fine = climb(&fine, k, 0, x.len() - 1);
    let quarter = 0.25 / (P2_TIME_CUTOFF_RATIO * cutoff) * fs;
    let at = if (k_fine as f64 - k as f64).abs() <= quarter {
        k_fine
    } else {
        k
    };
    Some((at, filtered[k]))
}
/// The P2 time is read from the force low-passed at this multiple of the
/// P2 cut-off (see the module's step 4).
pub const P2_TIME_CUTOFF_RATIO: f64 = 2.0;

/// From sample `k`, uphill on `y` to the nearest local maximum within
/// `[lo, hi]`.
fn climb(y: &[f64], mut k: usize, lo: usize, hi: usize) -> usize {
    let hi = hi.min(y.len() - 1);
    while k < hi && y[k + 1] > y[k] {
        k += 1;
    }
    while k > lo && y[k - 1] > y[k] {
        k -= 1;
    }
    k
}

/// The P2 force of Jenkins et al. (1974) for a dipped joint of total angle
/// `2α` (rad) at speed `v` (m/s), with static wheel load `p0` (N), unsprung
/// mass `mu` (kg) and the track's equivalent mass `mt` (kg), stiffness `kt`
/// (N/m) and damping `ct` (N·s/m):
///
/// `P2 = P0 + 2α V √(Mu/(Mu+Mt)) [1 − π Ct / (4 √(Kt (Mu+Mt)))] √(Kt Mu)`.
///
/// Units: `2α V √(Kt Mu)` is (m/s)·√(N/m·kg) = N; the bracket is
/// dimensionless (`Ct/√(Kt M)` = 2ζ).
pub fn jenkins_p2(p0: f64, two_alpha: f64, v: f64, mu: f64, mt: f64, kt: f64, ct: f64) -> f64 {
    let m = mu + mt;
    p0 + two_alpha
        * v
        * (mu / m).sqrt()
        * (1.0 - PI * ct / (4.0 * (kt * m).sqrt()))
        * (kt * mu).sqrt()
}

/// The equivalent track of the Jenkins formula from the model: `Kt` the
/// static track stiffness at the joint (N/m), and the coupled P2 mode of
/// frequency `f_p2` (Hz) and damping ratio `zeta` read as the unsprung mass
/// `mu` on that track: `(2π f_P2)² = Kt/(Mu + Mt)` gives `Mt`, and
/// `Ct = 2ζ √(Kt (Mu + Mt))`. Returns `(Mt, Ct)`; `Mt` is clamped at 0.
pub fn equivalent_track(kt: f64, mu: f64, f_p2: f64, zeta: f64) -> (f64, f64) {
    let w2 = (2.0 * PI * f_p2).powi(2);
    let mt = (kt / w2 - mu).max(0.0);
    (mt, 2.0 * zeta * (kt * (mu + mt)).sqrt())
}

/// The Jenkins P2 of a run's dipped joint with its inputs, all from the
/// model (see [`jenkins_reference`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JenkinsReference {
    /// The formula's inputs.
    pub static_wheel_load_n: f64,
    /// Total joint angle 2α (rad).
    pub total_angle_rad: f64,
    /// Train speed V (m/s).
    pub speed_m_per_s: f64,
    /// Unsprung mass M_u per wheel (kg).
    pub unsprung_mass_kg: f64,
    /// Equivalent track stiffness K_t (N/m), from the P2 mode.
    pub track_stiffness_n_per_m: f64,
    /// Equivalent track mass M_t (kg), from the P2 mode.
    pub track_mass_kg: f64,
    /// Equivalent track damping C_t (N·s/m), from the P2 mode.
    pub track_damping_n_s_per_m: f64,
    /// The model's P2 mode they come from.
    pub p2_mode_hz: f64,
    /// Damping ratio of that mode (1).
    pub p2_mode_damping_ratio: f64,
    /// Table 2's impact velocity `2α V` (m/s).
    pub impact_velocity_m_per_s: f64,
    /// The Jenkins P2 (N).
    pub p2_n: f64,
}

/// The Jenkins reference for the first dipped joint of `sys` (None without
/// one): the leading wheel's static load `P0` and mass `Mu`; `Kt` the
/// static track stiffness under a wheel load at the joint
/// ([`crate::solver::statics::track_static_stiffness`]); `Mt` and `Ct`
/// from the coupled mode labelled P2 (undamped modes, modal damping ratio
/// `φᵀCφ/(2ω)`) by [`equivalent_track`].
pub fn jenkins_reference(
    sys: &crate::model::system::System,
    static_loads: &[f64],
    p2: Option<&super::modes::NamedMode>,
) -> crate::error::Result<Option<JenkinsReference>> {
    let Some((position, angle)) = sys.excitations.iter().find_map(|e| e.dipped_joint()) else {
        return Ok(None);
    };
    let lead = sys.n_wheels() - 1;
    let p0 = static_loads[lead];
    let mu = sys.vehicle.mass[sys.vehicle.wheel_dofs[lead]];
    let local = (position - sys.track_origin).clamp(0.0, sys.track.rail.length);
    let kt = crate::solver::statics::track_static_stiffness(sys, local, p0)?;
    let Some(p2) = p2 else {
        return Ok(None);
    };
    let (mt, ct) = equivalent_track(kt, mu, p2.frequency_hz, p2.damping_ratio);
    let v = sys.speed;
    Ok(Some(JenkinsReference {
        static_wheel_load_n: p0,
        total_angle_rad: angle,
        speed_m_per_s: v,
        unsprung_mass_kg: mu,
        track_stiffness_n_per_m: kt,
        track_mass_kg: mt,
        track_damping_n_s_per_m: ct,
        p2_mode_hz: p2.frequency_hz,
        p2_mode_damping_ratio: p2.damping_ratio,
        impact_velocity_m_per_s: angle * v,
        p2_n: jenkins_p2(p0, angle, v, mu, mt, kt, ct),
    }))
}

/// First positive peak after the first unloading: the largest force of the
/// first excursion above `static_load` that follows the first drop below
/// `(1 − drop) × static_load`. Returns (time, force), or None.
pub fn first_positive_peak(
    t: &[f64],
    force: &[f64],
    static_load: f64,
    drop: f64,
) -> Option<(f64, f64)> {
    let start = force.iter().position(|&p| p < (1.0 - drop) * static_load)?;
    let rise = start + force[start..].iter().position(|&p| p > static_load)?;
    let end = rise
        + force[rise..]
            .iter()
            .position(|&p| p < static_load)
            .unwrap_or(force.len() - rise);
    let k = (rise..end).max_by(|&a, &b| force[a].total_cmp(&force[b]))?;
    Some((t[k], force[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_first_excursion_not_the_largest() {
        let t: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let f = [1.0, 1.0, 0.2, 0.8, 1.4, 1.5, 0.9, 2.5, 1.0, 1.0];
        assert_eq!(first_positive_peak(&t, &f, 1.0, 0.05), Some((5.0, 1.5)));
        assert_eq!(first_positive_peak(&t, &[1.0; 10], 1.0, 0.05), None);
    }

    /// Forward–backward Butterworth: the bilinear transform's exact gain
    /// `1/(1 + (tan(πf/fs)/tan(πf_c/fs))^8)` (→ `1/(1 + (f/f_c)^8)` for
    /// f ≪ fs) and no delay.
    #[test]
    fn the_zero_phase_filter_has_the_butterworth_gain_and_no_delay() {
        let fs = 10_000.0;
        let fc = 200.0;
        let exact = |f: f64| 1.0 / (1.0 + ((PI * f / fs).tan() / (PI * fc / fs).tan()).powi(8));
        for (f, want) in [(50.0, exact(50.0)), (200.0, 0.5), (400.0, exact(400.0))] {
            let t: Vec<f64> = (0..20_000).map(|i| i as f64 / fs).collect();
            let x: Vec<f64> = t.iter().map(|t| (2.0 * PI * f * t).sin()).collect();
            let y = low_pass_zero_phase(&x, fs, fc);
            // Amplitude and phase by projection over the middle half.
            let (mut c, mut s) = (0.0, 0.0);
            let (a, b) = (5000, 15000);
            for k in a..b {
                c += y[k] * (2.0 * PI * f * t[k]).cos();
                s += y[k] * (2.0 * PI * f * t[k]).sin();
            }
            let n = (b - a) as f64 / 2.0;
            let gain = (c * c + s * s).sqrt() / n;
            let phase = c.atan2(s);
            assert!(
                (gain / want - 1.0).abs() < 2e-3,
                "{f} Hz: gain {gain} vs {want}"
            );
            assert!(phase.abs() < 1e-3, "{f} Hz: phase {phase}");
        }
        // A constant passes unchanged (padding and initial state).
        let y = low_pass_zero_phase(&[3.0; 500], fs, fc);
        assert!(y.iter().all(|v| (v - 3.0).abs() < 1e-9));
    }

    /// Hand calculation: P0 = 100 kN, 2α = 0.02 rad, V = 30 m/s, Mu = 1000 kg,
    /// Mt = 500 kg, Kt = 100 MN/m, Ct = 100 kN·s/m:
    /// √(Mu/M) = √(2/3) = 0.816497; √(Kt M) = √(1.5e11) = 387 298.3;
    /// bracket = 1 − π·1e5/(4·387 298.3) = 1 − 0.202789 = 0.797211;
    /// √(Kt Mu) = √(1e11) = 316 227.8; P2 − P0 = 0.6 · 0.816497 · 0.797211 ·
    /// 316 227.8 = 123 503 N.
    #[test]
    fn jenkins_by_hand() {
        let p2 = jenkins_p2(100e3, 0.02, 30.0, 1000.0, 500.0, 100e6, 100e3);
        assert!((p2 - 223_503.0).abs() < 2.0, "{p2}");
        // The equivalent track back from its own P2 mode.
        let f = (100e6f64 / 1500.0).sqrt() / (2.0 * PI);
        let zeta = 100e3 / (2.0 * (100e6f64 * 1500.0).sqrt());
        let (mt, ct) = equivalent_track(100e6, 1000.0, f, zeta);
        assert!((mt - 500.0).abs() < 1e-6 && (ct - 100e3).abs() < 1e-6);
    }

    /// A landing that opens a "contact restored" span (the recorder's
    /// segment for a loss outside every defect) is one impact, not two;
    /// a loss that starts before a defect and lands in it is the defect's.
    #[test]
    fn a_landing_is_one_impact() {
        let dt = 1e-4;
        let t: Vec<f64> = (0..400).map(|i| i as f64 * dt).collect();
        // In the air from 10 ms to 14 ms, then a 1 ms spike of 300 kN.
        let f: Vec<f64> = t
            .iter()
            .map(|&x| {
                if (0.010..0.014).contains(&x) {
                    0.0
                } else if (0.014..0.015).contains(&x) {
                    100e3 + 200e3 * ((x - 0.014) / 1e-3 * PI).sin()
                } else {
                    100e3
                }
            })
            .collect();
        let settings = ImpactOptions::default().resolve(Some(50.0));
        let restored = [Span {
            from_s: 0.014,
            to_s: 0.014,
            cause: LANDING.into(),
        }];
        let got = impacts(&t, &f, &restored, &settings);
        assert_eq!(got.len(), 1, "{got:?}");
        assert!((got[0].impact_s - 0.014).abs() < 1e-9);
        assert!(got[0].p1_n > 290e3);
        let defect = [Span {
            from_s: 0.012,
            to_s: 0.013,
            cause: "excitation 1".into(),
        }];
        let got = impacts(&t, &f, &defect, &settings);
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(got[0].cause, "excitation 1");
        assert!((got[0].impact_s - 0.014).abs() < 1e-9, "{got:?}");
    }

    #[test]
    fn contact_losses_are_intervals() {
        let t: Vec<f64> = (0..8).map(|i| i as f64).collect();
        let f = [1.0, 0.0, 0.0, 2.0, 1.0, 0.0, 1.0, 1.0];
        assert_eq!(contact_losses(&t, &f), vec![(1.0, 2.0), (5.0, 1.0)]);
    }
}
