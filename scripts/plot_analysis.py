#!/usr/bin/python3
"""Draws `undulate analyze` results: kappa(s, t) measured and rebuilt from the fitted ellipse
(paper Fig. 3a), and the (w1, w2) loop with its ellipse.

Usage: /usr/bin/python3 scripts/plot_analysis.py DIR   ->  DIR/curvature.png, DIR/shape.png
"""
import json
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as missing:
    sys.exit("%s: needs Debian's python3-matplotlib and python3-numpy (%s)"
             % (os.path.basename(sys.argv[0]), missing))
except Exception as broken:  # an installed but failing matplotlib/numpy: say what failed
    sys.exit("%s: importing matplotlib/numpy failed: %s: %s"
             % (os.path.basename(sys.argv[0]), type(broken).__name__, broken))


def read_table(path):
    with open(path) as handle:
        lines = [line for line in handle if not line.startswith("#")]
    names = lines[0].strip().split(",")
    return names, np.genfromtxt(lines[1:], delimiter=",", ndmin=2)


def save(fig, folder, name):
    temporary = os.path.join(folder, "." + name + ".tmp")
    fig.savefig(temporary, dpi=110, format="png")
    os.replace(temporary, os.path.join(folder, name))


def main():
    folder = sys.argv[1]
    summary = json.load(open(os.path.join(folder, "summary.json")))
    names, measured = read_table(os.path.join(folder, "curvature.csv"))
    _, rebuilt = read_table(os.path.join(folder, "curvature_reconstructed.csv"))
    s = [float(n.split("kappa_s")[1]) for n in names[2:]]
    time = measured[:, 1]
    bound = np.nanpercentile(np.abs(measured[:, 2:]), 98) or 1.0
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True, sharey=True)
    for ax, data, title in [(axes[0], measured, "measured"),
                            (axes[1], rebuilt, "from the fitted ellipse (R² = %.2f)"
                             % summary["r2_ellipse"]["value"])]:
        image = ax.imshow(data[:, 2:], origin="lower", aspect="auto", cmap="RdBu_r",
                          extent=[s[0], s[-1], time[0], time[-1]], vmin=-bound, vmax=bound)
        ax.set_title("κ(s, t) " + title)
        ax.set_xlabel("s (BL)")
    axes[0].set_ylabel("time (s)")
    fig.colorbar(image, ax=axes, label="κ (1/BL)")
    save(fig, folder, "curvature.png")

    names, shape = read_table(os.path.join(folder, "shape.csv"))
    usable = shape[:, 4] > 0
    fig, ax = plt.subplots(figsize=(5, 5), constrained_layout=True)
    ax.plot(shape[usable, 2], shape[usable, 3], ".", ms=3, alpha=0.5, label="frames")
    ax.plot(shape[:, 5], shape[:, 6], "-", color="orange", lw=2, label="fitted ellipse")
    ax.legend(loc="upper right")
    xi = summary["xi"]["value"]
    ax.set_title("ξ = %.3f, σ = %.2f (ellipse %.2f), %s" % (
        xi, summary["sigma"]["value"], summary["sigma_ellipse"]["value"], summary["direction"]))
    ax.set_xlabel("w1 (1/BL)")
    ax.set_ylabel("w2 (1/BL)")
    ax.set_aspect("equal", "datalim")
    save(fig, folder, "shape.png")


if __name__ == "__main__":
    try:
        main()
    except Exception as error:  # one line for undulate's message, not a traceback
        sys.exit("%s: %s: %s" % (os.path.basename(sys.argv[0]), type(error).__name__, error))
