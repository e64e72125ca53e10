//! Spectra against closed forms and against scipy: Welch (every option
//! against `scipy.signal.welch` output stored once in
//! `tests/fixtures/welch_scipy.json`, made by `make_welch_fixture.py`),
//! the amplitude of a sine, white noise integrating to its variance,
//! Parseval, one-third-octave bands.
use std::f64::consts::PI;

use trackdyn::analysis::spectrum::{
    amplitude_spectrum, third_octave_bands, welch, Detrend, Scaling, WelchParams,
};

#[test]
fn welch_equals_scipy() {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/welch_scipy.json"),
    )
    .unwrap();
    let fx: serde_json::Value = serde_json::from_str(&text).unwrap();
    let fs = fx["fs"].as_f64().unwrap();
    let x: Vec<f64> = fx["x"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let cases = fx["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 6);
    for case in cases {
        let args = &case["args"];
        let mut p = WelchParams::new(args["nperseg"].as_u64().unwrap() as usize);
        if let Some(o) = args.get("noverlap") {
            p.noverlap = Some(o.as_u64().unwrap() as usize);
        }
        match args.get("detrend").and_then(|d| d.as_str()) {
            Some("linear") => p.detrend = Detrend::Linear,
            Some("none") => p.detrend = Detrend::None,
            _ => {}
        }
        if args.get("scaling").and_then(|s| s.as_str()) == Some("spectrum") {
            p.scaling = Scaling::Spectrum;
        }
        let got = welch(&x, fs, &p).unwrap();
        let f: Vec<f64> = case["frequency_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let want: Vec<f64> = case["psd"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(got.psd.len(), want.len(), "{}", case["name"]);
        let peak = want.iter().fold(0.0f64, |m, v| m.max(*v));
        let mut worst: f64 = 0.0;
        for k in 0..want.len() {
            assert!((got.frequency_hz[k] - f[k]).abs() < 1e-12 * fs);
            // Relative to each value, floored at 1e-6 of the peak (bins at
            // round-off level carry no digits worth comparing).
            let scale = want[k].abs().max(1e-6 * peak);
            worst = worst.max((got.psd[k] - want[k]).abs() / scale);
        }
        eprintln!(
            "{}: {} bins, largest relative difference {worst:.2e}",
            case["name"],
            want.len()
        );
        assert!(worst < 1e-10, "{}: {worst}", case["name"]);
    }
}

#[test]
fn a_sine_reads_its_amplitude_at_its_frequency() {
    let fs = 2048.0;
    let (a, f0) = (3.7, 100.0);
    let x: Vec<f64> = (0..4096)
        .map(|i| 0.5 + a * (2.0 * PI * f0 * i as f64 / fs + 0.4).sin())
        .collect();
    let (f, amp) = amplitude_spectrum(&x, fs);
    let k = (0..amp.len())
        .max_by(|&i, &j| amp[i].total_cmp(&amp[j]))
        .unwrap();
    assert!((f[k] - f0).abs() < 1e-9, "{}", f[k]);
    assert!((amp[k] / a - 1.0).abs() < 1e-9, "{}", amp[k]);
}

/// A deterministic uniform generator for the noise tests (SplitMix64).
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_add(0x9E3779B97F4A7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
            z ^= z >> 31;
            // Uniform on (−½, ½): variance 1/12.
            (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect()
}

#[test]
fn white_noise_integrates_to_its_variance_and_bands_add_up() {
    let fs = 1000.0;
    let x = noise(200_000, 7);
    let psd = welch(&x, fs, &WelchParams::new(1024)).unwrap();
    let total = psd.power_between(0.0, fs / 2.0);
    let var = 1.0 / 12.0;
    eprintln!("white noise: ∫PSD = {total:.6}, variance {var:.6}");
    assert!((total / var - 1.0).abs() < 0.01, "{total}");
    // Flat at σ²/(fs/2) = 1.667e-4 per Hz, within the estimate's scatter.
    let mean = psd.psd[10..500].iter().sum::<f64>() / 490.0;
    assert!((mean / (var / (fs / 2.0)) - 1.0).abs() < 0.01, "{mean}");
    // Bands 10 Hz … 400 Hz: their powers add to the power between the
    // lowest lower edge and the highest upper edge.
    let bands = third_octave_bands(&psd, 10.0, 400.0, 1.0);
    assert_eq!(bands.len(), 17, "10, 12.5, …, 400 Hz");
    let sum: f64 = bands.iter().map(|b| b.power).sum();
    let span = psd.power_between(bands[0].lower_hz, bands[16].upper_hz);
    assert!((sum / span - 1.0).abs() < 1e-12, "{sum} vs {span}");
    // White noise: power proportional to bandwidth (23.1 % of the centre).
    for b in &bands {
        let want = var / (fs / 2.0) * (b.upper_hz - b.lower_hz);
        assert!(
            (b.power / want - 1.0).abs() < 0.15,
            "{} Hz: {} vs {want}",
            b.nominal_hz,
            b.power
        );
    }
}

#[test]
fn a_pure_tone_lands_in_its_band_with_its_level() {
    let fs = 4096.0;
    let (a, f0) = (2.0, 250.0);
    let x: Vec<f64> = (0..(fs as usize * 20))
        .map(|i| a * (2.0 * PI * f0 * i as f64 / fs).sin())
        .collect();
    let psd = welch(&x, fs, &WelchParams::new(4096)).unwrap();
    let bands = third_octave_bands(&psd, 100.0, 1000.0, 1e-6);
    let loudest = bands
        .iter()
        .max_by(|a, b| a.power.total_cmp(&b.power))
        .unwrap();
    assert_eq!(loudest.nominal_hz, 250.0);
    // Mean square a²/2 = 2 N² → 10 log10(2 / 1e-12) = 123.01 dB re 1 µN.
    let want = 10.0 * (a * a / 2.0 / 1e-12f64).log10();
    eprintln!(
        "tone: {} dB in the {} Hz band, expected {want:.2}",
        loudest.level_db, loudest.nominal_hz
    );
    assert!((loudest.level_db - want).abs() < 0.01);
    // Parseval over all bins.
    assert!((psd.power_between(0.0, fs / 2.0) / (a * a / 2.0) - 1.0).abs() < 1e-9);
}
