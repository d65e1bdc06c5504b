//! The half-space BEM (`bem --boundary free`) against the built-in FE block on the same rough
//! surface: the thesis-sized block (W-M D = 2.4, G = 1.36e-11 m, M = 10 ridges, L = 1 µm,
//! 50 × 50 grid, E = 200 GPa, ν = 0.3, 8 steps to δ = 10 nm), and how the difference changes
//! as the FE block is made deeper (depth D_b = 1, 2, 4, 8 L: the default 12 graded layers,
//! continued downwards with the same growth ratio, so the cells near the surface are the
//! same; the sides stay free: a deeper column is softer), wider and deeper together (the rough
//! patch in the middle of a cube of edge w = 3, 5, 9 L whose margin is a flat at the patch's
//! lowest height, out of contact), and with the default block refined 2 × in plan
//! (discretisation).
//!
//! Each row: error = |P_FE / P_BEM - 1| at δ_max; the case text lists P_FE / P_BEM - 1 at
//! every δ. A half-space is the limit of a block infinitely deep and wide: the part of the
//! difference that the block's free sides cause shrinks as the cube grows (depth alone makes
//! it larger: a free-sided column under a load grows softer with its length); what remains is
//! the two discretisations of the contact (FE nodes against BEM cells).
//!
//! `quick`: the same on a 16 × 16 grid.

use super::{peak_rss_bytes, reset_peak_rss, BenchRow};
use crate::bem::{BemOptions, BemSolver, Boundary};
use crate::error::Result;
use crate::fe::solver::solve_on_mesh;
use crate::fe::{ContactCase, Material, MeshSpec, Space};
use crate::mesh::builder::{block_mesh_on_lines, graded_fractions};
use crate::mesh::Mesh;
use crate::surface::{HeightMap, SurfaceKind, WmParams};
use std::time::Instant;

/// The thesis-sized case (grid `n`).
pub fn thesis_case(n: usize) -> Result<ContactCase> {
    let p = WmParams { ridges: 10, ..WmParams::default() };
    let surface = HeightMap::generate(&SurfaceKind::Wm(p), n)?;
    Ok(ContactCase {
        surface,
        space: Space::ThreeD,
        mesh: MeshSpec::default(),
        material: Material::Elastic { young: 200e9, poisson: 0.3 },
        delta_max: 1e-8,
        steps: 8,
    })
}

/// Depth fractions (0 = base, 1 = surface) of a block `depth` × L deep whose top `layers`
/// follow [`graded_fractions`]`(layers, grading)` of the L-deep block and continue downwards
/// with the same growth ratio until the base.
pub fn deep_fractions(layers: usize, grading: f64, depth: f64) -> Vec<f64> {
    let base = graded_fractions(layers, grading);
    // Thicknesses from the top, in units of L.
    let mut thick: Vec<f64> = base.windows(2).rev().map(|w| w[1] - w[0]).collect();
    let ratio = if thick.len() > 1 { thick[1] / thick[0] } else { 1.0 };
    let mut total: f64 = thick.iter().sum();
    while total < depth - 1e-12 {
        let next = thick[thick.len() - 1] * ratio;
        thick.push(next);
        total += next;
    }
    // The last layer ends exactly at the base.
    let last = thick.len() - 1;
    thick[last] -= total - depth;
    if thick[last] <= 0.0 {
        thick.pop();
    }
    let mut s = vec![1.0];
    let mut acc = 0.0;
    for t in &thick {
        acc += t;
        s.push(1.0 - acc / depth);
    }
    let n = s.len();
    s[n - 1] = 0.0;
    s.reverse();
    s
}

/// Move the base of a built-in 3D block mesh of `map` from mean(z) - L to mean(z) - depth L,
/// keeping each node's relative position s in its column (node id (k ny + j) nx + i).
fn deepen(mesh: &mut Mesh, map: &HeightMap, nx: usize, ny: usize, depth: f64) {
    let mean = map.stats().mean;
    let (old, new) = (mean - map.length, mean - depth * map.length);
    let layer = nx * ny;
    let nz = mesh.nodes.len() / layer;
    for c in 0..layer {
        let top = mesh.nodes[(nz - 1) * layer + c][2];
        for k in 0..nz {
            let z = &mut mesh.nodes[k * layer + c][2];
            let s = if top > old { (*z - old) / (top - old) } else { 1.0 };
            *z = new + s * (top - new);
        }
    }
}

/// The FE block mesh of depth `depth` L and plan refinement `refine`.
pub fn deep_block(map: &HeightMap, depth: f64, refine: usize) -> Result<Mesh> {
    let spec = MeshSpec::default();
    let cells = (map.n - 1) * refine;
    let lines: Vec<f64> = (0..=cells).map(|i| map.length * i as f64 / cells as f64).collect();
    // The fractions are for the deep block; the builder places them on depth L, then the
    // columns are stretched to depth × L.
    let fractions = deep_fractions(spec.layers, spec.grading, depth);
    let mut mesh = block_mesh_on_lines(map, Space::ThreeD, &lines, &lines, &fractions)?;
    deepen(&mut mesh, map, lines.len(), lines.len(), depth);
    Ok(mesh)
}

/// The rough patch `map` in the middle of a block about `width` L wide and deep (margins: a
/// flat at the patch's lowest height, out of contact while δ < z_max - z_min); plan lines: the
/// patch's grid inside, cells growing by 1.3 per cell outside; depth layers as the L-deep
/// block's near the surface ([`deep_fractions`]).
pub fn wide_block(map: &HeightMap, width: f64) -> Result<Mesh> {
    let (n, h) = (map.n, map.spacing());
    let pad = (0.5 * (width - 1.0) * (n - 1) as f64).round() as usize;
    let margin = pad as f64 * h;
    let mut side = Vec::new();
    let (mut x, mut step) = (0.0, h);
    while x + 1.3 * step < margin {
        step *= 1.3;
        x += step;
        side.push(x);
    }
    side.push(margin);
    let nb = n + 2 * pad;
    let length = (nb - 1) as f64 * h;
    let mut lines: Vec<f64> = side.iter().rev().map(|d| margin - d).collect();
    lines.extend((0..n).map(|i| margin + i as f64 * h));
    lines.extend(side.iter().map(|d| margin + (n - 1) as f64 * h + d));
    lines[0] = 0.0;
    let last = lines.len() - 1;
    lines[last] = length;
    let low = map.z.iter().cloned().fold(f64::INFINITY, f64::min);
    let mut z = vec![low; nb * nb];
    for i in 0..n {
        for j in 0..n {
            z[(i + pad) * nb + j + pad] = map.at(i, j);
        }
    }
    let padded = HeightMap::closed(length, nb, z);
    let spec = MeshSpec::default();
    // The builder's block is L_b = length deep; in units of L that is length / L.
    let fractions = deep_fractions(spec.layers, spec.grading, length / map.length);
    block_mesh_on_lines(&padded, Space::ThreeD, &lines, &lines, &fractions)
}

fn relative(fe: &[f64], bem: &[f64]) -> Vec<f64> {
    fe.iter().zip(bem).map(|(f, b)| f / b - 1.0).collect()
}

fn row(label: &str, parameter: String, diff: &[f64], seconds: f64, dofs: usize) -> BenchRow {
    let list: Vec<String> = diff.iter().map(|d| format!("{:+.1}%", 100.0 * d)).collect();
    BenchRow {
        case: format!("{label}: P_FE/P_BEM-free - 1 at δ = 1..8 × δ_max/8: {}", list.join(" ")),
        method: "builtin-3d vs bem-free".into(),
        parameter,
        error: diff.last().map(|d| d.abs()).unwrap_or(f64::NAN),
        seconds,
        seconds_spread: 0.0,
        evaluations: Some(dofs as u64),
        peak_memory_bytes: peak_rss_bytes(),
    }
}

/// All rows of the section `bem-fe`.
pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let n = if quick { 16 } else { 50 };
    let case = thesis_case(n)?;
    let bem = BemSolver::new(BemOptions { boundary: Boundary::Free, tolerance: 1e-10, ..BemOptions::default() });
    let start = Instant::now();
    let reference = bem.solve_detailed(&case, None)?;
    let bem_seconds = start.elapsed().as_secs_f64();
    let p_bem: Vec<f64> = reference.curve.points.iter().map(|p| p.force).collect();
    let mut rows = vec![BenchRow {
        case: format!(
            "W-M D=2.4 M=10 {n}x{n}, 8 steps to 10 nm: bem-free forces (N) {}",
            p_bem.iter().map(|p| format!("{p:.4e}")).collect::<Vec<_>>().join(" ")
        ),
        method: "bem-free".into(),
        parameter: format!("grid={n}"),
        error: 0.0,
        seconds: bem_seconds,
        seconds_spread: 0.0,
        evaluations: Some(reference.steps.iter().map(|s| s.iterations as u64).sum()),
        peak_memory_bytes: None,
    }];
    for depth in [1.0, 2.0, 4.0, 8.0] {
        reset_peak_rss();
        let start = Instant::now();
        let mesh = deep_block(&case.surface, depth, 1)?;
        let curve = solve_on_mesh(&mesh, &case, &mut |_| {})?;
        let p_fe: Vec<f64> = curve.points.iter().map(|p| p.force).collect();
        rows.push(row(
            &format!("block L x L x {depth} L, {} layers", mesh.nodes.len() / (n * n) - 1),
            format!("depth={depth}L"),
            &relative(&p_fe, &p_bem),
            start.elapsed().as_secs_f64(),
            3 * mesh.nodes.len(),
        ));
    }
    for width in [3.0, 5.0, 9.0] {
        reset_peak_rss();
        let start = Instant::now();
        let mesh = wide_block(&case.surface, width)?;
        let curve = solve_on_mesh(&mesh, &case, &mut |_| {})?;
        let p_fe: Vec<f64> = curve.points.iter().map(|p| p.force).collect();
        rows.push(row(
            &format!("block {width}L x {width}L x {width}L, patch in the middle"),
            format!("width={width}L"),
            &relative(&p_fe, &p_bem),
            start.elapsed().as_secs_f64(),
            3 * mesh.nodes.len(),
        ));
    }
    {
        reset_peak_rss();
        let start = Instant::now();
        let mesh = deep_block(&case.surface, 1.0, 2)?;
        let curve = solve_on_mesh(&mesh, &case, &mut |_| {})?;
        let p_fe: Vec<f64> = curve.points.iter().map(|p| p.force).collect();
        rows.push(row(
            "block L x L x L refined 2x in plan",
            "refine=2".into(),
            &relative(&p_fe, &p_bem),
            start.elapsed().as_secs_f64(),
            3 * mesh.nodes.len(),
        ));
    }
    Ok(rows)
}
