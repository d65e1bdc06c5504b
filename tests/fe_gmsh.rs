//! The built-in solver on Gmsh meshes (Tet4, Tet10; Tri3, Tri6 in plane strain) read by
//! `mesh::msh`: a flat block with ν = 0 pressed by the flat is in uniaxial stress, P = E δ L
//! exactly (linear field), contact area L², every top node in contact.

mod common;

use roughcontact::fe::{solve_on_mesh, ContactCase, Material, MeshSpec, Space};
use roughcontact::mesh::msh::read_msh;
use roughcontact::surface::{HeightMap, SurfaceKind};
use std::process::Command;

const L: f64 = 1e-6;

fn geo(dim: usize) -> String {
    let h = 0.35 * L;
    if dim == 3 {
        format!(
            "SetFactory(\"OpenCASCADE\"); Box(1) = {{0,0,0,{L},{L},{L}}}; Mesh.MeshSizeMax = {h};
Physical Surface(\"bottom\", 1) = {{5}}; Physical Surface(\"top\", 2) = {{6}};
Physical Surface(\"sides\", 3) = {{1,2,3,4}}; Physical Volume(\"block\", 10) = {{1}};\n"
        )
    } else {
        format!(
            "h = {h};\nPoint(1) = {{0,0,0,h}}; Point(2) = {{{L},0,0,h}}; Point(3) = {{{L},{L},0,h}}; Point(4) = {{0,{L},0,h}};
Line(1) = {{1,2}}; Line(2) = {{2,3}}; Line(3) = {{3,4}}; Line(4) = {{4,1}};
Curve Loop(1) = {{1,2,3,4}}; Plane Surface(1) = {{1}};
Physical Curve(\"bottom\", 1) = {{1}}; Physical Curve(\"top\", 2) = {{3}};
Physical Curve(\"sides\", 3) = {{2,4}}; Physical Surface(\"block\", 10) = {{1}};\n"
        )
    }
}

#[test]
fn gmsh_simplex_meshes_uniaxial_stress() {
    let Some(gmsh) = common::installed("gmsh", "gmsh") else { return };
    let dir = tempfile::tempdir().unwrap();
    let e = 200e9;
    for dim in [2, 3] {
        for order in ["1", "2"] {
            let g = dir.path().join(format!("b{dim}.geo"));
            let m = dir.path().join(format!("b{dim}_{order}.msh"));
            std::fs::write(&g, geo(dim)).unwrap();
            let out = Command::new(&gmsh)
                .arg(format!("-{dim}"))
                .arg(&g)
                .args(["-format", "msh41", "-order", order, "-o"])
                .arg(&m)
                .output()
                .unwrap();
            assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
            let mesh = read_msh(&m).unwrap();
            let surface = HeightMap::generate(&SurfaceKind::Flat { length: L }, 2).unwrap();
            let space = if dim == 2 { Space::TwoD } else { Space::ThreeD };
            let case = ContactCase {
                surface,
                space,
                mesh: MeshSpec::default(),
                material: Material::Elastic { young: e, poisson: 0.0 },
                delta_max: 1e-9,
                steps: 2,
            };
            let curve = solve_on_mesh(&mesh, &case, &mut |_| {}).unwrap();
            for p in &curve.points {
                let exact = e * p.delta * L;
                assert!((p.force / exact - 1.0).abs() < 1e-8, "{:?}: P = {} vs {exact}", mesh.kind, p.force);
                assert_eq!(p.contact_nodes, Some(mesh.node_set("top").len()), "{:?}", mesh.kind);
                assert!(
                    (p.contact_area.unwrap() / (L * L) - 1.0).abs() < 1e-9,
                    "{:?}: area {:?}",
                    mesh.kind,
                    p.contact_area
                );
            }
        }
    }
}
