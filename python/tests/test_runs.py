"""``compare`` and ``study`` from Python: the CLI's files and JSON, the same numbers; the
oscillator functions' bad keywords."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import roughcontact as rc
from conftest import cli_json

CASE = """[surface]
dimension = 2.4
roughness = 1.36e-11
ridges = 10
grid = 9

[material]
kind = "elastic"
young = 200e9
poisson = 0.3

[static]
space = "3d"
steps = 4
delta_max = 2e-9
"""

STUDY = """[study]
name = "py-small"

[[surface]]
name = "D2.4"
dimension = 2.4
roughness = 1.36e-11
ridges = 10
grid = 33

[[material]]
name = "elastic"
kind = "elastic"
young = 200e9
poisson = 0.3

[[case]]
name = "D2.4"
surface = "D2.4"
material = "elastic"

[static]
solver = "bem"
space = "3d"
steps = 8
delta_max = 5e-9

[fit]
window = "all"
"""


def test_compare_writes_the_cli_files_and_numbers(tmp_path: Path) -> None:
    case = tmp_path / "case.toml"
    case.write_text(CASE)
    solvers = ["builtin", "bem"]
    out = cli_json("compare", str(case), "--solvers", ",".join(solvers), "--tolerance", "10", "-o", "cli", cwd=tmp_path)
    r = rc.compare(case, tmp_path / "py", solvers=solvers, tolerance=10.0)
    assert r.ran == out["ran"] == solvers and r.reference == "builtin"
    # The same curves (delta in m, force in N), bit for bit, and the same differences.
    # (A curve's `seconds` is its timing.)
    stored = json.loads((tmp_path / "py" / "compare.json").read_text())["curves"]
    assert [c["points"] for c in stored] == [c["points"] for c in out["curves"]]
    assert [c.solver for c in r.curves] == solvers
    assert [s.max_rel_diff for s in r.solvers] == [s["max_rel_diff"] for s in out["solvers"]]
    assert set(r.keys()) == set(out)
    for f in r.files:
        assert Path(f).is_file(), f
    assert r.exceeded == []


def test_compare_refuses_a_missing_solver_without_skip_missing(tmp_path: Path) -> None:
    case = tmp_path / "case.toml"
    case.write_text(CASE)
    with pytest.raises(ValueError, match="solver"):
        rc.compare(case, tmp_path / "o", solvers=["no-such-solver"])
    with pytest.raises(ValueError, match="tolerance"):
        rc.compare(case, tmp_path / "o", tolerance=-1.0)


def test_study_runs_the_file_and_matches_the_cli(tmp_path: Path) -> None:
    cfg = tmp_path / "study.toml"
    cfg.write_text(STUDY)
    out = cli_json("study", str(cfg), "-o", "cli", cwd=tmp_path)
    r = rc.study(cfg, tmp_path / "py")
    assert r.study == "py-small" and r.solver == "bem" and r.stages_computed > 0
    assert Path(r.report).is_file()
    (c,) = r.cases
    assert (c.k, c.n) == (out["cases"][0]["k"], out["cases"][0]["n"])
    assert np.array_equal(c.n_ci, out["cases"][0]["n_ci"])
    # A second run reuses every stored stage.
    again = rc.study(cfg, tmp_path / "py")
    assert again.stages_computed == 0 and again.stages_reused == r.stages_computed
    assert again.cases[0].n == c.n


BAD: list[tuple[Callable[..., Any], dict[str, Any], str]] = [
    (rc.free, {"exponent": 1.5, "pointz": 3}, "pointz"),
    (rc.free, {"exponent": 1.5, "points": 1}, "points"),
    (rc.free, {"exponent": 1.5, "restoring": "taylor"}, "restoring"),
    (rc.free, {"exponent": -1.0}, "exponent"),
    (rc.response, {"exponent": 1.5, "damping": 0.05, "force": 0.1, "omega": 1.0, "rtol": 1.0}, "rtol"),
    (rc.response, {"exponent": 1.5, "damping": 0.05, "base": 0.1, "omega": 1.0}, "force"),
    (rc.response, {"exponent": 1.5, "damping": -0.1, "force": 0.1, "omega": 1.0}, "damping"),
    (rc.response, {"exponent": 1.5, "damping": 0.05, "force": 0.1, "omega": 1.0, "omega_max": 2.0}, "omega_max"),
    (rc.map, {"exponent": 1.5, "damping": 0.05, "max_step": 0.0}, "max_step"),
    (rc.map, {"exponent": 1.5, "damping": 0.05, "model": "wind"}, "model"),
    (rc.map, {"exponent": 1.5, "damping": 0.05, "restoring": "table"}, "restoring"),
    (rc.map, {"exponent": 1.5, "damping": 0.05, "force_min": 0.3, "force_max": 0.1}, "force"),
    (rc.study, {"config": "x.toml", "out_dir": "o", "seeds": 0}, "seeds"),
    (rc.study, {"config": "x.toml", "out_dir": "o", "quik": True}, "quik"),
]


@pytest.mark.parametrize("fn,kwargs,name", BAD)
def test_bad_keywords_raise_value_error_naming_the_argument(
    fn: Callable[..., Any], kwargs: dict[str, Any], name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=name):
        fn(**kwargs)
