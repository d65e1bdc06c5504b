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
