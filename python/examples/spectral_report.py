"""A spectral report on a rough track: the rough-track study (Table 5 wagon,
FRA class 4, moving window) run over 200 m, its Welch spectra with the
frequency-domain prediction, and the leading wheel's contact-force PSD
plotted against the prediction with matplotlib (Agg).

    python python/examples/spectral_report.py [OUT_DIR]
"""

import pathlib
import sys

import numpy as np

import trackdyn as td

ROOT = pathlib.Path(__file__).resolve().parents[2]
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python-examples")
out.mkdir(parents=True, exist_ok=True)

sc = td.Scenario.load(ROOT / "analyses" / "rough-track-fra4.toml", ["run.distance_m=200"])
report = td.spectrum(sc, out / "spectral-report", predict=True, points=400)
f_lo, f_hi = report["settings"]["f_min_hz"], report["settings"]["f_max_hz"]
for s in report["signals"]:
    print(f"{s['signal']:42s} rms {s['rms']:.4g} {s['unit']} over {f_lo:.1f}-{f_hi:.0f} Hz")

table = np.load(out / "spectral-report" / "spectrum.npy")
header = (out / "spectral-report" / "spectrum.csv").read_text().splitlines()[0].split(",")
pred = np.load(out / "spectral-report" / "prediction.npy")
pred_header = (out / "spectral-report" / "prediction.csv").read_text().splitlines()[0].split(",")
name = "contact_force_psd_n2_per_hz_w4"
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: report only")
else:
    fig, ax = plt.subplots(figsize=(6, 4))
    f = table[:, header.index("frequency_hz")]
    ax.loglog(f[1:], table[1:, header.index(name)], label="time domain (Welch)")
    ax.loglog(pred[:, 0], pred[:, pred_header.index(name)], label="frequency-domain prediction")
    ax.set_xlabel("Frequency (Hz)")
    ax.set_ylabel("Contact force PSD (N²/Hz)")
    ax.set_title("Leading wheel on FRA class 4 track, 80 km/h")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "spectral_report.png", dpi=150)
    print(f"wrote {out / 'spectral_report.png'}")
