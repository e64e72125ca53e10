"""A Monte Carlo exceedance plot: the largest contact force of the
rough-track study over 24 roughness realisations (the seed of the profile
drawn per run, on every core), and its empirical exceedance probability
with the fitted Gumbel distribution (matplotlib, Agg).

    python python/examples/montecarlo_exceedance.py [OUT_DIR]
"""

import math
import pathlib
import sys

import numpy as np

import trackdyn as td

ROOT = pathlib.Path(__file__).resolve().parents[2]
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python-examples")
out.mkdir(parents=True, exist_ok=True)

sc = td.Scenario.load(ROOT / "analyses" / "rough-track-fra4.toml", ["run.distance_m=60"])
stats = td.montecarlo(sc, out / "montecarlo", 24, seed=7)
runs = stats["table"]  # runs.npy, a structured array: one record per run
x = np.sort(runs["max_contact_force_n"]) / 1e3  # kN
p = 1.0 - (np.arange(1, len(x) + 1) - 0.5) / len(x)
q = stats["quantities"][0]
print(f"{q['quantity']}: mean {q['summary']['mean']['value'] / 1e3:.2f} kN over {len(x)} runs")
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: statistics only")
else:
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy(x, p, "o", label="realisations")
    g = q["summary"].get("gumbel")
    if g:
        xs = np.linspace(x[0], x[-1], 100)
        mu, beta = g["location"] / 1e3, g["scale"] / 1e3
        ax.semilogy(xs, [1 - math.exp(-math.exp(-(v - mu) / beta)) for v in xs], label="Gumbel fit")
    ax.set_xlabel("Largest contact force of a run (kN)")
    ax.set_ylabel("Probability of exceedance (-)")
    ax.set_title("Rough-track study, 24 roughness realisations")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "montecarlo_exceedance.png", dpi=150)
    print(f"wrote {out / 'montecarlo_exceedance.png'}")
