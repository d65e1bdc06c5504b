//! `--restoring auto`: the Taylor answer where the Taylor model's amplitude is within the
//! tolerance of the exact law's (the map's Taylor-boundary criterion), the exact answer
//! elsewhere, and the output says which.

use roughcontact::dynamics::frc::{frequency_response, FrcSettings};
use roughcontact::dynamics::map::auto::{auto_frc, auto_response};
use roughcontact::dynamics::map::taylor::{relative_difference, taylor_adequate};
use roughcontact::dynamics::map::{compute_auto_map, MapSettings};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::dynamics::response::{time_history, ResponseOptions};
use std::process::Command;

const N: f64 = 1.5372; // thesis Table 2.1, D = 2.4
const TOL: f64 = 0.01;

fn osc(force: f64, omega: f64, restoring: Restoring) -> Oscillator {
    Oscillator {
        exponent: N,
        damping_ratio: 0.05,
        excitation: Excitation::Force { amplitude: force },
        restoring,
        omega,
    }
}

fn opts() -> ResponseOptions {
    ResponseOptions { periods: 60, record_periods: 2, ..Default::default() }
}

#[test]
fn response_auto_is_taylor_at_small_forcing_and_exact_at_large() {
    // Small F̂: the Taylor history itself, within TOL of the exact amplitude (its criterion).
    let (th, c) = auto_response(&osc(0.01, 1.0, Restoring::Exact), 0.0, 0.0, &opts(), TOL).unwrap();
    let exact = time_history(&osc(0.01, 1.0, Restoring::Exact), 0.0, 0.0, &opts()).unwrap();
    let taylor = time_history(&osc(0.01, 1.0, Restoring::Taylor), 0.0, 0.0, &opts()).unwrap();
    assert_eq!(c.restoring, "taylor");
    assert_eq!(th.amplitude, taylor.amplitude); // the same computation
    assert!(((th.amplitude - exact.amplitude) / exact.amplitude).abs() <= TOL);
    assert_eq!(c.taylor_error, Some(relative_difference(exact.amplitude, taylor.amplitude)));
    // Large F̂ at resonance: contact loss, the Taylor model is off by more than TOL.
    let (th, c) = auto_response(&osc(0.3, 1.0, Restoring::Exact), 0.0, 0.0, &opts(), TOL).unwrap();
    let exact = time_history(&osc(0.3, 1.0, Restoring::Exact), 0.0, 0.0, &opts()).unwrap();
    assert_eq!(c.restoring, "exact");
    assert!(c.taylor_error.unwrap().abs() > TOL, "{c:?}");
    assert_eq!(th.amplitude, exact.amplitude);
    assert!(th.contact_loss);
}

#[test]
fn frc_auto_switches_per_point() {
    let s = FrcSettings { omega_min: 0.6, omega_max: 1.4, ..Default::default() };
    // F̂ = 0.01: Taylor at every point, each within TOL of the exact curve at the same Ω.
    let auto = auto_frc(&osc(0.01, 0.6, Restoring::Exact), &s, TOL).unwrap();
    let exact = frequency_response(&osc(0.01, 0.6, Restoring::Exact), &s).unwrap();
    assert_eq!(auto.frc.points.len(), exact.points.len());
    assert!(auto.choices.iter().all(|c| c.taylor()), "{:?}", auto.choices);
    for (a, e) in auto.frc.points.iter().zip(&exact.points) {
        assert_eq!(a.omega, e.omega);
        assert!(((a.amplitude - e.amplitude) / e.amplitude).abs() <= TOL, "Ω = {}", a.omega);
    }
    assert_eq!(auto.taylor_ranges(), vec![(exact.points[0].omega, exact.points.last().unwrap().omega)]);
    // F̂ = 0.3: exact (with contact loss) near resonance, Taylor far from it.
    let auto = auto_frc(&osc(0.3, 0.6, Restoring::Exact), &s, TOL).unwrap();
    let exact = frequency_response(&osc(0.3, 0.6, Restoring::Exact), &s).unwrap();
    let mut n_exact = 0;
    for ((a, e), c) in auto.frc.points.iter().zip(&exact.points).zip(&auto.choices) {
        if c.taylor() {
            assert!(taylor_adequate(c.taylor_error.unwrap(), TOL));
            assert!(((a.amplitude - e.amplitude) / e.amplitude).abs() <= TOL);
        } else {
            n_exact += 1;
            assert!(c.taylor_error.is_none_or(|d| d.abs() > TOL), "{c:?}");
            assert_eq!(a.amplitude, e.amplitude);
        }
    }
    let loss = exact.points.iter().zip(&auto.choices).filter(|(p, _)| p.contact_loss);
    assert!(loss.clone().count() > 0);
    assert!(loss.into_iter().all(|(_, c)| !c.taylor()), "contact loss must be exact");
    assert!(n_exact > 0 && n_exact < exact.points.len(), "{n_exact}");
    assert!(!auto.taylor_ranges().is_empty());
}

#[test]
fn map_auto_labels_every_fold_piece_by_the_criterion() {
    let s = MapSettings {
        omega_min: 0.7,
        omega_max: 1.3,
        force_min: 0.05,
        force_max: 0.3,
        taylor_lines: 0,
        ..Default::default()
    };
    let map = compute_auto_map(&osc(0.3, 1.0, Restoring::Exact), &s).unwrap();
    assert!(!map.fold_curves.is_empty());
    for c in &map.fold_curves {
        let law = c.restoring.as_deref().unwrap();
        assert_eq!(c.taylor_error.len(), c.points.len());
        for &d in &c.taylor_error {
            assert_eq!(taylor_adequate(d, TOL), law == "taylor", "{law} piece with d = {d}");
        }
    }
    // At F̂_max = 0.3 the folds lose contact: the exact law's piece reaches the top.
    assert!(map.fold_curves.iter().any(|c| c.restoring.as_deref() == Some("exact")));
}

#[test]
fn response_cli_says_which_law() {
    for (force, law) in [("0.01", "taylor"), ("0.3", "exact")] {
        let dir = tempfile::tempdir().unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .args(["response", "--exponent", "1.5372", "--damping", "0.05", "--omega", "1", "--force", force])
            .args(["--restoring", "auto", "--periods", "60", "--json", "-o", dir.path().to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["restoring"], law);
        assert_eq!(v["restoring_requested"], "auto");
        let d = v["taylor_error"].as_f64().unwrap();
        assert_eq!(d.abs() <= TOL, law == "taylor", "{d}");
    }
}
