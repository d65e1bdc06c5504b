"""The contact oscillator beyond the FRC: free vibration, forced time histories, the map.

All quantities are normalised as in the CLI (docs/theory.md section 3): displacement
u = z/z_s (z_s the static deflection under the load W), time tau = omega_n t, frequency
Omega = omega/omega_n, forcing F-hat = F/W (Model I) or base amplitude Z = Y/z_s (Model II).
"""

from __future__ import annotations

import json
from typing import Any, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _core
from ._result import Result


class FreeResult(Result):
    """The ``free`` command's curve: ``.exponent`` and ``.u_max`` (one value, or one per
    exponent), ``.points`` (its JSON list); per orbit the arrays ``.u0`` (initial displacement
    at rest), ``.omega0`` (natural frequency Omega_0), ``.period`` (tau_0), ``.contact_loss``
    (bool), ``.u_low``, ``.u_high`` (turning points), ``.flight_time``, and ``.exponents``
    (the exponent of each orbit)."""

    u0: npt.NDArray[np.float64]
    omega0: npt.NDArray[np.float64]
    period: npt.NDArray[np.float64]
    contact_loss: npt.NDArray[np.bool_]
    exponents: npt.NDArray[np.float64]

    def __init__(self, data: dict[str, Any]) -> None:
        super().__init__(data)
        pts = data["points"]
        for key in ("u0", "omega0", "period", "u_low", "u_high", "flight_time"):
            setattr(self, key, np.array([p[key] for p in pts], dtype=np.float64))
        self.exponents = np.array([p["exponent"] for p in pts], dtype=np.float64)
        self.contact_loss = np.array([p["contact_loss"] for p in pts], dtype=bool)


class ResponseResult(Result):
    """The ``response`` command's summary of the last forcing period (``.max``, ``.min``,
    ``.amplitude``, ``.contact_loss``, ``.contact_losses``, ``.periodic``,
    ``.poincare_mismatch``, ``.restoring``, ``.rhs_evaluations``, ...: its JSON keys) and the
    recorded history as arrays: ``.tau`` (time), ``.u`` (displacement), ``.v`` (velocity u'),
    ``.poincare`` (one row [tau, u, u'] per forcing period)."""

    tau: npt.NDArray[np.float64]
    u: npt.NDArray[np.float64]
    v: npt.NDArray[np.float64]
    poincare: npt.NDArray[np.float64]
    amplitude: float
    periodic: bool

    def __init__(self, data: dict[str, Any]) -> None:
        super().__init__(data)
        self.poincare = np.array(data["poincare"], dtype=np.float64).reshape(-1, 3)


class MapResult(Result):
    """The ``map`` command's (Omega, F-hat) map: ``.fold_curves``, ``.contact_loss_curve``,
    ``.taylor_boundary``, ``.period_doubling_curves`` (lists of curves, each with
    ``.points``: ``.omega``, ``.force``, ``.amplitude``), ``.cusps``, ``.notes``,
    ``.seconds``, ``.exponent``, ``.damping``, ``.tolerance``, ``.restoring`` (its JSON
    keys)."""

    fold_curves: list[Result]
    cusps: list[Result]
    notes: list[str]


def free(*, exponent: Union[float, Sequence[float]], **options: Any) -> FreeResult:
    """Free undamped vibration u'' + (1/n)[(1+u)_+^n - 1] = 0 as ``roughcontact free``:
    ``exponent`` (n > 0, one value or a list), ``u0`` (initial displacements at rest, a list;
    default ``points`` (201) values over -1 <= u0 <= u_max), ``restoring`` ("exact")."""
    ns = [float(exponent)] if isinstance(exponent, (int, float)) else [float(n) for n in exponent]
    return FreeResult(json.loads(_core.free(exponent=ns, **options)))


def response(**options: Any) -> ResponseResult:
    """A forced time history of the contact oscillator as ``roughcontact response``:
    ``exponent`` (n), ``damping`` (zeta), ``omega`` (Omega), ``force`` (F-hat, model
    "force") or ``base`` (Z, models "base", "base-thesis"), ``model``, ``restoring``
    ("exact", "taylor", "auto"), ``tolerance`` (auto: Taylor amplitude error, 0.01), ``u0``,
    ``v0`` (initial state, 0), ``periods`` (100), ``record_periods`` (20),
    ``samples_per_period`` (100), ``rtol`` (1e-9; atol = rtol/100), ``max_steps``
    (2000000), ``periodic_tol`` (1e-6)."""
    return ResponseResult(json.loads(_core.response(**options)))


def map(**options: Any) -> MapResult:  # noqa: A001 - the CLI's command name
    """The (Omega, F-hat) map of the contact oscillator as ``roughcontact map``: ``exponent``
    (n), ``damping`` (zeta), ``model`` ("force", "base", "base-thesis"; for Model II the
    "force" is Z), ``omega_min`` (0.5), ``omega_max`` (1.5), ``force_min`` (0.01),
    ``force_max`` (0.3), ``restoring`` ("exact", "taylor", "auto"), ``tolerance`` (Taylor
    boundary, 0.01), ``max_step`` (seeding FRC, 0.03), ``taylor_lines`` (5)."""
    return MapResult(json.loads(_core.map(**options)))


