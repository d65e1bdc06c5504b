//! `roughcontact static` end to end.

use std::process::Command;

/// An M = 1 surface with --space auto runs in plane strain and says so; force.csv has the
/// contract columns; the JSON has curve, fit (k, n, r2), dofs, seconds, solver.
#[test]
fn static_auto_2d_json_and_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args([
            "static",
            "--ridges",
            "1",
            "--grid",
            "20",
            "--delta-max",
            "3e-9",
            "--steps",
            "6",
            "--layers",
            "6",
            "--json",
            "-o",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["space"], "2d");
    assert!(v["space_note"].as_str().unwrap().contains("plane strain"));
    assert_eq!(v["solver"], "builtin");
    assert_eq!(v["curve"].as_array().unwrap().len(), 6);
    for key in ["delta", "force", "delta_star", "force_star"] {
        assert!(v["curve"][5][key].as_f64().unwrap() > 0.0, "{key}");
    }
    let n = v["fit"]["n"].as_f64().unwrap();
    assert!(n > 0.8 && n < 3.0, "n = {n}");
    assert!(v["fit"]["k"].as_f64().unwrap() > 0.0 && v["fit"]["r2"].as_f64().unwrap() > 0.9);
    assert!(v["dofs"].as_u64().unwrap() > 0 && v["seconds"].as_f64().unwrap() >= 0.0);
    let csv = std::fs::read_to_string(dir.path().join("force.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "delta,force,delta_star,force_star,contact_nodes,contact_area");
    assert_eq!(csv.lines().count(), 7);
    assert!(dir.path().join("force.svg").exists());
}

/// Bad input is refused before any work, naming the flag.
#[test]
fn static_refuses_zero_delta() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["static", "--grid", "8", "--delta-max", "0", "-o"])
        .arg(dir.path().join("x"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("delta-max"));
    assert!(!dir.path().join("x").exists());
}
