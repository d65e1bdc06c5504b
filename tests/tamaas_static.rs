//! `static --solver tamaas` on the issue-25 case, a 128 × 128 spectral surface (H = 0.7,
//! seed 5, Rq = 1 nm on L = 1 µm): below full contact it runs to δ_max and agrees with the
//! built-in periodic BEM at every step; at or beyond full contact (δ ≥ z_max - z_mean, where
//! the mean gap Tamaas would be given is negative and Tamaas answered with a NaN) it is refused
//! before anything runs, with the bound the BEM states; `--load` alone gives the δ the BEM gives
//! at the same loads. Needs a Python with Tamaas except for the refusal.

mod common;

use std::path::Path;
use std::process::{Command, Output};

const SURFACE: [&str; 8] = ["--kind", "spectral", "--hurst", "0.7", "--seed", "5", "--grid", "128"];

fn run(args: &[&str], out: &Path, python: Option<&Path>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_roughcontact"));
    cmd.arg("static").args(SURFACE).args(args).arg("-o").arg(out);
    if let Some(p) = python {
        cmd.arg("--python").arg(p);
    }
    cmd.output().unwrap()
}

fn json(args: &[&str], out: &Path, python: Option<&Path>) -> serde_json::Value {
    let mut a = args.to_vec();
    a.push("--json");
    let o = run(&a, out, python);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn column(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v["curve"].as_array().unwrap().iter().map(|p| p[key].as_f64().unwrap()).collect()
}

/// The full-contact approach a refusal names (the number after `z_max - z_mean = `).
fn bound(err: &str) -> f64 {
    let tail = err.split("z_max - z_mean = ").nth(1).unwrap_or_else(|| panic!("{err}"));
    tail.trim_end().trim_end_matches(" m").parse().unwrap_or_else(|_| panic!("{err}"))
}

#[test]
fn beyond_full_contact_is_refused_with_the_bems_bound_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    // No --python: the bound is checked before an interpreter is looked for.
    let o = run(&["--solver", "tamaas", "--delta-max", "1e-8", "--steps", "10"], &out, None);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!o.status.success() && err.lines().count() == 1 && err.starts_with("error: "), "{err}");
    assert!(err.contains("invalid parameter --delta-max = 1e-8: needs more than full contact"), "{err}");
    assert!(!out.exists(), "{} written", out.display());
    let b = run(&["--solver", "bem", "--delta-max", "1e-8", "--steps", "10"], &dir.path().join("b"), None);
    let bem_err = String::from_utf8_lossy(&b.stderr).to_string();
    assert!(!b.status.success(), "{bem_err}");
    // The same period, the same bound (2.23e-9 m: the 10 nm of the issue is 4.5 times it).
    let (t, m) = (bound(&err), bound(&bem_err));
    assert!((t - m).abs() <= 1e-12 * m && t > 2e-9 && t < 2.5e-9, "tamaas {t:e}, bem {m:e}");
}

#[test]
fn tamaas_runs_the_128_spectral_case_to_delta_max_and_agrees_with_the_bem() {
    let Some(python) = common::tamaas_python() else { return };
    let dir = tempfile::tempdir().unwrap();
    // δ_max = 2.2 nm: 99 % of full contact (2.2285 nm), 13233 of 16129 points in contact.
    let args = ["--delta-max", "2.2e-9", "--steps", "10"];
    let t = json(&[&["--solver", "tamaas"][..], &args].concat(), &dir.path().join("t"), Some(&python));
    let b = json(&[&["--solver", "bem"][..], &args].concat(), &dir.path().join("b"), None);
    let (td, tf, bf) = (column(&t, "delta"), column(&t, "force"), column(&b, "force"));
    assert_eq!(td.len(), 10);
    assert!((td[9] - 2.2e-9).abs() <= 1e-18, "{td:?}");
    for (i, (x, y)) in tf.iter().zip(&bf).enumerate() {
        // Same kernel on the same grid: measured within 4e-7 relative at every step.
        assert!((x - y).abs() <= 1e-5 * y, "step {}: tamaas {x:e} N, bem {y:e} N", i + 1);
    }
    assert!(column(&t, "contact_nodes")[9] > 10000.0, "{t}");
}

#[test]
fn tamaas_load_alone_agrees_with_the_bem_at_the_loads() {
    let Some(python) = common::tamaas_python() else { return };
    let dir = tempfile::tempdir().unwrap();
    // From sparse contact (about 100 points) to about half the grid.
    let args = ["--load", "3e-6,5e-5,6e-4"];
    let t = json(&[&["--solver", "tamaas"][..], &args].concat(), &dir.path().join("t"), Some(&python));
    let b = json(&[&["--solver", "bem"][..], &args].concat(), &dir.path().join("b"), None);
    let (td, bd) = (column(&t, "delta"), column(&b, "delta"));
    for (f, w) in column(&t, "force").iter().zip([3e-6, 5e-5, 6e-4]) {
        assert!((f - w).abs() <= 1e-12 * w, "force {f:e} N at the load {w:e} N");
    }
    for (x, y) in td.iter().zip(&bd) {
        assert!((x - y).abs() <= 1e-5 * y, "δ: tamaas {x:e} m, bem {y:e} m");
    }
    assert!(bd.windows(2).all(|w| w[1] > w[0]), "{bd:?}");
}
