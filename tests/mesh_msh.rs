//! Reading Gmsh MSH 4.1 meshes (mesh::msh) made by the real `gmsh` program: counts against the
//! structured-mesh formulas, measure sums against the exact block, boundary node sets on the
//! right faces, quadratic mid-edge nodes at their edges' midpoints (Gmsh node ordering), and
//! errors for malformed files and unsupported cells.

mod common;

use roughcontact::mesh::msh::{parse_msh, read_msh};
use roughcontact::mesh::{CellKind, Mesh};
use roughcontact::Error;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

const LX: f64 = 1.0;
const LY: f64 = 2.0;
const LZ: f64 = 0.5;

fn gmsh() -> Option<PathBuf> {
    common::installed("gmsh", "gmsh")
}

/// The block [0, LX] × [0, LY] × [0, LZ] with the physical groups of the .geo contract.
/// `structured`: a transfinite 2 × 3 × 2 grid; `hex`: recombined into hexahedra.
fn box_geo(structured: bool, hex: bool) -> String {
    let mut g = format!(
        "Lx = {LX}; Ly = {LY}; Lz = {LZ}; h = 0.3;
Point(1) = {{0,0,0,h}}; Point(2) = {{Lx,0,0,h}}; Point(3) = {{Lx,Ly,0,h}}; Point(4) = {{0,Ly,0,h}};
Point(5) = {{0,0,Lz,h}}; Point(6) = {{Lx,0,Lz,h}}; Point(7) = {{Lx,Ly,Lz,h}}; Point(8) = {{0,Ly,Lz,h}};
Line(1) = {{1,2}}; Line(2) = {{2,3}}; Line(3) = {{3,4}}; Line(4) = {{4,1}};
Line(5) = {{5,6}}; Line(6) = {{6,7}}; Line(7) = {{7,8}}; Line(8) = {{8,5}};
Line(9) = {{1,5}}; Line(10) = {{2,6}}; Line(11) = {{3,7}}; Line(12) = {{4,8}};
Curve Loop(1) = {{1,2,3,4}}; Plane Surface(1) = {{1}};
Curve Loop(2) = {{5,6,7,8}}; Plane Surface(2) = {{2}};
Curve Loop(3) = {{1,10,-5,-9}}; Plane Surface(3) = {{3}};
Curve Loop(4) = {{2,11,-6,-10}}; Plane Surface(4) = {{4}};
Curve Loop(5) = {{3,12,-7,-11}}; Plane Surface(5) = {{5}};
Curve Loop(6) = {{4,9,-8,-12}}; Plane Surface(6) = {{6}};
Surface Loop(1) = {{1,2,3,4,5,6}}; Volume(1) = {{1}};
"
    );
    if structured {
        g += "Transfinite Curve{1,3,5,7} = 3; Transfinite Curve{2,4,6,8} = 4; Transfinite Curve{9:12} = 3;\n";
        g += "Transfinite Surface{1:6}; Transfinite Volume{1};\n";
    }
    if hex {
        g += "Recombine Surface{1:6}; Recombine Volume{1};\n";
    }
    g += "Physical Surface(\"bottom\", 1) = {1};\nPhysical Surface(\"top\", 2) = {2};\n";
    g += "Physical Surface(\"sides\", 3) = {3,4,5,6};\nPhysical Volume(\"block\", 10) = {1};\n";
    g
}

/// The rectangle [0, LX] × [0, LZ] of a plane-strain section. `xy`: drawn in the file's x-y
/// plane (y vertical), else in the x-z plane with a clockwise curve loop (cells need reversal).
fn rect_geo(xy: bool, quad: bool) -> String {
    let p = |x: f64, v: f64| if xy { format!("{{{x},{v},0,h}}") } else { format!("{{{x},0,{v},h}}") };
    let mut g = format!(
        "h = 0.15;\nPoint(1) = {}; Point(2) = {}; Point(3) = {}; Point(4) = {};
Line(1) = {{1,2}}; Line(2) = {{2,3}}; Line(3) = {{3,4}}; Line(4) = {{4,1}};\n",
        p(0.0, 0.0),
        p(LX, 0.0),
        p(LX, LZ),
        p(0.0, LZ)
    );
    g += if xy { "Curve Loop(1) = {1,2,3,4};\n" } else { "Curve Loop(1) = {-4,-3,-2,-1};\n" };
    g += "Plane Surface(1) = {1};\n";
    if quad {
        g += "Transfinite Curve{1,3} = 5; Transfinite Curve{2,4} = 4; Transfinite Surface{1}; Recombine Surface{1};\n";
    }
    g += "Physical Curve(\"bottom\", 1) = {1};\nPhysical Curve(\"top\", 2) = {3};\n";
    g += "Physical Curve(\"sides\", 3) = {2,4};\nPhysical Surface(\"block\", 10) = {1};\n";
    g
}

/// Run gmsh on `geo` in `dir`; returns the .msh path.
fn mesh_with_gmsh(gmsh: &Path, dir: &Path, name: &str, geo: &str, dim: usize, extra: &[&str]) -> PathBuf {
    let geo_path = dir.join(format!("{name}.geo"));
    let msh_path = dir.join(format!("{name}.msh"));
    std::fs::write(&geo_path, geo).unwrap();
    let out = Command::new(gmsh)
        .arg(format!("-{dim}"))
        .arg(&geo_path)
        .args(["-format", "msh41"])
        .args(extra)
        .arg("-o")
        .arg(&msh_path)
        .output()
        .unwrap();
    assert!(out.status.success(), "gmsh failed: {}", String::from_utf8_lossy(&out.stderr));
    msh_path
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn triple(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])
}

/// Signed measure of one cell: volume (tets by the triple product; hexes split into 6 tets
/// along the 0-6 diagonal, exact for the planar-faced boxes here) or area (shoelace, vertices).
fn measure(m: &Mesh, c: &[usize]) -> f64 {
    let p = |i: usize| m.nodes[c[i]];
    match m.kind {
        CellKind::Tet4 | CellKind::Tet10 => triple(sub(p(1), p(0)), sub(p(2), p(0)), sub(p(3), p(0))) / 6.0,
        CellKind::Hex8 => {
            // Kuhn triangulation of the hexahedron 0..7 (Gmsh order) around the diagonal 0-6.
            let tets = [[0, 1, 2, 6], [0, 2, 3, 6], [0, 3, 7, 6], [0, 7, 4, 6], [0, 4, 5, 6], [0, 5, 1, 6]];
            tets.iter().map(|t| triple(sub(p(t[1]), p(t[0])), sub(p(t[2]), p(t[0])), sub(p(t[3]), p(t[0]))) / 6.0).sum()
        }
        _ => {
            let n = if m.kind == CellKind::Quad4 { 4 } else { 3 };
            0.5 * (0..n).map(|i| p(i)[0] * p((i + 1) % n)[1] - p((i + 1) % n)[0] * p(i)[1]).sum::<f64>()
        }
    }
}

fn check_measure(m: &Mesh, exact: f64) {
    let mut total = 0.0;
    for c in &m.cells {
        assert_eq!(c.len(), m.kind.nodes());
        let v = measure(m, c);
        assert!(v > 0.0, "cell {c:?} has non-positive measure {v}");
        total += v;
    }
    assert!((total - exact).abs() <= 1e-12 * exact, "measure sum {total} vs {exact}");
}

/// Each named set equals the nodes on its faces, found by coordinates.
fn check_sets(m: &Mesh) {
    let vertical = if m.dim == 3 { 2 } else { 1 };
    let on =
        |f: &dyn Fn(&[f64; 3]) -> bool| -> BTreeSet<usize> { (0..m.nodes.len()).filter(|&i| f(&m.nodes[i])).collect() };
    let eq = |a: f64, b: f64| (a - b).abs() <= 1e-12;
    let bottom = on(&|p| eq(p[vertical], 0.0));
    let top = on(&|p| eq(p[vertical], LZ));
    let sides = if m.dim == 3 {
        on(&|p| eq(p[0], 0.0) || eq(p[0], LX) || eq(p[1], 0.0) || eq(p[1], LY))
    } else {
        on(&|p| eq(p[0], 0.0) || eq(p[0], LX))
    };
    let set = |name: &str| m.node_set(name).iter().copied().collect::<BTreeSet<usize>>();
    assert!(!bottom.is_empty() && !top.is_empty());
    assert_eq!(set("bottom"), bottom);
    assert_eq!(set("top"), top);
    assert_eq!(set("sides"), sides, "sides of {:?}", m.kind);
    if m.dim == 2 {
        assert!(m.nodes.iter().all(|p| p[2] == 0.0), "2D coordinates are [x, z, 0]");
    }
}

/// Quadratic cells: each mid-edge node is the midpoint of its edge (straight-sided mesh; Gmsh
/// places boundary nodes by curve parameter, off by ~1e-13), in
/// Gmsh's ordering: Tri6 3:(0,1) 4:(1,2) 5:(2,0); Tet10 4:(0,1) 5:(1,2) 6:(2,0) 7:(3,0) 8:(3,2) 9:(3,1).
fn check_midside(m: &Mesh) {
    let edges: &[(usize, usize)] = match m.kind {
        CellKind::Tri6 => &[(0, 1), (1, 2), (2, 0)],
        CellKind::Tet10 => &[(0, 1), (1, 2), (2, 0), (3, 0), (3, 2), (3, 1)],
        _ => return,
    };
    let first = if m.kind == CellKind::Tri6 { 3 } else { 4 };
    for c in &m.cells {
        for (k, &(a, b)) in edges.iter().enumerate() {
            let (pa, pb, pm) = (m.nodes[c[a]], m.nodes[c[b]], m.nodes[c[first + k]]);
            for d in 0..3 {
                assert!(
                    (0.5 * (pa[d] + pb[d]) - pm[d]).abs() <= 1e-12,
                    "cell {c:?} edge ({a},{b}): {pa:?} {pb:?} {pm:?} {:?}",
                    c.iter().map(|&i| m.nodes[i]).collect::<Vec<_>>()
                );
            }
        }
    }
}

#[test]
fn structured_hex_box_counts_volume_and_sets() {
    let Some(gmsh) = gmsh() else { return };
    let dir = tempfile::tempdir().unwrap();
    // Transfinite grid of 2 × 3 × 2 hexahedra on 3 × 4 × 3 points.
    for (name, extra) in [("hex", &[][..]), ("hex_bin", &["-bin"][..])] {
        let path = mesh_with_gmsh(&gmsh, dir.path(), name, &box_geo(true, true), 3, extra);
        let m = read_msh(&path).unwrap();
        assert_eq!((m.dim, m.kind, m.nodes.len(), m.cells.len()), (3, CellKind::Hex8, 36, 12), "{name}");
        check_measure(&m, LX * LY * LZ);
        check_sets(&m);
    }
}

/// Distinct vertex pairs (edges) of a linear tetrahedral mesh.
fn tet_edges(m: &Mesh) -> usize {
    let mut edges = BTreeSet::new();
    for c in &m.cells {
        for a in 0..4 {
            for b in a + 1..4 {
                edges.insert((c[a].min(c[b]), c[a].max(c[b])));
            }
        }
    }
    edges.len()
}

#[test]
fn unstructured_tet_box_orders_1_and_2_ascii_and_binary() {
    let Some(gmsh) = gmsh() else { return };
    let dir = tempfile::tempdir().unwrap();
    let geo = box_geo(false, false);
    let mut linear: Option<Mesh> = None;
    for order in ["1", "2"] {
        let a = read_msh(mesh_with_gmsh(&gmsh, dir.path(), &format!("a{order}"), &geo, 3, &["-order", order])).unwrap();
        let b = read_msh(mesh_with_gmsh(&gmsh, dir.path(), &format!("b{order}"), &geo, 3, &["-order", order, "-bin"]))
            .unwrap();
        assert_eq!(a.kind, if order == "1" { CellKind::Tet4 } else { CellKind::Tet10 });
        assert!(a.cells.len() > 100, "an unstructured mesh of h = 0.3: {}", a.cells.len());
        check_measure(&a, LX * LY * LZ);
        check_sets(&a);
        check_midside(&a);
        // Binary = ASCII up to the 16 significant digits of the ASCII coordinates.
        assert_eq!(a.nodes.len(), b.nodes.len());
        for (p, q) in a.nodes.iter().zip(&b.nodes) {
            assert!((0..3).all(|k| (p[k] - q[k]).abs() <= 1e-15 * LY), "{p:?} vs {q:?}");
        }
        assert_eq!(a.cells, b.cells);
        assert_eq!(a.node_sets, b.node_sets);
        // The same mesh at order 2 has one extra node per edge of the linear mesh.
        match &linear {
            None => linear = Some(a),
            Some(l) => {
                assert_eq!(a.cells.len(), l.cells.len());
                assert_eq!(a.nodes.len(), l.nodes.len() + tet_edges(l));
            }
        }
    }
}

#[test]
fn plane_strain_sections() {
    let Some(gmsh) = gmsh() else { return };
    let dir = tempfile::tempdir().unwrap();
    // Quad4: transfinite 4 × 3 cells, 5 × 4 nodes.
    let quad = read_msh(mesh_with_gmsh(&gmsh, dir.path(), "quad", &rect_geo(true, true), 2, &[])).unwrap();
    assert_eq!((quad.dim, quad.kind, quad.nodes.len(), quad.cells.len()), (2, CellKind::Quad4, 20, 12));
    check_measure(&quad, LX * LZ);
    check_sets(&quad);
    for xy in [true, false] {
        for order in ["1", "2"] {
            let name = format!("tri{order}{xy}");
            let m = read_msh(mesh_with_gmsh(&gmsh, dir.path(), &name, &rect_geo(xy, false), 2, &["-order", order]))
                .unwrap();
            assert_eq!(m.kind, if order == "1" { CellKind::Tri3 } else { CellKind::Tri6 });
            check_measure(&m, LX * LZ);
            check_sets(&m);
            check_midside(&m);
        }
    }
}

#[test]
fn malformed_files_are_parse_errors_naming_the_file() {
    let Some(gmsh) = gmsh() else { return };
    let dir = tempfile::tempdir().unwrap();
    let good = mesh_with_gmsh(&gmsh, dir.path(), "good", &box_geo(true, false), 3, &[]);
    let text = std::fs::read_to_string(&good).unwrap();
    // A node coordinate replaced by garbage, on a known line.
    let lines: Vec<&str> = text.lines().collect();
    let nodes_at = lines.iter().position(|l| *l == "$Nodes").unwrap();
    let bad_line = (nodes_at + 1..lines.len())
        .find(|&i| lines[i].split_whitespace().count() == 3 && lines[i].contains('.'))
        .unwrap();
    let mut garbled = lines.clone();
    garbled[bad_line] = "0.5 abc 0.25";
    let bad = dir.path().join("garbled.msh");
    std::fs::write(&bad, garbled.join("\n") + "\n").unwrap();
    match read_msh(&bad) {
        Err(Error::Parse { path, line, message }) => {
            assert_eq!(path, bad);
            assert_eq!(line, bad_line + 1, "{message}");
            assert!(message.contains("MSH 4.1") && message.contains("node"), "{message}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    // Truncated in the middle of the elements, and not a mesh at all.
    let cut = text.find("$Elements").unwrap() + 40;
    for (name, content) in [("truncated.msh", &text.as_bytes()[..cut]), ("noise.msh", b"hello\nworld\n".as_slice())] {
        let p = dir.path().join(name);
        std::fs::write(&p, content).unwrap();
        let e = read_msh(&p).unwrap_err();
        assert!(matches!(e, Error::Parse { .. }), "{name}: {e}");
        assert!(e.to_string().contains(name), "{e}");
    }
    // A missing file is an I/O error naming it.
    let e = read_msh(dir.path().join("absent.msh")).unwrap_err();
    assert!(matches!(e, Error::Io { .. }) && e.to_string().contains("absent.msh"), "{e}");
}

#[test]
fn unsupported_cells_and_missing_groups_are_clear_errors() {
    let Some(gmsh) = gmsh() else { return };
    let dir = tempfile::tempdir().unwrap();
    // Hexahedra at order 2 are Hex27 in Gmsh: not supported.
    let p = mesh_with_gmsh(&gmsh, dir.path(), "hex27", &box_geo(true, true), 3, &["-order", "2"]);
    let e = read_msh(&p).unwrap_err().to_string();
    assert!(e.contains("unsupported element type") && e.contains("Hex27") && e.contains("hex27.msh"), "{e}");
    // Without the "top" group.
    let geo = box_geo(true, false).replace("Physical Surface(\"top\", 2) = {2};\n", "");
    let p = mesh_with_gmsh(&gmsh, dir.path(), "notop", &geo, 3, &[]);
    let e = read_msh(&p).unwrap_err().to_string();
    assert!(e.contains("\"top\"") && e.contains("notop.msh"), "{e}");
    // The tag contract without $PhysicalNames: unnamed groups 1, 2, 3 are bottom, top, sides.
    let geo = box_geo(true, false).replace("\"bottom\", ", "").replace("\"top\", ", "").replace("\"sides\", ", "");
    let p = mesh_with_gmsh(&gmsh, dir.path(), "unnamed", &geo, 3, &[]);
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(!text.contains("\"top\""));
    let m = parse_msh(text.as_bytes(), &p).unwrap();
    check_sets(&m);
}

#[test]
fn hand_written_file_with_sparse_node_tags() {
    // One tetrahedron with node tags 10, 20, 30, 40 (sparse: mshio keeps the tag map), its
    // face z = 0 in group 1 and face y = 0 in group 2; no $PhysicalNames (tag contract).
    let text = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 2 1\n\
1 0 0 0 1 1 0 1 1 0\n2 0 0 0 1 0 1 1 2 0\n1 0 0 0 1 1 1 1 10 2 1 2\n$EndEntities\n\
$Nodes\n1 4 10 40\n3 1 0 4\n10\n20\n30\n40\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n\
$Elements\n3 3 1 3\n2 1 2 1\n1 10 30 20\n2 2 2 1\n2 10 20 40\n3 1 4 1\n3 10 20 30 40\n$EndElements\n";
    let m = parse_msh(text.as_bytes(), Path::new("one_tet.msh")).unwrap();
    assert_eq!((m.dim, m.kind), (3, CellKind::Tet4));
    assert_eq!(m.nodes, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(m.cells, vec![vec![0, 1, 2, 3]]);
    assert!((measure(&m, &m.cells[0]) - 1.0 / 6.0).abs() <= 1e-16);
    assert_eq!(m.node_set("bottom"), &[0, 1, 2]);
    assert_eq!(m.node_set("top"), &[0, 1, 3]);
    // An element naming a node that does not exist.
    let bad = text.replace("3 10 20 30 40", "3 10 20 30 50");
    let e = parse_msh(bad.as_bytes(), Path::new("one_tet.msh")).unwrap_err().to_string();
    assert!(e.contains("one_tet.msh") && e.contains("node tag 50"), "{e}");
}
