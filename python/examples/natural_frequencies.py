"""A natural-frequency study: the coupled system's named modes of Example 2
(Newton & Clark's wagon and track) against the pad stiffness, each mode
followed from point to point by its shape (trackdyn's mode tracking, not by
its label), plotted with matplotlib (Agg, no display needed).

    python python/examples/natural_frequencies.py [OUT_DIR]
"""

import pathlib
import sys

import numpy as np

import trackdyn as td

ROOT = pathlib.Path(__file__).resolve().parents[2]
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python-examples")
out.mkdir(parents=True, exist_ok=True)

pads = np.geomspace(50e6, 1000e6, 9)  # N/m
# The sweep runs the points in parallel and tracks every mode by its shape
# (MAC) from one stiffness to the next: sweep.csv has one column per family.
res = td.sweep(
    ROOT / "analyses" / "newton-clark-1979.toml",
    out / "pad-sweep",
    ["pad.stiffness_n_per_m=" + ",".join(f"{k:.6g}" for k in pads)],
    analysis="modes",
)
table = res["table"]  # sweep.npy, a structured array: sweep.csv's columns
families = {"P2 (wheelset on track)": "p2_hz", "rail on pads": "rail_on_pads_hz", "pinned-pinned": "pinned_pinned_hz"}
k = table["pad.stiffness_n_per_m"]
for i in range(len(k)):
    text = ", ".join(f"{name} {table[col][i]:7.1f} Hz" for name, col in families.items())
    print(f"pads {k[i] / 1e6:7.1f} MN/m: {text}")
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: table only")
else:
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, col in families.items():
        ax.semilogx(k / 1e6, table[col], "o-", label=name)
    ax.set_xlabel("Pad stiffness (MN/m)")
    ax.set_ylabel("Natural frequency (Hz)")
    ax.set_title("Example 2: named modes against the pad stiffness")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "natural_frequencies.png", dpi=150)
    print(f"wrote {out / 'natural_frequencies.png'}")
