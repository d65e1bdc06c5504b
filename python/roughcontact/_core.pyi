"""Type stubs of the compiled module ``roughcontact._core`` (see the package docstring)."""

from typing import Any, Callable, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class SolverError(RuntimeError): ...
class NotConvergedError(SolverError):
    method: str
    detail: str

class NumericalError(SolverError):
    context: str
    detail: str

class ExternalError(SolverError):
    program: str
    command: str
    workdir: str
    status: str
    log_tail: str

Array2 = npt.NDArray[np.float64]
Generated = Tuple[Array2, float, bool, str]
Progress = Optional[Callable[[int, int], object]]

def set_num_threads(n: int) -> None: ...
def get_num_threads() -> int: ...
def wm(
    *,
    grid: int = ...,
    dimension: float = ...,
    roughness: float = ...,
    length: float = ...,
    cutoff: float = ...,
    gamma: float = ...,
    ridges: int = ...,
    ridge_start: int = ...,
    seed: int = ...,
    **kwargs: Any,
) -> Generated: ...
def spectral(
    *,
    grid: int = ...,
    length: float = ...,
    hurst: Optional[float] = ...,
    dimension: float = ...,
    rolloff: Optional[float] = ...,
    cutoff: float = ...,
    rq: float = ...,
    seed: int = ...,
    **kwargs: Any,
) -> Generated: ...
def paraboloid(*, grid: int = ..., radius: float = ..., length: float = ..., **kwargs: Any) -> Generated: ...
def flat(*, grid: int = ..., length: float = ..., **kwargs: Any) -> Generated: ...
def read_topography(
    path: str,
    *,
    format: Optional[str] = ...,
    pixel_size: Optional[Tuple[float, float]] = ...,
    unit: Optional[str] = ...,
    missing: str = ...,
    detrend: str = ...,
    **kwargs: Any,
) -> Tuple[Array2, float, float, str, int]: ...
def analyse(
    heights: Array2,
    dx: float,
    dy: float,
    closed: bool,
    periodic: bool,
    *,
    detrend: str = ...,
    window: str = ...,
    q_range: Optional[Tuple[float, float]] = ...,
    bins: int = ...,
    missing: str = ...,
    **kwargs: Any,
) -> str: ...
def write_topography(
    heights: Array2,
    dx: float,
    dy: float,
    closed: bool,
    periodic: bool,
    path: str,
    *,
    format: Optional[str] = ...,
    **kwargs: Any,
) -> None: ...
def bem(
    heights: Array2,
    dx: float,
    dy: float,
    closed: bool,
    periodic: bool,
    *,
    young: float = ...,
    poisson: float = ...,
    loads: Optional[Sequence[float]] = ...,
    approaches: Optional[Sequence[float]] = ...,
    delta_max: Optional[float] = ...,
    steps: int = ...,
    boundary: str = ...,
    hardness: Optional[float] = ...,
    tolerance: Optional[float] = ...,
    max_iterations: Optional[int] = ...,
    material: str = ...,
    yield_strength: float = ...,
    space: str = ...,
    fields: Optional[Sequence[str]] = ...,
    progress: Progress = ...,
    **kwargs: Any,
) -> dict[str, Any]: ...
def static_curve(
    heights: Array2,
    dx: float,
    dy: float,
    closed: bool,
    periodic: bool,
    *,
    solver: str = ...,
    young: float = ...,
    poisson: float = ...,
    delta_max: float,
    steps: int = ...,
    material: str = ...,
    yield_strength: float = ...,
    tangent_modulus: float = ...,
    space: str = ...,
    refine: int = ...,
    grading: float = ...,
    layers: int = ...,
    mesher: str = ...,
    timeout: float = ...,
    python: Optional[str] = ...,
    work_dir: Optional[str] = ...,
    boundary: str = ...,
    tolerance: Optional[float] = ...,
    hardness: Optional[float] = ...,
    progress: Progress = ...,
    **kwargs: Any,
) -> dict[str, Any]: ...
def fit_power_law(
    delta_star: Sequence[float],
    force_star: Sequence[float],
    *,
    law: str = ...,
    window: str = ...,
    method: str = ...,
    tolerance: float = ...,
    smoothing: int = ...,
    segments: int = ...,
    **kwargs: Any,
) -> str: ...
def frc(
    *,
    exponent: float,
    damping: float,
    force: Optional[float] = ...,
    base: Optional[float] = ...,
    model: str = ...,
    omega_min: float = ...,
    omega_max: float = ...,
    method: str = ...,
    restoring: str = ...,
    harmonics: Optional[int] = ...,
    max_step: float = ...,
    sweep_points: int = ...,
    progress: Progress = ...,
    **kwargs: Any,
) -> str: ...
def free(
    *,
    exponent: Sequence[float],
    u0: Optional[Sequence[float]] = ...,
    points: int = ...,
    restoring: str = ...,
    **kwargs: Any,
) -> str: ...
def response(
    *,
    exponent: float,
    damping: float,
    omega: float,
    force: Optional[float] = ...,
    base: Optional[float] = ...,
    model: str = ...,
    restoring: str = ...,
    tolerance: float = ...,
    u0: float = ...,
    v0: float = ...,
    periods: int = ...,
    record_periods: int = ...,
    samples_per_period: int = ...,
    rtol: float = ...,
    max_steps: int = ...,
    periodic_tol: float = ...,
    **kwargs: Any,
) -> str: ...
def map(
    *,
    exponent: float,
    damping: float,
    model: str = ...,
    omega_min: float = ...,
    omega_max: float = ...,
    force_min: float = ...,
    force_max: float = ...,
    restoring: str = ...,
    tolerance: float = ...,
    max_step: float = ...,
    taylor_lines: int = ...,
    **kwargs: Any,
) -> str: ...
def compare(
    case: str,
    out_dir: str,
    *,
    solvers: Sequence[str] = ...,
    tolerance: float = ...,
    skip_missing: bool = ...,
    timeout: float = ...,
    **kwargs: Any,
) -> str: ...
def study(
    config: str,
    out_dir: str,
    *,
    quick: bool = ...,
    seeds: Optional[int] = ...,
    no_dynamics: bool = ...,
    solver: Optional[str] = ...,
    timeout: float = ...,
    **kwargs: Any,
) -> str: ...
