//! Free-boundary BEM against Hertz (Johnson, Contact Mechanics, 1985, §4.2): a rigid flat on an
//! elastic paraboloid z = -r²/(2R) of a half-space. The BEM's half-space is exact here, so the
//! difference is the discretisation alone.

use roughcontact::bem::{BemOptions, BemSolver, Boundary};
use roughcontact::fe::{ContactCase, Material, MeshSpec, Space};
use roughcontact::reference::hertz;
use roughcontact::surface::{HeightMap, SurfaceKind};

const L: f64 = 1e-3;
const R: f64 = 2e-3;
const E: f64 = 200e9;
const NU: f64 = 0.3;

/// Force and contact-radius errors relative to Hertz with a = L/4 on (cells + 1)² nodes.
fn errors(cells: usize) -> (f64, f64, f64) {
    let a = 0.25 * L;
    let delta = a * a / R;
    let surface = HeightMap::generate(&SurfaceKind::Paraboloid { radius: R, length: L }, cells + 1).unwrap();
    let material = Material::Elastic { young: E, poisson: NU };
    let case =
        ContactCase { surface, space: Space::ThreeD, mesh: MeshSpec::default(), material, delta_max: delta, steps: 1 };
    let solver = BemSolver::new(BemOptions { boundary: Boundary::Free, tolerance: 1e-10, ..BemOptions::default() });
    let r = solver.solve_detailed(&case, None).unwrap();
    let p = r.curve.points[0];
    let e_star = material.e_star();
    let force_err = p.force / hertz::force(e_star, R, delta) - 1.0;
    let a_num = (p.contact_area.unwrap() / std::f64::consts::PI).sqrt();
    let radius_err = a_num / hertz::contact_radius(R, delta) - 1.0;
    (force_err, radius_err, a / (L / cells as f64))
}

#[test]
fn hertz_force_and_radius_within_one_percent_at_30_cells_per_radius() {
    let (f, a, cells_per_radius) = errors(120);
    assert!(cells_per_radius >= 30.0);
    // Issue 13 requirement: within 1 % of Hertz (Johnson §4.2) with ≥ 30 cells across a.
    assert!(f.abs() < 0.01, "force error {f}");
    assert!(a.abs() < 0.01, "contact radius error {a}");
}

#[test]
fn hertz_force_converges_at_first_order_or_better() {
    let rows: Vec<(f64, f64)> = [30usize, 60, 120]
        .iter()
        .map(|&c| {
            let (f, _, _) = errors(c);
            eprintln!("cells {c}: force error {f:e}");
            (L / c as f64, f.abs())
        })
        .collect();
    let order = roughcontact::fit::convergence_order(&rows).unwrap();
    eprintln!("observed order {order}");
    // Piecewise-constant pressure with collocation: the error is set by the contact edge,
    // where p ~ √(a - r); second order is expected from midpoint collocation, the edge
    // quantisation scatters it (measured 2.4 over a/h = 7.5, 15, 30).
    assert!(order > 1.5, "observed order {order}");
}
