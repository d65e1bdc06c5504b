//! Built-in FE contact solver, linear elastic: uniaxial strain, Hertz.

use roughcontact::fe::samples::{constrained_modulus, uniaxial_block, HertzSample};
use roughcontact::fe::solver::solve_detailed;
use roughcontact::fe::{solve_on_mesh, Material, Space};

/// Flat block with rollers on the sides: P = M δ L (closed form, M = E(1-ν)/((1+ν)(1-2ν))),
/// reproduced to round-off by linear elements (the exact field is linear), in 2D and 3D.
#[test]
fn uniaxial_strain_matches_closed_form() {
    let (e, nu) = (200e9, 0.3);
    for space in [Space::TwoD, Space::ThreeD] {
        let (mesh, case) = uniaxial_block(space, 4, 3, Material::Elastic { young: e, poisson: nu }, 1e-9, 2).unwrap();
        let curve = solve_on_mesh(&mesh, &case, &mut |_| {}).unwrap();
        let l = case.surface.length;
        for p in &curve.points {
            let exact = constrained_modulus(e, nu) * p.delta / l * l * l;
            assert!((p.force / exact - 1.0).abs() < 1e-9, "{space:?}: P = {} vs {}", p.force, exact);
            assert_eq!(p.contact_nodes, Some(mesh.node_set("top").len()));
            assert!((p.contact_area.unwrap() / (l * l) - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn hertz_explore() {
    let s = HertzSample::default();
    for fine in [6, 8, 12] {
        let mesh = s.mesh(fine).unwrap();
        let case = s.elastic_case().unwrap();
        let t = std::time::Instant::now();
        let (mut curve, info) = solve_detailed(&mesh, &case, &mut |_| {}).unwrap();
        HertzSample::full_block(&mut curve);
        let err = s.max_error(&curve);
        eprintln!("fine {fine}: dofs {} time {:.2}s err {err:.4}", curve.dofs, t.elapsed().as_secs_f64());
        for (p, i) in curve.points.iter().zip(&info) {
            let h = roughcontact::fe::samples::hertz_force(case.material.e_star(), s.radius, p.delta);
            eprintln!("  d {:.3e} P/PH {:.4} nodes {:?} it {} fac {}", p.delta, p.force / h, p.contact_nodes, i.iterations, i.factorizations);
        }
    }
}
