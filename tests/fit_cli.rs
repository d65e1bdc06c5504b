//! `roughcontact fit` end to end: the JSON contract, the files written, `read_fit` and errors.

use roughcontact::fit::read_fit;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughcontact"))
}

/// A force.csv in the layout `roughcontact static` writes, following a two-segment law
/// (n = 1.4 below δ*_b = 4.6e-3, n = 3.5 above; issue 9's measured exponents), L = 1 µm,
/// E' = 200 GPa / (1 - 0.3²).
fn write_force_csv(dir: &std::path::Path) -> std::path::PathBuf {
    let e_star = 200e9 / (1.0 - 0.09);
    let mut s = String::from("delta,force,delta_star,force_star,contact_nodes,contact_area\n");
    for i in 1..=20 {
        let x = 5e-4 * i as f64;
        let y = if x <= 4.6e-3 { 0.8 * x.powf(1.4) } else { 0.8 * 4.6e-3f64.powf(1.4) * (x / 4.6e-3).powf(3.5) };
        s.push_str(&format!(
            "{:e},{:e},{:e},{:e},{},{:e}\n",
            x * 1e-6,
            y * 1e-12 * e_star,
            x,
            y,
            3 * i,
            i as f64 * 1e-15
        ));
    }
    let p = dir.join("force.csv");
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn fit_json_has_the_contract_keys_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write_force_csv(dir.path());
    let out = dir.path().join("out");
    let o = bin()
        .args(["fit", csv.to_str().unwrap(), "--law", "piecewise", "-o", out.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["k", "n", "k_ci", "n_ci", "r2", "window", "local_exponent", "segments", "warnings"] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    // The automatic window is the upper, longer branch (steps 11-20, δ* ≥ 5.5e-3 > δ*_b = 4.6e-3,
    // where n_loc = 3.5 exactly; nearer the break the n_loc stencil straddles it).
    assert!((v["n"].as_f64().unwrap() - 3.5).abs() < 1e-9, "n = {}", v["n"]);
    assert_eq!(v["segments"].as_array().unwrap().len(), 2);
    assert!((v["segments"][0]["n"].as_f64().unwrap() - 1.4).abs() < 1e-6);
    assert!(!v["warnings"].as_array().unwrap().is_empty());
    for f in ["fit.json", "fit_points.csv", "fit.svg"] {
        assert!(out.join(f).is_file(), "{f} not written");
    }
    let r = read_fit(out.join("fit.json")).unwrap();
    assert!((r.exponent_at(2e-3) - 1.4).abs() < 1e-6 && (r.exponent_at(8e-3) - 3.5).abs() < 1e-6);
    let svg = std::fs::read_to_string(out.join("fit.svg")).unwrap();
    assert!(svg.contains("local exponent") && svg.contains("piecewise"));
}

#[test]
fn malformed_csv_is_an_error_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.csv");
    std::fs::write(&p, "delta_star,force_star\n1e-3,2e-5\n2e-3,4e-5\n3e-3,oops\n").unwrap();
    let o = bin().args(["fit", p.to_str().unwrap(), "-o", dir.path().join("o").to_str().unwrap()]).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.csv:4") && err.contains("oops"), "{err}");

    std::fs::write(&p, "delta,force\n1,2\n").unwrap();
    let o = bin().args(["fit", p.to_str().unwrap(), "-o", dir.path().join("o").to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("delta_star"), "{err}");

    std::fs::write(&p, "delta_star,force_star\n1e-3,2e-5\n2e-3\n").unwrap();
    let o = bin().args(["fit", p.to_str().unwrap(), "-o", dir.path().join("o").to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("bad.csv:3"), "{err}");
}
