//! Frequency-response curves: closed forms, cross-checks between the three methods, folds,
//! jumps, stability and hard cases (issue 4, "What it must show").

use nalgebra::DVector;
use roughcontact::dynamics::continuation::Problem;
use roughcontact::dynamics::frc::{frequency_response, shooting_at, Frc, FrcPoint, FrcSettings, Method};
use roughcontact::dynamics::hbm::HarmonicBalance;
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::dynamics::ode::{Dopri5, Options};
use roughcontact::dynamics::shooting::Shooting;
use std::f64::consts::PI;

fn force(n: f64, zeta: f64, f: f64) -> Oscillator {
    Oscillator {
        exponent: n,
        damping_ratio: zeta,
        excitation: Excitation::Force { amplitude: f },
        restoring: Restoring::Exact,
        omega: 1.0,
    }
}

fn settings(method: Method, a: f64, b: f64) -> FrcSettings {
    FrcSettings { method, omega_min: a, omega_max: b, ..Default::default() }
}

/// The benchmark's sample problem: n = 1.5372 (thesis Table 2.1, D = 2.4), ζ = 0.05,
/// F̂ = 0.16: folds at Ω ≈ 0.9175 and 0.9017, contact lost on the upper branch.
fn fold_case() -> Oscillator {
    force(1.5372, 0.05, 0.16)
}

/// Linear steady state of u'' + 2ζu' + u = q cos Ωτ: amplitude q/√((1−Ω²)² + (2ζΩ)²)
/// (e.g. Thomson & Dahleh, Theory of Vibration, eq. 3.1-5).
fn linear_amplitude(q: f64, zeta: f64, w: f64) -> f64 {
    q / ((1.0 - w * w).powi(2) + (2.0 * zeta * w).powi(2)).sqrt()
}

fn assert_finite(frc: &Frc) {
    for p in &frc.points {
        for v in [p.omega, p.amplitude, p.max, p.min, p.first_harmonic] {
            assert!(v.is_finite(), "non-finite value in {p:?}");
        }
    }
}

/// n = 1 without contact loss (F̂ = 0.05: peak amplitude 0.5 < 1) is the linear oscillator:
/// shooting-continuation and harmonic balance give the closed form to 1e-8 over 0.3..1.5.
#[test]
fn linear_closed_form() {
    let osc = force(1.0, 0.05, 0.05);
    for method in [Method::Continuation, Method::Hbm] {
        let frc = frequency_response(&osc, &settings(method, 0.3, 1.5)).unwrap();
        assert!(frc.points.len() > 50);
        assert!(frc.folds.is_empty() && frc.jump_up.is_none() && frc.jump_down.is_none());
        assert!((frc.points[0].omega - 0.3).abs() < 1e-14 && (frc.points.last().unwrap().omega - 1.5).abs() < 1e-14);
        for p in &frc.points {
            let a = linear_amplitude(0.05, 0.05, p.omega);
            assert!((p.amplitude - a).abs() < 1e-8, "{method:?} Ω = {}: {} vs {a}", p.omega, p.amplitude);
            assert!((p.first_harmonic - a).abs() < 1e-8, "{method:?} first harmonic at Ω = {}", p.omega);
            assert!((p.max - a).abs() < 1e-8 && (p.min + a).abs() < 1e-8);
            assert!(p.stable && !p.contact_loss);
        }
    }
}

/// Interpolated amplitude of the stable continuation stretches at Ω, nearest to `a`, and the
/// unknowns of the curve point nearest to it (a Newton guess).
fn nearest_stable(points: &[FrcPoint], w: f64, a: f64) -> Option<&FrcPoint> {
    points
        .windows(2)
        .filter(|q| q[0].stable && q[1].stable && (q[0].omega - w) * (q[1].omega - w) <= 0.0)
        .map(|q| if (q[0].omega - w).abs() < (q[1].omega - w).abs() { &q[0] } else { &q[1] })
        .min_by(|p, q| (p.amplitude - a).abs().total_cmp(&(q.amplitude - a).abs()))
}

/// Sweep up and down lie on the stable branches of the continuation to 1e-6 (the continuation
/// orbit Newton-corrected at the sweep's Ω from the nearest stable curve point), and the jumps
/// are at the folds to within the sweep's frequency step.
#[test]
fn sweep_matches_continuation_and_jumps_at_folds() {
    let osc = fold_case();
    let cont = frequency_response(&osc, &settings(Method::Continuation, 0.85, 0.97)).unwrap();
    assert_eq!(cont.folds.len(), 2, "{:?}", cont.folds);
    let mut s = settings(Method::Sweep, 0.85, 0.97);
    s.sweep_points = 25;
    let step = 0.12 / 24.0;
    let sw = frequency_response(&osc, &s).unwrap();
    for p in &sw.points {
        let c = nearest_stable(&cont.points, p.omega, p.amplitude).expect("a stable branch at the sweep's Ω");
        let (orbit, stable) = shooting_at(&osc, p.omega, &c.unknowns, &s).unwrap();
        assert!(stable, "Ω = {}", p.omega);
        assert!(
            (orbit.amplitude - p.amplitude).abs() < 1e-6,
            "Ω = {}: continuation {} vs sweep {}",
            p.omega,
            orbit.amplitude,
            p.amplitude
        );
    }
    // Softening: the jump up (sweeping up) at the fold of the lower branch (larger Ω),
    // the jump down (sweeping down) at the fold of the upper branch.
    let (fu, fd) = (cont.folds[0].omega.max(cont.folds[1].omega), cont.folds[0].omega.min(cont.folds[1].omega));
    assert!((cont.jump_up.unwrap() - fu).abs() < 1e-12 && (cont.jump_down.unwrap() - fd).abs() < 1e-12);
    let (ju, jd) = (sw.jump_up.expect("sweep jump up"), sw.jump_down.expect("sweep jump down"));
    assert!((ju - fu).abs() <= step, "jump up {ju} vs fold {fu}");
    assert!((jd - fd).abs() <= step, "jump down {jd} vs fold {fd}");
}

/// Floquet: the branch between the folds has a multiplier outside the unit circle, the others
/// none; det Φ = e^{−2ζT} (Liouville) at every point; integrating from the unstable orbit the
/// Poincaré iterates leave it at the rate of the largest multiplier and settle on a stable orbit.
#[test]
fn floquet_unstable_branch_leaves() {
    let osc = fold_case();
    let s = settings(Method::Continuation, 0.85, 0.97);
    let sh = Shooting::new(osc).unwrap();
    let frc = frequency_response(&osc, &s).unwrap();
    let unstable: Vec<&FrcPoint> = frc.points.iter().filter(|p| !p.stable).collect();
    assert!(unstable.len() >= 3, "the unstable branch is traced");
    let (fd, fu) = (frc.folds[1].omega, frc.folds[0].omega);
    for p in &frc.points {
        let x = DVector::from_vec(p.unknowns.clone());
        let lin = sh.evaluate(&x, p.omega).unwrap();
        let mu = sh.multipliers(&x, p.omega, &lin).unwrap();
        let det = (mu[0] * mu[1]).re;
        assert!((det - (-2.0 * 0.05 * 2.0 * PI / p.omega).exp()).abs() < 1e-8, "Liouville at Ω = {}", p.omega);
        assert_eq!(p.stable, mu.iter().all(|m| m.norm() < 1.0));
        if !p.stable {
            assert!(p.omega > fd - 1e-9 && p.omega < fu + 1e-9, "unstable only between the folds");
        }
    }
    // The middle of the unstable branch.
    let p = unstable[unstable.len() / 2];
    let x = DVector::from_vec(p.unknowns.clone());
    let lin = sh.evaluate(&x, p.omega).unwrap();
    let mu_max = sh.multipliers(&x, p.omega, &lin).unwrap().iter().map(|m| m.norm()).fold(0.0, f64::max);
    assert!(mu_max > 1.0);
    let o = Oscillator { omega: p.omega, ..osc };
    let period = o.forcing_period();
    let stops: Vec<f64> = (1..=200).map(|k| k as f64 * period).collect();
    let start = [p.unknowns[0] + 1e-9, p.unknowns[1]];
    let sol = Dopri5::new(Options { rtol: 1e-12, atol: 1e-14, h_max: period / 16.0, ..Options::default() })
        .with_stop_times(stops)
        .with_event(
            roughcontact::dynamics::ode::Event::new(
                |_, y: &[f64]| y[0] + 1.0,
                roughcontact::dynamics::ode::Direction::Both,
            )
            .switching(),
        )
        .solve(&o, 0.0, &start, 200.0 * period)
        .unwrap();
    let dist: Vec<f64> = sol.stops.iter().map(|(_, y)| (y[0] - p.unknowns[0]).hypot(y[1] - p.unknowns[1])).collect();
    // Early growth rate (distances 1e-8 .. 1e-5: linear regime) against μ_max.
    let (k0, k1) = (dist.iter().position(|&d| d > 1e-8).unwrap(), dist.iter().position(|&d| d > 1e-5).unwrap());
    assert!(k1 > k0 + 2);
    let rate = (dist[k1] / dist[k0]).powf(1.0 / (k1 - k0) as f64);
    assert!((rate / mu_max - 1.0).abs() < 0.05, "growth {rate} vs μ_max {mu_max}");
    assert!(dist.last().unwrap() > &1e-2, "left the unstable orbit");
}

/// Where the motion is smooth (no contact loss: F̂ = 0.1 keeps min u > −0.71), shooting and
/// harmonic balance agree to 1e-6 in amplitude: force model with the exact law, and the
/// consistent base model with the Taylor law. Shooting starts from the HBM orbit's state
/// (u(0), u'(0)) = (Σ a_k, Ω Σ k b_k).
#[test]
fn shooting_matches_harmonic_balance_when_smooth() {
    let cases = [
        force(1.5372, 0.05, 0.1),
        Oscillator {
            excitation: Excitation::Base { amplitude: 0.08 },
            restoring: Restoring::Taylor,
            ..force(1.5372, 0.05, 0.0)
        },
    ];
    for osc in cases {
        let s = settings(Method::Hbm, 0.3, 1.5);
        let hb = frequency_response(&osc, &s).unwrap();
        assert!(hb.notes.is_empty(), "{:?}", hb.notes);
        let h = hb.harmonics.unwrap();
        for p in hb.points.iter().step_by(7) {
            assert!(!p.contact_loss);
            let c = &p.unknowns;
            let u0: f64 = c[0] + (1..=h).map(|k| c[2 * k - 1]).sum::<f64>();
            let v0: f64 = p.omega * (1..=h).map(|k| k as f64 * c[2 * k]).sum::<f64>();
            let (orbit, stable) = shooting_at(&osc, p.omega, &[u0, v0], &s).unwrap();
            assert!(
                (orbit.amplitude - p.amplitude).abs() < 1e-6,
                "Ω = {}: shooting {} vs HBM {}",
                p.omega,
                orbit.amplitude,
                p.amplitude
            );
            assert!((orbit.first_harmonic - p.first_harmonic).abs() < 1e-6);
            assert_eq!(stable, p.stable, "stability at Ω = {}", p.omega);
        }
    }
}

/// Superharmonic resonances: the k-th harmonic of the orbit peaks at Ω ≈ 1/k (k = 2, 3, 4;
/// the backbone is within 2 % of 1 at these amplitudes) and the continuation with a step of
/// at most 0.005 (`--max-step`) puts at least 5 points within ±0.02 of each peak.
#[test]
fn superharmonic_resonances_resolved() {
    let osc = force(1.5372, 0.05, 0.3);
    let mut s = settings(Method::Hbm, 0.2, 0.6);
    s.harmonics = Some(16);
    s.continuation.max_step = 0.005;
    let frc = frequency_response(&osc, &s).unwrap();
    let pts = &frc.points;
    for k in 2..=4usize {
        let ck: Vec<f64> = pts.iter().map(|p| p.unknowns[2 * k - 1].hypot(p.unknowns[2 * k])).collect();
        let peaks: Vec<f64> =
            (1..pts.len() - 1).filter(|&i| ck[i] > ck[i - 1] && ck[i] > ck[i + 1]).map(|i| pts[i].omega).collect();
        let near = peaks.iter().find(|&&w| (w * k as f64 - 1.0).abs() < 0.05);
        let w = *near.unwrap_or_else(|| panic!("no peak of harmonic {k} near 1/{k}: {peaks:?}"));
        let count = pts.iter().filter(|p| (p.omega - w).abs() < 0.02).count();
        assert!(count >= 5, "harmonic {k}: {count} points near its peak at {w}");
    }
}

/// Hard cases: a correct answer or a clear error, never NaN or a hang (ranges kept small):
/// light damping, repeated contact loss (F̂ = 0.5, amplitude ≈ 2.5 with flights), n = 0.6
/// (finite-difference monodromy), n = 2.1.
#[test]
fn hard_cases_answer_or_clear_error() {
    let cases = [
        ("zeta = 0.001", force(1.5372, 0.001, 0.01), 0.95, 1.0),
        ("repeated contact loss", force(1.5372, 0.05, 0.5), 0.7, 0.8),
        ("n = 0.6", force(0.6, 0.05, 0.1), 1.05, 1.12),
        ("n = 2.1", force(2.1, 0.05, 0.2), 0.8, 0.9),
    ];
    for (name, osc, a, b) in cases {
        // All four are answered (an error would also be acceptable by the issue, but these
        // are within reach and guarded against regressions).
        let frc =
            frequency_response(&osc, &settings(Method::Continuation, a, b)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_finite(&frc);
        assert!(frc.points.len() > 5, "{name}");
        for f in &frc.folds {
            assert!(f.omega.is_finite() && f.amplitude.is_finite());
        }
    }
    // Bad input names the parameter.
    let e = frequency_response(&force(-1.0, 0.05, 0.1), &settings(Method::Hbm, 0.3, 1.5)).unwrap_err().to_string();
    assert!(e.contains("exponent"), "{e}");
    let e = frequency_response(&force(1.5, 0.05, 0.1), &settings(Method::Hbm, 1.5, 0.3)).unwrap_err().to_string();
    assert!(e.contains("omega_max"), "{e}");
    // A sweep whose transients outlast the period budget stops with an error, not a hang.
    let mut s = settings(Method::Sweep, 0.95, 1.0);
    s.sweep.max_periods = 50;
    let e = frequency_response(&force(1.5372, 0.001, 0.01), &s).unwrap_err().to_string();
    assert!(e.contains("periods"), "{e}");
}

/// The HBM Jacobian against finite differences along a converged curve is in the unit tests;
/// here Hill's multipliers against shooting's on the fold case's lower branch (no contact loss).
#[test]
fn hill_matches_shooting_multipliers() {
    let osc = fold_case();
    let hb = HarmonicBalance::new(osc, 16).unwrap();
    let sh = Shooting::new(osc).unwrap();
    for w in [0.5, 0.85, 1.2] {
        let s = FrcSettings::default();
        let p = roughcontact::dynamics::continuation::correct_at(&hb, &hb.linear_guess(w).unwrap(), w, &s.continuation)
            .unwrap();
        let c = &p.x;
        let u0: f64 = c[0] + (1..=16).map(|k| c[2 * k - 1]).sum::<f64>();
        let v0: f64 = w * (1..=16).map(|k| k as f64 * c[2 * k]).sum::<f64>();
        let q =
            roughcontact::dynamics::continuation::correct_at(&sh, &DVector::from_vec(vec![u0, v0]), w, &s.continuation)
                .unwrap();
        let mut a: Vec<_> = p.multipliers.clone();
        let mut b: Vec<_> = q.multipliers.clone();
        a.sort_by(|x, y| x.im.total_cmp(&y.im));
        b.sort_by(|x, y| x.im.total_cmp(&y.im));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() < 1e-6, "Ω = {w}: Hill {x} vs shooting {y}");
        }
    }
}

/// Softening for n > 1, hardening for n < 1, and for small forcing (ζ = 0.01, peak amplitude
/// ≈ 0.5, no contact loss) the peak lies on the free-vibration backbone Ω₀(A) of
/// `dynamics::free` (same amplitude (u_high − u_low)/2): |Ω_peak − Ω₀(A_peak)| is a small
/// fraction of the shift 1 − Ω₀: within 3ζ² (the damped linear peak is off by ζ² = 1e-4;
/// measured: 1.0e-4 for both n, against shifts of 0.012 and 0.004).
#[test]
fn softening_hardening_and_backbone() {
    for (n, softening) in [(1.5372, true), (0.6914, false)] {
        let zeta = 0.01;
        let osc = force(n, zeta, 0.5 * n * 2.0 * zeta);
        let frc = frequency_response(&osc, &settings(Method::Hbm, 0.9, 1.1)).unwrap();
        assert!(frc.folds.is_empty(), "n = {n}: {:?}", frc.folds);
        let p = &frc.points;
        let i = (0..p.len()).max_by(|&a, &b| p[a].amplitude.total_cmp(&p[b].amplitude)).unwrap();
        // Parabola through the three points at the top.
        let (x0, x1, x2) = (p[i - 1].omega, p[i].omega, p[i + 1].omega);
        let (y0, y1, y2) = (p[i - 1].amplitude, p[i].amplitude, p[i + 1].amplitude);
        let d1 = (y1 - y0) / (x1 - x0);
        let d2 = ((y2 - y1) / (x2 - x1) - d1) / (x2 - x0);
        let w_peak = 0.5 * (x0 + x1) - d1 / (2.0 * d2);
        let a_peak = y1;
        assert!(!p[i].contact_loss && a_peak > 0.4 && a_peak < 0.6);
        assert_eq!(w_peak < 1.0, softening, "n = {n}: peak at {w_peak}");
        // Backbone: the free orbit of amplitude a_peak, by bisection on its upper turning point.
        let amp = |u0: f64| roughcontact::dynamics::free::orbit(n, u0).unwrap().amplitude();
        let (mut lo, mut hi) = (0.1, 1.2 * a_peak + 0.2);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if amp(mid) < a_peak {
                lo = mid
            } else {
                hi = mid
            }
        }
        let w0 = roughcontact::dynamics::free::orbit(n, 0.5 * (lo + hi)).unwrap().omega0;
        assert!((w_peak - w0).abs() < 3.0 * zeta * zeta, "n = {n}: peak {w_peak} vs backbone {w0}");
        assert!((1.0 - w0).abs() > 30.0 * zeta * zeta, "n = {n}: the backbone shift is resolved");
    }
}

/// Light damping (ζ = 0.001, F̂ = 0.01): the resonance leans so far that the upper fold lies
/// below the range; the curve from Ω_min turns at the lower fold and leaves through Ω_min,
/// so a second piece is traced from Ω_max: it carries the stable upper branch, onto which
/// the jump up at the lower fold lands.
#[test]
fn light_damping_curve_in_two_pieces() {
    let osc = force(1.5372, 0.001, 0.01);
    let frc = frequency_response(&osc, &settings(Method::Continuation, 0.9, 1.1)).unwrap();
    assert_finite(&frc);
    assert!(frc.notes.is_empty(), "{:?}", frc.notes);
    assert_eq!(frc.folds.len(), 1, "{:?}", frc.folds);
    assert!(frc.points.iter().any(|p| p.piece == 0) && frc.points.iter().any(|p| p.piece == 1));
    let fold = frc.folds[0];
    assert_eq!(frc.jump_up, Some(fold.omega));
    assert!(frc.jump_down.is_none());
    let jump = frc.jumps[0];
    let upper = frc
        .points
        .iter()
        .filter(|p| p.piece == 1 && p.stable && (p.omega - fold.omega).abs() < 0.01)
        .map(|p| p.amplitude)
        .fold(0.0, f64::max);
    assert!(
        jump.to_amplitude > 1.5 * jump.from_amplitude && upper >= jump.to_amplitude * 0.9,
        "{jump:?} upper {upper}"
    );
}
