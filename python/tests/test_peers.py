"""Side by side with the peers: Tamaas (PolonskyKeerRey) and SurfaceTopography."""

from __future__ import annotations

import numpy as np

import roughcontact as rc
from conftest import skip


def test_bem_against_tamaas_polonsky_keer_rey() -> None:
    try:
        import tamaas as tm  # type: ignore[import-not-found]
    except ImportError:
        skip("tamaas (pip install 'tamaas==2.9.*')")
    length, young, poisson = 1e-6, 200e9, 0.3
    topo = rc.spectral(grid=64, length=length, hurst=0.8, rq=1e-9, seed=11)  # open periodic
    h = topo.heights
    loads = [2e-6, 8e-6]
    r = rc.bem(topo, young=young, poisson=poisson, loads=loads, tolerance=1e-12, fields=[])
    tm.set_log_level(tm.LogLevel.warning)
    model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [1.0, 1.0], list(h.shape))
    model.E, model.nu = 1.0, poisson
    hn = h / length
    for w, approach in zip(loads, r.approach):
        solver = tm.PolonskyKeerRey(model, hn, 1e-12)
        solver.max_iter = 100000
        solver.solve(w / (length * length * young))
        theirs = (hn.max() - np.mean(model.displacement)) * length
        assert abs(approach - theirs) <= 1e-6 * theirs, (approach, theirs)


def test_surfacetopography_topography_passed_in_directly() -> None:
    try:
        from SurfaceTopography import Topography as STTopography  # type: ignore[import-not-found]
    except ImportError:
        skip("SurfaceTopography (pip install SurfaceTopography)")
    rng = np.random.default_rng(3)
    h = rng.normal(size=(48, 40)) * 1e-9
    st = STTopography(h, physical_sizes=(4.8e-6, 4.0e-6), periodic=False)
    a = rc.analyse(st, detrend="none", window="none")
    assert abs(a.rq - st.rms_height_from_area()) <= 1e-12 * a.rq
    assert abs(a.rms_slope - st.rms_gradient()) <= 1e-12 * a.rms_slope
    square = STTopography(h[:40, :40], physical_sizes=(4.0e-6, 4.0e-6), periodic=False)
    r = rc.bem(square, delta_max=1e-9, steps=2, boundary="free", fields=[])
    assert r.force.shape == (2,) and r.force[1] > r.force[0] > 0
