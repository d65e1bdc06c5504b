//! `compare` is strict about solvers that do not run (`--skip-missing` lists them instead),
//! records provenance, and re-solves a case against a stored baseline
//! (`--baseline PREVIOUS/compare.json --tolerance T [--force]`).

use std::path::Path;
use std::process::Command;

const CASE: &str = r#"[surface]
dimension = 2.4
roughness = 1.36e-11
grid = 8

[material]
kind = "elastic"
young = 200e9
poisson = 0.3

[static]
space = "2d"
steps = 6
delta_max = 1e-8

[static.mesh]
mesher = "builtin"
layers = 3
"#;

/// Run `compare` on `case` with `args`, output in `dir/out_name`; (success, JSON, stderr).
fn compare(
    dir: &Path,
    case: &str,
    out_name: &str,
    args: &[&str],
    env: &[(&str, &str)],
) -> (bool, serde_json::Value, String) {
    let p = dir.join(format!("{out_name}.toml"));
    std::fs::write(&p, case).unwrap();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_roughcontact"));
    cmd.arg("compare").arg(&p).args(args).arg("-o").arg(dir.join(out_name)).arg("--json");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let o = cmd.output().unwrap();
    let v = serde_json::from_slice(&o.stdout).unwrap_or(serde_json::Value::Null);
    (o.status.success(), v, String::from_utf8_lossy(&o.stderr).to_string())
}

#[test]
fn a_missing_solver_is_an_error_unless_skip_missing() {
    let dir = tempfile::tempdir().unwrap();
    // CalculiX cannot be found on this PATH (the built-in solver needs no program).
    let env = [("PATH", "/nonexistent")];
    let (ok, _, err) = compare(dir.path(), CASE, "strict", &["--solvers", "builtin,calculix"], &env);
    assert!(!ok);
    assert!(err.contains("calculix") && err.contains("not installed") && err.contains("--skip-missing"), "{err}");
    assert!(!dir.path().join("strict/compare.json").exists(), "nothing is written for a refused run");
    let (ok, v, err) = compare(dir.path(), CASE, "skip", &["--solvers", "builtin,calculix", "--skip-missing"], &env);
    assert!(ok, "{err}");
    assert_eq!(v["ran"], serde_json::json!(["builtin"]));
    assert_eq!(v["skipped"][0]["name"], "calculix");
    assert_eq!(v["skipped"][0]["why"], "not installed");
    // Provenance: apart from the numbers, in compare.json and provenance.json.
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("skip/provenance.json")).unwrap()).unwrap();
    assert_eq!(p, v["provenance"]);
    assert_eq!(p["roughcontact_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(p["case_hash"].as_str().unwrap().len(), 16);
    assert!(p["mesh_hashes"]["builtin"].is_string(), "{p}");
    assert!(p["date"].as_str().unwrap().ends_with('Z'));
}

#[test]
fn baseline_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let solvers = ["--solvers", "builtin"];
    let (ok, _, err) = compare(dir.path(), CASE, "base", &solvers, &[]);
    assert!(ok, "{err}");
    let base = dir.path().join("base/compare.json");
    let base = base.to_str().unwrap();

    // 1. The same case against its own baseline: the built-in solver is deterministic
    //    (measured difference 0), so a tolerance of 1e-12 passes.
    let (ok, v, err) =
        compare(dir.path(), CASE, "same", &["--solvers", "builtin", "--baseline", base, "--tolerance", "1e-12"], &[]);
    assert!(ok, "{err}");
    assert_eq!(v["regression"]["rows"][0]["status"], "ok");
    assert!(v["regression"]["rows"][0]["max_rel_diff"].as_f64().unwrap() <= 1e-12);
    assert_eq!(v["regression"]["changes"], serde_json::json!([]));

    // 2. E changed by 5 %: another case hash, refused without --force; with it, linear
    //    elasticity scales every force by 1.05, so each step differs by 5 % (> T = 1e-3) and
    //    the failure names the solver, the step and the difference, and the changed case.
    let stiffer = CASE.replace("young = 200e9", "young = 210e9");
    let args = ["--solvers", "builtin", "--baseline", base, "--tolerance", "1e-3"];
    let (ok, _, err) = compare(dir.path(), &stiffer, "stiffer", &args, &[]);
    assert!(!ok);
    assert!(err.contains("another case") && err.contains("--force"), "{err}");
    let forced = [&args[..], &["--force"]].concat();
    let (ok, v, err) = compare(dir.path(), &stiffer, "forced", &forced, &[]);
    assert!(!ok, "{v}");
    assert!(err.contains("builtin at step") && err.contains("relative difference"), "{err}");
    assert!(err.contains("case hash"), "{err}");
    let d = v["regression"]["rows"][0]["max_rel_diff"].as_f64().unwrap();
    assert!((d - 0.05).abs() < 1e-9, "E × 1.05 scales P by 1.05 (linear elasticity): {d}");

    // 3. A baseline from another case (another surface grid) is refused whatever T.
    let other = CASE.replace("grid = 8", "grid = 9");
    let (ok, _, err) =
        compare(dir.path(), &other, "other", &["--solvers", "builtin", "--baseline", base, "--tolerance", "1e3"], &[]);
    assert!(!ok);
    assert!(err.contains("another case"), "{err}");
}
