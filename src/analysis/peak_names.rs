//! What a spectral peak is named after: the kinematic frequencies of a
//! run (sleeper passing `k V/d`, wheel revolution `k V/(2πr)`, `V/λ` of a
//! single-wavelength excitation, bogie and axle passing) and the named
//! natural frequencies of the coupled system, each with the window within
//! which a peak takes its name.

use std::f64::consts::PI;

use serde::Serialize;

/// A frequency a spectral peak may be named after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reference {
    /// Frequency of the reference (Hz).
    pub frequency_hz: f64,
    /// Its name (a mode label or a passing frequency).
    pub name: String,
    /// Relative tolerance of the match (kinematic frequencies are exact,
    /// resonances broad and shifted by damping).
    pub tolerance: f64,
    /// A natural frequency of the system (rather than a kinematic
    /// frequency of the excitation).
    pub resonance: bool,
    /// For a harmonic `k f_1` of a family of lines: the spacing `f_1`
    /// between neighbouring lines (Hz). A peak is named after the line only
    /// within a quarter of it, and only where the resolution can tell the
    /// lines apart (`1.5 Δf ≤ f_1/4`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spacing_hz: Option<f64>,
}

impl Reference {
    /// The half-width of the window (Hz) in which a peak of a spectrum of
    /// resolution `df` is named after this reference: `max(1.5 Δf,
    /// tolerance f_ref)`, for a harmonic at most a quarter of the line
    /// spacing; `None` where the resolution cannot separate neighbouring
    /// harmonics (`1.5 Δf` above a quarter of the spacing: on a 0.45 s run,
    /// Δf 12.2 Hz, nearly every peak was "k × sleeper passing", the lines
    /// being 42 Hz apart).
    pub fn window_hz(&self, df: f64) -> Option<f64> {
        let w = (1.5 * df).max(self.tolerance * self.frequency_hz);
        match self.spacing_hz {
            Some(sp) if 1.5 * df > 0.25 * sp => None,
            Some(sp) => Some(w.min(0.25 * sp)),
            None => Some(w),
        }
    }
}

/// The name of a peak at `f` (Hz) in a spectrum of resolution `df` (Hz):
/// the nearest kinematic reference within its [`Reference::window_hz`]
/// (`max(1.5 Δf, tolerance f_ref)`, the k-th harmonic's tolerance
/// `min(1 %, 0.1/k)`, at most a quarter of the harmonic spacing, none where
/// the resolution cannot tell the harmonics apart),
/// and the nearest resonance within its tolerance. A peak at a kinematic
/// frequency close to a resonance gets both (`"24 × sleeper passing …, near
/// pinned-pinned …"`): the excitation line amplified by the resonance is the
/// mechanism a report has to state. `None` when nothing matches.
pub fn name_for(f: f64, df: f64, refs: &[Reference]) -> Option<String> {
    let nearest = |resonance: bool| {
        refs.iter()
            .filter(|r| r.resonance == resonance)
            .filter(|r| {
                r.window_hz(df)
                    .is_some_and(|w| (f - r.frequency_hz).abs() <= w)
            })
            .min_by(|a, b| {
                (f - a.frequency_hz)
                    .abs()
                    .total_cmp(&(f - b.frequency_hz).abs())
            })
    };
    match (nearest(false), nearest(true)) {
        (Some(k), Some(r)) => Some(format!("{}, near {}", k.name, r.name)),
        (Some(one), None) | (None, Some(one)) => Some(one.name.clone()),
        (None, None) => None,
    }
}

/// The kinematic references of a run at speed `v` (m/s): sleeper passing
/// `k V/d` and, with a wheel excitation (a radius given), wheel revolution
/// `k V/(2πr)` for k = 1..=`harmonics` (`None`: every harmonic below
/// `f_max`), and `V/λ` of each `(λ, label)` wavelength, below `f_max`.
pub fn kinematic_references(
    v: f64,
    sleeper_spacing_m: f64,
    wheel_radius_m: Option<f64>,
    wavelengths: &[(f64, String)],
    harmonics: Option<usize>,
    f_max: f64,
) -> Vec<Reference> {
    let mut refs = Vec::new();
    if v <= 0.0 || f_max.is_nan() {
        return refs;
    }
    // Every harmonic of the lower of the two base frequencies below f_max,
    // bounded so that a nonsensical f_max cannot ask for unbounded work.
    let lowest = wheel_radius_m.map_or(v / sleeper_spacing_m, |r| {
        (v / sleeper_spacing_m).min(v / (2.0 * PI * r))
    });
    let harmonics =
        harmonics.unwrap_or_else(|| (f_max / lowest).floor().clamp(0.0, 10_000.0) as usize);
    let ord = |k: usize| {
        if k == 1 {
            String::new()
        } else {
            format!("{k} × ")
        }
    };
    // 1 % of the frequency, but for the k-th harmonic at most a tenth of
    // the base frequency (0.1/k): with 1 % the window of the 60th
    // sleeper-passing harmonic (±19 Hz at 80 km/h) was wider than the
    // 32 Hz between harmonics, and any peak above 1.6 kHz got a name.
    let mut push = |f: f64, name: String, k: usize, spacing_hz: Option<f64>| {
        if f <= f_max {
            refs.push(Reference {
                frequency_hz: f,
                name,
                tolerance: 0.01f64.min(0.1 / k as f64),
                resonance: false,
                spacing_hz,
            });
        }
    };
    let f_sleeper = v / sleeper_spacing_m;
    for k in 1..=harmonics {
        let f = k as f64 * f_sleeper;
        push(
            f,
            format!("{}sleeper passing V/d ({f:.1} Hz)", ord(k)),
            k,
            Some(f_sleeper),
        );
        if let Some(r) = wheel_radius_m {
            let f1 = v / (2.0 * PI * r);
            let f = k as f64 * f1;
            push(
                f,
                format!("{}wheel revolution V/(2πr) ({f:.1} Hz)", ord(k)),
                k,
                Some(f1),
            );
        }
    }
    for (lambda, label) in wavelengths {
        let f = v / lambda;
        push(
            f,
            format!("{label} (λ = {lambda:.3} m, {f:.1} Hz)"),
            1,
            None,
        );
    }
    refs
}

/// Everything peaks are named after, below `f_max`: the kinematic
/// frequencies of [`kinematic_references`]
/// (every harmonic below `f_max`; the wheel revolution only with a wheel
/// excitation) and
/// the named natural frequencies of the coupled system `(frequency, label)`
/// (tolerance 5 %).
pub fn references(
    speed_m_per_s: f64,
    sleeper_spacing_m: f64,
    wheel_radius_m: Option<f64>,
    wavelengths: &[(f64, String)],
    modes: &[(f64, String)],
    f_max: f64,
) -> Vec<Reference> {
    let mut r = kinematic_references(
        speed_m_per_s,
        sleeper_spacing_m,
        wheel_radius_m,
        wavelengths,
        None,
        f_max,
    );
    r.extend(
        modes
            .iter()
            .filter(|(f, _)| *f <= f_max)
            .map(|(f, label)| Reference {
                frequency_hz: *f,
                name: format!("{label} ({f:.1} Hz)"),
                tolerance: 0.05,
                resonance: true,
                spacing_hz: None,
            }),
    );
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonics are named within a quarter of their spacing and not at all
    /// where the resolution cannot tell them apart: at 80 km/h on 0.6 m
    /// bays (V/d = 37.04 Hz), a 0.45 s run's Δf of 12.2 Hz names no
    /// harmonic (1.5 Δf = 18.3 Hz > 9.26 Hz), a 2 Hz resolution names the
    /// 27th (1000.0 Hz) within ±3.70 Hz (0.1/27 of it, a tenth of V/d) but
    /// not 5 Hz off.
    #[test]
    fn harmonics_are_named_only_where_the_resolution_allows() {
        let v = 80.0 / 3.6;
        let refs = kinematic_references(v, 0.6, None, &[], None, 2000.0);
        let f27 = 27.0 * v / 0.6;
        assert!(name_for(f27, 12.2, &refs).is_none());
        assert_eq!(
            name_for(f27 + 2.9, 2.0, &refs).as_deref(),
            Some("27 × sleeper passing V/d (1000.0 Hz)")
        );
        assert!(name_for(f27 + 5.0, 2.0, &refs).is_none());
        let r27 = refs
            .iter()
            .find(|r| (r.frequency_hz - f27).abs() < 1e-9)
            .unwrap();
        assert!((r27.window_hz(2.0).unwrap() - 0.1 * v / 0.6).abs() < 1e-9);
        assert_eq!(r27.window_hz(6.2), None);
        // The 1st harmonic: 1 % of 37 Hz is below 1.5 Δf (3 Hz), a quarter
        // of the spacing (9.26 Hz) above it.
        assert_eq!(refs[0].window_hz(2.0), Some(3.0));
    }
}
