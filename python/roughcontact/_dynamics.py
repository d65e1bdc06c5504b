"""The power-law fit and the contact oscillator's frequency response."""

from __future__ import annotations

import json
from typing import Any, Optional

import numpy as np
import numpy.typing as npt

from . import _core
from ._result import Result


class FitResult(Result):
    """The ``fit`` command's report: ``.k``, ``.n``, ``.k_ci``, ``.n_ci`` (95 %), ``.r2``,
    ``.warnings``, ``.window``, ``.local_exponent``, ``.segments``, ... (its JSON keys)."""

    k: float
    n: float
    n_ci: npt.NDArray[np.float64]
    warnings: list[str]


class FrcResult(Result):
    """The ``frc`` command's curve: per point ``.omega``, ``.amplitude``, ``.max``, ``.min``,
    ``.first_harmonic``, ``.stable`` (bool), ``.branch``, ``.contact_loss``; ``.folds``,
    ``.period_doublings``, ``.jumps``, ``.jump_up``, ``.jump_down``, ``.points`` (the JSON's
    list of points), ``.notes``."""

    omega: npt.NDArray[np.float64]
    amplitude: npt.NDArray[np.float64]
    stable: npt.NDArray[np.bool_]
    folds: list[Result]
    jump_up: Optional[float]
    jump_down: Optional[float]
    notes: list[str]

    def __init__(self, data: dict[str, Any]) -> None:
        super().__init__(data)
        pts = data["points"]
        for key in ("omega", "amplitude", "max", "min", "first_harmonic"):
            setattr(self, key, np.array([p[key] for p in pts], dtype=np.float64))
        for key in ("stable", "contact_loss"):
            setattr(self, key, np.array([p[key] for p in pts], dtype=bool))
        for key in ("branch", "piece"):
            setattr(self, key, np.array([p[key] for p in pts], dtype=np.int64))


def fit_power_law(delta_star: npt.ArrayLike, force_star: npt.ArrayLike, **options: Any) -> FitResult:
    """Fit P* = k (delta*)^n as ``roughcontact fit``: ``law`` ("single", "piecewise"),
    ``window`` ("auto", "all", "steps:FIRST,LAST", "delta:LO,HI"), ``method`` ("loglog",
    "nonlinear"), ``tolerance`` (on n_loc, 0.1), ``smoothing`` (2), ``segments`` (2)."""
    d = np.asarray(delta_star, dtype=np.float64)
    f = np.asarray(force_star, dtype=np.float64)
    for name, a in (("delta_star", d), ("force_star", f)):
        if a.ndim != 1:
            raise ValueError(f"invalid parameter {name} = {a.ndim}-D array: need a 1D array")
    return FitResult(json.loads(_core.fit_power_law(d.tolist(), f.tolist(), **options)))


def frc(**options: Any) -> FrcResult:
    """The frequency-response curve of the contact oscillator as ``roughcontact frc``:
    ``exponent`` (n), ``damping`` (zeta), ``force`` (F-hat, model "force") or ``base`` (Z,
    models "base", "base-thesis"), ``omega_min`` (0.3), ``omega_max`` (1.5), ``method``
    ("continuation", "hbm", "sweep"), ``restoring`` ("exact", "taylor"), ``harmonics``,
    ``max_step`` (0.03), ``sweep_points`` (121), ``progress``."""
    return FrcResult(json.loads(_core.frc(**options)))
