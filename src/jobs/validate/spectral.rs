//! Spectra and roughness: generated profiles against their spectra, Welch
//! against scipy, and the time domain against the frequency-domain
//! prediction (one wavelength, and band by band on random roughness).

use std::f64::consts::PI;

use super::spec;
use super::{Ctx, Outcome};
use crate::analysis::prediction::transfer;
use crate::analysis::response_spectra::{complete, SpectralOptions};
use crate::error::{Error, Result};
use crate::model::excitation::profile::{Generation, Method};
use crate::model::excitation::roughness::Spectrum;
use crate::plot::{Chart, Figure};
use crate::report::validation::{sig, Check, Tolerance};
use crate::results::channel::Channel;
use crate::results::spectra::SpectrumRecorder;
use crate::scenario::Scenario;
use crate::signal::spectrum::{sine_amplitude, welch, welch_psd, Detrend, Scaling, WelchParams};

/// The rms of generated profiles (over seeds) against `√∫S dΩ` over the
/// band, for three spectra and both methods; the Welch PSD of a long FRA 4
/// profile against S(Ω) octave by octave (and its figure).
pub(super) fn roughness(ctx: &Ctx) -> Result<Outcome> {
    let seeds = if ctx.quick { 8 } else { 20 };
    let mut checks = Vec::new();
    // Every named spectrum over its stated band, phases random (the FFT's
    // amplitudes then give the band's variance up to the discretisation
    // of the integral): 200 longest wavelengths long, 5 samples to the
    // shortest.
    for name in [
        "fra1",
        "fra2",
        "fra3",
        "fra4",
        "fra5",
        "fra6",
        "german_low",
        "german_high",
        "iso3095",
    ] {
        let s = Spectrum::named(name)?;
        let band = s.natural_band_m();
        let g = Generation::new(s.clone(), band, 200.0 * band.1, band.0 / 5.0, 1);
        g.validate("validate")?;
        checks.push(Check::new(
            spec(
                "roughness",
                &format!("{name}: rms of a profile over its stated band"),
                "rms (m)",
                SOURCES,
            ),
            g.generate().rms(),
            Some(s.variance(band.0, band.1).sqrt()),
            format!("√∫S(Ω) dΩ over {}–{} m", sig(band.0), sig(band.1)),
            Tolerance::Relative { of: 0.01 },
        ));
    }
    // Random amplitudes, and the direct sum of cosines: over seeds.
    for (name, band, amps, method) in [
        ("fra4", (1.524, 30.0), false, Method::Fft),
        ("german_low", (1.0, 80.0), true, Method::Fft),
        ("fra6", (2.0, 30.0), false, Method::Cosines),
    ] {
        let s = Spectrum::named(name)?;
        let target = s.variance(band.0, band.1).sqrt();
        let mut mean_sq = 0.0;
        for seed in 0..seeds {
            let mut g = Generation::new(s.clone(), band, 5000.0, 0.1, seed);
            g.random_amplitudes = amps;
            g.method = method;
            g.validate("validate")?;
            mean_sq += g.generate().rms().powi(2) / seeds as f64;
        }
        checks.push(Check::new(
            spec(
                "roughness",
                &format!("{name}, {method:?}, random amplitudes {amps}: rms over {seeds} profiles of 5 km"),
                "rms (m)",
                SOURCES,
            ),
            mean_sq.sqrt(),
            Some(target),
            format!("√∫S(Ω) dΩ over {}–{} m", band.0, band.1),
            Tolerance::Relative { of: 0.03 },
        ));
    }
    let s = Spectrum::named("fra4")?;
    let (dx, band) = (0.1, (1.5, 24.0));
    let mut g = Generation::new(s.clone(), band, 20_000.0, dx, 7);
    g.random_amplitudes = true;
    let p = g.generate();
    let (n, gpsd) = welch_psd(&p.depth, 1.0 / dx, 4096);
    let mut worst: f64 = 0.0;
    let mut lam = band.0;
    while lam * 2.0 <= band.1 * 1.0001 {
        let (lo, hi) = (1.0 / (2.0 * lam), 1.0 / lam);
        let bins: Vec<usize> = (0..n.len()).filter(|&k| n[k] >= lo && n[k] < hi).collect();
        let est: f64 = bins.iter().map(|&k| gpsd[k] / (2.0 * PI)).sum::<f64>() / bins.len() as f64;
        let want: f64 =
            bins.iter().map(|&k| s.psd(2.0 * PI * n[k])).sum::<f64>() / bins.len() as f64;
        worst = worst.max((est / want - 1.0).abs());
        lam *= 2.0;
    }
    checks.push(Check::new(
        spec(
            "roughness",
            "fra4: Welch PSD of a 20 km profile, worst octave of 1.5–24 m",
            "|Welch / S(Ω) − 1| (1)",
            "the spectrum's formula (Hamid & Yang 1981)",
        ),
        worst,
        None,
        "S(Ω) averaged over the octave's bins",
        Tolerance::AtMost { limit: 0.10 },
    ));
    let keep: Vec<usize> = (1..n.len())
        .filter(|&k| n[k] >= 1.0 / band.1 && n[k] <= 1.0 / band.0)
        .collect();
    let omega: Vec<f64> = keep.iter().map(|&k| 2.0 * PI * n[k]).collect();
    let chart = Chart::new(
        "FRA 4 profile: PSD against the spectrum",
        "wavenumber Ω (rad/m)",
        "S(Ω) (m²/(rad/m))",
    )
    .with(
        "Welch, 20 km profile",
        &omega,
        &keep
            .iter()
            .map(|&k| gpsd[k] / (2.0 * PI))
            .collect::<Vec<_>>(),
    )
    .with(
        "FRA class 4",
        &omega,
        &omega.iter().map(|&o| s.psd(o)).collect::<Vec<_>>(),
    )
    .log(true, true);
    Ok((
        checks,
        vec![(
            "roughness_psd".into(),
            Figure::new(&chart.title.clone(), vec![chart]),
        )],
    ))
}

/// Where the roughness spectra's formulas come from.
const SOURCES: &str =
    "the spectrum's formula (FRA: Hamid & Yang 1981; German: Zhai 2004; EN ISO 3095:2013 Fig. 2)";

const WELCH_FIXTURE: &str = include_str!("../../../tests/fixtures/welch_scipy.json");

/// Welch (every option) against `scipy.signal.welch` output stored once
/// (`tests/fixtures/welch_scipy.json`, made by `make_welch_fixture.py`):
/// the worst relative difference over the bins above 1e-6 of the peak.
pub(super) fn welch_scipy(_ctx: &Ctx) -> Result<Vec<Check>> {
    let bad = |what: &str| Error::Message(format!("the Welch fixture has no {what}"));
    let fx: serde_json::Value =
        serde_json::from_str(WELCH_FIXTURE).map_err(|e| Error::Message(e.to_string()))?;
    let floats = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
            .unwrap_or_default()
    };
    let fs = fx["fs"].as_f64().ok_or_else(|| bad("fs"))?;
    let x = floats(&fx["x"]);
    let mut checks = Vec::new();
    for case in fx["cases"].as_array().ok_or_else(|| bad("cases"))? {
        let args = &case["args"];
        let mut p =
            WelchParams::new(args["nperseg"].as_u64().ok_or_else(|| bad("nperseg"))? as usize);
        if let Some(o) = args.get("noverlap").and_then(|o| o.as_u64()) {
            p.noverlap = Some(o as usize);
        }
        match args.get("detrend").and_then(|d| d.as_str()) {
            Some("linear") => p.detrend = Detrend::Linear,
            Some("none") => p.detrend = Detrend::None,
            _ => {}
        }
        if args.get("scaling").and_then(|s| s.as_str()) == Some("spectrum") {
            p.scaling = Scaling::Spectrum;
        }
        let got = welch(&x, fs, &p)?;
        let want = floats(&case["psd"]);
        let peak = want.iter().fold(0.0f64, |m, v| m.max(*v));
        let worst = if got.psd.len() == want.len() {
            (0..want.len())
                .map(|k| (got.psd[k] - want[k]).abs() / want[k].abs().max(1e-6 * peak))
                .fold(0.0, f64::max)
        } else {
            f64::INFINITY
        };
        checks.push(Check::new(
            spec(
                "spectra",
                &format!(
                    "Welch against scipy: {}",
                    case["name"].as_str().unwrap_or("?")
                ),
                "largest relative difference (1)",
                "scipy.signal.welch 1.x, tests/fixtures/welch_scipy.json",
            ),
            worst,
            None,
            format!("{} bins", want.len()),
            Tolerance::AtMost { limit: 1e-10 },
        ));
    }
    Ok(checks)
}

/// Example 1's wheel on a track of the same support per metre with
/// sleepers every 0.1 m, on the moving window, over one sine wavelength
/// (20 µm): the steady contact-force amplitude against `|T(V/λ)|` × the
/// amplitude (the moving-irregularity model is exact here but for the
/// contact's nonlinearity and the discrete supports).
pub(super) fn one_wavelength(ctx: &Ctx) -> Result<Vec<Check>> {
    let dir = ctx.scratch.join("sine");
    let (d, a) = (0.1, 2e-5);
    let mut checks = Vec::new();
    for lambda in [0.6, 0.25] {
        let sc = super::cases::dense_sine_track(
            &ctx.analysis("dong-1994"),
            d,
            lambda,
            a,
            &dir.join(format!("sine-{lambda}.csv")),
        )?;
        let sim = sc.build()?;
        let v = sc.speed_m_per_s();
        let f = v / lambda;
        let out = sim.run(&mut [])?;
        let t = out.history.column("time_s").unwrap_or_default();
        let p = out.history.column("contact_force_n_w1").unwrap_or_default();
        let k0 = t.partition_point(|&x| x <= 0.3);
        let measured = sine_amplitude(&t[k0..], &p[k0..], f);
        let tr = transfer(&sim.system, v, &[f], 8)?;
        let predicted = tr.contact_force[0][0].sqrt() * a;
        checks.push(Check::new(
            spec(
                "spectra",
                &format!("one wavelength λ = {lambda} m ({f:.1} Hz) on a dense track"),
                "contact-force amplitude (N)",
                "frequency-domain prediction: moving-irregularity model (Grassie et al. 1982)",
            ),
            measured,
            Some(predicted),
            "|T(V/λ)| × 20 µm, averaged over 8 positions in a bay",
            Tolerance::Relative { of: 0.02 },
        ));
    }
    Ok(checks)
}

/// Example 1 on a window over German low-disturbance roughness 0.05–2 m:
/// the rms off the sleeper-passing lines and every one-third-octave band
/// of 20–1000 Hz (but the one holding the pinned–pinned frequency, which a
/// moving wheel excites less than the position-averaged prediction: Nordborg
/// 1998) against the prediction.
pub(super) fn bands(ctx: &Ctx) -> Result<Outcome> {
    let distance = if ctx.quick { 150.0 } else { 400.0 };
    let text = crate::scenario::read_limited(&ctx.analysis("dong-1994"), 1 << 20)?
        .replace("sleepers = 100\n", "window = true\n")
        .replace("duration_s = 0.5 ", &format!("distance_m = {distance}\n# was: duration_s = 0.5 "))
        .replace(
            "[output]",
            "[[excitation]]\nkind = \"roughness\"\nspectrum = \"german_low\"\nband_m = [0.05, 2.0]\nseed = 3\n\n[output]",
        );
    let sc = Scenario::from_toml_str(&text, &[], "validation bands")?;
    let sim = sc.build()?;
    let sys = &sim.system;
    let inputs = sc.spectral_inputs()?;
    let options = SpectralOptions {
        signals: vec![
            Channel::ContactForce { wheel: 0.into() },
            Channel::WheelAcceleration { wheel: 0.into() },
            Channel::RailDisplacement { wheel: 0.into() },
        ],
        predict_points: Some(if ctx.quick { 600 } else { 2000 }),
        moving_window: true,
        ..Default::default()
    };
    let dt = sim.settings.newmark.dt;
    let duration = sim.settings.steps as f64 * dt;
    let settings = options.settings(sys, &inputs, duration, dt)?;
    let mut rec = SpectrumRecorder::new(
        options.channels(sys, sim.settings.monitor_sleeper),
        settings.settle_s,
        dt,
        1,
        WelchParams::new(settings.nperseg),
    )?;
    sim.run(&mut [&mut rec])?;
    let (r, _) = complete(sys, &inputs, &options, settings, rec.finish())?;
    let pinned = r
        .references
        .iter()
        .find(|x| x.name.starts_with("pinned-pinned"))
        .map(|x| x.frequency_hz)
        .unwrap_or(f64::NAN);
    let source =
        "frequency-domain prediction from the roughness spectrum (trackdyn's, Grassie et al. 1982)";
    let mut checks = Vec::new();
    let mut figures = Vec::new();
    for c in &r.comparisons {
        checks.push(Check::new(
            spec(
                "spectra",
                &format!("{}: rms off the lines, {distance} m", c.signal),
                "time / prediction (1)",
                source,
            ),
            c.rms_time_domain_off_lines / c.rms_predicted_off_lines,
            Some(1.0),
            format!("{:.1}–{:.0} Hz", c.f_lo_hz, c.f_hi_hz),
            Tolerance::Relative { of: 0.10 },
        ));
        let mut worst: f64 = 0.0;
        let mut compared = 0;
        let (mut f, mut ratio) = (Vec::new(), Vec::new());
        let mut left_out = None;
        for b in &c.bands {
            let lower = b.nominal_hz * 2f64.powf(-1.0 / 6.0);
            let upper = b.nominal_hz * 2f64.powf(1.0 / 6.0);
            let holds_pinned = lower <= pinned && pinned < upper;
            if let Some(x) = b.ratio_off_lines {
                f.push(b.nominal_hz);
                ratio.push(x);
                if holds_pinned {
                    left_out = Some((b.nominal_hz, x));
                }
                if (20.0..=1000.0).contains(&b.nominal_hz) && !holds_pinned {
                    worst = worst.max((x - 1.0).abs());
                    compared += 1;
                }
            }
        }
        checks.push(Check::new(
            spec(
                "spectra",
                &format!(
                    "{}: worst of {compared} one-third-octave bands 20–1000 Hz",
                    c.signal
                ),
                "|time / prediction − 1| (1)",
                source,
            ),
            if compared >= 10 { worst } else { f64::NAN },
            None,
            format!("off the lines; the band of the pinned–pinned mode ({pinned:.0} Hz) left out"),
            Tolerance::AtMost { limit: 0.25 },
        ));
        if c.signal.starts_with("contact_force") {
            let one = vec![1.0; f.len()];
            let mut chart = Chart::new(
                "Contact force: time domain over prediction by band",
                "band centre (Hz)",
                "time / prediction (1)",
            )
            .with_markers("off the sleeper-passing lines", &f, &ratio)
            .with("equal", &f, &one)
            .log(true, false);
            if let Some((fb, x)) = left_out {
                chart = chart.annotate(fb, x, "pinned–pinned band, left out");
            }
            figures.push((
                "bands_contact_force".into(),
                Figure::new(&chart.title.clone(), vec![chart]),
            ));
        }
    }
    Ok((checks, figures))
}
