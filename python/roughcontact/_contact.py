"""Contact: the half-space boundary-element solver and the ``static`` command's solvers."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np
import numpy.typing as npt

from . import _core
from ._result import Result
from ._surface import Sizes, as_topography


class BemResult(Result):
    """A BEM solve: 1D per step ``.approach`` (m), ``.force`` (N), ``.contact_area`` (m^2),
    ``.contact_fraction``, ``.iterations``, ``.contact_points``, ``.plastic_points``,
    ``.residual``; 3D (step x x x y) ``.pressure`` (Pa), ``.gap`` (m), ``.displacement`` (m,
    with ``fields=[..., "displacement"]``), None when not kept; ``.hardness`` (Pa or None),
    ``.e_star`` (Pa), ``.length`` (m), ``.dofs``, ``.seconds``."""

    approach: npt.NDArray[np.float64]
    force: npt.NDArray[np.float64]
    contact_area: npt.NDArray[np.float64]
    contact_fraction: npt.NDArray[np.float64]
    iterations: npt.NDArray[np.int64]
    pressure: Optional[npt.NDArray[np.float64]]
    gap: Optional[npt.NDArray[np.float64]]

    def __init__(self, data: dict[str, Any]) -> None:
        self._data = data
        for k, v in data.items():
            setattr(self, k, v)


class StaticResult(BemResult):
    """A ``static`` force curve: ``.approach`` (delta, m), ``.force`` (N), ``.delta_star``,
    ``.force_star``, ``.contact_nodes``, ``.contact_area`` (m^2), ``.dofs``, ``.seconds``,
    ``.solver``, ``.space``."""

    delta_star: npt.NDArray[np.float64]
    force_star: npt.NDArray[np.float64]


def bem(
    surface: Any,
    *,
    physical_sizes: Optional[Sizes] = None,
    periodic: Optional[bool] = None,
    **options: Any,
) -> BemResult:
    """Frictionless contact of a rigid flat with an elastic half-space of rough surface
    ``surface`` (a Topography, a SurfaceTopography topography, or a 2D array with
    ``physical_sizes``), by FFT boundary elements (``roughcontact static --solver bem``).

    Keywords: ``young`` (Pa, 200e9), ``poisson`` (0.3); one schedule: ``loads`` (N, load
    control), ``approaches`` (m from first touch) or ``delta_max`` (m) with ``steps`` (20);
    ``boundary`` ("periodic" or "free"), ``hardness`` (pressure cap H, Pa), ``tolerance``
    (CG relative residual, 1e-11), ``max_iterations``, ``material``/``yield_strength`` (cap
    2.8 Y), ``space`` ("auto", "2d", "3d"), ``fields`` (kept per step: "pressure", "gap",
    "displacement"), ``progress`` (callable(done, total))."""
    t = as_topography(surface, physical_sizes, periodic)
    return BemResult(_core.bem(*t._args(), **options))


def static(
    surface: Any,
    *,
    physical_sizes: Optional[Sizes] = None,
    periodic: Optional[bool] = None,
    **options: Any,
) -> StaticResult:
    """The force curve P(delta) of ``roughcontact static``: ``solver`` ("builtin", "calculix",
    "freefem", "fenicsx", "tamaas", "bem"), ``young`` (Pa), ``poisson``, ``delta_max`` (m),
    ``steps``, ``material`` ("elastic", "bilinear"), ``yield_strength``, ``tangent_modulus``
    (Pa), ``space``, ``refine``, ``grading``, ``layers``, ``mesher``, ``timeout`` (s),
    ``python`` (Tamaas interpreter), ``work_dir`` (kept decks and logs; default a temporary
    directory), ``boundary``, ``tolerance``, ``hardness`` (bem), ``progress``."""
    t = as_topography(surface, physical_sizes, periodic)
    return StaticResult(_core.static_curve(*t._args(), **options))
