//! The (Ω, F̂) map of the contact oscillator against `frc`, the Helmholtz-Duffing closed forms,
//! brute-force time integration and `response` min(u).

use roughcontact::dynamics::frc::{frequency_response, FrcSettings};
use roughcontact::dynamics::map::{
    compute_map, fold_points_at_force, grazing_point_at_omega, CuspKind, Map, MapCurve, MapSettings, StopReason,
};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::dynamics::response::{time_history, ResponseOptions};
use roughcontact::dynamics::shooting::orbit_summary;
use roughcontact::dynamics::sweep::{steady_state, SweepSettings};
use roughcontact::reference::helmholtz_duffing::HelmholtzDuffing;
use std::sync::OnceLock;

const THESIS_N: f64 = 1.5372; // D = 2.4 elastic fit, thesis Table 2.1

fn oscillator(n: f64, zeta: f64) -> Oscillator {
    Oscillator {
        exponent: n,
        damping_ratio: zeta,
        excitation: Excitation::Force { amplitude: 0.1 },
        restoring: Restoring::Exact,
        omega: 1.0,
    }
}

fn at(osc: &Oscillator, omega: f64, force: f64) -> Oscillator {
    Oscillator { omega, excitation: Excitation::Force { amplitude: force }, ..*osc }
}

/// The thesis case n = 1.5372, ζ = 0.05, Ω 0.5..1.5, F̂ 0.01..0.3 (computed once).
fn thesis() -> &'static (Oscillator, MapSettings, Map) {
    static MAP: OnceLock<(Oscillator, MapSettings, Map)> = OnceLock::new();
    MAP.get_or_init(|| {
        let osc = oscillator(THESIS_N, 0.05);
        let s = MapSettings::default();
        let map = compute_map(&osc, &s).unwrap();
        (osc, s, map)
    })
}

/// Every end of every curve says why it is there: on a face of the box (and the point lies
/// on it), closed (back at its start), or a stop with a non-empty explanation.
fn check_ends(map: &Map, s: &MapSettings) {
    let curves: Vec<&MapCurve> = map
        .fold_curves
        .iter()
        .chain(&map.contact_loss_curve)
        .chain(&map.taylor_boundary)
        .chain(&map.period_doubling_curves)
        .collect();
    for c in curves {
        assert!(!c.points.is_empty());
        for (reason, p) in [(&c.start, c.points.first().unwrap()), (&c.end, c.points.last().unwrap())] {
            match reason {
                StopReason::Boundary { parameter, value } => {
                    let v = if parameter == "omega" { p.omega } else { p.force };
                    assert!((v - value).abs() <= 1e-9 * value.abs(), "{parameter} end {v} not on the face {value}");
                    let on_box = [s.omega_min, s.omega_max, s.force_min, s.force_max].contains(value);
                    assert!(on_box, "{value} is not a face of the box");
                }
                StopReason::Closed => {
                    let (a, b) = (c.points.first().unwrap(), c.points.last().unwrap());
                    assert!(a.omega == b.omega && a.force == b.force);
                }
                StopReason::Failed { detail } => assert!(!detail.is_empty()),
                StopReason::PointLimit { points } => assert!(*points > 0),
            }
        }
        assert!(c.points.iter().all(|p| p.omega.is_finite() && p.force.is_finite()), "{}", c.seed);
    }
}

#[test]
fn linear_oscillator_has_no_folds() {
    // n = 1 in contact is linear: below F̂ = 0.08 the peak amplitude F̂/(2ζ) = 0.8 < 1 never
    // loses contact, and the Taylor law of n = 1 is linear for any forcing.
    let s = MapSettings { force_max: 0.08, taylor_lines: 0, ..Default::default() };
    let map = compute_map(&oscillator(1.0, 0.05), &s).unwrap();
    assert!(map.fold_curves.is_empty() && map.cusps.is_empty() && map.contact_loss_curve.is_empty(), "{map:?}");
    let taylor = Oscillator { restoring: Restoring::Taylor, ..oscillator(1.0, 0.05) };
    let s = MapSettings { force_max: 0.3, taylor_lines: 0, ..Default::default() };
    let map = compute_map(&taylor, &s).unwrap();
    assert!(map.fold_curves.is_empty() && map.cusps.is_empty(), "{map:?}");
    assert!(map.period_doubling_curves.is_empty());
}

#[test]
fn thesis_map_has_one_cusp_and_closed_in_the_box() {
    let (_, s, map) = thesis();
    check_ends(map, s);
    assert_eq!(map.fold_curves.len(), 1, "{:?}", map.notes);
    let cusps: Vec<_> = map.cusps.iter().filter(|c| c.kind == CuspKind::Cusp).collect();
    assert_eq!(cusps.len(), 1, "{:?}", map.cusps);
    let c = cusps[0];
    eprintln!("thesis cusp Ω = {:.6}, F̂ = {:.6}, amplitude {:.4}", c.omega, c.force, c.amplitude);
    // the FRC at F̂ = 0.16 (bench::frc) has two folds, so the cusp lies below 0.16; the
    // Helmholtz-Duffing estimate F̂_c ≈ 0.20 is beyond its small-amplitude validity here (a ≈ 1).
    assert!(c.minimum && c.force < 0.16 && c.force > 0.05);
    assert!(!map.contact_loss_curve.is_empty() && !map.taylor_boundary.is_empty());
}

#[test]
fn fold_frequencies_match_frc_at_ten_forcing_levels() {
    let (osc, s, map) = thesis();
    let fc = map.cusps[0].force;
    let mut worst: f64 = 0.0;
    for k in 0..10 {
        let f = fc + 0.01 + (0.29 - fc - 0.01) * k as f64 / 9.0;
        let fs = FrcSettings { omega_min: s.omega_min, omega_max: s.omega_max, ..Default::default() };
        let frc = frequency_response(&at(osc, 1.0, f), &fs).unwrap();
        let mut expected: Vec<f64> = frc.folds.iter().map(|b| b.omega).collect();
        let mut got: Vec<f64> = fold_points_at_force(osc, s, map, f).unwrap().iter().map(|p| p.omega).collect();
        expected.sort_by(f64::total_cmp);
        got.sort_by(f64::total_cmp);
        assert_eq!(got.len(), expected.len(), "F̂ = {f}: map {got:?} vs frc {expected:?}");
        for (a, b) in got.iter().zip(&expected) {
            worst = worst.max((a - b).abs());
            // both locate R_x singular on the shooting orbit at rtol 1e-10, Newton to 1e-8
            assert!((a - b).abs() < 1e-6, "F̂ = {f}: fold Ω map {a} vs frc {b}");
        }
    }
    eprintln!("fold frequencies map vs frc at 10 levels: max |ΔΩ| = {worst:.2e}");
}

fn hd_errors(zeta: f64) -> (f64, f64, f64) {
    let hd = HelmholtzDuffing::contact(THESIS_N, zeta);
    let c = hd.cusp().unwrap();
    let fc = THESIS_N * c.forcing; // Model I: P = F̂/n
    let top = hd.folds(2.5 * c.forcing);
    let s = MapSettings {
        omega_min: top[1].omega - 10.0 * zeta,
        omega_max: 1.0 + 5.0 * zeta,
        force_min: 0.3 * fc,
        force_max: 2.5 * fc,
        taylor_lines: 0,
        ..Default::default()
    };
    let osc = oscillator(THESIS_N, zeta);
    let map = compute_map(&osc, &s).unwrap();
    check_ends(&map, &s);
    let cusps: Vec<_> = map.cusps.iter().filter(|c| c.kind == CuspKind::Cusp).collect();
    assert_eq!(cusps.len(), 1, "ζ = {zeta}: {:?} {:?}", map.cusps, map.notes);
    let m = cusps[0];
    let e_omega = ((m.omega - 1.0) - (c.omega - 1.0)).abs() / (c.omega - 1.0).abs();
    let e_force = (m.force - fc).abs() / fc;
    // folds at twice the cusp forcing: Ω − 1 of both against the closed form
    let hd2 = hd.folds(2.0 * c.forcing);
    let mut got: Vec<f64> = fold_points_at_force(&osc, &s, &map, 2.0 * fc).unwrap().iter().map(|p| p.omega).collect();
    got.sort_by(f64::total_cmp);
    let mut want: Vec<f64> = hd2.iter().map(|p| p.omega).collect();
    want.sort_by(f64::total_cmp);
    assert_eq!(got.len(), 2);
    let e_fold =
        got.iter().zip(&want).map(|(a, b)| ((a - 1.0) - (b - 1.0)).abs() / (b - 1.0).abs()).fold(0.0, f64::max);
    eprintln!("ζ = {zeta}: cusp map (Ω {:.6}, F̂ {:.4e}) vs HD (Ω {:.6}, F̂ {:.4e}); rel. errors Ω−1 {e_omega:.3e}, F̂ {e_force:.3e}, folds at 2F̂_c {e_fold:.3e}", m.omega, m.force, c.omega, fc);
    (e_omega, e_force, e_fold)
}

#[test]
fn small_amplitude_cusp_and_folds_converge_to_helmholtz_duffing() {
    // Nayfeh & Mook 1979 §4.1.5: the first-order harmonic balance errs by O(a²), and a² = O(ζ)
    // at the cusp, so halving ζ should roughly halve the relative errors (observed ratio ≤ 0.75
    // asserted), and at ζ = 0.001 (a_c ≈ 0.16) they are within a few per cent.
    let errors: Vec<(f64, f64, f64)> = [0.004, 0.002, 0.001].iter().map(|&z| hd_errors(z)).collect();
    for w in errors.windows(2) {
        assert!(w[1].0 < 0.75 * w[0].0, "cusp Ω error does not decrease with ζ: {errors:?}");
        assert!(w[1].1 < 0.75 * w[0].1, "cusp F̂ error does not decrease with ζ: {errors:?}");
        assert!(w[1].2 < 0.75 * w[0].2, "fold error does not decrease with ζ: {errors:?}");
    }
    let last = errors.last().unwrap();
    assert!(last.0 < 0.05 && last.1 < 0.05 && last.2 < 0.05, "{errors:?}");
}

/// The distinct steady amplitudes reached from a set of initial states (brute force).
fn attractors(osc: &Oscillator) -> Vec<f64> {
    let ss = SweepSettings::default();
    let mut found: Vec<f64> = vec![];
    for u0 in [-0.9, 0.0, 1.0, 2.0, 3.0] {
        for v0 in [-1.5, 0.0, 1.5] {
            let Ok((x, _)) = steady_state(osc, [u0, v0], &ss) else { continue };
            let a = orbit_summary(osc, &x, ss.options).unwrap().amplitude;
            if !found.iter().any(|b| (a - b).abs() < 1e-3 * (1.0 + a)) {
                found.push(a);
            }
        }
    }
    found
}

#[test]
fn bistable_region_against_time_integration() {
    let (osc, s, map) = thesis();
    for f in [0.17, 0.25] {
        let mut w: Vec<f64> = fold_points_at_force(osc, s, map, f).unwrap().iter().map(|p| p.omega).collect();
        w.sort_by(f64::total_cmp);
        assert_eq!(w.len(), 2);
        let inside = 0.5 * (w[0] + w[1]);
        assert!(map.bistable(inside, f));
        let found = attractors(&at(osc, inside, f));
        assert_eq!(found.len(), 2, "F̂ = {f}, Ω = {inside}: inside the fold curves, attractors {found:?}");
        for outside in [w[0] - 0.05, w[1] + 0.05] {
            assert!(!map.bistable(outside, f));
            let found = attractors(&at(osc, outside, f));
            assert_eq!(found.len(), 1, "F̂ = {f}, Ω = {outside}: outside, attractors {found:?}");
        }
    }
}

#[test]
fn contact_loss_boundary_against_response_min_u() {
    let (osc, s, map) = thesis();
    let candidates: Vec<(f64, f64)> = map
        .contact_loss_curve
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| p.stable == Some(true) && !map.bistable(p.omega, p.force) && p.force < 0.29)
        .map(|p| (p.omega, p.force))
        .collect();
    assert!(candidates.len() >= 3, "{candidates:?}");
    let opts = ResponseOptions { periods: 300, record_periods: 1, ..Default::default() };
    let min_plus_one = |w: f64, f: f64| time_history(&at(osc, w, f), 0.0, 0.0, &opts).unwrap().min + 1.0;
    let mut worst: f64 = 0.0;
    for k in [candidates.len() / 5, candidates.len() / 2, 4 * candidates.len() / 5] {
        let (w, f_guess) = candidates[k];
        let g = grazing_point_at_omega(osc, s, map, w).unwrap();
        let f_map =
            g.iter().map(|p| p.force).min_by(|a, b| (a - f_guess).abs().total_cmp(&(b - f_guess).abs())).unwrap();
        // bisection of min u(F̂) + 1 = 0 on the time history from rest
        let (mut lo, mut hi) = (0.97 * f_map, 1.03 * f_map);
        assert!(min_plus_one(w, lo) > 0.0 && min_plus_one(w, hi) < 0.0, "Ω = {w}: no crossing near {f_map}");
        for _ in 0..24 {
            let mid = 0.5 * (lo + hi);
            if min_plus_one(w, mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let f_resp = 0.5 * (lo + hi);
        worst = worst.max((f_resp - f_map).abs() / f_map);
        // response rtol 1e-9 after 300 periods (transient e^{-ζτ} < 1e-30): min u to ~1e-8
        assert!((f_resp - f_map).abs() < 1e-5 * f_map, "Ω = {w}: grazing F̂ map {f_map} vs response {f_resp}");
    }
    eprintln!("contact-loss boundary vs response min u = -1: max relative |ΔF̂| = {worst:.2e}");
}

#[test]
fn hard_cases_end_with_reasons() {
    let cases = [
        ("n < 1", oscillator(0.6914, 0.05), MapSettings { taylor_lines: 2, ..Default::default() }),
        (
            "ζ = 0.001",
            oscillator(THESIS_N, 0.001),
            MapSettings {
                omega_min: 0.95,
                omega_max: 1.02,
                force_min: 1e-4,
                force_max: 2e-3,
                taylor_lines: 2,
                ..Default::default()
            },
        ),
        (
            "repeated contact loss",
            oscillator(THESIS_N, 0.05),
            MapSettings {
                omega_min: 0.4,
                omega_max: 1.5,
                force_min: 0.05,
                force_max: 1.0,
                taylor_lines: 0,
                ..Default::default()
            },
        ),
    ];
    for (name, osc, s) in cases {
        let t = std::time::Instant::now();
        let map = compute_map(&osc, &s).unwrap();
        check_ends(&map, &s);
        eprintln!(
            "{name}: {:.1} s, {} fold curves, {} cusps, {} contact-loss, {} Taylor, {} PD curves; ends {:?}; notes {:?}",
            t.elapsed().as_secs_f64(),
            map.fold_curves.len(),
            map.cusps.len(),
            map.contact_loss_curve.len(),
            map.taylor_boundary.len(),
            map.period_doubling_curves.len(),
            map.fold_curves.iter().chain(&map.contact_loss_curve).map(|c| (&c.start, &c.end)).collect::<Vec<_>>(),
            map.notes
        );
    }
}

#[test]
fn s_curve_at_fixed_omega_matches_frc_inside_the_bistable_range() {
    use nalgebra::DVector;
    use roughcontact::dynamics::continuation::{correct_at, Settings};
    use roughcontact::dynamics::frc::shooting_at;
    use roughcontact::dynamics::map::force_curve::{force_response, ForceProblem};
    use roughcontact::dynamics::map::orbit::Orbit;
    let (osc, s, map) = thesis();
    let f0 = 0.2;
    let mut w: Vec<f64> = fold_points_at_force(osc, s, map, f0).unwrap().iter().map(|p| p.omega).collect();
    w.sort_by(f64::total_cmp);
    let omega = 0.5 * (w[0] + w[1]);
    let cs = Settings { max_step: 0.03, max_turn: 0.1, ..Default::default() };
    let sc = force_response(osc, omega, s.force_min, s.force_max, s.shooting, &cs).unwrap();
    assert_eq!(sc.folds.len(), 2, "{:?}", sc.folds);
    // the S-curve's folds lie on the map's fold curves (same R_x singular condition)
    for f in &sc.folds {
        let on_map = fold_points_at_force(osc, s, map, f.force).unwrap();
        let d = on_map.iter().map(|p| (p.omega - omega).abs()).fold(f64::INFINITY, f64::min);
        assert!(d < 1e-6, "S-curve fold at F̂ = {} is {d:e} from the map's fold curve", f.force);
    }
    // the three orbits at F̂ = f0 from the S-curve and from frc at that F̂, Newton-refined
    let problem = ForceProblem { orbit: Orbit { oscillator: *osc, options: s.shooting }, omega };
    let mut from_s: Vec<f64> = vec![];
    for p in sc.points.windows(2).filter(|p| (p[0].force - f0) * (p[1].force - f0) <= 0.0) {
        let t = (f0 - p[0].force) / (p[1].force - p[0].force);
        let x: Vec<f64> = (0..2).map(|k| p[0].unknowns[k] + t * (p[1].unknowns[k] - p[0].unknowns[k])).collect();
        let q = correct_at(&problem, &DVector::from_vec(x), f0, &cs).unwrap();
        from_s.push(problem.orbit.summary(q.x.as_slice(), omega, f0).unwrap().amplitude);
    }
    let fs = FrcSettings { omega_min: s.omega_min, omega_max: s.omega_max, ..Default::default() };
    let o = at(osc, 1.0, f0);
    let frc = frequency_response(&o, &fs).unwrap();
    let mut from_frc: Vec<f64> = vec![];
    for p in frc.points.windows(2).filter(|p| (p[0].omega - omega) * (p[1].omega - omega) <= 0.0) {
        let t = (omega - p[0].omega) / (p[1].omega - p[0].omega);
        let x: Vec<f64> = (0..2).map(|k| p[0].unknowns[k] + t * (p[1].unknowns[k] - p[0].unknowns[k])).collect();
        from_frc.push(shooting_at(&o, omega, &x, &fs).unwrap().0.amplitude);
    }
    from_s.sort_by(f64::total_cmp);
    from_frc.sort_by(f64::total_cmp);
    assert_eq!(from_s.len(), 3, "{from_s:?}");
    assert_eq!(from_frc.len(), 3, "{from_frc:?}");
    for (a, b) in from_s.iter().zip(&from_frc) {
        // the same shooting orbit reached from two continuations: Newton tolerance 1e-8
        assert!((a - b).abs() < 1e-7, "S-curve {from_s:?} vs frc {from_frc:?}");
    }
    eprintln!("S-curve at Ω = {omega:.5}: amplitudes at F̂ = {f0}: {from_s:?} (frc {from_frc:?})");
}
