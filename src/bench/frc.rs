//! Work against error of the three FRC methods on one curve: n = 1.5372 (thesis Table 2.1,
//! D = 2.4), ζ = 0.05, F̂ = 0.16, Ω from 0.3 to 1.5, with two folds (Ω ≈ 0.9017, 0.9175) and
//! contact loss on the upper branch — the sample problem of `tests/frc_curves.rs`.
//!
//! Reference: shooting continuation at rtol = 1e-13. Error of a run: the largest of (a) the
//! amplitude error at up to 40 of its points (each against the reference orbit at the same Ω,
//! Newton-corrected from the point itself) and (b) the error of the fold frequencies (for the
//! sweep: of its jump frequencies; a missed fold counts as error 1).

use crate::bench::{time_it, BenchRow};
use crate::dynamics::frc::{frequency_response, shooting_at, Frc, FrcSettings, Method};
use crate::dynamics::hbm::HarmonicBalance;
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::dynamics::ode::Options;
use nalgebra::DVector;

/// The benchmark oscillator.
pub fn fold_case() -> Oscillator {
    Oscillator {
        exponent: 1.5372,
        damping_ratio: 0.05,
        excitation: Excitation::Force { amplitude: 0.16 },
        restoring: Restoring::Exact,
        omega: 1.0,
    }
}

fn reference_settings() -> FrcSettings {
    let mut s =
        FrcSettings { shooting: Options { rtol: 1e-13, atol: 1e-15, ..Options::default() }, ..Default::default() };
    s.continuation.tolerance = 1e-12;
    s
}

fn error_of(frc: &Frc, osc: &Oscillator, reference: &Frc, rs: &FrcSettings) -> f64 {
    let stride = (frc.points.len() / 40).max(1);
    let mut err: f64 = 0.0;
    for p in frc.points.iter().step_by(stride) {
        let guess = match frc.harmonics {
            Some(h) => HarmonicBalance::new(*osc, h)
                .map(|hb| hb.initial_state(&DVector::from_vec(p.unknowns.clone()), p.omega))
                .unwrap_or([0.0, 0.0]),
            None => [p.unknowns[0], p.unknowns[1]],
        };
        err = err.max(match shooting_at(osc, p.omega, &guess, rs) {
            Ok((orbit, _)) => (orbit.amplitude - p.amplitude).abs(),
            Err(_) => 1.0,
        });
    }
    let mut ref_folds: Vec<f64> = reference.folds.iter().map(|f| f.omega).collect();
    let mut folds: Vec<f64> = match frc.method {
        Method::Sweep => frc.jump_down.into_iter().chain(frc.jump_up).collect(),
        _ => frc.folds.iter().map(|f| f.omega).collect(),
    };
    ref_folds.sort_by(f64::total_cmp);
    folds.sort_by(f64::total_cmp);
    if folds.len() != ref_folds.len() {
        return 1.0;
    }
    folds.iter().zip(&ref_folds).fold(err, |e, (a, b)| e.max((a - b).abs()))
}

/// The rows: shooting continuation (rtol), harmonic balance (H), sweep (frequency count).
pub fn rows(quick: bool) -> Vec<BenchRow> {
    let osc = fold_case();
    let rs = reference_settings();
    let Ok(reference) = frequency_response(&osc, &rs) else { return vec![] };
    let case = "FRC n=1.5372 zeta=0.05 F=0.16 Omega 0.3..1.5 (vs shooting rtol 1e-13)";
    let mut runs: Vec<(String, FrcSettings)> = Vec::new();
    let rtols: &[f64] = if quick { &[1e-8] } else { &[1e-6, 1e-8, 1e-10] };
    for &rtol in rtols {
        let mut s =
            FrcSettings { shooting: Options { rtol, atol: rtol * 1e-2, ..Options::default() }, ..Default::default() };
        s.continuation.tolerance = (rtol * 10.0).min(1e-8);
        runs.push((format!("continuation rtol={rtol:e}"), s));
    }
    let hs: &[usize] = if quick { &[16] } else { &[8, 16, 32] };
    for &h in hs {
        runs.push((
            format!("hbm H={h}"),
            FrcSettings { method: Method::Hbm, harmonics: Some(h), ..Default::default() },
        ));
    }
    let counts: &[usize] = if quick { &[61] } else { &[61, 121, 241] };
    for &m in counts {
        let mut s = FrcSettings { method: Method::Sweep, sweep_points: m, ..Default::default() };
        s.sweep.tolerance = 1e-8;
        s.sweep.options = Options { rtol: 1e-9, atol: 1e-11, ..Options::default() };
        runs.push((format!("sweep points={m}"), s));
    }
    let reps = if quick { 1 } else { 3 };
    let mut rows = Vec::new();
    for (parameter, s) in runs {
        let (seconds, spread, out) = time_it(reps, || frequency_response(&osc, &s));
        let Ok(frc) = out else { continue };
        rows.push(BenchRow {
            case: case.into(),
            method: format!("{:?}", s.method).to_lowercase(),
            parameter,
            error: error_of(&frc, &osc, &reference, &rs),
            seconds,
            seconds_spread: spread,
            evaluations: None,
            peak_memory_bytes: None,
        });
    }
    rows
}
