//! `--from-fit` on `free`, `response` and `frc`: the exponent valid at the static operating
//! point of a fitted piecewise law (issue 9). Reference: an exact two-segment law
//! P* = k1 δ*^1.4 below δ*_b = 0.005, k2 δ*^3.2 above, continuous (k2 = k1 δ*_b^(1.4-3.2)),
//! fitted by `roughcontact fit --law piecewise`; u_max = (n+1)^(1/n) - 1 is docs/theory.md, the contact oscillator.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const K1: f64 = 2.0;
const N1: f64 = 1.4;
const N2: f64 = 3.2;
const BREAK: f64 = 0.005;

fn k2() -> f64 {
    K1 * BREAK.powf(N1 - N2)
}

fn exact(d: f64) -> f64 {
    if d <= BREAK {
        K1 * d.powf(N1)
    } else {
        k2() * d.powf(N2)
    }
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughcontact"))
}

fn run_json(args: &[&str]) -> Value {
    let out = bin().args(args).arg("--json").output().unwrap();
    assert!(out.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn run_err(args: &[&str]) -> String {
    let out = bin().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} should fail");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Write the two-segment curve (40 steps of 2.5e-4, breakpoint at step 20), fit it, return fit.json.
fn fitted(dir: &Path) -> PathBuf {
    let mut csv = String::from("delta_star,force_star\n");
    for i in 1..=40 {
        let d = 2.5e-4 * i as f64;
        csv += &format!("{d:e},{:e}\n", exact(d));
    }
    let curve = dir.join("curve.csv");
    std::fs::write(&curve, csv).unwrap();
    let out = dir.join("fit");
    let r = run_json(&["fit", "--law", "piecewise", curve.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r["segments"].as_array().unwrap().len(), 2);
    out.join("fit.json")
}

fn u_max(n: f64) -> f64 {
    (n + 1.0).powf(1.0 / n) - 1.0
}

#[test]
fn free_frc_response_take_the_segment_exponent() {
    let tmp = tempfile::tempdir().unwrap();
    let fit = fitted(tmp.path());
    let fit = fit.to_str().unwrap();
    // One point inside each segment.
    for (x, n, seg) in [("0.002", N1, 1), ("0.008", N2, 2)] {
        let o = tmp.path().join(format!("free{seg}"));
        let r =
            run_json(&["free", "--from-fit", fit, "--operating-point", x, "--points", "5", "-o", o.to_str().unwrap()]);
        let f = &r["from_fit"];
        assert!((f["n"].as_f64().unwrap() - n).abs() < 1e-6, "{f}");
        assert_eq!(f["segment"].as_u64().unwrap(), seg);
        assert_eq!(f["delta_star"].as_f64().unwrap(), x.parse::<f64>().unwrap());
        assert_eq!(f["file"].as_str().unwrap(), fit);
        assert!(f["note"].as_str().unwrap().contains(&format!("segment {seg} of 2")));
        assert!((r["exponent"].as_f64().unwrap() - n).abs() < 1e-6);
        assert!((r["u_max"].as_f64().unwrap() - u_max(n)).abs() < 1e-6, "u_max {} vs {}", r["u_max"], u_max(n));

        let o = tmp.path().join(format!("frc{seg}"));
        let r = run_json(&[
            "frc",
            "--from-fit",
            fit,
            "--operating-point",
            x,
            "--damping",
            "0.05",
            "--force",
            "0.01",
            "--omega-min",
            "0.8",
            "--omega-max",
            "1.2",
            "--method",
            "hbm",
            "-o",
            o.to_str().unwrap(),
        ]);
        assert!((r["from_fit"]["n"].as_f64().unwrap() - n).abs() < 1e-6);
        assert!((r["exponent"].as_f64().unwrap() - n).abs() < 1e-6);
        assert_eq!(r["from_fit"]["segment"].as_u64().unwrap(), seg);

        let o = tmp.path().join(format!("resp{seg}"));
        let r = run_json(&[
            "response",
            "--from-fit",
            fit,
            "--operating-point",
            x,
            "--damping",
            "0.05",
            "--force",
            "0.01",
            "--omega",
            "1",
            "--periods",
            "10",
            "--record-periods",
            "2",
            "-o",
            o.to_str().unwrap(),
        ]);
        assert!((r["from_fit"]["n"].as_f64().unwrap() - n).abs() < 1e-6);
        assert!((r["exponent"].as_f64().unwrap() - n).abs() < 1e-6);
    }
}

#[test]
fn default_point_is_the_window_middle_and_human_text_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let fit = fitted(tmp.path());
    let report: Value = serde_json::from_str(&std::fs::read_to_string(&fit).unwrap()).unwrap();
    let w = &report["window"]["delta_star"];
    let mid = (w[0].as_f64().unwrap() * w[1].as_f64().unwrap()).sqrt();
    let o = tmp.path().join("free");
    let r = run_json(&["free", "--from-fit", fit.to_str().unwrap(), "--points", "5", "-o", o.to_str().unwrap()]);
    assert!((r["from_fit"]["delta_star"].as_f64().unwrap() - mid).abs() < 1e-12 * mid);
    let out = bin()
        .args(["free", "--from-fit", fit.to_str().unwrap(), "--points", "5", "-o", o.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("geometric middle of the fit window"), "{text}");
    assert!(text.contains("from fit"), "{text}");
}

#[test]
fn dimensional_route_inverts_the_law() {
    let tmp = tempfile::tempdir().unwrap();
    let fit = fitted(tmp.path());
    let (area, e_star, length) = (1e-4, 1e9, 1e-6);
    // Target δ*_s in each segment; W = P*_s A0 E' with P*_s from the exact law, and the hand
    // inversion δ*_s = (P*_s / k_j)^(1/n_j) of that segment.
    for (target, k, n) in [(0.0015, K1, N1), (0.0092, k2(), N2)] {
        let p = exact(target);
        let load = p * area * e_star;
        let by_hand = (p / k).powf(1.0 / n);
        let o = tmp.path().join("free");
        let r = run_json(&[
            "free",
            "--from-fit",
            fit.to_str().unwrap(),
            "--static-load",
            &format!("{load:e}"),
            "--length",
            &format!("{length:e}"),
            "--area",
            &format!("{area:e}"),
            "--e-star",
            &format!("{e_star:e}"),
            "--points",
            "5",
            "-o",
            o.to_str().unwrap(),
        ]);
        let f = &r["from_fit"];
        let d = f["delta_star"].as_f64().unwrap();
        assert!((d - by_hand).abs() < 1e-9 * by_hand, "delta*_s {d} vs {by_hand}");
        assert!((f["z_s"].as_f64().unwrap() - d * length).abs() < 1e-12 * d * length);
        assert!((f["n"].as_f64().unwrap() - n).abs() < 1e-6);
    }
}

#[test]
fn bad_file_and_out_of_range_point_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let o = tmp.path().join("out");
    let o = o.to_str().unwrap();
    let missing = tmp.path().join("missing.json");
    let e = run_err(&["free", "--from-fit", missing.to_str().unwrap(), "-o", o]);
    assert!(e.contains("missing.json"), "{e}");
    let garbled = tmp.path().join("garbled.json");
    std::fs::write(&garbled, "{\"law\": 3").unwrap();
    let e = run_err(&[
        "response",
        "--from-fit",
        garbled.to_str().unwrap(),
        "--damping",
        "0.05",
        "--force",
        "0.01",
        "--omega",
        "1",
        "-o",
        o,
    ]);
    assert!(e.contains("garbled.json") && e.contains("not a fit report"), "{e}");

    let fit = fitted(tmp.path());
    let fit = fit.to_str().unwrap();
    // The curve spans δ* in [2.5e-4, 1e-2].
    let e = run_err(&["free", "--from-fit", fit, "--operating-point", "0.02", "-o", o]);
    assert!(e.contains("2.000000e-2") && e.contains("2.500000e-4") && e.contains("1.000000e-2"), "{e}");
    let e = run_err(&[
        "frc",
        "--from-fit",
        fit,
        "--operating-point",
        "1e-5",
        "--damping",
        "0.05",
        "--force",
        "0.01",
        "-o",
        o,
    ]);
    assert!(e.contains("outside the fitted curve"), "{e}");
    // --exponent and --from-fit exclude each other; one of them is required.
    let e = run_err(&["free", "--from-fit", fit, "--exponent", "2", "-o", o]);
    assert!(e.contains("cannot be used with"), "{e}");
    let e = run_err(&["free", "-o", o]);
    assert!(e.contains("--exponent"), "{e}");
}

#[test]
fn single_law_outside_its_window_is_used_with_a_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let fit = fitted(tmp.path());
    let curve = tmp.path().join("curve.csv");
    let single = tmp.path().join("single");
    // The automatic window of the single law lies in the upper segment (n = 3.2).
    let r = run_json(&["fit", "--law", "single", curve.to_str().unwrap(), "-o", single.to_str().unwrap()]);
    let n = r["n"].as_f64().unwrap();
    assert!((n - N2).abs() < 1e-6, "single-law n {n}");
    let single_fit = single.join("fit.json");
    assert!(fit.exists() && single_fit.exists());
    let o = tmp.path().join("free");
    let r = run_json(&[
        "free",
        "--from-fit",
        single_fit.to_str().unwrap(),
        "--operating-point",
        "0.002",
        "--points",
        "5",
        "-o",
        o.to_str().unwrap(),
    ]);
    let f = &r["from_fit"];
    assert!(f["segment"].is_null());
    assert!((f["n"].as_f64().unwrap() - n).abs() < 1e-12);
    assert!(f["note"].as_str().unwrap().contains("OUTSIDE the fit window"), "{f}");
}
