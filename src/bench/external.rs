//! Wall time and peak memory of each external solver beside the built-in one, on the same
//! Gmsh mesh and δ schedule: the sample rough block of the external tests
//! ([`crate::external::sample_rough_case`], docs/theory.md §2 static contact, linear elastic). The error column is
//! the largest relative force difference from the built-in solver on that mesh. A solver
//! that is not installed is skipped (its row is missing). Each solver runs once (external
//! runs take seconds; their spread is not measured).

use super::BenchRow;
use crate::external::{sample_rough_case, CalculiX, FenicsX, FreeFem};
use crate::fe::case::{ContactSolver, ForceCurve, Material, WorkDir};
use crate::solvers::BuiltinOnGmsh;

/// Rows for builtin-gmsh, fenicsx, fenicsx under mpirun -n 2, freefem and calculix.
/// `quick`: a 9 × 9 grid (921 DOFs); else 17 × 17.
pub fn external_solvers(quick: bool) -> Vec<BenchRow> {
    let grid = if quick { 9 } else { 17 };
    let material = Material::Elastic { young: 200e9, poisson: 0.3 };
    let Ok(case) = sample_rough_case(material, grid) else { return Vec::new() };
    let run = |s: &dyn ContactSolver| -> Option<ForceCurve> { s.solve(&case, &WorkDir::temporary().ok()?).ok() };
    let Some(reference) = run(&BuiltinOnGmsh::default()) else { return Vec::new() };
    let solvers: Vec<Box<dyn ContactSolver>> = vec![
        Box::new(FenicsX::default()),
        Box::new(FenicsX::parallel(2)),
        Box::new(FreeFem::default()),
        Box::new(CalculiX::default()),
    ];
    let mut curves = vec![reference.clone()];
    curves.extend(solvers.iter().filter_map(|s| run(s.as_ref())));
    curves
        .into_iter()
        .map(|c| {
            let error = c
                .points
                .iter()
                .zip(&reference.points)
                .map(|(p, q)| ((p.force - q.force) / q.force).abs())
                .fold(0.0, f64::max);
            BenchRow {
                case: format!("rough block {grid}x{grid} grid, {} steps, error vs builtin-gmsh", case.steps),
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
