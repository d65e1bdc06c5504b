"""The package imports from the installed wheel; topographies; bad inputs name the argument."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import roughcontact as rc
from conftest import REPO


def test_imported_from_the_installed_wheel_not_the_source_tree() -> None:
    assert not Path(rc.__file__).resolve().is_relative_to(REPO / "python" / "roughcontact")
    assert rc.__version__.count(".") == 2


def test_topography_grid_conventions() -> None:
    h = np.arange(12.0).reshape(4, 3) * 1e-9
    t = rc.Topography(h, (4e-6, 3e-6), periodic=True)
    assert t.heights is h  # float64 input is kept, not copied
    assert t.pixel_sizes == (1e-6, 1e-6)
    assert t.periodic and t.grid == "open"
    c = rc.Topography(h, (3e-6, 2e-6), grid="closed")
    assert c.pixel_sizes == (1e-6, 1e-6)
    w = rc.wm(grid=17)
    assert w.grid == "closed" and w.heights.shape == (17, 17)
    assert w.physical_sizes == (1e-6, 1e-6)
    assert w.pixel_sizes[0] == 1e-6 / 16


def test_open_and_closed_periodic_grids_solve_alike() -> None:
    # A spectral surface is an open periodic grid of 32 samples; the closed grid of 33 points
    # (sample 0 repeated at x = L, y = L) is the same periodic BEM problem.
    o = rc.spectral(grid=32, hurst=0.7, seed=5)
    assert o.grid == "open" and o.periodic and o.pixel_sizes[0] == 1e-6 / 32
    c = rc.Topography(np.pad(o.heights, ((0, 1), (0, 1)), mode="wrap"), o.physical_sizes, True, grid="closed")
    a = rc.bem(o, approaches=[2e-10, 5e-10])
    b = rc.bem(c, approaches=[2e-10, 5e-10])
    assert a.pressure is not None and b.pressure is not None
    assert a.pressure.shape == b.pressure.shape == (2, 32, 32)
    assert np.array_equal(a.force, b.force)
    assert np.array_equal(a.pressure, b.pressure)


def test_write_and_read_back_bit_exact(tmp_path: Path) -> None:
    t = rc.Topography(np.random.default_rng(1).normal(size=(8, 6)) * 1e-9, (8e-6, 6e-6))
    for fmt in ("x3p", "gsf", "matrix", "xyz"):
        p = tmp_path / f"s.{fmt}"
        t.write(p)
        r = rc.read_topography(p, pixel_size=1e-6) if fmt == "matrix" else rc.read_topography(p)
        assert r.heights.shape == (8, 6), fmt
        assert r.pixel_sizes == pytest.approx((1e-6, 1e-6), rel=1e-12), fmt
        if fmt != "gsf":  # GSF stores 32-bit floats
            assert np.array_equal(r.heights, t.heights), fmt


def test_measured_fixture_reads_and_analyses() -> None:
    files = sorted((REPO / "fixtures" / "topography").glob("*.x3p"))
    assert files, "fixtures/topography has X3P files"
    t = rc.read_topography(files[0])
    a = t.analyse()
    assert a.rq > 0 and a.rms_slope > 0
    q, c = a.psd
    assert q.shape == c.shape and q.size > 3 and (np.diff(q) > 0).all()


def _message(e: pytest.ExceptionInfo[ValueError]) -> str:
    return str(e.value)


def test_bad_inputs_raise_value_error_naming_the_argument() -> None:
    s = rc.spectral(grid=9)
    with pytest.raises(ValueError) as e:
        rc.bem(np.zeros((4, 5)), physical_sizes=(1e-6, 1.25e-6), delta_max=1e-9)
    assert "heights" in _message(e)
    with pytest.raises(ValueError) as e:
        rc.Topography(np.array([[0.0, np.nan], [0.0, 0.0]]), 1e-6)
    assert "invalid parameter heights = nan" in _message(e)
    with pytest.raises(ValueError) as e:
        rc.bem(s, young=-1e9, delta_max=1e-10)
    assert _message(e).startswith("invalid parameter young = -1000000000")
    with pytest.raises(ValueError) as e:
        rc.bem(np.zeros(16), physical_sizes=1e-6, delta_max=1e-9)
    assert "heights = 1-D array" in _message(e)
    with pytest.raises(ValueError) as e:
        rc.bem(s, delta_max=1e-10, yuong=1e9)
    assert "yuong" in _message(e)
    with pytest.raises(ValueError) as e:
        rc.wm(grid=9, dimension=3.5)
    assert "fractal_dimension = 3.5" in _message(e)
    with pytest.raises(ValueError) as e:
        rc.bem(np.zeros((4, 4)), delta_max=1e-9)
    assert "physical_sizes" in _message(e)
    with pytest.raises(ValueError) as e:
        rc.frc(exponent=1.5, damping=0.05, force=0.1, omega_min=2.0, omega_max=1.0)
    assert "omega_max" in _message(e)
    with pytest.raises(ValueError) as e:
        rc.set_num_threads(-1)
    assert "invalid parameter n = -1" in _message(e)


def test_solver_error_carries_the_data() -> None:
    s = rc.spectral(grid=17, seed=2)
    with pytest.raises(rc.NotConvergedError) as e:
        rc.bem(s, delta_max=5e-10, steps=1, max_iterations=2)
    assert isinstance(e.value, rc.SolverError)
    assert "did not converge" in str(e.value) and e.value.method  # type: ignore[attr-defined]
