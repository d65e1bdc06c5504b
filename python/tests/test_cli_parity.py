"""Python and the CLI give the same numbers for the same inputs, bit for bit."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

import roughcontact as rc
from conftest import cli_json


def test_surface_heights_bit_for_bit(tmp_path: Path) -> None:
    cli_json("surface", "--grid", "17", "--seed", "7", "--ridges", "10", "--format", "csv", "-o", "s", cwd=tmp_path)
    with open(tmp_path / "s" / "surface.csv") as f:
        # The grid tag is a `#` line before the header.
        z = np.array([float(r["z"]) for r in csv.DictReader(line for line in f if not line.startswith("#"))])
    t = rc.wm(grid=17, seed=7, ridges=10)
    assert np.array_equal(t.heights.ravel(), z)


def test_spectral_bem_load_sweep_bit_for_bit(tmp_path: Path) -> None:
    args = ["--kind", "spectral", "--grid", "33", "--hurst", "0.8", "--seed", "4", "--rq", "2e-9"]
    out = cli_json("static", "--solver", "bem", *args, "--delta-max", "3e-9", "--steps", "5", "-o", "b", cwd=tmp_path)
    r = rc.bem(rc.spectral(grid=33, hurst=0.8, seed=4, rq=2e-9), delta_max=3e-9, steps=5)
    curve = out["curve"]
    assert np.array_equal(r.approach, [p["delta"] for p in curve])
    assert np.array_equal(r.force, [p["force"] for p in curve])
    assert np.array_equal(r.contact_area, [p["contact_area"] for p in curve])
    assert np.array_equal(r.contact_fraction, [p["contact_fraction"] for p in curve])
    assert np.array_equal(r.iterations, [p["cg_iterations"] for p in curve])
    # Load control too: the CLI's --load.
    out = cli_json("static", "--solver", "bem", *args, "--load", "1e-6,2e-6", "-o", "l", cwd=tmp_path)
    r = rc.bem(rc.spectral(grid=33, hurst=0.8, seed=4, rq=2e-9), loads=[1e-6, 2e-6])
    assert np.array_equal(r.approach, [p["delta"] for p in out["curve"]])


def test_builtin_fe_curve_and_fit_bit_for_bit(tmp_path: Path) -> None:
    args = ["--grid", "7", "--ridges", "10", "--seed", "3", "--delta-max", "2e-9", "--steps", "4", "--layers", "3"]
    out = cli_json("static", *args, "-o", "fe", cwd=tmp_path)
    t = rc.wm(grid=7, ridges=10, seed=3)
    r = rc.static(t, solver="builtin", delta_max=2e-9, steps=4, layers=3)
    assert np.array_equal(r.force, [p["force"] for p in out["curve"]])
    assert np.array_equal(r.delta_star, [p["delta_star"] for p in out["curve"]])
    assert np.array_equal(r.force_star, [p["force_star"] for p in out["curve"]])
    fit = cli_json("fit", str(tmp_path / "fe" / "force.csv"), "--window", "all", "-o", "fit", cwd=tmp_path)
    f = rc.fit_power_law(r.delta_star, r.force_star, window="all")
    assert (f.k, f.n) == (fit["k"], fit["n"])
    assert np.array_equal(f.n_ci, fit["n_ci"])
    assert f.warnings == fit["warnings"]


def test_frc_bit_for_bit(tmp_path: Path) -> None:
    out = cli_json("frc", "--exponent", "1.5", "--damping", "0.05", "--force", "0.2", "-o", "frc", cwd=tmp_path)
    r = rc.frc(exponent=1.5, damping=0.05, force=0.2)
    assert np.array_equal(r.omega, [p["omega"] for p in out["points"]])
    assert np.array_equal(r.amplitude, [p["amplitude"] for p in out["points"]])
    assert np.array_equal(r.stable, [p["stable"] for p in out["points"]])
    assert [f.omega for f in r.folds] == [f["omega"] for f in out["folds"]]
    assert len(r.folds) == 2  # the hardening n = 1.5 curve bends over at F-hat = 0.2


def test_free_bit_for_bit(tmp_path: Path) -> None:
    out = cli_json("free", "--exponent", "1.5,0.8", "--points", "9", "-o", "free", cwd=tmp_path)
    r = rc.free(exponent=[1.5, 0.8], points=9)
    assert np.array_equal(r.u_max, out["u_max"])
    assert np.array_equal(r.u0, [p["u0"] for p in out["points"]])
    assert np.array_equal(r.omega0, [p["omega0"] for p in out["points"]])
    assert np.array_equal(r.period, [p["period"] for p in out["points"]])
    assert np.array_equal(r.contact_loss, [p["contact_loss"] for p in out["points"]])
    # Explicit u0 beyond u_max: an orbit with contact loss, one exponent (scalar JSON keys).
    out = cli_json("free", "--exponent", "1.5", "--u0", "0.2,1.2", "-o", "free1", cwd=tmp_path)
    r = rc.free(exponent=1.5, u0=[0.2, 1.2])
    assert r.u_max == out["u_max"] and r.exponent == out["exponent"]
    assert np.array_equal(r.omega0, [p["omega0"] for p in out["points"]])
    assert list(r.contact_loss) == [False, True]


def test_response_bit_for_bit(tmp_path: Path) -> None:
    args = ["--exponent", "1.5", "--damping", "0.05", "--force", "0.2", "--omega", "0.9", "--periods", "30"]
    out = cli_json("response", *args, "--record-periods", "5", "-o", "resp", cwd=tmp_path)
    r = rc.response(exponent=1.5, damping=0.05, force=0.2, omega=0.9, periods=30, record_periods=5)
    for key in ("max", "min", "amplitude", "contact_loss", "contact_losses", "periodic", "poincare_mismatch"):
        assert getattr(r, key) == out[key], key
    assert r.rhs_evaluations == out["rhs_evaluations"]
    with open(tmp_path / "resp" / "response.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    # The CSV holds the recorded history as the shortest round-trip decimal: equal as floats.
    assert np.array_equal(r.tau, [float(x["tau"]) for x in rows])
    assert np.array_equal(r.u, [float(x["u"]) for x in rows])
    assert np.array_equal(r.v, [float(x["v"]) for x in rows])
    assert r.poincare.shape[1] == 3
    # restoring auto reports the law it used and the Taylor error, as the CLI does.
    out = cli_json("response", *args, "--restoring", "auto", "-o", "auto", cwd=tmp_path)
    r = rc.response(exponent=1.5, damping=0.05, force=0.2, omega=0.9, periods=30, restoring="auto")
    assert (r.restoring, r.taylor_error, r.amplitude) == (out["restoring"], out["taylor_error"], out["amplitude"])


def test_map_bit_for_bit(tmp_path: Path) -> None:
    args = ["--exponent", "1.5372", "--damping", "0.05", "--omega-min", "0.7", "--omega-max", "1.2"]
    args += ["--force-min", "0.05", "--force-max", "0.25", "--taylor-lines", "1"]
    out = cli_json("map", *args, "-o", "map", cwd=tmp_path)
    r = rc.map(
        exponent=1.5372, damping=0.05, omega_min=0.7, omega_max=1.2, force_min=0.05, force_max=0.25, taylor_lines=1
    )
    # Every key of the CLI's JSON but its timing and the files it wrote, value for value.
    skip = {"seconds", "csv", "figure"}
    assert set(out) - skip == set(r.keys()) - {"seconds"}
    for key in set(out) - skip:
        assert r.to_dict()[key] == out[key], key
    assert len(r.cusps) == 1  # the thesis case's cusp (F-hat_c ~ 0.1419) lies in this box
