"""Side-by-side check against SurfaceTopography (Pastewka et al.): read each file given on the
command line (X3P and height matrices with SurfaceTopography's own readers; GSF and x y z tables
with numpy, SurfaceTopography having no reader for them), remove the mean, and print as JSON
Sq (areal Rq), rms gradient, rms curvature and the isotropic PSD (Hann window, log bins)."""
import json
import sys

import numpy as np
from SurfaceTopography import Topography, read_topography


def read_gsf(fn):
    raw = open(fn, "rb").read()
    nul = raw.index(b"\0")
    keys = dict(l.split("=", 1) for l in raw[:nul].decode().splitlines()[1:] if "=" in l)
    keys = {k.strip(): v.strip() for k, v in keys.items()}
    nx, ny = int(keys["XRes"]), int(keys["YRes"])
    start = nul + (4 - nul % 4)
    h = np.frombuffer(raw[start:], dtype="<f4").astype(float).reshape(ny, nx).T
    assert keys.get("XYUnits", "m") == "m" and keys.get("ZUnits", "m") == "m"
    return Topography(h, (float(keys["XReal"]), float(keys["YReal"])), periodic=False)


def read_xyz(fn):
    d = np.loadtxt(fn, delimiter=",", skiprows=1)
    xs, ys = np.unique(d[:, 0]), np.unique(d[:, 1])
    nx, ny = len(xs), len(ys)
    h = np.empty((nx, ny))
    h[np.searchsorted(xs, d[:, 0]), np.searchsorted(ys, d[:, 1])] = d[:, 2]
    dx, dy = (xs[-1] - xs[0]) / (nx - 1), (ys[-1] - ys[0]) / (ny - 1)
    return Topography(h, (nx * dx, ny * dy), periodic=False)


out = {}
for fn in sys.argv[1:]:
    if fn.endswith(".gsf"):
        t = read_gsf(fn)
    elif fn.endswith(".csv"):
        t = read_xyz(fn)
    else:
        t = read_topography(fn, periodic=False)
        if t.unit != "m":
            t = t.to_unit("m")
    t = t.detrend("center")
    q, c = t.power_spectrum_from_area(window="hann", reliable=False)
    out[fn] = {
        "nx": int(t.nb_grid_pts[0]),
        "ny": int(t.nb_grid_pts[1]),
        "rq": float(t.Sq()),
        "rms_slope": float(t.rms_gradient()),
        "rms_curvature": float(t.rms_curvature_from_area()),
        "psd_q": [float(v) for v in np.ma.compressed(q)],
        "psd_c": [float(v) for v in np.ma.compressed(c)],
    }
print(json.dumps(out))
