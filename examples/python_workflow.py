"""From a measured topography to a frequency response, with the Python package.

Reads the measured scan ``fixtures/topography/study_scan.txt`` (a height matrix with a
Gwyddion header, one missing point), analyses it (Rq, rms slope, PSD, Hurst exponent), solves
the elastic contact of a rigid flat on it by the half-space BEM (free boundary: a measured
patch is not periodic), fits P* = k (delta*)^n, and computes the frequency-response curve of
the contact oscillator with the fitted exponent. With matplotlib installed it saves three
figures to the output directory (first argument, default ``python-example-out``).

    pip install ./python && python examples/python_workflow.py out
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import roughcontact as rc

HERE = Path(__file__).resolve().parent
SCAN = HERE.parent / "fixtures" / "topography" / "study_scan.txt"


def main(out: Path) -> int:
    topo = rc.read_topography(SCAN, detrend="plane")
    an = topo.analyse()
    print(f"{SCAN.name}: {topo}, Rq = {an.rq:.4e} m, rms slope = {an.rms_slope:.4f}, H = {an.hurst}")

    curve = rc.static(topo, solver="bem", boundary="free", young=200e9, poisson=0.3, delta_max=2 * an.rq, steps=16)
    fit = rc.fit_power_law(curve.delta_star, curve.force_star)
    print(f"P* = {fit.k:.5g} (delta*)^{fit.n:.4f}, n 95 % CI [{fit.n_ci[0]:.4f}, {fit.n_ci[1]:.4f}]")
    for w in fit.warnings:
        print(f"warning: {w}")

    response = rc.frc(exponent=float(fit.n), damping=0.05, force=0.2)
    stable = int(np.count_nonzero(response.stable))
    print(f"FRC: {response.omega.size} points, {stable} stable, {len(response.folds)} folds")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no figures")
        return 0
    out.mkdir(parents=True, exist_ok=True)
    q, c = an.psd
    fig, ax = plt.subplots()
    ax.loglog(q[c > 0], c[c > 0])
    ax.set_xlabel("q (1/m)")
    ax.set_ylabel("C (m^4)")
    fig.savefig(out / "psd.png")
    fig, ax = plt.subplots()
    ax.loglog(curve.delta_star, curve.force_star, "o", label="BEM")
    ax.loglog(curve.delta_star, fit.k * curve.delta_star**fit.n, label=f"fit n = {fit.n:.3f}")
    ax.set_xlabel("delta* = delta / L")
    ax.set_ylabel("P* = P / (A0 E')")
    ax.legend()
    fig.savefig(out / "force.png")
    fig, ax = plt.subplots()
    ax.plot(response.omega[response.stable], response.amplitude[response.stable], ".", label="stable")
    ax.plot(response.omega[~response.stable], response.amplitude[~response.stable], ".", label="unstable")
    ax.set_xlabel("Omega")
    ax.set_ylabel("amplitude")
    ax.legend()
    fig.savefig(out / "frc.png")
    print(f"wrote {out}/psd.png, force.png, frc.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "python-example-out")))
