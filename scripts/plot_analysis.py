#!/usr/bin/python3
"""Draws `undulate analyze` results with undulate.plot.analysis_figures: kappa(s, t) measured and
rebuilt from the fitted ellipse (paper Fig. 3a), and the (w1, w2) loop with its ellipse.

Usage: /usr/bin/python3 scripts/plot_analysis.py DIR   ->  DIR/curvature.png, DIR/shape.png
"""
import json
import os
import sys
from types import SimpleNamespace

from plot_common import np, plot, read_table  # exits with one line when matplotlib is missing


def main():
    folder = sys.argv[1]
    with open(os.path.join(folder, "summary.json")) as handle:
        summary = json.load(handle)
    names, measured = read_table(os.path.join(folder, "curvature.csv"))
    _, rebuilt = read_table(os.path.join(folder, "curvature_reconstructed.csv"))
    _, shape = read_table(os.path.join(folder, "shape.csv"))
    # The fields of undulate.Analysis that the figures use, from the result files.
    analysis = SimpleNamespace(
        summary=summary, s=np.array([float(n.split("kappa_s")[1]) for n in names[2:]]),
        time=measured[:, 1], curvature=measured[:, 2:], curvature_ellipse=rebuilt[:, 2:],
        usable=shape[:, 4] > 0, shape=shape[:, 2:4], shape_ellipse=shape[:, 5:7])
    plot.analysis_figures(analysis, folder)


if __name__ == "__main__":
    try:
        main()
    except Exception as error:  # one line for undulate's message, not a traceback
        sys.exit("%s: %s: %s" % (os.path.basename(sys.argv[0]), type(error).__name__, error))
