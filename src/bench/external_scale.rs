//! Same-mesh timings of every FE solver on the thesis-sized 3D case (WM D = 2.4, M = 10,
//! 50 × 50 grid, 20 steps to δ_max = 10 nm; the Gmsh mesh all solvers share), elastic and
//! bilinear (Y = 250 MPa, E_t = 10 GPa), and the scale-out rows: a larger case (100 × 100) with
//! FEniCSx at 1 and 2 MPI ranks beside the built-in solver on the same mesh. Seconds include
//! the Gmsh run; peak memory is the summed resident set of the solver's process tree
//! (built-in: the whole bench process, sampled by the solver's caller). The error column is
//! the largest relative force difference from the built-in solver on that mesh. A solver
//! that fails or hits its timeout gets a row "not finished: why" with the seconds until it
//! stopped and no error (NaN); a built-in failure leaves the whole case out. `quick`: 9 × 9 and
//! 13 × 13 grids, 4 steps. Each run happens once (minutes each at full size).

use super::BenchRow;
use crate::external::{CalculiX, FenicsX, FreeFem};
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, MeshSpec, Mesher, Space, WorkDir};
use crate::solvers::BuiltinOnGmsh;
use crate::surface::{HeightMap, SurfaceKind, WmParams};
use std::time::Instant;

fn case(grid: usize, steps: usize, material: Material) -> Option<ContactCase> {
    let kind = SurfaceKind::Wm(WmParams { ridges: 10, seed: 1, ..WmParams::default() });
    let surface = HeightMap::generate(&kind, grid).ok()?;
    Some(ContactCase {
        surface,
        space: Space::ThreeD,
        mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: 1, layers: 1, grading: 8.0, order: 1 },
        material,
        delta_max: 1e-8,
        steps,
    })
}

fn rows_for(label: &str, case: &ContactCase, solvers: &[Box<dyn ContactSolver>]) -> Vec<BenchRow> {
    // Ok(curve), or Err((solver, seconds until it failed, the one-line reason)).
    let run = |s: &dyn ContactSolver| -> Result<ForceCurve, (String, f64, String)> {
        let start = Instant::now();
        let c = WorkDir::temporary().and_then(|w| s.solve(case, &w));
        c.map_err(|e| {
            eprintln!("bench external: {} on {label}: {e}", s.name());
            (s.name().to_string(), start.elapsed().as_secs_f64(), e.to_string())
        })
    };
    let Ok(reference) = run(&BuiltinOnGmsh::default()) else { return Vec::new() };
    let row =
        |method: String, parameter: String, error: f64, seconds: f64, dofs: Option<u64>, peak: Option<u64>| BenchRow {
            case: format!("{label}, error vs builtin-gmsh"),
            method,
            parameter,
            error,
            seconds,
            seconds_spread: 0.0,
            evaluations: dofs,
            peak_memory_bytes: peak,
        };
    let mut rows = Vec::new();
    let results = std::iter::once(Ok(reference.clone())).chain(solvers.iter().map(|s| run(s.as_ref())));
    for result in results {
        match result {
            Ok(c) => {
                let error = c
                    .points
                    .iter()
                    .zip(&reference.points)
                    .filter(|(_, q)| q.force > 0.0)
                    .map(|(p, q)| ((p.force - q.force) / q.force).abs())
                    .fold(0.0, f64::max);
                eprintln!(
                    "bench external: {label} {}: {} DOFs, {:.1} s, peak {:?} B, error {error:.2e}",
                    c.solver, c.dofs, c.seconds, c.peak_memory_bytes
                );
                rows.push(row(
                    c.solver.clone(),
                    format!("dofs={}", c.dofs),
                    error,
                    c.seconds,
                    Some(c.dofs as u64),
                    c.peak_memory_bytes,
                ));
            }
            // Measured, not finished (a timeout or a failure): the seconds until it stopped and
            // why, no error (NaN) and no curve.
            Err((name, seconds, why)) => {
                let why: String = why.chars().take(120).collect();
                rows.push(row(name, format!("not finished: {why}"), f64::NAN, seconds, None, None));
            }
        }
    }
    rows
}

/// The thesis-sized rows (every solver, elastic and bilinear) and the scale-out rows.
pub fn scale_out(quick: bool) -> Vec<BenchRow> {
    let (grid, large, steps) = if quick { (9, 13, 4) } else { (50, 100, 20) };
    let elastic = Material::Elastic { young: 200e9, poisson: 0.3 };
    let bilinear = Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 10e9 };
    let mut rows = Vec::new();
    if let Some(c) = case(grid, steps, elastic) {
        let solvers: Vec<Box<dyn ContactSolver>> = vec![
            Box::new(FenicsX::default()),
            Box::new(FenicsX::parallel(2)),
            Box::new(CalculiX::default()),
            Box::new(FreeFem::default()),
        ];
        rows.extend(rows_for(
            &format!("thesis WM M=10 {grid}x{grid} 3D {steps} steps elastic, same Gmsh mesh"),
            &c,
            &solvers,
        ));
    }
    if let Some(c) = case(grid, steps, bilinear) {
        let solvers: Vec<Box<dyn ContactSolver>> =
            vec![Box::new(FenicsX::default()), Box::new(FenicsX::parallel(2)), Box::new(CalculiX::default())];
        rows.extend(rows_for(
            &format!("thesis WM M=10 {grid}x{grid} 3D {steps} steps bilinear, same Gmsh mesh"),
            &c,
            &solvers,
        ));
    }
    if let Some(c) = case(large, steps, elastic) {
        let solvers: Vec<Box<dyn ContactSolver>> = vec![Box::new(FenicsX::default()), Box::new(FenicsX::parallel(2))];
        rows.extend(rows_for(
            &format!("scale-out WM M=10 {large}x{large} 3D {steps} steps elastic, same Gmsh mesh"),
            &c,
            &solvers,
        ));
    }
    rows
}
