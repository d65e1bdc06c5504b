//! Forced time histories (docs/theory.md, the contact oscillator): closed forms for n = 1, hard cases, and the CLI
//! commands `free` and `response` (flags and JSON keys of issue 3).

use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::dynamics::response::{time_history, ResponseOptions};
use roughcontact::dynamics::samples::linear_forced;
use roughcontact::reference::oscillator::LinearOscillator;
use std::process::Command;

fn linear(excitation: Excitation) -> Oscillator {
    Oscillator { excitation, ..linear_forced().model() }
}

#[test]
fn linear_steady_state_amplitude_matches_closed_form() {
    // n = 1, ζ = 0.05, Ω = 0.9: X = P/√((1-Ω²)² + (2ζΩ)²) (reference::oscillator). From rest,
    // 150 periods: the transient has decayed by e^(-ζ·150·2π/Ω) ≈ 1e-23.
    let s = linear_forced();
    let l = s.oscillator;
    let opts = ResponseOptions {
        periods: 150,
        ode: roughcontact::dynamics::ode::Options { rtol: 1e-11, atol: 1e-13, ..ResponseOptions::default().ode },
        ..Default::default()
    };
    let th = time_history(&linear(Excitation::Force { amplitude: l.forcing_amplitude }), 0.0, 0.0, &opts).unwrap();
    assert!((th.amplitude - l.steady_amplitude()).abs() < 1e-8, "{} vs {}", th.amplitude, l.steady_amplitude());
    assert!((th.max - l.steady_amplitude()).abs() < 1e-8 && (th.min + l.steady_amplitude()).abs() < 1e-8);
    assert!(th.periodic && !th.contact_loss);
    // Base excitation, n = 1. Consistent form: forcing Z Ω² cos, relative amplitude Z Ω² / D.
    // Thesis form: forcing Z cos + 2ζZΩ sin, amplitude Z √(1 + (2ζΩ)²)/D (transmissibility).
    let z = 0.1;
    let d = ((1.0 - l.omega.powi(2)).powi(2) + (2.0 * l.damping_ratio * l.omega).powi(2)).sqrt();
    let th = time_history(&linear(Excitation::Base { amplitude: z }), 0.0, 0.0, &opts).unwrap();
    assert!((th.amplitude - z * l.omega.powi(2) / d).abs() < 1e-8);
    let th = time_history(&linear(Excitation::BaseThesis { amplitude: z }), 0.0, 0.0, &opts).unwrap();
    let expected = z * (1.0 + (2.0 * l.damping_ratio * l.omega).powi(2)).sqrt() / d;
    assert!((th.amplitude - expected).abs() < 1e-8, "{} vs {expected}", th.amplitude);
}

#[test]
fn samples_follow_the_complete_linear_solution() {
    let s = linear_forced();
    let l: LinearOscillator = s.oscillator;
    let opts = ResponseOptions {
        periods: 10,
        record_periods: 10,
        samples_per_period: 50,
        ode: roughcontact::dynamics::ode::Options { rtol: 1e-11, atol: 1e-13, ..Default::default() },
        ..Default::default()
    };
    let th = time_history(&linear(Excitation::Force { amplitude: l.forcing_amplitude }), s.u0, s.v0, &opts).unwrap();
    assert_eq!(th.tau.len(), 501);
    assert_eq!(th.poincare.len(), 11);
    for i in 0..th.tau.len() {
        let (u, v) = l.solution(s.u0, s.v0, th.tau[i]);
        assert!((th.u[i] - u).abs() < 1e-8 && (th.v[i] - v).abs() < 1e-8, "τ = {}", th.tau[i]);
    }
}

#[test]
fn hard_cases_error_or_answer() {
    let base = Oscillator {
        exponent: 1.5372,
        damping_ratio: 0.05,
        excitation: Excitation::Force { amplitude: 0.1 },
        restoring: Restoring::Exact,
        omega: 0.9,
    };
    let opts = ResponseOptions { periods: 40, ..Default::default() };
    for (osc, field) in [
        (Oscillator { exponent: 0.0, ..base }, "exponent"),
        (Oscillator { exponent: -2.0, ..base }, "exponent"),
        (Oscillator { damping_ratio: -0.1, ..base }, "damping_ratio"),
        (Oscillator { omega: 0.0, ..base }, "omega"),
    ] {
        let e = time_history(&osc, 0.0, 0.0, &opts).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
    // n → 1: the response is continuous in n.
    let a1 = time_history(&Oscillator { exponent: 1.0, ..base }, 0.0, 0.0, &opts).unwrap().amplitude;
    let a2 = time_history(&Oscillator { exponent: 1.0 + 1e-9, ..base }, 0.0, 0.0, &opts).unwrap().amplitude;
    assert!((a1 - a2).abs() < 1e-7);
    // n < 1 with contact loss every period (g' singular at u = -1): finite, located, and
    // converged (two tolerances agree).
    let hard = Oscillator { exponent: 0.6, excitation: Excitation::Force { amplitude: 1.5 }, ..base };
    let coarse = time_history(&hard, 0.0, 0.0, &opts).unwrap();
    let fine = time_history(
        &hard,
        0.0,
        0.0,
        &ResponseOptions { ode: roughcontact::dynamics::ode::Options { rtol: 1e-11, atol: 1e-13, ..opts.ode }, ..opts },
    )
    .unwrap();
    assert!(coarse.contact_loss && coarse.contact_losses > 10 && coarse.min < -1.0);
    assert!(coarse.max.is_finite() && (coarse.max - fine.max).abs() < 1e-5, "{} vs {}", coarse.max, fine.max);
    // 10^6 forcing periods: more steps than the default max_steps, a clear error (no hang).
    let e = time_history(&base, 0.0, 0.0, &ResponseOptions { periods: 1_000_000, ..Default::default() })
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_steps"), "{e}");
}

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_roughcontact")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn cli_free_writes_curve_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let (ok, stdout, stderr) = run(&["free", "--exponent", "1.5372", "--u0", "0.5,1.0", "-o", d, "--json"]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    // Thesis Table 3.1: u_max = 0.8325 for n = 1.5372.
    assert!((v["u_max"].as_f64().unwrap() - 0.8325).abs() < 1e-4);
    let p = v["points"].as_array().unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p[0]["contact_loss"], false);
    assert_eq!(p[1]["contact_loss"], true);
    let w = roughcontact::dynamics::free::natural_frequency(1.5372, 0.5).unwrap();
    assert_eq!(p[0]["u0"].as_f64().unwrap(), 0.5);
    assert!((p[0]["omega0"].as_f64().unwrap() - w).abs() < 1e-15);
    assert!(dir.path().join("free.csv").exists() && dir.path().join("free.svg").exists());
    // A list of exponents: one curve each over the admissible range.
    let (ok, stdout, _) = run(&["free", "--exponent", "0.6914,1,2.1092", "--points", "11", "-o", d, "--json"]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["u_max"].as_array().unwrap().len(), 3);
    assert_eq!(v["points"].as_array().unwrap().len(), 33);
    // Bad exponent: a one-line error naming it.
    let (ok, _, stderr) = run(&["free", "--exponent", "-1", "-o", d]);
    assert!(!ok && stderr.contains("exponent"), "{stderr}");
}

#[test]
fn cli_response_writes_history_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let s = linear_forced();
    let l = s.oscillator;
    let (ok, stdout, stderr) = run(&[
        "response",
        "--model",
        "force",
        "--exponent",
        "1",
        "--damping",
        "0.05",
        "--force",
        "0.1",
        "--omega",
        "0.9",
        "--periods",
        "150",
        "--rtol",
        "1e-11",
        "-o",
        d,
        "--json",
    ]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in ["max", "min", "amplitude", "contact_loss", "periodic"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!((v["amplitude"].as_f64().unwrap() - l.steady_amplitude()).abs() < 1e-8);
    assert_eq!(v["periodic"], true);
    assert_eq!(v["contact_loss"], false);
    for f in ["response.csv", "poincare.csv", "response.svg", "phase.svg"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    // Contact loss for n < 1 with the thesis's base form and the Taylor law both run.
    let (ok, stdout, stderr) = run(&[
        "response",
        "--model",
        "base-thesis",
        "--exponent",
        "0.6",
        "--damping",
        "0.05",
        "--base",
        "0.5",
        "--omega",
        "0.5",
        "--periods",
        "20",
        "-o",
        d,
        "--json",
    ]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["contact_loss"], true);
    let (ok, _, stderr) = run(&[
        "response",
        "--model",
        "base",
        "--exponent",
        "1.5",
        "--damping",
        "0.05",
        "--base",
        "0.02",
        "--omega",
        "0.5",
        "--restoring",
        "taylor",
        "--periods",
        "20",
        "-o",
        d,
    ]);
    assert!(ok, "{stderr}");
    // Mismatched excitation flag and a negative damping: clear errors.
    let (ok, _, stderr) = run(&[
        "response",
        "--model",
        "base",
        "--exponent",
        "1.5",
        "--damping",
        "0.05",
        "--force",
        "0.1",
        "--omega",
        "1",
        "-o",
        d,
    ]);
    assert!(!ok && stderr.contains("--base"), "{stderr}");
    let (ok, _, stderr) =
        run(&["response", "--exponent", "1.5", "--damping", "-0.05", "--force", "0.1", "--omega", "1", "-o", d]);
    assert!(!ok && stderr.contains("damping"), "{stderr}");
}
