//! `roughcontact frc`: the flags, JSON keys, CSV columns and plot of issue 4.

use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughcontact")).arg("frc").args(args).output().expect("run roughcontact")
}

#[test]
fn frc_json_csv_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    // The fold case of tests/frc_curves.rs on a narrow window around its folds.
    let r = run(&[
        "--model",
        "force",
        "--exponent",
        "1.5372",
        "--damping",
        "0.05",
        "--force",
        "0.16",
        "--omega-min",
        "0.85",
        "--omega-max",
        "0.97",
        "--method",
        "continuation",
        "--restoring",
        "exact",
        "-o",
        o,
        "--json",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(v["method"], "continuation");
    assert!(v["seconds"].as_f64().unwrap() > 0.0);
    let points = v["points"].as_array().unwrap();
    assert!(points.len() > 10);
    for key in ["omega", "amplitude", "max", "min", "stable"] {
        assert!(points.iter().all(|p| !p[key].is_null()), "key {key}");
    }
    assert!(points.iter().any(|p| p["stable"] == false), "the unstable branch is in the output");
    let folds = v["folds"].as_array().unwrap();
    assert_eq!(folds.len(), 2);
    let fold_omegas: Vec<f64> = folds.iter().map(|f| f["omega"].as_f64().unwrap()).collect();
    assert!(folds.iter().all(|f| f["amplitude"].as_f64().unwrap() > 0.5));
    let (ju, jd) = (v["jump_up"].as_f64().unwrap(), v["jump_down"].as_f64().unwrap());
    assert!(fold_omegas.contains(&ju) && fold_omegas.contains(&jd) && ju > jd, "softening: {ju} {jd}");

    let csv = std::fs::read_to_string(out.join("frc.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in ["omega", "amplitude", "max", "min", "first_harmonic", "stable", "branch"] {
        assert!(header.split(',').any(|c| c == col), "CSV column {col}: {header}");
    }
    assert_eq!(csv.lines().count(), points.len() + 1);
    let svg = std::fs::read_to_string(out.join("frc.svg")).unwrap();
    assert!(svg.contains("stable solid, unstable dashed"), "legend of the branch styles");
    assert!(svg.contains("backbone"), "backbone overlaid");
    assert!(out.join("frc.json").exists());
}

#[test]
fn frc_several_exponents_one_plot() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    let r = run(&[
        "--exponent",
        "1.2,1.5372,2.1",
        "--damping",
        "0.05",
        "--force",
        "0.1",
        "--method",
        "hbm",
        "-o",
        o,
        "--json",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 3);
    assert_eq!(curves[2]["exponent"], 2.1);
    assert_eq!(v["method"], "hbm");
    let svg = std::fs::read_to_string(dir.path().join("frc.svg")).unwrap();
    for n in ["n = 1.2 ", "n = 1.5372 ", "n = 2.1 "] {
        assert!(svg.contains(n), "legend {n}");
    }
}

#[test]
fn frc_rejects_inconsistent_flags() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    let r = run(&["--model", "base", "--exponent", "1.5", "--damping", "0.05", "--force", "0.1", "-o", o]);
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("--base"));
    let r = run(&["--exponent", "1.5", "--damping", "-0.1", "--force", "0.1", "-o", o]);
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("damping_ratio"));
}
