//! Same-mesh timings of every FE solver on the thesis-sized 3D case (WM D = 2.4, M = 10,
//! 50 × 50 grid, 20 steps to δ_max = 10 nm; the Gmsh mesh all solvers share), elastic and
//! bilinear (Y = 250 MPa, E_t = 10 GPa), and the scale-out rows: a larger case (100 × 100) with
//! FEniCSx at 1 and 2 MPI ranks beside the built-in solver on the same mesh. Seconds include
//! the Gmsh run; peak memory is the summed resident set of the solver's process tree
//! (built-in: the whole bench process, sampled by the solver's caller). The error column is
//! the largest relative force difference from the built-in solver on that mesh. A solver
//! that is not installed or fails is left out (its row is missing). `quick`: 9 × 9 and
//! 13 × 13 grids, 4 steps. Each run happens once (minutes each at full size).

use super::BenchRow;
use crate::external::{CalculiX, FenicsX, FreeFem};
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, MeshSpec, Mesher, Space, WorkDir};
use crate::solvers::BuiltinOnGmsh;
use crate::surface::{HeightMap, SurfaceKind, WmParams};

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
    let run = |s: &dyn ContactSolver| -> Option<ForceCurve> {
        let c = s.solve(case, &WorkDir::temporary().ok()?);
        if let Err(e) = &c {
            eprintln!("bench external: {} on {label}: {e}", s.name());
        }
        c.ok()
    };
    let Some(reference) = run(&BuiltinOnGmsh::default()) else { return Vec::new() };
    let mut curves = vec![reference.clone()];
    curves.extend(solvers.iter().filter_map(|s| run(s.as_ref())));
    curves
        .into_iter()
        .map(|c| {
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
            BenchRow {
                case: format!("{label}, error vs builtin-gmsh"),
                method: c.solver.clone(),
                parameter: format!("dofs={}", c.dofs),
                error,
                seconds: c.seconds,
                seconds_spread: 0.0,
                evaluations: Some(c.dofs as u64),
                peak_memory_bytes: c.peak_memory_bytes,
            }
        })
        .collect()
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
