//! The FE block approaches the half-space as it grows: on a small thesis-like rough block
//! (W-M D = 2.4, M = 10, 16 × 16 grid, 8 steps to 10 nm) the difference between the built-in
//! FE and `bem --boundary free` at δ_max shrinks as the FE block grows from the L-cube to a
//! cube of edge 3 L with the rough patch in the middle (the free sides move away; the
//! half-space is the limit), and a 5 L cube changes it by less than a point: what is left is
//! the two discretisations of the contact (measured when this test was written: 45.4 %,
//! 18.2 %, 18.3 %). Depth alone does not do it: a deeper block with free sides is a softer
//! column, and its difference grows. docs/solvers.md (bem section) gives the thesis-sized
//! numbers from `roughcontact bench --section bem-fe`.

use roughcontact::bem::{BemOptions, BemSolver, Boundary};
use roughcontact::bench::bem_fe::{deep_block, thesis_case, wide_block};
use roughcontact::fe::solver::solve_on_mesh;

#[test]
fn fe_block_difference_shrinks_as_the_block_grows() {
    let case = thesis_case(16).unwrap();
    let bem = BemSolver::new(BemOptions { boundary: Boundary::Free, tolerance: 1e-10, ..BemOptions::default() });
    let p_bem = bem.solve_detailed(&case, None).unwrap().curve.points.last().unwrap().force;
    let diff = |mesh| {
        let curve = solve_on_mesh(&mesh, &case, &mut |_| {}).unwrap();
        (curve.points.last().unwrap().force / p_bem - 1.0).abs()
    };
    let cube = diff(deep_block(&case.surface, 1.0, 1).unwrap());
    let w3 = diff(wide_block(&case.surface, 3.0).unwrap());
    let w5 = diff(wide_block(&case.surface, 5.0).unwrap());
    assert!(w3 < 0.5 * cube && (w5 - w3).abs() < 0.01, "|P_FE/P_BEM - 1|: L {cube:.3}, 3L {w3:.3}, 5L {w5:.3}");
    let deep = diff(deep_block(&case.surface, 4.0, 1).unwrap());
    assert!(deep > cube, "a 4L-deep free-sided column {deep:.3} against the cube {cube:.3}");
}
