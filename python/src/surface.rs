//! Surfaces: the CLI's generators (same parameters, same defaults), measured files read with
//! the CLI's options, the `analyse` quantities, and the topography writers.

use crate::args::{no_extra, Surface};
use crate::errors::{bad, IntoPy};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use roughcontact::surface::{HeightMap, RidgeIndexing, SpectralAmplitude, SpectralParams, SurfaceKind, WmParams};
use roughcontact::topography::analysis::{analyse as analyse_topography, Options};
use roughcontact::topography::detrend::Detrend;
use roughcontact::topography::format::{self, Format, ReadOptions};
use roughcontact::topography::missing::FillRule;
use roughcontact::topography::psd::Window;

/// An n × m numpy array owning `z` (moved, not copied).
pub fn array2<'py>(py: Python<'py>, z: Vec<f64>, n: usize, m: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_vec(py, z).reshape([n, m])
}

/// (heights, length L, periodic, grid convention) of `kind` on `grid` points per side, as the
/// CLI generates it.
type Generated<'py> = (Bound<'py, PyArray2<f64>>, f64, bool, &'static str);

fn generated<'py>(py: Python<'py>, kind: SurfaceKind, grid: usize) -> PyResult<Generated<'py>> {
    let map = py.detach(|| HeightMap::generate(&kind, grid)).py_err()?;
    let (n, length, periodic, convention) = (map.n, map.length, map.periodic, map.grid.name());
    Ok((array2(py, map.z, n, n)?, length, periodic, convention))
}

/// Weierstrass-Mandelbrot surface (the CLI's `--kind wm` flags and defaults).
#[pyfunction]
#[pyo3(signature = (*, grid=roughcontact::study::config::DEFAULT_GRID, dimension=WmParams::default().fractal_dimension,
    roughness=WmParams::default().roughness, length=WmParams::default().length, cutoff=WmParams::default().cutoff,
    gamma=WmParams::default().gamma, ridges=WmParams::default().ridges, ridge_start=1, seed=WmParams::default().seed, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn wm<'py>(
    py: Python<'py>,
    grid: usize,
    dimension: f64,
    roughness: f64,
    length: f64,
    cutoff: f64,
    gamma: f64,
    ridges: usize,
    ridge_start: u8,
    seed: u64,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Generated<'py>> {
    no_extra("wm", kwargs)?;
    let indexing = match ridge_start {
        0 => RidgeIndexing::FromZero,
        1 => RidgeIndexing::FromOne,
        r => return Err(bad("ridge_start", r, "the first ridge index is 0 or 1")),
    };
    let p = WmParams { fractal_dimension: dimension, roughness, length, cutoff, gamma, ridges, indexing, seed };
    generated(py, SurfaceKind::Wm(p), grid)
}

/// Spectral self-affine periodic surface (the CLI's `--kind spectral` flags and defaults).
#[pyfunction]
#[pyo3(signature = (*, grid=roughcontact::study::config::DEFAULT_GRID, length=WmParams::default().length,
    hurst=None, dimension=WmParams::default().fractal_dimension, rolloff=None, cutoff=WmParams::default().cutoff,
    rq=roughcontact::surface::spectral::DEFAULT_RQ, seed=WmParams::default().seed, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn spectral<'py>(
    py: Python<'py>,
    grid: usize,
    length: f64,
    hurst: Option<f64>,
    dimension: f64,
    rolloff: Option<f64>,
    cutoff: f64,
    rq: f64,
    seed: u64,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Generated<'py>> {
    no_extra("spectral", kwargs)?;
    let p = SpectralParams {
        hurst: hurst.unwrap_or(3.0 - dimension),
        length,
        rolloff: rolloff.unwrap_or(length),
        cutoff,
        amplitude: SpectralAmplitude::Rq(rq),
        seed,
    };
    generated(py, SurfaceKind::Spectral(p), grid)
}

/// One paraboloidal asperity of apex radius `radius` (m) at the block centre.
#[pyfunction]
#[pyo3(signature = (*, grid=roughcontact::study::config::DEFAULT_GRID, radius=roughcontact::surface::DEFAULT_RADIUS,
    length=WmParams::default().length, **kwargs))]
pub fn paraboloid<'py>(
    py: Python<'py>,
    grid: usize,
    radius: f64,
    length: f64,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Generated<'py>> {
    no_extra("paraboloid", kwargs)?;
    generated(py, SurfaceKind::Paraboloid { radius, length }, grid)
}

/// A flat top z = 0.
#[pyfunction]
#[pyo3(signature = (*, grid=roughcontact::study::config::DEFAULT_GRID, length=WmParams::default().length, **kwargs))]
pub fn flat<'py>(
    py: Python<'py>,
    grid: usize,
    length: f64,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Generated<'py>> {
    no_extra("flat", kwargs)?;
    generated(py, SurfaceKind::Flat { length }, grid)
}

/// Read a measured topography (X3P, GSF, matrix, xyz) in SI units; missing points filled by
/// `missing` (refuse, mean, neighbours), then detrended by `detrend` (none, mean, plane).
/// Returns (heights nx × ny, dx, dy, format name, points filled).
#[pyfunction]
#[pyo3(signature = (path, *, format=None, pixel_size=None, unit=None, missing="neighbours", detrend="none", **kwargs))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn read_topography<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    format: Option<&str>,
    pixel_size: Option<(f64, f64)>,
    unit: Option<String>,
    missing: &str,
    detrend: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, f64, f64, String, usize)> {
    no_extra("read_topography", kwargs)?;
    let format = format.map(Format::parse).transpose().py_err()?;
    if let Some((dx, dy)) = pixel_size {
        if !(dx > 0.0 && dy > 0.0 && dx.is_finite() && dy.is_finite()) {
            return Err(bad("pixel_size", format!("({dx:e}, {dy:e})"), "the pixel size must be > 0 (m)"));
        }
    }
    let rule = FillRule::parse(missing).py_err()?;
    let how = Detrend::parse(detrend).py_err()?;
    let opts = ReadOptions { format, pixel_size, unit };
    let (t, name, filled) = py
        .detach(|| -> roughcontact::Result<_> {
            let loaded = format::read(&path, &opts)?;
            let mut t = loaded.topography;
            let filled = roughcontact::topography::missing::fill(&mut t, rule)
                .map_err(|e| e.within(format!("surface {}", path.display())))?;
            roughcontact::topography::detrend::apply(&mut t, how);
            Ok((t, loaded.format.name().to_string(), filled))
        })
        .py_err()?;
    let (nx, ny, dx, dy) = (t.nx, t.ny, t.dx, t.dy);
    Ok((array2(py, t.z, nx, ny)?, dx, dy, name, filled))
}

/// The `analyse` command's analysis as its JSON text (keys as the CLI's `--json`).
#[pyfunction]
#[pyo3(signature = (heights, dx, dy, closed, periodic, *, detrend="plane", window="hann", q_range=None, bins=50, missing="neighbours", **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn analyse<'py>(
    py: Python<'py>,
    heights: PyReadonlyArray2<'py, f64>,
    dx: f64,
    dy: f64,
    closed: bool,
    periodic: bool,
    detrend: &str,
    window: &str,
    q_range: Option<(f64, f64)>,
    bins: usize,
    missing: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<String> {
    no_extra("analyse", kwargs)?;
    let window = match window {
        "hann" => Window::Hann,
        "none" => Window::None,
        w => return Err(bad("window", w, "the window is hann or none")),
    };
    if let Some((lo, hi)) = q_range {
        if !(lo > 0.0 && hi > lo) {
            return Err(bad("q_range", format!("({lo:e}, {hi:e})"), "give (LO, HI) in 1/m with 0 < LO < HI"));
        }
    }
    if bins == 0 {
        return Err(bad("bins", bins, "the histogram needs at least 1 bin"));
    }
    let opts = Options {
        detrend: Detrend::parse(detrend).py_err()?,
        missing: FillRule::parse(missing).py_err()?,
        window,
        q_range: q_range.map(|(a, b)| [a, b]),
        bins,
    };
    let t = Surface::new(heights, dx, dy, closed, periodic)?.topography()?;
    let an = py.detach(|| analyse_topography(&t, &opts)).py_err()?;
    serde_json::to_string(&an).map_err(|e| bad("analysis", "?", &e.to_string()))
}

/// Write heights in a topography format (x3p, gsf, matrix, xyz) to `path`, atomically.
#[pyfunction]
#[pyo3(signature = (heights, dx, dy, closed, periodic, path, *, format=None, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn write_topography<'py>(
    py: Python<'py>,
    heights: PyReadonlyArray2<'py, f64>,
    dx: f64,
    dy: f64,
    closed: bool,
    periodic: bool,
    path: std::path::PathBuf,
    format: Option<&str>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<()> {
    no_extra("write", kwargs)?;
    let name = match format {
        Some(f) => f.to_string(),
        None => path.extension().map(|e| e.to_string_lossy().to_string()).unwrap_or_default(),
    };
    let fmt = Format::parse(&name).py_err()?;
    let t = Surface::new(heights, dx, dy, closed, periodic)?.topography()?;
    py.detach(|| -> roughcontact::Result<()> {
        let bytes = format::write(&t, fmt)?;
        roughcontact::report::write_atomic(&path, &bytes)
    })
    .py_err()
}
