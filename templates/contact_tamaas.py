# roughcontact: frictionless contact of a rough elastic half-space with a rigid flat (Tamaas).
# Tested with Tamaas 2.9.0 (pip install tamaas, in a virtual environment).
# Run: python3 contact_tamaas.py      (the python3 that imports tamaas)
#
# Problem (roughcontact docs/theory.md, the half-space section): the surface in HEIGHTS (one
# period of a periodic surface; rows x columns of heights in m; one row = a profile in plane
# strain) on an elastic half-space of modulus E* = E / (1 - nu^2), pressed by a rigid flat.
# Tamaas (Frerot, Anciaux, Rey, Pham-Ba, Molinari 2020, "Tamaas: a library for elastic-plastic
# contact of periodic rough surfaces", JOSS 5(51), 2121) solves it by FFT-BEM with the
# periodic spectral kernel u~ = 2 p~ / (E* |q|) and the Polonsky-Keer constrained conjugate
# gradient (Polonsky & Keer 1999; Rey, Anciaux & Molinari 2017), or with a pressure cap
# p <= PMAX by Kato's saturated solver.
# Tamaas's convention: the displacement u equals the surface height h where in contact
# (gap = u - h >= 0), so the approach of the flat from first contact (roughcontact's delta)
# is delta = max(h) - mean(u), and the mean gap is mean(u) - mean(h) = (max(h) - mean(h)) - delta.
# MODE "displacement": each delta in VALUES is imposed through the mean gap (gap control);
# MODE "load": each total force in VALUES (N; mean pressure = force / AREA) is imposed (load
# control) and delta is read back. Forces: mean pressure x AREA (plane strain: per unit depth
# x the depth L, AREA = L^2 either way).
# Output: CSV (step, delta, force, contact_nodes, iterations, dofs): contact_nodes = grid
# points with p > 1e-10 max p, iterations 0 (Tamaas does not report it), dofs = grid points;
# written only when every step converged (Tamaas's error <= 10 TOL within MAX_ITER
# iterations, and delta met to DELTA_RTOL; GAP_ACCEPT where only gap control can run: see
# pressure_of). Exit status 2: no convergence, with one stderr line naming the step, the delta
# (or load), the contact count of the step before and the fallbacks tried. An elastic delta at
# or beyond full contact (max(h) - mean(h): the mean gap would be negative, which Tamaas
# reports as a NaN) is refused before Tamaas runs.
import os
import sys

import numpy as np
import tamaas as tm

HEIGHTS = "{{heights_file}}"
OUTPUT = "{{output}}"
LENGTH = {{length}}
AREA = {{area}}
E = {{young}}
NU = {{poisson}}
MODE = "{{mode}}"
VALUES = [{{values}}]
PMAX = {{pmax}}
TOL = {{tolerance}}

tm.set_log_level(tm.LogLevel.warning)
# Tamaas runs in scaled units (lengths / LENGTH, stresses / E): its error measures are then
# O(1)-scaled and converge to TOL (in SI units, micrometre heights stall them near 1e-10).
# Lengths and pressures are converted back when written.
h = np.atleast_2d(np.loadtxt(HEIGHTS, delimiter=",")) / LENGTH
profile = h.shape[0] == 1
if profile:
    h = np.ascontiguousarray(h[0])
    model = tm.ModelFactory.createModel(tm.model_type.basic_1d, [1.0], [h.size])
else:
    model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [1.0, 1.0], list(h.shape))
model.E = 1.0
model.nu = NU
full_contact = float(h.max() - h.mean())
capped = np.isfinite(PMAX)


MAX_ITER = 100000
# Gap-control iterations that give the starting pressure of the load-controlled refinement
# (gap control converges slowly on rough grids with few contact points: 2000 iterations of a
# 256^2 grid take 30 s and stall near 1e-8, while each load-controlled solve converges to TOL
# in well under a second), and the relative accuracy of delta that refinement reaches (the
# force then to about n x DELTA_RTOL).
GAP_ITER = 100
DELTA_RTOL = 1e-11
# Gap control's accepted error where load control cannot run (a single point in contact): its
# error measure stalls near 1e-10..1e-8 there while the pressure it finds gives the same delta
# back to about 1e-10 (measured).
GAP_ACCEPT = 1e-8


# What pressure_of tried for the current step, named when it fails.
TRIED = []


def secant(delta, p):
    """The mean pressure whose load-controlled approach is delta (secant in log-log)."""
    d, err = approach_of(p)
    prev = None
    for _ in range(60):
        if not (err <= 10 * TOL) or not (d > 0):
            return p, err
        if abs(d - delta) <= DELTA_RTOL * delta:
            return p, err
        # Local exponent of P ~ delta^n from the last two solves (n = 1.5 to start: Hertz).
        n = 1.5 if prev is None else np.log(p / prev[0]) / np.log(d / prev[1])
        if not np.isfinite(n) or n <= 0:
            n = 1.5
        prev = (p, d)
        p = p * (delta / d) ** n
        d, err = approach_of(p)
    return p, float("inf")


def approach_of(mean_pressure):
    """delta at a mean pressure: load control."""
    if capped:
        solver = tm.KatoSaturated(model, h, TOL, PMAX / E)
    else:
        solver = tm.PolonskyKeerRey(model, h, TOL)
    solver.max_iter = MAX_ITER
    err = solver.solve(mean_pressure)
    return float(h.max() - np.mean(model.displacement)), err


def pressure_of(delta):
    """Mean pressure at an approach delta, its error and the error accepted. Elastic: gap
    control for GAP_ITER iterations (its error measure stalls near 1e-8 on rough grids with few
    contact points), then, unless it converged to TOL, a secant iteration on load control (each
    solve converged to TOL) in log p against log delta from the gap-control pressure, until
    delta is met to DELTA_RTOL. Where load control fails (Tamaas raises on a contact of a single
    grid point), gap control runs on to MAX_ITER and is accepted at GAP_ACCEPT. Capped:
    bisection on load control to 1e-12 of the load."""
    if not capped:
        if not (delta < full_contact):
            raise ValueError(f"delta {delta * LENGTH:e} m needs more than full contact (max h - mean h = {full_contact * LENGTH:e} m)")
        TRIED.append(f"gap control ({GAP_ITER} iterations)")
        solver = tm.PolonskyKeerRey(model, h, TOL, tm.PolonskyKeerRey.gap, tm.PolonskyKeerRey.gap)
        solver.max_iter = GAP_ITER
        err = solver.solve(full_contact - delta)
        p = float(np.mean(model.traction))
        if err <= 10 * TOL:
            return p, err, 10 * TOL
        if not (p > 0):
            # No usable start: a pressure of the right order (the full-contact pressure scale
            # of a surface with slopes of order delta / LENGTH, in units of E).
            p = delta
        try:
            TRIED.append("load-control secant")
            p, err = secant(delta, p)
            return p, err, 10 * TOL
        except Exception as e:  # Tamaas's own FloatingPointError type
            print(f"roughcontact: load control failed ({e}); gap control to {MAX_ITER} iterations", flush=True)
        TRIED.append(f"gap control ({MAX_ITER} iterations)")
        solver = tm.PolonskyKeerRey(model, h, TOL, tm.PolonskyKeerRey.gap, tm.PolonskyKeerRey.gap)
        solver.max_iter = MAX_ITER
        err = solver.solve(full_contact - delta)
        return float(np.mean(model.traction)), err, GAP_ACCEPT
    TRIED.append("bisection on load control (Kato, capped)")
    lo, hi = 0.0, PMAX / E
    d_hi, err = approach_of(hi * (1 - 1e-9))
    if d_hi < delta:
        return float("nan"), float("inf"), 10 * TOL
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        d, err = approach_of(mid)
        if d < delta:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-12 * hi:
            break
    return float(np.mean(model.traction)), err, 10 * TOL


def fail(step, value, why):
    """One stderr line on the step that did not converge, then exit status 2."""
    at = f"delta {value:e} m" if MODE == "displacement" else f"load {value:e} N"
    before = f"{rows[-1][3]} points in contact at step {step - 1}" if rows else "the first step"
    tried = ", then ".join(TRIED) if TRIED else "load control (Polonsky-Keer)"
    print(
        f"roughcontact: Tamaas did not converge at step {step} of {len(VALUES)} ({at}; {before}; "
        f"{h.size} grid points): {why}; tried {tried}",
        file=sys.stderr,
        flush=True,
    )
    sys.exit(2)


rows = []
for step, value in enumerate(VALUES, start=1):
    TRIED.clear()
    try:
        if MODE == "displacement":
            delta = value
            p_mean, err, accept = pressure_of(delta / LENGTH)
            p_mean *= E
        else:
            p_mean = value / AREA
            delta, err = approach_of(p_mean / E)
            delta *= LENGTH
            accept = 10 * TOL
    except Exception as e:  # Tamaas's FloatingPointError, or the full-contact bound
        fail(step, value, str(e).replace("\n", " "))
    if not (err <= accept) or not np.isfinite(p_mean):
        fail(step, value, f"error {err:e} > {accept:e}")
    p = np.asarray(model.traction)
    n_contact = int(np.count_nonzero(p > 1e-10 * max(float(p.max()), 1e-300)))
    force = p_mean * AREA
    rows.append((step, delta, force, n_contact, 0, h.size))
    print(f"step {step} delta {delta:.9e} force {force:.9e} contact {n_contact} error {err:.3e}", flush=True)

tmp = OUTPUT + ".tmp"
with open(tmp, "w") as f:
    f.write("step,delta,force,contact_nodes,iterations,dofs\n")
    for (s, d, w, nc, its, n) in rows:
        f.write(f"{s},{d:.17e},{w:.17e},{nc},{its},{n}\n")
os.replace(tmp, OUTPUT)
