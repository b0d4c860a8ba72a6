"""Prints the numbers of docs/claims.md (C2, C3) from the files scripts/claims_limbs.sh writes."""
import csv
import math
import sys
from pathlib import Path

import numpy as np


def table(path):
    lines = [line for line in open(path) if not line.startswith("#")]
    rows = list(csv.reader(lines))
    return rows[0], rows[1:]


def field(path):
    header, rows = table(path)
    data = np.array([[float(v) for v in row] for row in rows])
    return {name: data[:, k] for k, name in enumerate(header)}


def switch_normal(s, xi=0.65):
    """Unit normal of the girdle-phase switch line u = cos(2 pi xi s) w1 - sin(2 pi xi s) w2 = 0."""
    a = 2 * math.pi * xi * s
    return np.array([math.cos(a), -math.sin(a)])


def c2_stripes(out):
    limbless = field(out / "field-limbless" / "field.csv")
    w = np.stack([limbless["r1"], limbless["r2"]], axis=1)
    band = 1.0  # two contact widths (0.5 1/BL) either side of a switch line
    disk = np.linalg.norm(w, axis=1) <= 6.0  # where the loops of amplitude 6 lie
    fore = (np.abs(w @ switch_normal(0.0)) < band) & disk
    hind = (np.abs(w @ switch_normal(1.0)) < band) & disk
    print("## C2: where the limbs change the height function (H_x, 81 x 81 grid on [-8, 8]^2)\n")
    print("Shares of the integral of |H_x(model) - H_x(limbless)| over the disk |w| <= 6 that lie "
          f"within 1/BL of each switch line; the bands cover {fore.sum() / disk.sum():.2f} (fore, "
          f"w1 = 0) and {hind.sum() / disk.sum():.2f} (hind) of the disk.\n")
    print("| model | max abs H_x in the disk | max abs difference | share near the fore switch | "
          "share near the hind switch |")
    print("|---|---|---|---|---|")
    print(f"| limbless (xi 0.65) | {np.abs(limbless['H_x'][disk]).max():.4g} | - | - | - |")
    for model in ["lizard-kadwa", "lizard-fore-only", "lizard-hind-only"]:
        f = field(out / f"field-{model}" / "field.csv")
        diff = np.abs(f["H_x"] - limbless["H_x"])
        total = diff[disk].sum()
        print(f"| {model} | {np.abs(f['H_x'][disk]).max():.4g} | {diff[disk].max():.4g} | "
              f"{diff[fore].sum() / total:.2f} | {diff[hind].sum() / total:.2f} |")
    print()


def best_over_angle(path):
    header, rows = table(path)
    x = header.index("exact_x")
    angle = header.index("angle")
    ok = [r for r in rows if r[header.index("status")] == "ok"]
    best = max(ok, key=lambda r: float(r[x]))
    return float(best[x]), float(best[angle])


def c2_sigma(out):
    header, rows = table(out / "sigma-amplitude" / "sweep.csv")
    s, angle, x = header.index("sigma"), header.index("angle"), header.index("exact_x")
    print("## C2: forward displacement (BL/cycle) of clockwise ellipses, best orientation\n")
    print("| sigma | fixed amplitude a = 6: exact_x | angle (deg) | fixed path length: exact_x | "
          "angle (deg) |")
    print("|---|---|---|---|---|")
    best = {"amplitude": (-1, 0), "path": (-1, 0)}
    for sigma in sorted({float(r[s]) for r in rows}):
        sel = [r for r in rows if float(r[s]) == sigma]
        top = max(sel, key=lambda r: float(r[x]))
        path_x, path_angle = best_over_angle(out / f"sigma-path-{sigma:g}" / "sweep.csv")
        print(f"| {sigma:.1f} | {float(top[x]):.4f} | {float(top[angle]):.0f} | {path_x:.4f} | "
              f"{path_angle:.0f} |")
        best["amplitude"] = max(best["amplitude"], (float(top[x]), sigma))
        best["path"] = max(best["path"], (path_x, sigma))
    print(f"\nbest sigma at fixed amplitude: {best['amplitude'][1]:.1f} "
          f"({best['amplitude'][0]:.4f} BL/cycle); at fixed path length: {best['path'][1]:.1f} "
          f"({best['path'][0]:.4f} BL/cycle)\n")


def c3(out):
    header, rows = table(out / "gamma" / "sweep.csv")
    col = {name: header.index(name) for name in header}
    print("## C3: forward speed (BL/cycle) against gamma, clockwise circle r = 5\n")
    print("| limb length | gait (xi) | best gamma | speed | best gamma without tip-over | speed | "
          "speed at gamma = 0 | first tipped gamma |")
    print("|---|---|---|---|---|---|---|---|")
    for length in ["0.05", "0.17", "0.3"]:
        for xi, name in [("1", "pace"), ("0.75", "lateral sequence"), ("0.5", "trot")]:
            sel = [r for r in rows
                   if r[col["limbs.length"]] == length and r[col["body.spatial_frequency"]] == xi]
            points = [(float(r[col["limbs.gamma"]]), float(r[col["exact_x"]]),
                       float(r[col["tipover_fraction"]])) for r in sel]
            best = max(points, key=lambda p: p[1])
            upright = [p for p in points if p[2] == 0.0]
            best_upright = max(upright, key=lambda p: p[1])
            tipped = [p[0] for p in points if p[2] > 0.0]
            first = f"{min(tipped):.2f}" if tipped else "none"
            print(f"| {float(length):.2f} | {name} ({xi}) | {best[0]:.2f} | {best[1]:.4f} | "
                  f"{best_upright[0]:.2f} | {best_upright[1]:.4f} | {points[0][1]:.4f} | {first} |")
    print()


if __name__ == "__main__":
    out = Path(sys.argv[1])
    c2_stripes(out)
    c2_sigma(out)
    c3(out)
