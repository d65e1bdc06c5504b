//! Fit diagnostics on a built-in FE curve of a rough surface (issue: fit diagnostics).
//!
//! A thesis surface with M = 1 (plane strain, exact for an extruded profile) pressed to 20 nm:
//! first one ridge carries the load — in plane strain a single cylindrical asperity gives
//! P ∝ δ up to a logarithmic term, so n_loc ≈ 1 — then further ridges come into contact and
//! n_loc rises. One power law does not describe the whole curve; the fit must say so.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughcontact"))
}

#[test]
fn window_local_exponent_and_piecewise_fit_of_a_rough_fe_curve() {
    let dir = tempfile::tempdir().unwrap();
    let st = dir.path().join("static");
    let o = bin()
        .args([
            "static",
            "--ridges",
            "1",
            "--grid",
            "30",
            "--delta-max",
            "2e-8",
            "--steps",
            "20",
            "--json",
            "-o",
            st.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fitdir = dir.path().join("fit");
    let o = bin()
        .args([
            "fit",
            st.join("force.csv").to_str().unwrap(),
            "--law",
            "piecewise",
            "--json",
            "-o",
            fitdir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();

    // The whole curve is not one law: a warning, and an automatic window shorter than the curve.
    let warnings = v["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w.as_str().unwrap().contains("not one power law")), "{warnings:?}");
    assert_eq!(v["window"]["whole_curve"], false);
    assert!(v["window"]["points"].as_u64().unwrap() >= 5);

    // n_loc at every loaded step; ≈ 1 while one ridge carries the load (2D line contact).
    let nloc = v["local_exponent"].as_array().unwrap();
    assert_eq!(nloc.len(), 20);
    let first = nloc[0]["n_loc"].as_f64().unwrap();
    assert!((first - 1.0).abs() < 0.05, "n_loc at the first step = {first}");
    let max = nloc.iter().map(|p| p["n_loc"].as_f64().unwrap()).fold(f64::MIN, f64::max);
    assert!(max > first + 0.3, "n_loc must rise when further ridges touch: max {max}");

    // Piecewise law: ≥ 2 continuous segments covering the curve, the first ≈ 1, a steeper one after.
    let segs = v["segments"].as_array().unwrap();
    assert!(segs.len() >= 2);
    let n0 = segs[0]["n"].as_f64().unwrap();
    let n_last = segs[segs.len() - 1]["n"].as_f64().unwrap();
    assert!((n0 - 1.0).abs() < 0.05 && n_last > n0 + 0.3, "segments n = {n0} .. {n_last}");
    for w in segs.windows(2) {
        assert_eq!(w[0]["delta_star"][1], w[1]["delta_star"][0], "segments meet at their breakpoint");
    }
    let svg = std::fs::read_to_string(fitdir.join("fit.svg")).unwrap();
    assert!(svg.contains("n_loc"), "the plot shows the local exponent");
}
