#!/usr/bin/python3
"""The serpenoid-viscous local connection A(r) in numpy, vectorised over the body's elements: the
baseline of issue 12's "fields at the floor" (scripts/timing.sh field) and an independent check of
undulate's A and dA (the CTest numpy_connection_test, tests/CMakeLists.txt).

The model is the preset's (docs/mechanics.md): kappa(s) = w1 sin(2 pi xi s) + w2 cos(2 pi xi s),
xi = 1, 64 straight elements of 1/64 BL whose headings are theta_k = w . integral of b up to the
element's midpoint, one contact point at each midpoint, viscous drag f = -(v.t) t - k (v.n) n per
length, k = 2, body frame at the centre of mass with x along the mean heading (com-mean). At each
shape the force balance K xi + C r_dot = 0 gives A = -K^-1 C.

  numpy_connection.py POINTS [FIELD_CSV]
      A on the POINTS x POINTS grid over [-8, 8]^2, r1 fastest; prints the time per point. With
      FIELD_CSV (undulate field's field.csv on the same grid) it also differentiates its own A by
      a six-point stencil (step 1e-3) into dA = dA_2/dr1 - dA_1/dr2, prints the largest
      differences from undulate's A and dA relative to their largest values, and exits 1 unless
      they are below 1e-12 and 1e-10.
"""
import sys
import time

import numpy as np

ELEMENTS, XI, DRAG_RATIO, WINDOW = 64, 1.0, 2.0, 8.0

s = (np.arange(ELEMENTS) + 0.5) / ELEMENTS
length = 1.0 / ELEMENTS
omega = 2.0 * np.pi * XI
# d theta_k / d r: the integrals of b1 = sin, b2 = cos from the head to each midpoint.
heading_map = np.stack([(1.0 - np.cos(omega * s)) / omega, np.sin(omega * s) / omega], axis=1)


def connection(r):
    theta = heading_map @ r
    c, si = np.cos(theta), np.sin(theta)
    step = length * np.stack([c, si], axis=1)                  # node k -> k+1 is -step_k
    head = -np.vstack([np.zeros(2), np.cumsum(step, axis=0)[:-1]])  # each element's head node
    centre = head - 0.5 * step
    # d(position)/dr: moving a heading swings every node behind it.
    normal = np.stack([-si, c], axis=1)                        # d(c, s)/d theta
    swing = length * normal[:, :, None] * heading_map[:, None, :]   # d step_k / dr, (n, 2, 2)
    head_jacobian = -np.concatenate([np.zeros((1, 2, 2)), np.cumsum(swing, axis=0)[:-1]])
    centre_jacobian = head_jacobian - 0.5 * swing
    # com-mean frame: origin the mean midpoint, heading the mean heading.
    origin, phi = centre.mean(axis=0), theta.mean()
    origin_jacobian, phi_jacobian = centre_jacobian.mean(axis=0), heading_map.mean(axis=0)
    rotation = np.array([[np.cos(phi), np.sin(phi)], [-np.sin(phi), np.cos(phi)]])  # R(-phi)
    p = (centre - origin) @ rotation.T
    tangent = np.stack([c, si], axis=1) @ rotation.T
    turn = np.array([[0.0, -1.0], [1.0, 0.0]])
    dp = np.einsum("ab,nbj->naj", rotation, centre_jacobian - origin_jacobian) \
        - np.einsum("ab,nb,j->naj", turn, p, phi_jacobian)
    t, n = tangent, tangent @ turn.T
    drag = -length * (np.einsum("na,nb->nab", t, t) + DRAG_RATIO * np.einsum("na,nb->nab", n, n))
    g = np.zeros((ELEMENTS, 2, 3))
    g[:, 0, 0] = g[:, 1, 1] = 1.0
    g[:, 0, 2], g[:, 1, 2] = -p[:, 1], p[:, 0]
    gd = np.einsum("nai,nab->nib", g, drag)
    stiffness = np.einsum("nib,nbj->ij", gd, g)
    coupling = np.einsum("nib,nbj->ij", gd, dp)
    return -np.linalg.solve(stiffness, coupling)


def main():
    points = int(sys.argv[1])
    axis = np.linspace(-WINDOW, WINDOW, points)
    shapes = [np.array([r1, r2]) for r2 in axis for r1 in axis]
    start = time.perf_counter()
    field = np.array([connection(r) for r in shapes])
    elapsed = time.perf_counter() - start
    print(f"numpy connection: {len(shapes)} points, {elapsed * 1e6 / len(shapes):.1f} us per point")
    if len(sys.argv) > 2:
        data = np.genfromtxt(sys.argv[2], delimiter=",", names=True, skip_header=3)
        names = ["A_x1", "A_x2", "A_y1", "A_y2", "A_theta1", "A_theta2"]
        theirs = np.stack([data[name] for name in names], axis=1).reshape(-1, 3, 2)
        a_error = np.abs(field - theirs).max() / np.abs(field).max()
        step, weights = 1e-3, {3: 1.0, 2: -9.0, 1: 45.0, -1: -45.0, -2: 9.0, -3: -1.0}

        def derivative(r, column, axis):
            offset = np.eye(2)[axis] * step
            return sum(w * connection(r + k * offset)[:, column] for k, w in weights.items()) \
                / (60.0 * step)

        da = np.array([derivative(r, 1, 0) - derivative(r, 0, 1) for r in shapes])
        da_theirs = np.stack([data[name] for name in ["dA_x", "dA_y", "dA_theta"]], axis=1)
        da_error = np.abs(da - da_theirs).max() / np.abs(da).max()
        print(f"max |A_numpy - A_undulate| / max |A|: {a_error:.3e}")
        print(f"max |dA_numpy - dA_undulate| / max |dA|: {da_error:.3e}")
        if not (a_error < 1e-12 and da_error < 1e-10):
            sys.exit("numpy_connection: undulate's A or dA differs from numpy's")


if __name__ == "__main__":
    main()
