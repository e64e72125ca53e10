//! FFT-based spectra of steady-state responses (realfft over rustfft).

use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// Periodic Hann window of length n (as scipy.signal.get_window("hann", n)).
pub fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
        .collect()
}

/// Frequency (Hz) of the largest spectral peak of `signal` sampled at `fs`
/// (Hz), above `min_hz`: mean removed, Hann window, zero-padded to 16× the
/// next power of two, refined by a parabola through the log-magnitudes of the
/// peak bin and its neighbours. Accurate to a small fraction of `fs/len`.
pub fn dominant_frequency(signal: &[f64], fs: f64, min_hz: f64) -> Option<f64> {
    let n = signal.len();
    if n < 8 {
        return None;
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let w = hann(n);
    let nfft = (n.next_power_of_two()) * 16;
    let mut buf = vec![0.0; nfft];
    for i in 0..n {
        buf[i] = (signal[i] - mean) * w[i];
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nfft);
    let mut spec = fft.make_output_vec();
    fft.process(&mut buf, &mut spec).ok()?;
    let df = fs / nfft as f64;
    let k0 = ((min_hz / df).ceil() as usize).max(1);
    let mag: Vec<f64> = spec.iter().map(|c| c.norm()).collect();
    let k = (k0..mag.len() - 1).max_by(|&a, &b| mag[a].total_cmp(&mag[b]))?;
    let (a, b, c) = (mag[k - 1].ln(), mag[k].ln(), mag[k + 1].ln());
    let denom = a - 2.0 * b + c;
    let shift = if denom.abs() > 0.0 {
        0.5 * (a - c) / denom
    } else {
        0.0
    };
    Some((k as f64 + shift) * df)
}

/// One-sided power spectral density by Welch's method with the conventions of
/// `scipy.signal.welch` defaults: periodic Hann window, `nperseg` samples per
/// segment, 50 % overlap, constant detrend per segment, density scaling
/// `1/(fs Σw²)`, every bin doubled except DC and (even nperseg) Nyquist.
/// Returns (frequencies in Hz, PSD in units²/Hz).
pub fn welch_psd(signal: &[f64], fs: f64, nperseg: usize) -> (Vec<f64>, Vec<f64>) {
    let nperseg = nperseg.min(signal.len()).max(2);
    let step = nperseg - nperseg / 2;
    let w = hann(nperseg);
    let scale = 1.0 / (fs * w.iter().map(|v| v * v).sum::<f64>());
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nperseg);
    let mut spec = fft.make_output_vec();
    let nbins = nperseg / 2 + 1;
    let mut psd = vec![0.0; nbins];
    let mut count = 0usize;
    let mut buf = vec![0.0; nperseg];
    let mut start = 0;
    while start + nperseg <= signal.len() {
        let seg = &signal[start..start + nperseg];
        let mean = seg.iter().sum::<f64>() / nperseg as f64;
        for i in 0..nperseg {
            buf[i] = (seg[i] - mean) * w[i];
        }
        fft.process(&mut buf, &mut spec).expect("fft length");
        for (p, c) in psd.iter_mut().zip(&spec) {
            *p += c.norm_sqr();
        }
        count += 1;
        start += step;
    }
    let last = if nperseg.is_multiple_of(2) {
        nbins - 1
    } else {
        nbins
    };
    for (k, p) in psd.iter_mut().enumerate() {
        *p *= scale / count.max(1) as f64;
        if k > 0 && k < last {
            *p *= 2.0;
        }
    }
    let freqs = (0..nbins).map(|k| k as f64 * fs / nperseg as f64).collect();
    (freqs, psd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dominant_frequency_of_a_sinusoid() {
        let fs = 10000.0;
        let f = 52.03;
        let s: Vec<f64> = (0..2000)
            .map(|i| 3.0 + (2.0 * PI * f * i as f64 / fs).sin())
            .collect();
        let est = dominant_frequency(&s, fs, 1.0).unwrap();
        // 2000 samples: bin width 5 Hz; interpolation gets well inside it.
        assert!((est / f - 1.0).abs() < 2e-3, "{est}");
    }

    #[test]
    fn welch_integrates_to_the_variance() {
        // Parseval: ∫ PSD df = mean square of a zero-mean sinusoid = A²/2.
        let fs = 1000.0;
        let a = 2.0;
        let s: Vec<f64> = (0..20000)
            .map(|i| a * (2.0 * PI * 62.5 * i as f64 / fs).sin())
            .collect();
        let (f, p) = welch_psd(&s, fs, 256);
        let df = f[1] - f[0];
        let power: f64 = p.iter().sum::<f64>() * df;
        assert!((power / (a * a / 2.0) - 1.0).abs() < 1e-3, "{power}");
        // The peak sits in the bin of 62.5 Hz (bin width 3.90625 Hz, exact bin 16).
        let k = (0..p.len()).max_by(|&i, &j| p[i].total_cmp(&p[j])).unwrap();
        assert_eq!(k, 16);
    }
}
