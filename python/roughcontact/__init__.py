"""roughcontact: the dynamics of rough contacts on numpy arrays.

The same library as the ``roughcontact`` command line, on numpy arrays: rough surfaces
(generated, read from measured files, analysed, written), the half-space boundary-element
solver and the finite-element and external solvers of ``roughcontact static``, the power-law
fit P* = k (delta*)^n, the contact oscillator (free vibration, time histories, frequency
response, the (Omega, F-hat) map), and the ``compare`` and ``study`` runs on TOML files.

Units are SI throughout (metres, pascals, newtons, seconds) unless a quantity is normalised
(delta* = delta/L, P* = P/(A0 E'), u, tau, Omega), as in the CLI. Result attributes carry the
names of the CLI's JSON keys.

Long solves release the GIL and run on a thread pool built for the call (safe after
``os.fork``); Ctrl-C raises ``KeyboardInterrupt`` within a second. Bad arguments raise
``ValueError`` with the CLI's one-line message naming the argument; non-convergence,
numerical and external failures raise a :class:`SolverError` subclass.
"""

from __future__ import annotations

from ._core import (
    ExternalError,
    NotConvergedError,
    NumericalError,
    SolverError,
    __version__,
    get_num_threads,
    set_num_threads,
)
from ._contact import BemResult, StaticResult, bem, static
from ._dynamics import FitResult, FrcResult, fit_power_law, frc
from ._oscillator import FreeResult, MapResult, ResponseResult, free, map, response
from ._study import CompareResult, StudyResult, compare, study
from ._surface import (
    Analysis,
    Topography,
    analyse,
    as_topography,
    flat,
    paraboloid,
    read_topography,
    spectral,
    wm,
)

__all__ = [
    "Analysis",
    "BemResult",
    "CompareResult",
    "ExternalError",
    "FitResult",
    "FreeResult",
    "FrcResult",
    "MapResult",
    "NotConvergedError",
    "NumericalError",
    "ResponseResult",
    "SolverError",
    "StaticResult",
    "StudyResult",
    "Topography",
    "__version__",
    "analyse",
    "as_topography",
    "bem",
    "compare",
    "fit_power_law",
    "flat",
    "free",
    "frc",
    "get_num_threads",
    "map",
    "paraboloid",
    "read_topography",
    "response",
    "set_num_threads",
    "spectral",
    "static",
    "study",
    "wm",
]
