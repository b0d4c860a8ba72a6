#!/usr/bin/python3
"""undulate from Python, notebook style (docs/python.md). Run by the test suite:

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python_quickstart.py --out out/

1. load a bundled trial (the sea lamprey, data/lamprey), analyse it and plot its (w1, w2) loop;
2. build a model, compute its height function and plot it with a gait on top;
3. integrate the gait and sweep its flatness.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import undulate
import undulate.plot

parser = argparse.ArgumentParser()
parser.add_argument("--out", default="results/python_quickstart")
out = parser.parse_args().out
os.makedirs(out, exist_ok=True)

# %% 1. A bundled trial: tracks -> body wave
trial = os.path.join(undulate.data_dir, "lamprey")
analysis = undulate.analyze(os.path.join(trial, "lampreydata.csv"),
                            config=os.path.join(trial, "trial.toml"))
print(f"lamprey: xi = {analysis.xi:.3f} waves/BL, sigma = {analysis.sigma:.3f}, "
      f"{analysis.frequency_hz:.2f} Hz, {analysis.direction}, quality {analysis.quality}")
fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
undulate.plot.loop(analysis, ax=left)
undulate.plot.curvature(analysis, ax=right)
fig.tight_layout()
fig.savefig(os.path.join(out, "lamprey.png"), dpi=100)

# %% 2. A model: the serpenoid body on granular media, its height function H_x
model = undulate.Model.preset("serpenoid-granular", body={"elements": 32})
field = model.field(21)
gait = undulate.Gait.parse("ellipse:a=6,sigma=0.5,angle=45,direction=cw")
print(f"{model.name}: max |H_x| = {np.abs(field.height[:, :, 0]).max():.4f} on a "
      f"{len(field.r1)} x {len(field.r2)} grid")
# 32 elements keep the example quick; the field's convergence diagnostic (as field.json's, and
# a UserWarning above its 2 % tolerance) says what that costs.
d = field.discretisation
print(f"  H changes by {100 * max(d['height_error'].values()):.1f} % between {d['elements']} and "
      f"{d['refined_elements']} elements ({'converged' if d['converged'] else 'not converged'})")
fig, ax = plt.subplots(figsize=(5, 4))
undulate.plot.height(field, "x", gait=gait, ax=ax)
fig.savefig(os.path.join(out, "height_x.png"), dpi=100)

# %% 3. The gait's displacement, and a sweep over the loop's flatness
result = model.gait(gait, steps=200)
print(f"gait {gait.spec}: exact x = {result.exact[0]:.4f} BL/cycle, "
      f"Stokes x = {result.stokes[0]:.4f}")
sweep = undulate.sweep(model, gait, {"sigma": np.linspace(0, 1, 3)}, steps=100)
for row in sweep.data:
    print(f"  sigma = {row['sigma']:.2f}: exact x = {row['exact_x']:.4f} ({row['status']})")
