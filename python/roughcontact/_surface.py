"""Surfaces: :class:`Topography` (heights on a regular grid, m), the CLI's generators, measured
files, the ``analyse`` quantities and the writers."""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _core
from ._result import Result

Sizes = Union[float, Tuple[float, float], Sequence[float]]


def _bad(name: str, value: object, reason: str) -> ValueError:
    """The library's one-line message for a bad argument."""
    return ValueError(f"invalid parameter {name} = {value}: {reason}")


def _heights(heights: Any, name: str = "heights") -> npt.NDArray[np.float64]:
    try:
        h = np.asarray(heights, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise _bad(name, type(heights).__name__, f"need a 2D array of numbers ({e})") from None
    if h.ndim != 2:
        raise _bad(name, f"{h.ndim}-D array of shape {h.shape}", "need a 2D array (nx, ny) of heights (m)")
    if h.shape[0] < 2 or h.shape[1] < 2:
        raise _bad(name, f"shape {h.shape}", "need at least 2 x 2 points")
    if not np.isfinite(h).all():
        i, j = np.argwhere(~np.isfinite(h))[0]
        raise _bad(name, h[i, j], f"heights must be finite (point ({i}, {j}); fill missing points first)")
    return h


def _sizes(physical_sizes: Any) -> Tuple[float, float]:
    if physical_sizes is None:
        raise _bad("physical_sizes", None, "give the physical sizes (Lx, Ly) in m with a plain array")
    s = np.atleast_1d(np.asarray(physical_sizes, dtype=np.float64))
    if s.ndim != 1 or s.size not in (1, 2):
        raise _bad("physical_sizes", physical_sizes, "give L or (Lx, Ly) in m")
    lx, ly = (float(s[0]), float(s[0])) if s.size == 1 else (float(s[0]), float(s[1]))
    if not (np.isfinite(lx) and np.isfinite(ly) and lx > 0 and ly > 0):
        raise _bad("physical_sizes", f"({lx:g}, {ly:g})", "the sizes must be finite and > 0 (m)")
    return lx, ly


class Topography:
    """Heights on a regular nx x ny grid.

    ``heights[i, j]`` is the height (m) at x_i = i dx, y_j = j dy (x along the first axis).
    ``grid="open"`` (the default, the convention of measured data and SurfaceTopography): nx
    samples of spacing dx = Lx/nx, the physical size is nx dx (periodic data: sample nx would
    repeat sample 0). ``grid="closed"``: nx points over [0, Lx], dx = Lx/(nx - 1), first and
    last included (the CLI's generated surfaces). The array is kept as given when it is
    float64 (no copy); ``periodic`` says whether it is one period of an infinite surface.
    """

    def __init__(
        self,
        heights: npt.ArrayLike,
        physical_sizes: Sizes,
        periodic: bool = False,
        *,
        grid: str = "open",
        info: Optional[dict[str, Any]] = None,
    ) -> None:
        if grid not in ("open", "closed"):
            raise _bad("grid", grid, "the grid convention is open or closed")
        self._heights = _heights(heights)
        self._sizes = _sizes(physical_sizes)
        self._periodic = bool(periodic)
        self._grid = grid
        self.info: dict[str, Any] = dict(info or {})

    @property
    def heights(self) -> npt.NDArray[np.float64]:
        """The heights (m), shape (nx, ny)."""
        return self._heights

    @property
    def physical_sizes(self) -> Tuple[float, float]:
        """(Lx, Ly) in m."""
        return self._sizes

    @property
    def pixel_sizes(self) -> Tuple[float, float]:
        """(dx, dy) in m: L/n on an open grid, L/(n-1) on a closed one."""
        nx, ny = self._heights.shape
        k = 0 if self._grid == "open" else 1
        return self._sizes[0] / (nx - k), self._sizes[1] / (ny - k)

    @property
    def nb_grid_pts(self) -> Tuple[int, int]:
        """(nx, ny)."""
        nx, ny = self._heights.shape
        return int(nx), int(ny)

    @property
    def periodic(self) -> bool:
        """True when the heights are one period of an infinite surface."""
        return self._periodic

    @property
    def grid(self) -> str:
        """The grid convention: "open" or "closed"."""
        return self._grid

    def _args(self) -> Tuple[npt.NDArray[np.float64], float, float, bool, bool]:
        dx, dy = self.pixel_sizes
        return self._heights, dx, dy, self._grid == "closed", self._periodic

    def analyse(self, **options: Any) -> "Analysis":
        """The ``analyse`` command's statistics (``detrend="plane"``, ``window="hann"``,
        ``q_range=None`` (1/m), ``bins=50``, ``missing="neighbours"``); see :class:`Analysis`."""
        return Analysis(json.loads(_core.analyse(*self._args(), **options)))

    def write(self, path: Union[str, os.PathLike[str]], format: Optional[str] = None) -> None:
        """Write as x3p, gsf, matrix or xyz (from the extension unless ``format``), atomically."""
        _core.write_topography(*self._args(), os.fspath(path), format=format)

    def __repr__(self) -> str:
        nx, ny = self.nb_grid_pts
        return (
            f"Topography({nx} x {ny}, physical_sizes=({self._sizes[0]:g}, {self._sizes[1]:g}) m, "
            f"grid={self._grid!r}, periodic={self._periodic})"
        )


class Analysis(Result):
    """The ``analyse`` quantities: ``.rq`` (m), ``.rms_slope``, ``.rms_curvature`` (1/m),
    ``.hurst``, ``.dimension``, ``.psd`` = (q in 1/m, C in m^4), ``.psd_x``, ``.psd_y`` (1D,
    m^3), ... named as the keys of ``roughcontact analyse --json``."""

    rq: float
    ra: float
    rms_slope: float
    rms_curvature: float
    hurst: Optional[float]
    dimension: Optional[float]
    psd_integral: float
    psd: Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]

    def __init__(self, data: dict[str, Any]) -> None:
        super().__init__(data)
        for key in ("psd", "psd_x", "psd_y"):
            p = data[key]
            setattr(self, key, (np.asarray(p["q"], dtype=np.float64), np.asarray(p["c"], dtype=np.float64)))


def as_topography(surface: Any, physical_sizes: Optional[Sizes] = None, periodic: Optional[bool] = None) -> Topography:
    """A :class:`Topography`, an object with ``heights()`` and ``physical_sizes`` (a
    SurfaceTopography topography: open grid, its ``is_periodic``), or a 2D array with
    ``physical_sizes`` (open grid)."""
    if isinstance(surface, Topography):
        if physical_sizes is not None:
            raise _bad("physical_sizes", physical_sizes, "a Topography carries its own sizes")
        return surface
    h = getattr(surface, "heights", None)
    if callable(h) and hasattr(surface, "physical_sizes"):
        p = periodic if periodic is not None else bool(getattr(surface, "is_periodic", False))
        return Topography(h(), surface.physical_sizes if physical_sizes is None else physical_sizes, p)
    if physical_sizes is None:
        raise _bad("physical_sizes", None, "a plain array needs physical_sizes=(Lx, Ly) in m")
    return Topography(surface, physical_sizes, bool(periodic))


def analyse(
    surface: Any, *, physical_sizes: Optional[Sizes] = None, periodic: Optional[bool] = None, **options: Any
) -> Analysis:
    """:meth:`Topography.analyse` of any surface :func:`as_topography` takes."""
    return as_topography(surface, physical_sizes, periodic).analyse(**options)


def _generated(out: Tuple[npt.NDArray[np.float64], float, bool, str], info: dict[str, Any]) -> Topography:
    h, length, periodic, grid = out
    return Topography(h, (length, length), periodic, grid=grid, info=info)


def wm(**params: Any) -> Topography:
    """Weierstrass-Mandelbrot surface, the CLI's ``--kind wm`` flags as keywords with its
    defaults: ``grid=50``, ``dimension=2.4``, ``roughness=1.36e-11`` (m), ``length=1e-6`` (m),
    ``cutoff=1.5e-7`` (m), ``gamma=1.5``, ``ridges=1``, ``ridge_start=1``, ``seed``. A closed
    grid over [0, L]^2."""
    return _generated(_core.wm(**params), {"kind": "wm", **params})


def spectral(**params: Any) -> Topography:
    """Isotropic self-affine periodic surface (``--kind spectral``): ``grid``, ``length`` (m),
    ``hurst`` (default 3 - ``dimension``), ``rolloff`` (m, default L), ``cutoff`` (m), ``rq``
    (m, default 1e-9), ``seed``. An open periodic grid: ``grid`` distinct samples of one
    period L."""
    return _generated(_core.spectral(**params), {"kind": "spectral", **params})


def paraboloid(**params: Any) -> Topography:
    """One paraboloidal asperity z = -r^2/(2R) at the centre: ``grid``, ``radius`` (m, 1e-5),
    ``length`` (m)."""
    return _generated(_core.paraboloid(**params), {"kind": "paraboloid", **params})


def flat(**params: Any) -> Topography:
    """A flat top z = 0: ``grid``, ``length`` (m)."""
    return _generated(_core.flat(**params), {"kind": "flat", **params})


def read_topography(path: Union[str, os.PathLike[str]], **options: Any) -> Topography:
    """Read a measured topography (X3P, GSF, height matrix, x y z table) in SI units, with the
    CLI's options: ``format``, ``pixel_size`` (m: S or (dx, dy)), ``unit``, ``missing``
    ("neighbours", "mean", "refuse"), ``detrend`` ("none", "mean", "plane"). An open grid."""
    px = options.get("pixel_size")
    if px is not None and np.ndim(px) == 0:
        options["pixel_size"] = (float(px), float(px))
    h, dx, dy, fmt, filled = _core.read_topography(os.fspath(path), **options)
    nx, ny = h.shape
    info = {"path": os.fspath(path), "format": fmt, "missing_filled": filled}
    return Topography(h, (nx * dx, ny * dy), False, info=info)
