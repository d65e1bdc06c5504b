//! From a topography to the square N × N [`HeightMap`] the solvers use. A grid that already
//! is one (nx = ny, square pixels) is taken as it is, on the grid convention decided for the
//! file ([`Convention`]: open, L = N dx; closed, L = (N - 1) dx; the file's tagged L when it
//! has one). Otherwise the largest square from the
//! origin, side L = min((nx-1) dx, (ny-1) dy), is sampled by bilinear interpolation on N points
//! per side (default: the finer pixel size, N = floor(L / min(dx, dy)) + 1) — and the returned
//! note says so.

use super::convention::Convention;
use super::Topography;
use crate::error::{require, Result};
use crate::surface::{Grid, HeightMap};

/// A square height map from `t` and a sentence saying how it was obtained. `n`: points per
/// side wanted (None: native where possible, else the finer pixel size); `conv`: the grid
/// convention of the native grid (a resampled map is closed and not periodic). No missing
/// points.
pub fn to_height_map(t: &Topography, n: Option<usize>, conv: &Convention) -> Result<(HeightMap, String)> {
    require(t.missing() == 0, "missing", t.missing(), "fill the missing points before resampling")?;
    let (lx, ly) = ((t.nx - 1) as f64 * t.dx, (t.ny - 1) as f64 * t.dy);
    require(
        lx.is_finite() && ly.is_finite() && lx > 0.0 && ly > 0.0,
        "pixel_size",
        format!("{:e} x {:e}", t.dx, t.dy),
        "the surface's size (points x pixel size) must be finite and > 0 m",
    )?;
    let native = t.nx == t.ny && t.square_pixels() && n.is_none_or(|n| n == t.nx);
    if native {
        let cells = match conv.grid {
            Grid::Closed => t.nx - 1,
            Grid::Open => t.nx,
        };
        let own = cells as f64 * t.dx;
        let length = match conv.length {
            Some(l) => {
                require(
                    (l - own).abs() <= 1e-6 * own,
                    "length",
                    l,
                    &format!(
                        "the file's grid tag gives L, but its {} x {} points of {:e} m span {own:e} m",
                        t.nx, t.ny, t.dx
                    ),
                )?;
                l
            }
            None => own,
        };
        let map = HeightMap { length, n: t.nx, z: t.z.clone(), source: None, grid: conv.grid, periodic: conv.periodic };
        let note =
            format!("native grid {} x {} of spacing {:e} m, not resampled; {}", t.nx, t.ny, t.dx, conv.describe());
        return Ok((map, note));
    }
    let length = ((t.nx - 1) as f64 * t.dx).min((t.ny - 1) as f64 * t.dy);
    let n = n.unwrap_or_else(|| default_points(t));
    require(n >= 2, "grid", n, "the resampled grid needs N >= 2 points per side")?;
    // Before the N² heights are allocated (the run's own budget check comes later, once the
    // case is built): refuse what the default memory budget cannot hold.
    let points = n as f64 * n as f64;
    if let Err(e) =
        crate::budget::Budget::default().check("resampling", crate::budget::Estimate::new(points * 8.0, points * 20.0))
    {
        return Err(crate::error::Error::param("grid", n, &e.to_string()));
    }
    let h = length / (n - 1) as f64;
    let interp = |x: f64, y: f64| -> f64 {
        let (fx, fy) = ((x / t.dx).min((t.nx - 1) as f64), (y / t.dy).min((t.ny - 1) as f64));
        let (i, j) = ((fx.floor() as usize).min(t.nx - 2), (fy.floor() as usize).min(t.ny - 2));
        let (a, b) = (fx - i as f64, fy - j as f64);
        (1.0 - a) * ((1.0 - b) * t.at(i, j) + b * t.at(i, j + 1))
            + a * ((1.0 - b) * t.at(i + 1, j) + b * t.at(i + 1, j + 1))
    };
    let mut z = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            z.push(interp(i as f64 * h, j as f64 * h));
        }
    }
    let note = format!(
        "resampled (bilinear) from {} x {} points of {:e} x {:e} m ({lx:e} x {ly:e} m) to a square {n} x {n} grid of spacing {h:e} m over {length:e} m (closed grid, not periodic)",
        t.nx, t.ny, t.dx, t.dy
    );
    Ok((HeightMap::closed(length, n, z), note))
}

/// Points per side of the square cells of the finer pixel size over the largest square from
/// the origin: N = floor(L / min(dx, dy)) + 1, L = min((nx-1) dx, (ny-1) dy).
pub fn default_points(t: &Topography) -> usize {
    let length = ((t.nx - 1) as f64 * t.dx).min((t.ny - 1) as f64 * t.dy);
    (length / t.dx.min(t.dy) * (1.0 + 1e-12)).floor() as usize + 1
}
