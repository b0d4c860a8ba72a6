#!/usr/bin/python3
"""Writes the tracks file of the kinematics timing (docs/performance.md, scripts/timing.sh): a
single-animal DeepLabCut CSV of a synthetic undulating body, the same wave as undulate's
make_synthetic_trial (kappa(s, t) = w1 sin 2 pi xi s + w2 cos 2 pi xi s, xi = 0.8, (w1, w2) on an
ellipse of flatness 0.5 at 2 Hz, 150 fps, 400 px per BL, video y down), with 1 % BL position
noise and 2 % dropouts (likelihood 0.1, displaced). Seeded: the same bytes on every run.

Usage: /usr/bin/python3 scripts/bench_tracks.py OUT.csv [FRAMES [POINTS]]
"""
import sys

import numpy as np


def body_points(w1, w2, xi, points, fine=2000):
    """Marker positions (points x 2, BL) of the curvature-basis body, centred, mean heading 0."""
    omega = 2 * np.pi * xi
    s = np.linspace(0.0, 1.0, fine + 1)
    theta = w1 * (1 - np.cos(omega * s)) / omega + w2 * np.sin(omega * s) / omega
    theta -= np.trapz(theta, s)
    step = -0.5 / fine * np.stack([np.cos(theta[:-1]) + np.cos(theta[1:]),
                                   np.sin(theta[:-1]) + np.sin(theta[1:])], axis=1)
    body = np.vstack([[0.0, 0.0], np.cumsum(step, axis=0)])
    body -= body.mean(axis=0)
    return body[np.rint(np.arange(points) * fine / (points - 1)).astype(int)]


def main():
    out = sys.argv[1]
    frames = int(sys.argv[2]) if len(sys.argv) > 2 else 10000
    points = int(sys.argv[3]) if len(sys.argv) > 3 else 21
    xi, amplitude, sigma, orientation = 0.8, 6.0, 0.5, np.radians(30.0)
    frequency, fps, speed, pixels, noise, dropout = 2.0, 150.0, 0.3, 400.0, 0.01, 0.02
    rng = np.random.default_rng(1)
    rotation = np.array([[np.cos(orientation), -np.sin(orientation)],
                         [np.sin(orientation), np.cos(orientation)]])
    names = ["p%d" % (p + 1) for p in range(points)]
    lines = ["scorer" + ",DLC_resnet50_benchJan1shuffle1_100000" * (3 * points),
             "bodyparts" + "".join(",%s,%s,%s" % (n, n, n) for n in names),
             "coords" + ",x,y,likelihood" * points]
    for f in range(frames):
        phase = 2 * np.pi * frequency * f / fps
        # Clockwise in (w1, w2): a head-to-tail wave.
        w = rotation @ np.array([amplitude * np.cos(phase), -sigma * amplitude * np.sin(phase)])
        q = body_points(w[0], w[1], xi, points)
        q[:, 0] += speed * frequency * f / fps
        q += rng.normal(0.0, noise, q.shape)
        likelihood = np.full(points, 0.95)
        lost = rng.random(points) < dropout
        likelihood[lost] = 0.1
        q[lost] += 0.3 * (rng.random((int(lost.sum()), 2)) - 0.5)
        x = pixels * (q[:, 0] + 2.0)
        y = pixels * (2.0 - q[:, 1])
        cells = [str(f)]
        for p in range(points):
            cells += [repr(float(x[p])), repr(float(y[p])), repr(float(likelihood[p]))]
        lines.append(",".join(cells))
    with open(out, "w") as handle:
        handle.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
