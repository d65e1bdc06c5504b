//! surface.csv / VTK round trip and malformed-file errors.

use roughcontact::surface::{HeightMap, SurfaceKind, WmParams};

#[test]
fn csv_round_trip_is_exact() {
    let map = HeightMap::generate(&SurfaceKind::Wm(WmParams { ridges: 3, ..Default::default() }), 12).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.csv");
    std::fs::write(&path, map.to_csv()).unwrap();
    let back = HeightMap::read_csv(&path).unwrap();
    assert_eq!(back.n, 12);
    assert!((back.length - map.length).abs() < 1e-18);
    assert_eq!(back.z, map.z, "{{:e}} formatting round-trips f64 exactly");
}

#[test]
fn vtk_has_the_structured_grid_header() {
    let map = HeightMap::generate(&SurfaceKind::Flat { length: 1e-6 }, 4).unwrap();
    let v = map.to_vtk();
    assert!(v.starts_with("# vtk DataFile Version 3.0"));
    assert!(v.contains("DIMENSIONS 4 4 1") && v.contains("POINTS 16 double") && v.contains("POINT_DATA 16"));
}

#[test]
fn malformed_csv_names_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    std::fs::write(&path, "x,y,z\n0,0,0\n0,1,0\n1,0,abc\n1,1,0\n").unwrap();
    let e = HeightMap::read_csv(&path).unwrap_err().to_string();
    assert!(e.contains(":4:") && e.contains("abc"), "{e}");
    std::fs::write(&path, "x,y,z\n0,0,0\n0,1,0\n1,0,0\n").unwrap();
    let e = HeightMap::read_csv(&path).unwrap_err().to_string();
    assert!(e.contains("square"), "{e}");
    std::fs::write(&path, "a,b\n1,2\n").unwrap();
    assert!(HeightMap::read_csv(&path).unwrap_err().to_string().contains("missing column 'x'"));
}
