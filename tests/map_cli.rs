//! `roughcontact map`: the JSON contract and the figure, and a bad input rejected before any
//! file is written.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughcontact"))
}

#[test]
fn map_json_keys_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = bin()
        .args(["map", "--exponent", "1.5372", "--damping", "0.05", "--omega-min", "0.7", "--omega-max", "1.2"])
        .args(["--force-min", "0.05", "--force-max", "0.25", "--taylor-lines", "2", "--json", "-o"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in
        ["fold_curves", "cusps", "contact_loss_curve", "taylor_boundary", "period_doubling_curves", "seconds", "method"]
    {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    let folds = v["fold_curves"].as_array().unwrap();
    assert_eq!(folds.len(), 1);
    let p = &folds[0]["points"][0];
    assert!(p["omega"].is_f64() && p["force"].is_f64());
    assert_eq!(folds[0]["start"]["reason"], "boundary");
    // the cusp of the thesis case (tests/dynamics_map.rs: F̂_c ≈ 0.1419) lies in this box
    assert_eq!(v["cusps"].as_array().unwrap().len(), 1);
    let svg = std::fs::read_to_string(dir.path().join("map.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("polygon"));
    assert!(dir.path().join("map.json").exists() && dir.path().join("map.csv").exists());
}

#[test]
fn map_rejects_an_empty_force_range() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    let out = bin()
        .args(["map", "--exponent", "1.5", "--damping", "0.05", "--force-min", "0.3", "--force-max", "0.1", "-o"])
        .arg(&target)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("force_max") && err.contains("0.1"), "{err}");
    assert!(!target.exists(), "no output directory on a bad input");
}

#[test]
fn frc_continue_force_gives_the_s_curve() {
    let dir = tempfile::tempdir().unwrap();
    let out = bin()
        .args(["frc", "--continue", "force", "--omega", "0.86", "--exponent", "1.5372", "--damping", "0.05"])
        .args(["--force-min", "0.01", "--force-max", "0.3", "--json", "-o"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["points", "folds", "period_doublings", "jumps", "jump_up", "jump_down", "notes", "method", "seconds"] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    let p = &v["points"][0];
    assert!(p["force"].is_f64() && p.get("omega").is_none());
    // Ω = 0.86 lies inside the bistable band of F̂ ≈ 0.2 (tests/dynamics_map.rs): an S with two folds
    assert_eq!(v["folds"].as_array().unwrap().len(), 2, "{}", v["folds"]);
    assert!(v["folds"][0]["force"].is_f64());
    let missing = bin()
        .args(["frc", "--continue", "force", "--exponent", "1.5", "--damping", "0.05", "-o"])
        .arg(dir.path().join("x"))
        .output()
        .unwrap();
    assert!(!missing.status.success() && String::from_utf8_lossy(&missing.stderr).contains("--omega"));
}
