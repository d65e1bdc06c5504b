//! The built-in half-space BEM solver against Tamaas through `compare --solvers bem,tamaas` on
//! a 256 × 256 periodic grid (a 257-point height map whose last row and column are the period's
//! repeat): the same kernel ũ = 2 p̃/(E* |q|) on the same grid, so the forces at equal δ agree to
//! the solvers' tolerances. Needs a python3 that imports tamaas and the `bem` solver.

mod common;

use std::process::Command;

const CASE: &str = r#"[surface]
dimension = 2.4
roughness = 1.36e-11
ridges = 10
grid = 257

[material]
kind = "elastic"
young = 200e9
poisson = 0.3

[static]
space = "3d"
steps = 4
delta_max = 2e-9
"#;

#[test]
fn bem_and_tamaas_agree_on_a_periodic_256_grid() {
    if !roughcontact::solvers::names().contains(&"bem") {
        eprintln!("skipped: the bem solver is not registered in this build");
        return;
    }
    let Some(python) = common::tamaas_python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.toml");
    std::fs::write(&p, CASE).unwrap();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_roughcontact"));
    cmd.arg("compare").arg(&p).args(["--solvers", "bem,tamaas", "--tolerance", "1e-6", "--json", "-o"]);
    cmd.arg(dir.path().join("out"));
    cmd.env("TAMAAS_PYTHON", python);
    let o = cmd.output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or(serde_json::Value::Null);
    assert!(o.status.success(), "{}\n{v}", String::from_utf8_lossy(&o.stderr));
    let rows = v["solvers"].as_array().unwrap();
    for r in rows {
        eprintln!("{}: {} s, max rel diff {}", r["name"], r["seconds"], r["max_rel_diff"]);
        assert!(r["seconds"].as_f64().is_some_and(|s| s > 0.0), "{r}");
    }
    // Same kernel, same grid: forces at equal approach within 1e-6 relative (the issue's bound).
    assert!(rows[1]["max_rel_diff"].as_f64().unwrap() < 1e-6, "{v}");
}
