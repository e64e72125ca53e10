//! Random profiles against their target spectra: rms, Welch PSD by octave,
//! Gaussian values, reproducibility; the spectra's unit conventions.
use std::f64::consts::PI;

use statrs::distribution::Normal;
use statrs::stats_tests::ks_test::{ks_onesample, KSOneSampleAlternativeMethod};
use statrs::stats_tests::NaNPolicy;
use trackdyn::analysis::spectrum::welch_psd;
use trackdyn::model::excitation::profile::{Generation, Method};
use trackdyn::model::excitation::roughness::Spectrum;

fn generation(spectrum: &str, band: (f64, f64), length: f64, dx: f64, seed: u64) -> Generation {
    Generation::new(Spectrum::named(spectrum).unwrap(), band, length, dx, seed)
}

#[test]
fn rms_matches_the_spectrum_over_the_band() {
    for (name, band, amps, method) in [
        ("fra4", (1.524, 30.0), false, Method::Fft),
        ("german_low", (1.0, 80.0), true, Method::Fft),
        ("fra6", (2.0, 30.0), false, Method::Cosines),
    ] {
        let target = Spectrum::named(name)
            .unwrap()
            .variance(band.0, band.1)
            .sqrt();
        let mut mean_sq = 0.0;
        for seed in 0..20 {
            let mut g = generation(name, band, 5000.0, 0.1, seed);
            g.random_amplitudes = amps;
            g.method = method;
            g.validate("test").unwrap();
            let p = g.generate();
            mean_sq += p.rms().powi(2) / 20.0;
        }
        let rms = mean_sq.sqrt();
        eprintln!("{name} {method:?} random amplitudes {amps}: rms {rms:.4e} m, target sqrt(∫S) {target:.4e} m");
        assert!(
            (rms / target - 1.0).abs() < 0.03,
            "{name}: {rms} vs {target}"
        );
    }
}

#[test]
fn welch_estimate_matches_the_target_in_every_octave() {
    let s = Spectrum::named("fra4").unwrap();
    let (dx, band) = (0.1, (1.5, 24.0));
    let mut g = generation("fra4", band, 20_000.0, dx, 7);
    g.random_amplitudes = true;
    let p = g.generate();
    // Welch in cycles/m: G(n) one-sided, S(Ω) = G/(2π).
    let (n, gpsd) = welch_psd(&p.depth, 1.0 / dx, 4096);
    let mut lam = band.0;
    while lam * 2.0 <= band.1 * 1.0001 {
        let (n_lo, n_hi) = (1.0 / (2.0 * lam), 1.0 / lam);
        let bins: Vec<usize> = (0..n.len())
            .filter(|&k| n[k] >= n_lo && n[k] < n_hi)
            .collect();
        let est: f64 = bins.iter().map(|&k| gpsd[k] / (2.0 * PI)).sum::<f64>() / bins.len() as f64;
        let want: f64 =
            bins.iter().map(|&k| s.psd(2.0 * PI * n[k])).sum::<f64>() / bins.len() as f64;
        eprintln!(
            "octave {:.2}–{:.2} m ({} bins): Welch/target {:.3}",
            lam,
            2.0 * lam,
            bins.len(),
            est / want
        );
        assert!(
            (est / want - 1.0).abs() < 0.10,
            "octave {lam}–{} m",
            2.0 * lam
        );
        lam *= 2.0;
    }
}

#[test]
fn values_are_gaussian() {
    // Independent draws: the profile at four points 250 m apart (beyond any
    // correlation of the 1.5–30 m band), over 400 seeds, random phases only.
    let band = (1.524, 30.0);
    let sigma = Spectrum::named("fra4")
        .unwrap()
        .variance(band.0, band.1)
        .sqrt();
    let mut z = Vec::new();
    for seed in 0..400 {
        let p = generation("fra4", band, 800.0, 0.1, 1000 + seed).generate();
        for k in 0..4 {
            z.push(p.depth[k * 2500] / sigma);
        }
    }
    let (d, pvalue) = ks_onesample(
        z,
        &Normal::new(0.0, 1.0).unwrap(),
        KSOneSampleAlternativeMethod::TwoSidedAsymptotic,
        NaNPolicy::Error,
    )
    .unwrap();
    eprintln!("KS against N(0, σ²): D = {d:.4}, p = {pvalue:.3}");
    assert!(pvalue > 0.01);
}

#[test]
fn the_same_seed_gives_the_same_bytes_on_any_thread_count() {
    let g = generation("german_high", (0.5, 80.0), 500.0, 0.01, 42);
    let a = g.generate();
    let b = g.generate();
    assert_eq!(
        a.depth.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.depth.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    let c = generation("german_high", (0.5, 80.0), 500.0, 0.01, 43).generate();
    assert!(a.depth != c.depth);
    // Another stream of the same seed is another profile.
    let mut d = g.clone();
    d.stream = 1;
    assert!(d.generate().depth != a.depth);
    // Inside rayon pools of 1 and 2 threads: identical.
    let gen_in = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| g.generate())
    };
    assert_eq!(gen_in(1).depth, a.depth);
    assert_eq!(gen_in(2).depth, a.depth);
}

#[test]
fn trackdyn_roughness_writes_the_profile_a_run_uses() {
    // The resolved scenario of a rough-track run names where its profile
    // starts, how long it is, its spacing, band and seed; `trackdyn
    // roughness` with those values writes the profile the wheels ran over.
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("analyses/rough-track-fra4.toml");
    let sc = trackdyn::scenario::Scenario::load(&path, &["run.distance_m=20".into()]).unwrap();
    let resolved = sc.resolved();
    let Some(trackdyn::model::excitation::ExcitationSpec::Roughness {
        start_m: Some(start),
        length_m: Some(length),
        spacing_m: Some(dx),
        band_m: Some(band),
        seed,
        ..
    }) = resolved.model.excitations.first().cloned()
    else {
        panic!("the resolved roughness names its stretch, spacing and band");
    };
    let sim = sc.build().unwrap();
    let out = std::env::temp_dir().join(format!("trackdyn-rough-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(["roughness", "--spectrum", "fra4", "--quiet", "--out"])
        .arg(&out)
        .args([
            "--start-m",
            &start.to_string(),
            "--length-m",
            &length.to_string(),
        ])
        .args(["--dx-m", &dx.to_string(), "--seed", &seed.to_string()])
        .args(["--band-m", &format!("{}:{}", band[0], band[1])])
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(out.join("profile.csv")).unwrap();
    let mut worst: f64 = 0.0;
    let mut n = 0;
    let mut sq = 0.0;
    for line in text.lines().skip(1) {
        let (x, z) = line.split_once(',').unwrap();
        let (x, z): (f64, f64) = (x.parse().unwrap(), z.parse().unwrap());
        // Inside the stretch (the last sample is where the profile ends).
        if x < start + length - dx {
            worst = worst.max((sim.system.irregularity_at(0, x) - z).abs());
            sq += z * z;
            n += 1;
        }
    }
    let rms = (sq / n as f64).sqrt();
    eprintln!("{n} samples from {start} m: largest difference {worst:.3e} m, rms {rms:.3e} m");
    assert!(n > 100);
    assert!(worst < 1e-8 * rms, "{worst} vs rms {rms}");
    let _ = std::fs::remove_dir_all(&out);
}
