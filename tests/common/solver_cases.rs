//! The cases and comparisons shared by the external-solver tests: the default `static` case
//! (the thesis's M = 1 surface, solved in plane strain by `--space auto`) on a Gmsh mesh, a
//! solve that names the solver when it fails, and the largest relative force difference.

use roughcontact::fe::case::{ContactCase, ContactSolver, ForceCurve, Material, MeshSpec, Mesher, Space, WorkDir};
use roughcontact::surface::{HeightMap, SurfaceKind, WmParams};

/// The docs/theory.md values Y = 250 MPa, E_t = 10 GPa (strongly plastic on these surfaces).
pub const BILINEAR: Material =
    Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 10e9 };

/// The default case of `static`: WM with the thesis parameters, M = 1 ridge, seed 1, a 50-point
/// grid, plane strain (the surface varies in x only), Gmsh mesh with refinement 1 and grading
/// 8; δ_max = 0.3 (z_max - z_min).
pub fn default_case(material: Material, steps: usize) -> ContactCase {
    let surface = HeightMap::generate(&SurfaceKind::Wm(WmParams::default()), 50).unwrap();
    assert!(surface.is_extruded_in_y(), "M = 1 must be solved in plane strain by --space auto");
    let s = surface.stats();
    ContactCase {
        surface,
        space: Space::TwoD,
        mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: 1, layers: 1, grading: 8.0, order: 1 },
        material,
        delta_max: 0.3 * (s.z_max - s.z_min),
        steps,
    }
}

/// Solve `case` with `s` in a temporary work dir (a failure panics naming the solver).
pub fn run(s: &dyn ContactSolver, case: &ContactCase) -> ForceCurve {
    let c = s.solve(case, &WorkDir::temporary().unwrap()).unwrap_or_else(|e| panic!("{}: {e}", s.name()));
    eprintln!(
        "{}: {} dofs, {:.2} s, P = {:?}",
        c.solver,
        c.dofs,
        c.seconds,
        c.points.iter().map(|p| p.force).collect::<Vec<_>>()
    );
    c
}

/// max |P_a / P_b - 1| over the steps (same δ steps).
pub fn max_rel_diff(a: &ForceCurve, b: &ForceCurve) -> f64 {
    assert_eq!(a.points.len(), b.points.len());
    a.points.iter().zip(&b.points).map(|(p, q)| ((p.force - q.force) / q.force).abs()).fold(0.0, f64::max)
}
