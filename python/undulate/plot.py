"""Figures from undulate's Python results (matplotlib, Debian's python3-matplotlib).

Each axes-level function draws on `ax` (a new figure when None) and returns the axes;
`analysis_figures` and `field_figure` write the PNGs of the CLI's `--figures` (its scripts read
the result files into the same structures and call them). This module needs only numpy and
matplotlib, not the compiled `_core`, so the CLI's scripts can load it from the source tree."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .kinematics import Analysis
    from .mechanics import Field, Gait

_ROWS = {"x": 0, "y": 1, "theta": 2}


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure().add_subplot()


def loop(analysis: Analysis, ax: Any = None) -> Any:
    """The (w1, w2) loop of an analysed trial with its fitted ellipse."""
    ax = _axes(ax)
    ax.plot(analysis.w1, analysis.w2, ".", ms=2, alpha=0.5, label="frames")
    ax.plot(analysis.shape_ellipse[:, 0], analysis.shape_ellipse[:, 1], "-", lw=1.5,
            label=f"ellipse (sigma = {analysis.sigma:.2f})")
    ax.set_xlabel("w1 (1/BL)")
    ax.set_ylabel("w2 (1/BL)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def curvature(analysis: Analysis, ax: Any = None) -> Any:
    """kappa(s, t) of an analysed trial."""
    ax = _axes(ax)
    image = ax.pcolormesh(analysis.s, analysis.time, analysis.curvature, cmap="RdBu_r",
                          shading="auto")
    ax.figure.colorbar(image, ax=ax, label="kappa (1/BL)")
    ax.set_xlabel("s (head 0, tail 1)")
    ax.set_ylabel("t (s)")
    return ax


def height(field: Field, row: str = "x", gait: Gait | None = None, ax: Any = None) -> Any:
    """The height function H_row over the field's grid, with a gait loop on top."""
    ax = _axes(ax)
    h = field.height[:, :, _ROWS[row]]
    limit = float(np.nanmax(np.abs(h))) or 1.0
    image = ax.pcolormesh(field.r1, field.r2, h.T, cmap="RdBu_r", vmin=-limit, vmax=limit,
                          shading="auto")
    ax.figure.colorbar(image, ax=ax, label=f"H_{row}")
    if gait is not None:
        r = gait.shape(np.linspace(0.0, 2.0 * np.pi, 201))
        ax.plot(r[:, 0], r[:, 1], "k-", lw=1.5)
    unit = field.model.shape_unit
    ax.set_xlabel(f"r1 ({unit})")
    ax.set_ylabel(f"r2 ({unit})")
    ax.set_aspect("equal")
    return ax


def connection(field: Field, row: str = "x", ax: Any = None, stride: int = 1) -> Any:
    """One row of the connection, (A_row1, A_row2), as arrows over shape space."""
    ax = _axes(ax)
    k = _ROWS[row]
    R1, R2 = np.meshgrid(field.r1, field.r2, indexing="ij")
    s = slice(None, None, stride)
    ax.quiver(R1[s, s], R2[s, s], field.connection[s, s, k, 0], field.connection[s, s, k, 1])
    ax.set_title(f"A_{row}")
    ax.set_aspect("equal")
    return ax


def _save(fig: Any, folder: str, name: str) -> str:
    """Writes `fig` as folder/name atomically (a temporary file renamed into place)."""
    temporary = os.path.join(folder, "." + name + ".tmp")
    fig.savefig(temporary, dpi=110, format="png")
    target = os.path.join(folder, name)
    os.replace(temporary, target)
    return target


def analysis_figures(analysis: Analysis, folder: str) -> list[str]:
    """`undulate analyze --figures`: folder/curvature.png, kappa(s, t) measured and rebuilt from
    the fitted ellipse (paper Fig. 3a), and folder/shape.png, the (w1, w2) loop with its ellipse.
    Uses `summary`, `s`, `time`, `curvature`, `curvature_ellipse`, `usable`, `shape` and
    `shape_ellipse`; returns the paths written."""
    import matplotlib.pyplot as plt

    summary = analysis.summary
    s, time = analysis.s, analysis.time
    bound = np.nanpercentile(np.abs(analysis.curvature), 98) or 1.0
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True, sharey=True)
    for ax, data, title in [(axes[0], analysis.curvature, "measured"),
                            (axes[1], analysis.curvature_ellipse,
                             "from the fitted ellipse (R² = %.2f)"
                             % summary["r2_ellipse"]["value"])]:
        image = ax.imshow(data, origin="lower", aspect="auto", cmap="RdBu_r",
                          extent=[s[0], s[-1], time[0], time[-1]], vmin=-bound, vmax=bound)
        ax.set_title("κ(s, t) " + title)
        ax.set_xlabel("s (BL)")
    axes[0].set_ylabel("time (s)")
    fig.colorbar(image, ax=axes, label="κ (1/BL)")
    written = [_save(fig, folder, "curvature.png")]

    usable = np.asarray(analysis.usable, dtype=bool)
    shape, ellipse = analysis.shape, analysis.shape_ellipse
    fig, ax = plt.subplots(figsize=(5, 5), constrained_layout=True)
    ax.plot(shape[usable, 0], shape[usable, 1], ".", ms=3, alpha=0.5, label="frames")
    ax.plot(ellipse[:, 0], ellipse[:, 1], "-", color="orange", lw=2, label="fitted ellipse")
    ax.legend(loc="upper right")
    ax.set_title("ξ = %.3f, σ = %.2f (ellipse %.2f), %s" % (
        summary["xi"]["value"], summary["sigma"]["value"], summary["sigma_ellipse"]["value"],
        summary["direction"]))
    ax.set_xlabel("w1 (1/BL)")
    ax.set_ylabel("w2 (1/BL)")
    ax.set_aspect("equal", "datalim")
    written.append(_save(fig, folder, "shape.png"))
    return written


def field_figure(field: Field, folder: str, loop: np.ndarray | None = None) -> str:
    """`undulate field --figures`: folder/field.png, each row of the connection as a vector field
    over the grid (titled with its curl share where `summary` has the decomposition) and the
    height functions H_x, H_y, H_theta, with the gait loop `loop` (samples × 2 shapes) on top
    when given. Uses `r1`, `r2`, `connection`, `height` and `summary`; returns the path."""
    import matplotlib.pyplot as plt

    r1, r2 = np.asarray(field.r1), np.asarray(field.r2)
    R1, R2 = (grid.T for grid in np.meshgrid(r1, r2, indexing="ij"))  # [j, i]: r1 fastest
    extent = [r1.min(), r1.max(), r2.min(), r2.max()]
    shares = (field.summary.get("decomposition") or {}).get("rows", {})
    fig, grid_axes = plt.subplots(2, 3, figsize=(15, 9), constrained_layout=True)
    step = max(1, len(r1) // 21)
    for ax, (k, row) in zip(grid_axes[0], enumerate(["x", "y", "theta"])):
        ax.quiver(R1[::step, ::step], R2[::step, ::step],
                  field.connection[:, :, k, 0].T[::step, ::step],
                  field.connection[:, :, k, 1].T[::step, ::step], color="k")
        title = "connection, %s row (A_%s1, A_%s2)" % (row, row, row)
        if row in shares:
            title += "\ncurl share %.2f, gradient %.2f, harmonic %.2f" % (
                shares[row]["curl_share"], shares[row]["gradient_share"],
                shares[row]["harmonic_share"])
        ax.set_title(title)
    for ax, (k, name) in zip(grid_axes[1], enumerate(["H_x", "H_y", "H_theta"])):
        values = field.height[:, :, k].T
        bound = np.nanmax(np.abs(values)) or 1.0
        image = ax.imshow(values, origin="lower", extent=extent, cmap="RdBu_r",
                          vmin=-bound, vmax=bound, aspect="auto")
        fig.colorbar(image, ax=ax)
        ax.set_title(name + " (ccw loops integrate +H)")
    for ax in grid_axes.ravel():
        ax.set_xlabel("r1")
        ax.set_ylabel("r2")
        if loop is not None:
            ax.plot(loop[:, 0], loop[:, 1], color="orange", lw=2)
            ax.annotate("", xy=(loop[5, 0], loop[5, 1]), xytext=(loop[0, 0], loop[0, 1]),
                        arrowprops=dict(arrowstyle="->", color="orange", lw=2))
    return _save(fig, folder, "field.png")
