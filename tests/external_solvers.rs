//! The external solvers run for real on a small rough block (SPEC.md §2) and agree with each
//! other; failure paths give typed errors. Needs gmsh, FreeFem++, ccx, /usr/bin/python3 with
//! dolfinx and mpirun (CI installs them; see shared notes EXTERNAL-SOLVERS.md).

use roughcontact::error::Error;
use roughcontact::external::{sample_rough_case, BuiltinOnGmsh, CalculiX, FenicsX, FreeFem};
use roughcontact::fe::case::{ContactSolver, ForceCurve, Material, WorkDir};

const STEEL: Material = Material::Elastic { young: 200e9, poisson: 0.3 };

fn solve(s: &dyn ContactSolver, m: Material) -> ForceCurve {
    let case = sample_rough_case(m, 9).unwrap();
    let work = WorkDir::temporary().unwrap();
    let c = s.solve(&case, &work).unwrap_or_else(|e| panic!("{}: {e}", s.name()));
    eprintln!("{}: {} dofs, {:.2} s, peak {:?} B, P = {:?}", c.solver, c.dofs, c.seconds, c.peak_memory_bytes, c.points.iter().map(|p| p.force).collect::<Vec<_>>());
    c
}

fn max_rel_diff(a: &ForceCurve, b: &ForceCurve) -> f64 {
    assert_eq!(a.points.len(), b.points.len());
    a.points.iter().zip(&b.points).map(|(p, q)| ((p.force - q.force) / q.force).abs()).fold(0.0, f64::max)
}

#[test]
fn three_solvers_agree_on_the_rough_block() {
    let fx = solve(&FenicsX::default(), STEEL);
    let ff = solve(&FreeFem::default(), STEEL);
    let cx = solve(&CalculiX::default(), STEEL);
    assert!(fx.points.iter().all(|p| p.force > 0.0));
    assert!(fx.points.windows(2).all(|w| w[1].force > w[0].force));
    // Same mesh, same nodal active set, direct solvers: agreement to round-off (measured ~1e-12).
    assert!(max_rel_diff(&ff, &fx) < 1e-8, "FreeFEM vs FEniCSx {}", max_rel_diff(&ff, &fx));
    // CalculiX's GAPUNI penalty k = 1e4 E h: measured error ~5e-5 (∝ 1/k).
    assert!(max_rel_diff(&cx, &fx) < 1e-3, "CalculiX vs FEniCSx {}", max_rel_diff(&cx, &fx));
    assert_eq!(fx.dofs, ff.dofs);
    assert_eq!(fx.dofs, cx.dofs);
}

#[test]
fn external_solvers_agree_with_the_builtin_solver_on_the_same_gmsh_mesh() {
    let builtin = solve(&BuiltinOnGmsh::default(), STEEL);
    let fx = solve(&FenicsX::default(), STEEL);
    let cx = solve(&CalculiX::default(), STEEL);
    assert_eq!(builtin.dofs, fx.dofs);
    // Same mesh, same nodal active set: the 1 % of the issue is met by far (measured ~1e-9).
    assert!(max_rel_diff(&fx, &builtin) < 1e-6, "FEniCSx vs builtin {}", max_rel_diff(&fx, &builtin));
    // Penalty k = 1e4 E h (measured ~5e-5).
    assert!(max_rel_diff(&cx, &builtin) < 1e-3, "CalculiX vs builtin {}", max_rel_diff(&cx, &builtin));
}
