//! `roughcontact compare`: every installed solver on one small 3D case on the same Gmsh mesh
//! agrees with the built-in solver; a solver that disagrees makes the exit status non-zero.

mod common;

use std::process::Command;

const CASE_3D: &str = r#"[surface]
dimension = 2.4
roughness = 1.36e-11
grid = 8

[material]
kind = "elastic"
young = 200e9
poisson = 0.3

[static]
space = "3d"
steps = 10
delta_max = 1e-8

[static.mesh]
mesher = "gmsh"
layers = 3
"#;

fn compare(case: &str, solvers: &str, tolerance: &str) -> (bool, serde_json::Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.toml");
    std::fs::write(&p, case).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args([
            "compare",
            p.to_str().unwrap(),
            "--solvers",
            solvers,
            "--tolerance",
            tolerance,
            "-o",
            dir.path().join("out").to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    let v = serde_json::from_slice(&o.stdout).unwrap_or(serde_json::Value::Null);
    assert!(v.is_null() || dir.path().join("out/compare.svg").is_file());
    (o.status.success(), v, String::from_utf8_lossy(&o.stderr).to_string())
}

#[test]
fn installed_solvers_agree_on_the_same_mesh() {
    if common::installed("gmsh", "gmsh").is_none() {
        return;
    }
    // Measured on this case: builtin-gmsh, fenicsx, freefem agree to round-off, calculix to
    // 3e-5 (its own linear solver); tolerance 1e-3.
    let (ok, v, err) = compare(CASE_3D, "builtin,fenicsx,freefem,calculix", "1e-3");
    assert!(ok, "{err}\n{v}");
    let solvers = v["solvers"].as_array().unwrap();
    assert_eq!(solvers.len(), 4);
    let ran: Vec<&serde_json::Value> = solvers.iter().filter(|s| s["status"] == "ok").collect();
    assert!(ran.len() >= 2, "{v}");
    for s in &solvers[..] {
        assert!(s["status"] == "ok" || s["status"] == "not installed", "{s}");
        for key in ["name", "k", "n", "seconds", "max_rel_diff"] {
            assert!(s.get(key).is_some(), "missing {key} in {s}");
        }
    }
    let n0 = ran[0]["n"].as_f64().unwrap();
    for s in &ran {
        assert!(s["max_rel_diff"].as_f64().unwrap() < 1e-3, "{s}");
        assert!((s["n"].as_f64().unwrap() - n0).abs() < 1e-3, "{s}");
    }
}

#[test]
fn a_difference_beyond_the_tolerance_fails() {
    // The Winkler estimate ignores the interaction of the columns: it is far from the FE curve.
    let case = CASE_3D.replace("space = \"3d\"", "space = \"2d\"").replace("mesher = \"gmsh\"", "mesher = \"builtin\"");
    let (ok, v, err) = compare(&case, "builtin,winkler", "0.05");
    assert!(!ok, "{v}");
    assert!(err.contains("exceeds --tolerance") && err.contains("winkler"), "{err}");
    assert_eq!(v["exceeded"][0], "winkler");
    assert!(v["solvers"][1]["max_rel_diff"].as_f64().unwrap() > 0.05);
}
