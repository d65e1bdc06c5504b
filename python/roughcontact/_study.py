"""``compare`` and ``study`` from Python: a case or study file (TOML) and an output folder."""

from __future__ import annotations

import json
import os
from typing import Any, Union

from . import _core
from ._result import Result

PathLike = Union[str, "os.PathLike[str]"]


class CompareResult(Result):
    """The ``compare`` command's compare.json: ``.reference``, ``.solvers`` (a row each:
    ``.name``, ``.status``, ``.max_rel_diff``, ``.k``, ``.n``, ``.dofs``, ``.seconds``,
    ``.curve``), ``.exceeded`` (solvers beyond ``tolerance``), ``.ran``, ``.skipped``,
    ``.curves`` (delta in m, force in N), ``.provenance``, ``.files`` (the paths written)."""

    reference: str
    exceeded: list[str]
    ran: list[str]
    files: list[str]


class StudyResult(Result):
    """The ``study`` command's JSON: ``.study``, ``.quick``, ``.seeds``, ``.solver``,
    ``.stages_computed``, ``.stages_reused``, ``.cases`` (per case ``.name``, ``.k``, ``.n``,
    ``.k_ci``, ``.n_ci``, ``.r2``, ``.window``, ``.warnings``, ``.k_mean``, ``.k_std``,
    ``.n_mean``, ``.n_std``, ``.thesis_k``, ``.thesis_n``), ``.report`` (path of report.md)."""

    cases: list[Result]
    report: str
    stages_computed: int
    stages_reused: int


def compare(case: PathLike, out_dir: PathLike, **options: Any) -> CompareResult:
    """One contact case through several solvers as ``roughcontact compare CASE -o DIR``:
    ``solvers`` (list, default builtin, fenicsx, freefem, calculix; the first that runs is the
    reference), ``tolerance`` (largest max relative difference in P, 0.05), ``skip_missing``
    (False: a requested solver that does not run raises SolverError), ``timeout`` (s per
    external program, 1800). Writes compare.md/.csv/.svg/.json, provenance.json and run.json
    to ``out_dir``."""
    return CompareResult(json.loads(_core.compare(os.fspath(case), os.fspath(out_dir), **options)))


def study(config: PathLike, out_dir: PathLike, **options: Any) -> StudyResult:
    """A study file end to end as ``roughcontact study CONFIG -o DIR``: ``quick`` (the file's
    [quick] section), ``seeds`` (phase realisations per surface), ``no_dynamics``, ``solver``
    (overrides static.solver), ``timeout`` (s, 1800). Stages stored in ``out_dir`` are reused
    by the next run; report.md is written there."""
    return StudyResult(json.loads(_core.study(os.fspath(config), os.fspath(out_dir), **options)))
