//! x y z tables: one point a line, columns separated by commas, semicolons or white space, an
//! optional header line naming the columns (`x,y,z` in any order, a unit after a name
//! ignored: `x(m)`, `X [um]`; a header that does not name all three is an error). The
//! points must lie on a regular grid (any order, any nx × ny, dx ≠ dy allowed); grid points
//! without a line, and lines with z = NaN, are missing points.

use super::Topography;
use crate::error::{Error, Result};
use std::path::Path;

/// Sorted distinct values, merging those within 1e-9 of the range.
fn distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    let tol = 1e-9 * (v[v.len() - 1] - v[0]).abs().max(f64::MIN_POSITIVE);
    v.dedup_by(|a, b| (*a - *b).abs() <= tol);
    v
}

/// Read an x y z table; `unit` is metres per unit of all three columns (default m).
pub fn read(path: &Path, unit: Option<f64>) -> Result<Topography> {
    // A line of text (at least 6 bytes) becomes a point of 24 bytes, then a height of 8 and a
    // flag: the file is held about 6 times over.
    let text = crate::input::read_text(path, "cannot read surface file", 6.0)?;
    let bad = |line: usize, m: String| Error::Parse { path: path.to_path_buf(), line, message: m };
    let split = |l: &str| -> Vec<String> {
        l.split(|c: char| c.is_whitespace() || c == ',' || c == ';')
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect()
    };
    let mut cols = [0usize, 1, 2];
    let mut pts: Vec<(f64, f64, f64)> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let f = split(l);
        if pts.is_empty() && f.iter().any(|s| s.parse::<f64>().is_err()) {
            // Header: it must name the x, y and z columns (a unit after the name, `x(m)` or
            // `X [um]`, is allowed and ignored: `--unit` gives it). Taking unnamed columns in
            // order could swap a coordinate with the height without a word.
            let names: Vec<String> = f
                .iter()
                .map(|s| s.trim_matches('"'))
                .filter(|s| !(s.starts_with('[') || s.starts_with('(')))
                .map(|s| s.split(['(', '[']).next().unwrap_or("").trim().to_lowercase())
                .collect();
            let find = |n: &str| names.iter().position(|c| c == n);
            match (find("x"), find("y"), find("z")) {
                (Some(x), Some(y), Some(z)) => cols = [x, y, z],
                _ => {
                    return Err(bad(
                        k + 1,
                        format!(
                            "the header '{l}' does not name the x, y and z columns (e.g. 'x,y,z' or 'x(m) y(m) z(m)')"
                        ),
                    ))
                }
            }
            continue;
        }
        let get = |c: usize| -> Result<f64> {
            let s = f
                .get(c)
                .ok_or_else(|| bad(k + 1, format!("expected at least {} columns, found {}", c + 1, f.len())))?;
            s.parse::<f64>().map_err(|_| bad(k + 1, format!("'{s}' is not a number")))
        };
        let (x, y, z) = (get(cols[0])?, get(cols[1])?, get(cols[2])?);
        if !(x.is_finite() && y.is_finite()) {
            return Err(bad(k + 1, format!("non-finite coordinate ({x}, {y})")));
        }
        if z.is_infinite() {
            return Err(bad(k + 1, format!("z = {z} is not a finite height (only NaN marks a missing point)")));
        }
        pts.push((x, y, z));
    }
    if pts.len() < 4 {
        return Err(Error::bad_file(path, format!("{} points: a surface needs at least 2 x 2", pts.len())));
    }
    let xs = distinct(pts.iter().map(|p| p.0).collect());
    let ys = distinct(pts.iter().map(|p| p.1).collect());
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 || nx.saturating_mul(ny) > 4 * pts.len() {
        return Err(Error::bad_file(
            path,
            format!("{} points with {nx} distinct x and {ny} distinct y do not form a regular grid", pts.len()),
        ));
    }
    let (dx, dy) = ((xs[nx - 1] - xs[0]) / (nx - 1) as f64, (ys[ny - 1] - ys[0]) / (ny - 1) as f64);
    let f = unit.unwrap_or(1.0);
    let mut z = vec![f64::NAN; nx * ny];
    let mut seen = vec![false; nx * ny];
    for (k, p) in pts.iter().enumerate() {
        let (fi, fj) = ((p.0 - xs[0]) / dx, (p.1 - ys[0]) / dy);
        let (i, j) = (fi.round(), fj.round());
        if (fi - i).abs() > 1e-6 || (fj - j).abs() > 1e-6 {
            return Err(Error::bad_file(
                path,
                format!("point {} ({:e}, {:e}) is not on the regular grid of spacing {dx:e} x {dy:e}", k + 1, p.0, p.1),
            ));
        }
        let idx = i as usize * ny + j as usize;
        if seen[idx] {
            return Err(Error::bad_file(path, format!("point {} ({:e}, {:e}) appears twice", k + 1, p.0, p.1)));
        }
        seen[idx] = true;
        z[idx] = p.2 * f;
    }
    let mut t = Topography::new(nx, ny, dx * f, dy * f, z).map_err(|e| Error::bad_file(path, e.to_string()))?;
    t.x0 = xs[0] * f;
    t.y0 = ys[0] * f;
    Ok(t)
}

/// An x,y,z CSV (header `x,y,z`, metres, x the slow index: the layout of `surface.csv`).
pub fn write(t: &Topography) -> Vec<u8> {
    let xs: Vec<f64> = (0..t.nx).map(|i| t.x0 + i as f64 * t.dx).collect();
    let ys: Vec<f64> = (0..t.ny).map(|j| t.y0 + j as f64 * t.dy).collect();
    crate::surface::io::xyz_csv(&xs, &ys, &t.z)
}
