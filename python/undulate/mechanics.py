"""Models, the local connection A(r), the height function H(r), fields, gaits and sweeps
(docs/mechanics.md; conventions: docs/conventions.md -- undulate's A is the negative of GSP's)."""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core, _toml

__all__ = ["Preset", "presets", "Model", "HeightFunction", "Field", "Gait", "GaitResult",
           "SweepResult", "sweep"]


@dataclass(frozen=True)
class Preset:
    """A built-in model: `toml` is the editable model file (docs/model-files.md)."""

    name: str
    description: str
    toml: str


def presets() -> list[Preset]:
    """The built-in models (`undulate presets`)."""
    return [Preset(*p) for p in _core.presets()]


@dataclass(frozen=True)
class HeightFunction:
    """H = dA + [A1, A2] at one shape: total, its exterior derivative and bracket parts (x, y,
    theta), and the connection A(r) (3 x 2) it was computed from."""

    total: np.ndarray
    exterior_derivative: np.ndarray
    bracket: np.ndarray
    connection: np.ndarray

    @property
    def x(self) -> float:
        return float(self.total[0])

    @property
    def y(self) -> float:
        return float(self.total[1])

    @property
    def theta(self) -> float:
        return float(self.total[2])


class Model:
    """A locomotor model: a body on a substrate, optional limbs, solver settings.

    Build one with `Model.preset(name)`, `Model.load(path_or_name)`, `Model.from_toml(text)` or
    `Model.from_dict(values)`; each takes overrides as `set={"substrate.drag_ratio": 3}` and as
    keyword sections, e.g. `Model.preset("purcell-viscous", substrate={"drag_ratio": 3})`.
    Shapes r are 1-D arrays of the model's shape coordinates (unit: `shape_unit`)."""

    def __init__(self, core: Any, parameters: dict[str, Any], source: str, text: str | None,
                 overrides: list[str], preset: bool = False):
        self._core = core
        self.parameters: dict[str, Any] = parameters
        """The full resolved model parameters, defaults included (as result files record)."""
        self._source = source
        self._text = text
        self._overrides = overrides
        self._preset = preset

    # -- construction
    @classmethod
    def load(cls, name_or_path: str | os.PathLike, /, *,
             set: Mapping[str, Any] | Iterable[str] | None = None, **sections: Any) -> "Model":
        """A model file when one exists at that path, else a preset name."""
        overrides = _toml.overrides(set, sections)
        source = os.fspath(name_or_path)
        core, parameters = _core.load_model(source, overrides)
        return cls(core, parameters, source, None, overrides)

    @classmethod
    def preset(cls, name: str, /, *, set: Mapping[str, Any] | Iterable[str] | None = None,
               **sections: Any) -> "Model":
        """A built-in model (see `presets()`), never a file of that name."""
        overrides = _toml.overrides(set, sections)
        core, parameters = _core.preset_model(name, overrides)
        return cls(core, parameters, name, None, overrides, preset=True)

    @classmethod
    def from_toml(cls, text: str, /, *, set: Mapping[str, Any] | Iterable[str] | None = None,
                  source: str = "TOML text", **sections: Any) -> "Model":
        """A model from the text of a model file."""
        overrides = _toml.overrides(set, sections)
        core, parameters = _core.model_from_toml(text, source, overrides)
        return cls(core, parameters, source, text, overrides)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any], /, *,
                  set: Mapping[str, Any] | Iterable[str] | None = None,
                  **sections: Any) -> "Model":
        """A model from nested dicts with the model file's schema, e.g.
        `{"name": "m", "body": {"kind": "links", "lengths": [1, 1, 1]}, "substrate": {...}}`."""
        return cls.from_toml(_toml.document(values), set=set, source="dict", **sections)

    # -- description
    @property
    def name(self) -> str:
        return self._core.name

    @property
    def shape_dim(self) -> int:
        return self._core.shape_dim

    @property
    def shape_unit(self) -> str:
        return self._core.shape_unit

    @property
    def is_linear(self) -> bool:
        return self._core.is_linear

    @property
    def legs(self) -> list[str]:
        return list(self._core.legs)

    @property
    def field_window(self) -> tuple[tuple[float, float], tuple[float, float], int]:
        """The model's default field window: (r1 range, r2 range, points per axis)."""
        r1, r2, n = self._core.field_window
        return (tuple(r1), tuple(r2), n)

    def __repr__(self) -> str:
        return f"Model({self.name!r}, shape_dim={self.shape_dim}, shape_unit={self.shape_unit!r})"

    # -- mechanics at a shape
    def connection(self, r: Sequence[float] | np.ndarray) -> np.ndarray:
        """The local connection A(r), 3 x m, with xi = A(r) r_dot (rows x, y, theta)."""
        return _core.connection(self._core, _vector(r, "r"))

    def body_velocity(self, r: Sequence[float] | np.ndarray,
                      r_dot: Sequence[float] | np.ndarray) -> np.ndarray:
        """The body velocity xi(r, r_dot) = (xi_x, xi_y, xi_theta) of the full (nonlinear) model."""
        return _core.body_velocity(self._core, _vector(r, "r"), _vector(r_dot, "r_dot"))

    def height_function(self, r: Sequence[float] | np.ndarray, *,
                        derivative_step: float = 1e-4) -> HeightFunction:
        """H(r) = dA + [A1, A2] at a 2-D shape, differentiated at r (not across a grid)."""
        d = _core.height_function(self._core, _vector(r, "r"), derivative_step)
        return HeightFunction(**d)

    # -- fields and gaits
    def field(self, grid: int | None = None, *, r1: tuple[float, float] | None = None,
              r2: tuple[float, float] | None = None, linearity: bool = True,
              discretisation: bool = True) -> "Field":
        """A(r) and H(r) on a grid x grid grid (default: the model's window and size), computed
        in parallel without the GIL; Ctrl-C raises KeyboardInterrupt.

        With `discretisation` (as `undulate field`), `summary["discretisation"]` holds the
        convergence diagnostic of field.json: A and H on a 6 x 6 subgrid of the window
        recomputed with twice the body elements (a link chain, integrated exactly, has none:
        only its "method"); maps whose H changes by more than its "tolerance" (2 %) warn
        (UserWarning). It costs about 72 points' solves at up to twice the elements."""
        w1, w2, n = self.field_window
        n = n if grid is None else int(grid)
        window1, window2 = list(r1 or w1), list(r2 or w2)
        d = _core.compute_field(self._core, window1, window2, n, n, 4 if linearity else 0)
        if discretisation:
            error = _core.field_discretisation(self._core, self._source, self._text, self._preset,
                                               self._overrides, window1, window2, n, n)
            d["summary"]["discretisation"] = error
            if not error.get("converged", True):
                worst = max(error["height_error"].values())
                warnings.warn(
                    f"{self.name}: H changes by {100 * worst:.1f} % of its largest value between "
                    f"{error['elements']} and {error['refined_elements']} body elements: the maps "
                    "may show discretisation (raise body.elements)", stacklevel=2)
        return Field(model=self, **d)

    def gait(self, gait: "Gait | str", *, steps: int = 1000, estimate_error: bool = True) -> "GaitResult":
        """Net displacement over one cycle of `gait` (a `Gait` or a SPEC such as
        "circle:r=0.5"): exact, linear and Stokes (as `undulate gait`)."""
        g = gait if isinstance(gait, Gait) else Gait.parse(gait)
        summary = _core.gait_displacement(self._core, g._core, int(steps), bool(estimate_error))
        return GaitResult(summary, g)

    def loop(self, gait: "Gait | str", samples: int = 200) -> dict[str, np.ndarray]:
        """The loop at samples + 1 phases: phi, r1, r2, ... and, with legs, contact_<leg> and
        tipover (the columns of gait_loop.csv)."""
        g = gait if isinstance(gait, Gait) else Gait.parse(gait)
        names, table = _core.loop_samples(self._core, g._core, int(samples))
        return {name: table[:, k] for k, name in enumerate(names)}


def _vector(v: Any, name: str) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{name}: expected a 1-D array of shape coordinates, got shape {a.shape}")
    return a


@dataclass(frozen=True, eq=False)
class Field:
    """A(r) and H(r) on a grid; arrays are indexed [i, j] for r = (r1[i], r2[j]) (use
    `np.meshgrid(r1, r2, indexing="ij")`).

    connection (n1, n2, 3, 2): A with rows x, y, theta and columns r1, r2; height (n1, n2, 3): H;
    exterior_derivative, bracket: its parts; linearity_error (n1, n2); contact (n1, n2, legs);
    tipover, collision (n1, n2) booleans; summary: field.json's body, with its "discretisation"
    unless the field was computed with `discretisation=False`."""

    model: Model
    r1: np.ndarray
    r2: np.ndarray
    connection: np.ndarray
    height: np.ndarray
    exterior_derivative: np.ndarray
    bracket: np.ndarray
    linearity_error: np.ndarray
    contact: np.ndarray
    tipover: np.ndarray
    collision: np.ndarray
    summary: dict[str, Any]

    @property
    def discretisation(self) -> dict[str, Any] | None:
        """field.json's convergence diagnostic (`summary["discretisation"]`), or None when not
        computed (`Model.field(discretisation=False)`)."""
        return self.summary.get("discretisation")

    def to_xarray(self):
        """An xarray Dataset on (r1, r2); needs xarray."""
        import xarray as xr

        return xr.Dataset(
            {
                "connection": (("r1", "r2", "row", "column"), self.connection),
                "height": (("r1", "r2", "row"), self.height),
                "exterior_derivative": (("r1", "r2", "row"), self.exterior_derivative),
                "bracket": (("r1", "r2", "row"), self.bracket),
                "linearity_error": (("r1", "r2"), self.linearity_error),
                "tipover": (("r1", "r2"), self.tipover),
            },
            coords={"r1": self.r1, "r2": self.r2, "row": ["x", "y", "theta"],
                    "column": ["r1", "r2"]},
        )

    def to_pandas(self):
        """One row per grid point, the columns of field.csv; needs pandas."""
        import pandas as pd

        R1, R2 = np.meshgrid(self.r1, self.r2, indexing="ij")
        data: dict[str, Any] = {"r1": R1.ravel(), "r2": R2.ravel()}
        for k, row in enumerate(("x", "y", "theta")):
            for c in range(2):
                data[f"A_{row}{c + 1}"] = self.connection[:, :, k, c].ravel()
        for k, row in enumerate(("x", "y", "theta")):
            data[f"H_{row}"] = self.height[:, :, k].ravel()
        data["linearity_error"] = self.linearity_error.ravel()
        for k, leg in enumerate(self.model.legs):
            data[f"contact_{leg}"] = self.contact[:, :, k].ravel()
        data["tipover"] = self.tipover.ravel()
        data["collision"] = self.collision.ravel()
        return pd.DataFrame(data)


class Gait:
    """A closed loop r(phi) = c0 + sum_k (a_k cos k phi + b_k sin k phi), phi in [0, 2 pi)."""

    def __init__(self, core: Any, spec: str | None = None):
        self._core = core
        self.spec = spec
        """The SPEC it was parsed from, if any (sweeps vary its fields)."""

    @classmethod
    def parse(cls, spec: str) -> "Gait":
        """A gait SPEC: circle:r=1[,cx,cy,direction], ellipse:a=6,sigma=0.5[,angle=45,...],
        sinusoid:A=0.8,psi=90, fourier:c0=x;y,a1=x;y,b1=x;y, file:PATH (docs/model-files.md)."""
        return cls(_core.parse_gait(spec), spec)

    @classmethod
    def fourier(cls, offset: Sequence[float], cosine: np.ndarray, sine: np.ndarray,
                description: str = "fourier") -> "Gait":
        """From coefficients: offset (m,), cosine and sine (m, K), column k-1 for harmonic k."""
        off = np.asarray(offset, dtype=float)
        cos = np.asarray(cosine, dtype=float)
        sin = np.asarray(sine, dtype=float)
        if cos.ndim == 1:
            cos = cos.reshape(-1, 1)
        if sin.ndim == 1:
            sin = sin.reshape(-1, 1)
        if off.ndim != 1 or cos.shape != (off.size, cos.shape[1]) or sin.shape != cos.shape:
            raise ValueError(f"fourier gait: expected offset (m,), cosine and sine (m, K); got "
                             f"{off.shape}, {cos.shape}, {sin.shape}")
        return cls(_core.Gait(off, cos, sin, description))

    @classmethod
    def ellipse(cls, a: float, sigma: float = 1.0, *, angle: float = 0.0,
                centre: Sequence[float] = (0.0, 0.0), clockwise: bool = False) -> "Gait":
        """Semi-major axis a along `angle` (degrees from the r1 axis), minor sigma * a."""
        return cls(_core.ellipse_gait(np.asarray(centre, dtype=float), a, sigma, angle,
                                      clockwise))

    @classmethod
    def fit(cls, samples: np.ndarray, harmonics: int = 3) -> "Gait":
        """Least-squares Fourier fit of a measured loop, samples (frames, m), e.g.
        `Analysis.shape`; its phase is the unwrapped angle about the loop's centre."""
        s = np.asarray(samples, dtype=float)
        if s.ndim != 2:
            raise ValueError(f"samples: expected an array of shape (frames, m), got shape {s.shape}")
        return cls(_core.fit_loop(s.T.copy(), int(harmonics)))

    @property
    def description(self) -> str:
        return self._core.description

    @property
    def shape_dim(self) -> int:
        return self._core.shape_dim

    def shape(self, phi: float | np.ndarray) -> np.ndarray:
        """r(phi): (m,) for a scalar phi, (len(phi), m) for an array."""
        if np.ndim(phi) == 0:
            return self._core.shape(float(phi))
        return np.array([self._core.shape(float(p)) for p in np.asarray(phi).ravel()])

    def velocity(self, phi: float) -> np.ndarray:
        return self._core.velocity(float(phi))

    def signed_area(self) -> float:
        """Enclosed area of a 2-D loop, > 0 counter-clockwise."""
        return self._core.signed_area()

    def __repr__(self) -> str:
        return f"Gait({self.spec or self.description!r})"


@dataclass(frozen=True)
class GaitResult:
    """One cycle's net displacement in the body frame at its start (science.md §5).

    exact, linear: (x, y, theta); stokes: the integral of H over the loop, or None (with the
    reason in summary["displacement"]); summary: gait.json's body."""

    summary: dict[str, Any]
    gait: Gait

    def _pose(self, key: str) -> np.ndarray | None:
        v = self.summary["displacement"].get(key)
        if v is None:
            return None
        return np.array([v["x"], v["y"], v["theta"]], dtype=float)

    @property
    def exact(self) -> np.ndarray:
        return self._pose("exact")

    @property
    def linear(self) -> np.ndarray:
        return self._pose("linear")

    @property
    def stokes(self) -> np.ndarray | None:
        return self._pose("stokes")


@dataclass(frozen=True)
class SweepResult:
    """A sweep's rows: `data` is a numpy structured array with one field per column of
    sweep.csv (each axis key, exact_x/y/theta, linear_*, stokes_*, speed, tipover_fraction,
    status); `axes` the swept keys and values."""

    data: np.ndarray
    axes: dict[str, np.ndarray]

    @property
    def columns(self) -> list[str]:
        return list(self.data.dtype.names)

    def __getitem__(self, column: str) -> np.ndarray:
        return self.data[column]

    def __len__(self) -> int:
        return len(self.data)

    @property
    def ok(self) -> np.ndarray:
        return self.data["status"] == "ok"

    def best(self) -> dict[str, Any]:
        """The row with the largest forward displacement exact_x."""
        x = np.where(self.ok, self.data["exact_x"], -np.inf)
        row = self.data[int(np.argmax(x))]
        return {name: row[name].item() for name in self.columns}

    def to_pandas(self):
        import pandas as pd

        return pd.DataFrame({name: self.data[name] for name in self.columns})


def sweep(model: Model | str, gait: Gait | str, vary: Mapping[str, Iterable[float]], *,
          steps: int = 400, journal: str | os.PathLike | None = None) -> SweepResult:
    """Evaluates the gait at every point of the grid of `vary`'s values (the last key varies
    fastest), in parallel without the GIL, as `undulate sweep`. A key is a gait SPEC field
    (sigma, psi, a, ...; the gait must then be a SPEC or a Gait parsed from one) or a model key
    path (limbs.gamma, body.spatial_frequency, ...); a sweep of model keys only takes any Gait.
    A failed point has NaN numbers and its reason in `status`. With `journal`, finished rows are
    kept in that file and a rerun of the same sweep computes only the missing points.
    Ctrl-C raises KeyboardInterrupt."""
    if isinstance(model, str):
        model = Model.load(model)
    if not isinstance(gait, Gait):
        gait = Gait.parse(gait)
    if not vary:
        raise ValueError("sweep: vary needs at least one key")
    axes = {str(k): np.atleast_1d(np.asarray(list(v), dtype=float)) for k, v in vary.items()}
    columns, rows = _core.run_sweep(model._core, model._source, model._text, model._overrides,
                                    gait._core, gait.spec,
                                    [(k, list(map(float, v))) for k, v in axes.items()],
                                    int(steps), os.fspath(journal) if journal else "")
    dtype = [(c, object if c == "status" else float) for c in columns]
    data = np.empty(len(rows), dtype=[(c, "U200" if t is object else t) for c, t in dtype])
    for i, cells in enumerate(rows):
        data[i] = tuple(cell if c == "status" else _number(cell) for c, cell in zip(columns, cells))
    return SweepResult(data, axes)


def _number(cell: str) -> float:
    try:
        return float(cell)
    except ValueError:
        return math.nan
