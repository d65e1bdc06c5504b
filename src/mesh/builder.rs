//! The built-in mesher: the block [0, L] × [0, L] × [z_b, z(x, y)] whose top face is a
//! [`HeightMap`] z(x, y) and whose flat base lies at z_b = mean(z) - L (docs/theory.md §2 static contact: a block
//! L × L × L with the rough surface on top).
//!
//! Given the height map, the model space and the mesh spec (refinement r, layers m, grading g),
//! it builds a structured mesh: in plan the surface grid with each cell split r × r (so with
//! r = 1 the top nodes are exactly the grid points; finer nodes take the bilinear interpolant
//! of the grid, or the exact analytic height for a paraboloid/flat), and through the depth m
//! layers whose thicknesses grow geometrically from the surface to the base with ratio
//! (bottom / top) = g. Each node column runs straight down from its surface point to the base,
//! so the top nodes lie on the surface. Cells: trilinear hexahedra (Hex8) in 3D, bilinear
//! quadrilaterals (Quad4) in 2D plane strain (the x-z section at y = L/2, node coordinates
//! `[x, z, 0]`). Node sets: "bottom", "top", "sides". Gmsh node ordering.
//!
//! [`centred_lines`] gives plan coordinates refined towards the block centre (for an
//! indentation whose contact is small compared with L, e.g. the Hertz check) for
//! [`block_mesh_on_lines`].

use super::spec::{MeshSpec, Space};
use super::{CellKind, Mesh};
use crate::error::{require, Result};
use crate::surface::{HeightMap, SurfaceKind};
use std::collections::BTreeMap;

/// Relative positions s ∈ [0, 1] (0 = base, 1 = surface) of the `layers + 1` node planes,
/// thickness ratio bottom layer / top layer = `grading`.
pub fn graded_fractions(layers: usize, grading: f64) -> Vec<f64> {
    let layers = layers.max(1);
    let ratio = if layers > 1 { grading.powf(1.0 / (layers - 1) as f64) } else { 1.0 };
    // Thickness of layer k counted from the top: t_k = t_0 ratio^k.
    let thick: Vec<f64> = (0..layers).map(|k| ratio.powi(k as i32)).collect();
    let total: f64 = thick.iter().sum();
    let mut s = vec![1.0; layers + 1];
    for k in 0..layers {
        s[k + 1] = s[k] - thick[k] / total;
    }
    s[layers] = 0.0;
    s.reverse();
    s
}

/// Coordinates on [0, length]: `fine_cells` equal cells over the central window of width
/// `fine_width`, then `coarse_cells` cells on each side growing geometrically from the fine
/// size to the edge.
pub fn centred_lines(length: f64, fine_width: f64, fine_cells: usize, coarse_cells: usize) -> Result<Vec<f64>> {
    require(fine_width > 0.0 && fine_width < length, "fine_width", fine_width, "must be in (0, L)")?;
    require(fine_cells >= 1, "fine_cells", fine_cells, "must be >= 1")?;
    let h = fine_width / fine_cells as f64;
    let side = 0.5 * (length - fine_width);
    let mut out_side = Vec::new();
    if coarse_cells > 0 {
        // Solve h (r + r² + ... + r^m) = side for the growth ratio r (bisection; r may be < 1).
        let sum = |r: f64| (1..=coarse_cells).map(|k| h * r.powi(k as i32)).sum::<f64>();
        let (mut lo, mut hi) = (1e-3, 10.0);
        require(sum(hi) > side, "coarse_cells", coarse_cells, "too few cells to reach the block edge")?;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if sum(mid) < side {
                lo = mid
            } else {
                hi = mid
            }
        }
        let r = 0.5 * (lo + hi);
        let mut acc = 0.0;
        for k in 1..=coarse_cells {
            acc += h * r.powi(k as i32);
            out_side.push(acc);
        }
        *out_side.last_mut().unwrap() = side;
    }
    let c0 = 0.5 * (length - fine_width);
    let mut xs: Vec<f64> = out_side.iter().rev().map(|d| c0 - d).collect();
    if let Some(f) = xs.first_mut() {
        *f = 0.0;
    }
    for i in 0..=fine_cells {
        xs.push(c0 + h * i as f64);
    }
    let c1 = c0 + fine_width;
    for d in &out_side {
        xs.push(c1 + d);
    }
    *xs.last_mut().unwrap() = length;
    Ok(xs)
}

/// Surface height at (x, y): exact for an analytic paraboloid or flat, else the bilinear
/// interpolant of the grid.
pub fn height_at(map: &HeightMap, x: f64, y: f64) -> f64 {
    match &map.source {
        Some(SurfaceKind::Paraboloid { radius, length }) => {
            let c = 0.5 * length;
            -((x - c).powi(2) + (y - c).powi(2)) / (2.0 * radius)
        }
        Some(SurfaceKind::Flat { .. }) => 0.0,
        _ => {
            let h = map.spacing();
            let locate = |v: f64| {
                let f = (v / h).clamp(0.0, (map.n - 1) as f64);
                let i = (f.floor() as usize).min(map.n - 2);
                (i, f - i as f64)
            };
            let (i, fx) = locate(x);
            let (j, fy) = locate(y);
            let z00 = map.at(i, j);
            let z10 = map.at(i + 1, j);
            let z01 = map.at(i, j + 1);
            let z11 = map.at(i + 1, j + 1);
            (1.0 - fx) * ((1.0 - fy) * z00 + fy * z01) + fx * ((1.0 - fy) * z10 + fy * z11)
        }
    }
}

/// The block mesh of `map` for `spec` (built-in mesher; `spec.order` must be 1).
pub fn block_mesh(map: &HeightMap, space: Space, spec: &MeshSpec) -> Result<Mesh> {
    require(spec.refinement >= 1, "refinement", spec.refinement, "must be >= 1")?;
    require(spec.layers >= 1, "layers", spec.layers, "must be >= 1")?;
    require(spec.grading >= 1.0, "grading", spec.grading, "must be >= 1")?;
    require(spec.order == 1, "order", spec.order, "the built-in mesher makes linear cells only (order 1)")?;
    let cells = (map.n - 1) * spec.refinement;
    let lines: Vec<f64> = (0..=cells).map(|i| map.length * i as f64 / cells as f64).collect();
    block_mesh_on_lines(map, space, &lines, &lines, &graded_fractions(spec.layers, spec.grading))
}

/// The block mesh with plan node lines `xs`, `ys` (increasing, from 0 to L; `ys` unused in 2D)
/// and depth fractions `fractions` (increasing from 0 = base to 1 = surface).
pub fn block_mesh_on_lines(map: &HeightMap, space: Space, xs: &[f64], ys: &[f64], fractions: &[f64]) -> Result<Mesh> {
    require(
        xs.len() >= 2 && ys.len() >= 2,
        "lines",
        xs.len().min(ys.len()),
        "need at least 2 node lines per direction",
    )?;
    require(fractions.len() >= 2, "layers", fractions.len().saturating_sub(1), "need at least one layer")?;
    let stats = map.stats();
    let base = stats.mean - map.length;
    let nz = fractions.len();
    let mut node_sets: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    let mut nodes = Vec::new();
    let mut cells = Vec::new();
    match space {
        Space::TwoD => {
            let nx = xs.len();
            let y_mid = 0.5 * map.length;
            let id = |i: usize, k: usize| k * nx + i;
            for (k, s) in fractions.iter().enumerate() {
                for (i, &x) in xs.iter().enumerate() {
                    let top = height_at(map, x, y_mid);
                    nodes.push([x, base + s * (top - base), 0.0]);
                    if k == 0 {
                        node_sets.entry("bottom".into()).or_default().push(id(i, k));
                    }
                    if k == nz - 1 {
                        node_sets.entry("top".into()).or_default().push(id(i, k));
                    }
                    if i == 0 || i == nx - 1 {
                        node_sets.entry("sides".into()).or_default().push(id(i, k));
                    }
                }
            }
            for k in 0..nz - 1 {
                for i in 0..nx - 1 {
                    cells.push(vec![id(i, k), id(i + 1, k), id(i + 1, k + 1), id(i, k + 1)]);
                }
            }
            Ok(Mesh { dim: 2, kind: CellKind::Quad4, nodes, cells, node_sets })
        }
        Space::ThreeD => {
            let (nx, ny) = (xs.len(), ys.len());
            let id = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
            for (k, s) in fractions.iter().enumerate() {
                for (j, &y) in ys.iter().enumerate() {
                    for (i, &x) in xs.iter().enumerate() {
                        let top = height_at(map, x, y);
                        nodes.push([x, y, base + s * (top - base)]);
                        let n = id(i, j, k);
                        if k == 0 {
                            node_sets.entry("bottom".into()).or_default().push(n);
                        }
                        if k == nz - 1 {
                            node_sets.entry("top".into()).or_default().push(n);
                        }
                        if i == 0 || i == nx - 1 || j == 0 || j == ny - 1 {
                            node_sets.entry("sides".into()).or_default().push(n);
                        }
                    }
                }
            }
            for k in 0..nz - 1 {
                for j in 0..ny - 1 {
                    for i in 0..nx - 1 {
                        cells.push(vec![
                            id(i, j, k),
                            id(i + 1, j, k),
                            id(i + 1, j + 1, k),
                            id(i, j + 1, k),
                            id(i, j, k + 1),
                            id(i + 1, j, k + 1),
                            id(i + 1, j + 1, k + 1),
                            id(i, j + 1, k + 1),
                        ]);
                    }
                }
            }
            Ok(Mesh { dim: 3, kind: CellKind::Hex8, nodes, cells, node_sets })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_are_graded() {
        let s = graded_fractions(4, 8.0);
        assert_eq!(s.len(), 5);
        assert_eq!(s[0], 0.0);
        assert_eq!(s[4], 1.0);
        let bottom = s[1] - s[0];
        let top = s[4] - s[3];
        assert!((bottom / top - 8.0).abs() < 1e-12);
    }

    #[test]
    fn centred_lines_span_the_block() {
        let xs = centred_lines(1.0, 0.2, 10, 5).unwrap();
        assert_eq!(xs.len(), 21);
        assert_eq!(xs[0], 0.0);
        assert_eq!(*xs.last().unwrap(), 1.0);
        assert!(xs.windows(2).all(|w| w[1] > w[0]));
        assert!(((xs[10] - 0.5) as f64).abs() < 1e-12);
    }
}
