//! Arguments as Python passes them: unknown keywords refused by name, a surface given as its
//! heights and pixel sizes, choices given as strings.

use crate::errors::bad;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use roughcontact::surface::{Grid, HeightMap};

/// `ValueError` naming the first keyword that the function does not take.
pub fn no_extra(function: &str, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    if let Some(k) = kwargs {
        if let Some((key, _)) = k.iter().next() {
            let key: String = key.extract().unwrap_or_else(|_| key.to_string());
            return Err(bad(&key, "(given)", &format!("{function}() takes no keyword argument '{key}'")));
        }
    }
    Ok(())
}

/// A surface as the Python layer hands it over: heights (nx × ny, m) with pixel sizes (m),
/// the grid convention and periodicity.
pub struct Surface {
    pub nx: usize,
    pub ny: usize,
    pub dx: f64,
    pub dy: f64,
    /// Closed: N points over [0, L] (spacing L/(N-1)); open: N samples of spacing L/N.
    pub closed: bool,
    pub periodic: bool,
    /// Row-major heights, `z[i * ny + j]` (one copy of the array).
    pub z: Vec<f64>,
}

impl Surface {
    /// Copy the heights out of `h` (the one copy a solve makes) and check them.
    pub fn new(h: PyReadonlyArray2<'_, f64>, dx: f64, dy: f64, closed: bool, periodic: bool) -> PyResult<Surface> {
        let a = h.as_array();
        let (nx, ny) = a.dim();
        if nx < 2 || ny < 2 {
            return Err(bad("heights", format!("shape ({nx}, {ny})"), "need at least 2 x 2 points"));
        }
        let z: Vec<f64> = match h.as_slice() {
            Ok(s) => s.to_vec(),
            Err(_) => a.iter().copied().collect(),
        };
        if let Some(k) = z.iter().position(|v| !v.is_finite()) {
            return Err(bad(
                "heights",
                z[k],
                &format!("heights must be finite (point ({}, {}); fill missing points first)", k / ny, k % ny),
            ));
        }
        for (name, d) in [("pixel_sizes", dx), ("pixel_sizes", dy)] {
            if !(d.is_finite() && d > 0.0) {
                return Err(bad(name, roughcontact::error::number(d), "pixel sizes must be finite and > 0 (m)"));
            }
        }
        Ok(Surface { nx, ny, dx, dy, closed, periodic, z })
    }

    /// The solvers' square height map ([`HeightMap`] carries the grid convention and
    /// periodicity: each solver takes the samples it needs, e.g. the periodic BEM every
    /// distinct sample of one period, the FE the closed grid).
    pub fn into_height_map(self) -> PyResult<HeightMap> {
        let (nx, ny) = (self.nx, self.ny);
        if nx != ny || (self.dx - self.dy).abs() > 1e-9 * self.dx.max(self.dy) {
            return Err(bad(
                "heights",
                format!("{nx} x {ny} points of {:e} x {:e} m", self.dx, self.dy),
                "the contact solvers take a square grid of square pixels; resample it first",
            ));
        }
        let n = nx;
        let (grid, intervals) = if self.closed { (Grid::Closed, n - 1) } else { (Grid::Open, n) };
        Ok(HeightMap { length: intervals as f64 * self.dx, n, z: self.z, source: None, grid, periodic: self.periodic })
    }

    /// The measured-topography form (one pixel per point) for the analysis and the writers.
    pub fn topography(&self) -> PyResult<roughcontact::topography::Topography> {
        roughcontact::topography::Topography::new(self.nx, self.ny, self.dx, self.dy, self.z.clone())
            .map_err(crate::errors::to_py)
    }
}
