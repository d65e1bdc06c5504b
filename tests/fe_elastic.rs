//! Built-in FE contact solver, linear elastic: patch test, uniaxial strain, Hertz, the
//! condensed solve against Newton, and the hard cases.

mod common;

use roughcontact::fe::assembly::Assembler;
use roughcontact::fe::material::MaterialState;
use roughcontact::fe::samples::{constrained_modulus, uniaxial_block, HertzSample};
use roughcontact::fe::solver::{case_mesh, solve_with, Method, Options};
use roughcontact::fe::sparse::Cholesky;
use roughcontact::fe::{solve_on_mesh, ContactCase, Material, MeshSpec, Space};
use roughcontact::mesh::{builder, CellKind, Mesh};
use roughcontact::surface::{HeightMap, SurfaceKind, WmParams};
use std::collections::HashMap;

use common::STEEL;

/// A distorted structured mesh of the unit-ish block in the requested cell kind.
fn patch_mesh(kind: CellKind) -> Mesh {
    let flat = HeightMap::generate(&SurfaceKind::Flat { length: 1.0 }, 2).unwrap();
    let lines = [0.0, 0.3, 0.55, 1.0];
    let space = if kind.dim() == 2 { Space::TwoD } else { Space::ThreeD };
    let mut mesh = builder::block_mesh_on_lines(&flat, space, &lines, &lines, &[0.0, 0.4, 0.7, 1.0]).unwrap();
    // Move interior nodes (deterministic offsets), keeping the boundary straight.
    let dim = mesh.dim;
    let (lo, hi) = bounds(&mesh);
    for (n, x) in mesh.nodes.iter_mut().enumerate() {
        let interior = (0..dim).all(|d| x[d] > lo[d] + 1e-9 && x[d] < hi[d] - 1e-9);
        if interior {
            for d in 0..dim {
                x[d] += 0.06 * ((n * 7 + d * 3) as f64).sin();
            }
        }
    }
    match kind {
        CellKind::Hex8 | CellKind::Quad4 => mesh,
        CellKind::Tet4 => split_hexes(mesh),
        CellKind::Tri3 => split_quads(mesh),
        CellKind::Tet10 | CellKind::Tri6 => {
            add_midside_nodes(if dim == 3 { split_hexes(mesh) } else { split_quads(mesh) })
        }
    }
}

fn bounds(mesh: &Mesh) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for x in &mesh.nodes {
        for d in 0..3 {
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    (lo, hi)
}

fn orient(mesh: &Mesh, mut c: Vec<usize>) -> Vec<usize> {
    let p = |i: usize| mesh.nodes[c[i]];
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let vol = if c.len() == 4 {
        let (a, b, d) = (sub(p(1), p(0)), sub(p(2), p(0)), sub(p(3), p(0)));
        a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) + a[2] * (b[0] * d[1] - b[1] * d[0])
    } else {
        let (a, b) = (sub(p(1), p(0)), sub(p(2), p(0)));
        a[0] * b[1] - a[1] * b[0]
    };
    if vol < 0.0 {
        c.swap(1, 2);
    }
    c
}

/// Each hexahedron into six tetrahedra around its diagonal 0-6 (conforming on a structured grid).
fn split_hexes(mesh: Mesh) -> Mesh {
    let mut cells = Vec::new();
    for h in &mesh.cells {
        for t in [[0, 1, 2, 6], [0, 2, 3, 6], [0, 3, 7, 6], [0, 7, 4, 6], [0, 4, 5, 6], [0, 5, 1, 6]] {
            cells.push(orient(&mesh, t.iter().map(|&i| h[i]).collect()));
        }
    }
    Mesh { kind: CellKind::Tet4, cells, ..mesh }
}

fn split_quads(mesh: Mesh) -> Mesh {
    let mut cells = Vec::new();
    for q in &mesh.cells {
        cells.push(orient(&mesh, vec![q[0], q[1], q[2]]));
        cells.push(orient(&mesh, vec![q[0], q[2], q[3]]));
    }
    Mesh { kind: CellKind::Tri3, cells, ..mesh }
}

/// Tet4 → Tet10 / Tri3 → Tri6 with Gmsh's edge order.
fn add_midside_nodes(mut mesh: Mesh) -> Mesh {
    let edges: &[(usize, usize)] = if mesh.kind == CellKind::Tet4 {
        &[(0, 1), (1, 2), (2, 0), (3, 0), (3, 2), (3, 1)]
    } else {
        &[(0, 1), (1, 2), (2, 0)]
    };
    let mut made: HashMap<(usize, usize), usize> = HashMap::new();
    let old = std::mem::take(&mut mesh.cells);
    for c in old {
        let mut cell = c.clone();
        for &(a, b) in edges {
            let key = (c[a].min(c[b]), c[a].max(c[b]));
            let id = *made.entry(key).or_insert_with(|| {
                let (p, q) = (mesh.nodes[c[a]], mesh.nodes[c[b]]);
                mesh.nodes.push([0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])]);
                mesh.nodes.len() - 1
            });
            cell.push(id);
        }
        mesh.cells.push(cell);
    }
    mesh.kind = if mesh.kind == CellKind::Tet4 { CellKind::Tet10 } else { CellKind::Tri6 };
    mesh
}

/// Patch test (Irons; Zienkiewicz & Taylor 2000, §9): with a linear displacement u = A x + c
/// imposed on the boundary of a distorted mesh, every element kind reproduces it exactly inside
/// (to round-off, 1e-10 relative).
#[test]
fn patch_test_all_cell_kinds() {
    for kind in [CellKind::Quad4, CellKind::Tri3, CellKind::Tri6, CellKind::Hex8, CellKind::Tet4, CellKind::Tet10] {
        let mesh = patch_mesh(kind);
        let dim = mesh.dim;
        let exact = |x: &[f64; 3], d: usize| {
            1e-3 * ([0.3, -0.7, 0.2][d]
                + [[1.0, 0.4, -0.3], [0.2, -0.8, 0.5], [0.6, 0.1, 0.9]][d]
                    .iter()
                    .zip(x)
                    .map(|(a, b)| a * b)
                    .sum::<f64>())
        };
        let mut asm = Assembler::new(&mesh).unwrap();
        let states = vec![MaterialState::default(); asm.points()];
        asm.assemble(&STEEL, &vec![0.0; asm.dofs], &states, true);
        let (lo, hi) = bounds(&mesh);
        let boundary: Vec<bool> = mesh
            .nodes
            .iter()
            .map(|x| (0..dim).any(|d| (x[d] - lo[d]).abs() < 1e-9 || (x[d] - hi[d]).abs() < 1e-9))
            .collect();
        let constrained: Vec<bool> = (0..asm.dofs).map(|i| boundary[i / dim]).collect();
        let target: Vec<f64> =
            (0..asm.dofs).map(|i| if constrained[i] { exact(&mesh.nodes[i / dim], i % dim) } else { 0.0 }).collect();
        let mut k = asm.matrix.clone();
        let mut rhs = vec![0.0; asm.dofs];
        for j in 0..k.n {
            for p in k.col_ptr[j]..k.col_ptr[j + 1] {
                let i = k.row_idx[p];
                let v = k.values[p];
                if i == j {
                    continue;
                }
                if constrained[j] && !constrained[i] {
                    rhs[i] -= v * target[j];
                }
                if constrained[i] && !constrained[j] {
                    rhs[j] -= v * target[i];
                }
                if constrained[i] || constrained[j] {
                    k.values[p] = 0.0;
                }
            }
        }
        for i in 0..k.n {
            if constrained[i] {
                rhs[i] = k.values[k.col_ptr[i]] * target[i];
            }
        }
        let mut chol = Cholesky::analyse(&k).unwrap();
        chol.factorize(&k).unwrap();
        chol.solve(&mut rhs);
        let mut worst: f64 = 0.0;
        for i in 0..asm.dofs {
            worst = worst.max((rhs[i] - exact(&mesh.nodes[i / dim], i % dim)).abs());
        }
        assert!(worst < 1e-13, "{kind:?}: largest nodal error {worst:e} (field ~1e-3)");
        assert!(boundary.iter().any(|b| !b), "{kind:?}: the patch has interior nodes");
    }
}

/// Flat block with rollers on the sides: P = M δ L (closed form, M = E(1-ν)/((1+ν)(1-2ν))),
/// reproduced to round-off by linear elements (the exact field is linear), in 2D and 3D,
/// by both the condensed and the Newton solve.
#[test]
fn uniaxial_strain_matches_closed_form() {
    let (e, nu) = (200e9, 0.3);
    for space in [Space::TwoD, Space::ThreeD] {
        for method in [Method::Condensed, Method::Newton] {
            let (mesh, case) =
                uniaxial_block(space, 4, 3, Material::Elastic { young: e, poisson: nu }, 1e-9, 2).unwrap();
            let (curve, _) = solve_with(&mesh, &case, &Options { method, ..Options::default() }, &mut |_| {}).unwrap();
            let l = case.surface.length;
            for p in &curve.points {
                let exact = constrained_modulus(e, nu) * p.delta / l * l * l;
                assert!((p.force / exact - 1.0).abs() < 1e-9, "{space:?} {method:?}: P = {} vs {}", p.force, exact);
                assert_eq!(p.contact_nodes, Some(mesh.node_set("top").len()));
                assert!((p.contact_area.unwrap() / (l * l) - 1.0).abs() < 1e-12);
            }
        }
    }
}

/// Hertz (docs/theory.md, the static contact problem): P = (4/3) E' R^(1/2) δ^(3/2) for a ≪ L. Quarter model refined at the
/// apex (HertzSample), a_max = 0.04 L. Measured on this mesh family (fine = 8, 12, 16 cells
/// over 1.25 a_max): largest deviation over the curve 3.5 %, 2.0 %, 1.5 %.
#[test]
fn hertz_force_exponent_and_convergence() {
    let s = HertzSample::default();
    let case = s.elastic_case().unwrap();
    let mut errors = Vec::new();
    for fine in [8, 12] {
        let mesh = s.mesh(fine).unwrap();
        let mut curve = solve_on_mesh(&mesh, &case, &mut |_| {}).unwrap();
        HertzSample::full_block(&mut curve);
        let err = s.max_error(&curve);
        errors.push((1.0 / fine as f64, err));
        // Force within 5 % of Hertz at every step.
        assert!(err < 0.05, "fine {fine}: largest deviation from Hertz {err}");
        // Fitted exponent within 0.03 of 3/2.
        let fit = roughcontact::fit::power_law(&curve.normalized()).unwrap();
        assert!((fit.n - 1.5).abs() < 0.03, "fine {fine}: n = {}", fit.n);
        // Contact radius: area ≈ π a², a = (R δ)^(1/2), within the node spacing.
        let last = curve.points.last().unwrap();
        let a_fe = (last.contact_area.unwrap() / std::f64::consts::PI).sqrt();
        let a = (s.radius * last.delta).sqrt();
        assert!((a_fe / a - 1.0).abs() < 2.0 / fine as f64, "fine {fine}: a_FE = {a_fe:e}, a = {a:e}");
    }
    // The error falls with refinement; measured order 1.35 between fine 8 and 12 (linear
    // elements, nodal contact: first order or better expected).
    let p = roughcontact::fit::convergence_order(&errors).unwrap();
    assert!(p > 0.8 && p < 2.5, "observed order {p}, errors {errors:?}");
}

fn wm_case(space: Space, grid: usize, ridges: usize, delta_max: f64, steps: usize) -> ContactCase {
    let kind = SurfaceKind::Wm(WmParams { ridges, seed: 3, ..WmParams::default() /* thesis D, G, L, L_s, γ */ });
    let surface = HeightMap::generate(&kind, grid).unwrap();
    ContactCase {
        surface,
        space,
        mesh: MeshSpec { layers: 6, grading: 6.0, ..MeshSpec::default() },
        material: STEEL,
        delta_max,
        steps,
    }
}

/// On a rough surface the condensed solve (one factorisation) and Newton with the active set
/// give the same curve (to 1e-7 relative), in 2D and 3D.
#[test]
fn condensed_matches_newton_on_rough_surface() {
    for (space, ridges) in [(Space::TwoD, 1), (Space::ThreeD, 3)] {
        let case = wm_case(space, 12, ridges, 4e-9, 4);
        let mesh = case_mesh(&case).unwrap();
        let run = |method| solve_with(&mesh, &case, &Options { method, ..Options::default() }, &mut |_| {}).unwrap().0;
        let (a, b) = (run(Method::Condensed), run(Method::Newton));
        for (p, q) in a.points.iter().zip(&b.points) {
            assert!(p.force > 0.0);
            assert!((p.force / q.force - 1.0).abs() < 1e-7, "{space:?}: {} vs {}", p.force, q.force);
            assert_eq!(p.contact_nodes, q.contact_nodes);
        }
        // Forces grow with δ and contact spreads.
        assert!(a.points.windows(2).all(|w| w[1].force > w[0].force && w[1].contact_nodes >= w[0].contact_nodes));
    }
}

/// Hard cases: δ = 0 is refused naming the parameter; a δ so large the whole surface touches
/// gives full contact (area = L², every top node); a Newton that cannot converge fails with an
/// error naming the step and the residual.
#[test]
fn hard_cases() {
    let mut case = wm_case(Space::TwoD, 12, 1, 0.0, 2);
    let err = solve_on_mesh(&case_mesh(&ContactCase { delta_max: 1e-9, ..case.clone() }).unwrap(), &case, &mut |_| {})
        .unwrap_err();
    assert!(err.to_string().contains("delta-max"), "{err}");

    let st = case.surface.stats();
    case.delta_max = 3.0 * (st.z_max - st.z_min);
    let mesh = case_mesh(&case).unwrap();
    let curve = solve_on_mesh(&mesh, &case, &mut |_| {}).unwrap();
    let last = curve.points.last().unwrap();
    assert_eq!(last.contact_nodes, Some(mesh.node_set("top").len()));
    assert!((last.contact_area.unwrap() / 1e-12 - 1.0).abs() < 1e-9);

    case.delta_max = 2e-9;
    let err = solve_with(
        &mesh,
        &case,
        &Options { method: Method::Newton, max_iterations: 1, max_cuts: 2, ..Options::default() },
        &mut |_| {},
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("load step 1 of 2") && err.contains("residual"), "{err}");
}
