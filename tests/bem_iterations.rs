//! The constrained CG without restarts ([`Method::Bugnicourt`], preconditioned) against the
//! earlier Polonsky-Keer CG with restarts on the same arrays: the same answers (forces and
//! pressures to the stopping tolerance), and an iteration count per step that stays bounded
//! from sparse to nearly full contact on a small grid (not a timing: a count of FFT products).

use roughcontact::bem::solver::surface_problem;
use roughcontact::bem::{Boundary, CgSettings, CgState, Control, Method};
use roughcontact::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind, WmParams};

const E_STAR: f64 = 2.2e11;

fn settings(hardness: f64) -> CgSettings {
    CgSettings { tolerance: 1e-10, max_iterations: 20_000, hardness }
}

fn spectral(n: usize) -> HeightMap {
    let p = SpectralParams {
        hurst: 0.8,
        length: 1e-4,
        rolloff: 2.5e-5,
        cutoff: 1e-4 / 16.0,
        amplitude: SpectralAmplitude::Rq(1e-7),
        seed: 3,
    };
    HeightMap::generate(&SurfaceKind::Spectral(p), n).unwrap()
}

fn wm(n: usize) -> HeightMap {
    let p = WmParams { fractal_dimension: 2.6, ridges: 10, seed: 2, ..WmParams::default() };
    HeightMap::generate(&SurfaceKind::Wm(p), n).unwrap()
}

/// δ through the bearing quantiles of s, then towards full contact (periodic: up to 0.98 of the
/// mean separation, about 80 % contact; free: up to twice the largest separation, over 50 %).
fn schedule(s: &[f64], boundary: Boundary) -> Vec<f64> {
    let mut sorted = s.to_vec();
    sorted.sort_by(f64::total_cmp);
    let q = |b: f64| sorted[(b * sorted.len() as f64) as usize];
    let mut d: Vec<f64> = [0.01, 0.1, 0.3, 0.6].iter().map(|&b| q(b)).collect();
    match boundary {
        Boundary::Periodic => {
            let full = s.iter().sum::<f64>() / s.len() as f64;
            d.retain(|&x| x < 0.8 * full);
            d.extend([0.8 * full, 0.9 * full, 0.98 * full]);
        }
        Boundary::Free => d.extend([sorted[sorted.len() - 1], 2.0 * sorted[sorted.len() - 1]]),
    }
    d
}

#[test]
fn both_methods_give_the_same_answers_and_the_new_one_stays_below_60_per_step() {
    for (name, map) in [("spectral", spectral(65)), ("wm", wm(65))] {
        for boundary in [Boundary::Periodic, Boundary::Free] {
            let map = if boundary == Boundary::Free { trim(&map) } else { map.clone() };
            let mut pr = surface_problem(&map, boundary, E_STAR).unwrap();
            let controls: Vec<Control> =
                schedule(&pr.separation, boundary).into_iter().map(Control::Approach).collect();
            let (new, sn) = pr.run_with(Method::Bugnicourt, &controls, &settings(f64::INFINITY)).unwrap();
            let (old, so) = pr.run_with(Method::PolonskyKeer, &controls, &settings(f64::INFINITY)).unwrap();
            let label = format!("{name} {boundary:?}");
            let last = new[new.len() - 1].contact_fraction;
            assert!(
                new[0].contact_fraction < 0.02 && last > 0.5,
                "{label}: fractions {} to {last}",
                new[0].contact_fraction
            );
            for (a, b) in new.iter().zip(&old) {
                assert!(a.residual <= 1e-10 && b.residual <= 1e-10);
                // A residual of 1e-10 relative to ‖u‖ + ‖s‖ fixes the force to about 1e-7 at
                // the sparsest step (where ‖s‖ dwarfs the deflections).
                assert!((a.force / b.force - 1.0).abs() < 1e-6, "{label}: {:e} vs {:e}", a.force, b.force);
                assert!(a.iterations <= 60, "{label}: {} iterations at A_c/A_0 = {}", a.iterations, a.contact_fraction);
            }
            let total = |v: &[roughcontact::bem::BemStep]| v.iter().map(|s| s.iterations).sum::<usize>();
            assert!(total(&new) < total(&old), "{label}: {} vs {}", total(&new), total(&old));
            let pmax = so.p.iter().cloned().fold(0.0, f64::max);
            let diff = sn.p.iter().zip(&so.p).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(diff < 1e-5 * pmax, "{label}: pressures differ by {diff:e} of {pmax:e}");
        }
    }
}

/// The first 64 × 64 heights of a 65-point map (a free patch of 64² cells).
fn trim(map: &HeightMap) -> HeightMap {
    let m = map.n - 1;
    let z = (0..m).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| map.at(i, j)).collect();
    HeightMap {
        length: map.spacing() * (m - 1) as f64,
        n: m,
        z,
        source: None,
        grid: Default::default(),
        periodic: false,
    }
}

#[test]
fn capped_and_load_controlled_solves_agree_between_methods() {
    let map = spectral(65);
    for boundary in [Boundary::Periodic, Boundary::Free] {
        let mut pr = surface_problem(&map, boundary, E_STAR).unwrap();
        let full = pr.full_contact_approach();
        let (el, _) =
            pr.run_with(Method::Bugnicourt, &[Control::Approach(0.6 * full)], &settings(f64::INFINITY)).unwrap();
        let h = 0.5 * el[0].force / (el[0].contact_points as f64 * pr.influence.cell_area);
        for control in [Control::Approach(0.6 * full), Control::Load(0.5 * el[0].force)] {
            for hardness in [f64::INFINITY, h] {
                let (a, _) = pr.run_with(Method::Bugnicourt, &[control], &settings(hardness)).unwrap();
                let (b, _) = pr.run_with(Method::PolonskyKeer, &[control], &settings(hardness)).unwrap();
                let label = format!("{boundary:?} {control:?} H = {hardness:e}");
                assert!((a[0].force / b[0].force - 1.0).abs() < 1e-7, "{label}: {:e} vs {:e}", a[0].force, b[0].force);
                assert!(
                    (a[0].delta / b[0].delta - 1.0).abs() < 1e-6,
                    "{label}: δ {:e} vs {:e}",
                    a[0].delta,
                    b[0].delta
                );
                assert_eq!(a[0].plastic_points > 0, b[0].plastic_points > 0, "{label}");
            }
        }
    }
}

/// The drivers' warm start, the secant prediction along the branch (`CgState::follow_branch`),
/// against the last step's pressures on the bench's W-M D = 2.6 free 128² sweep (measured 202
/// against 222 iterations, docs/solvers.md): fewer iterations in all, the same answers to the
/// stopping tolerance, and a capped sweep that stays inside the box.
#[test]
fn the_branch_predictor_saves_iterations_without_moving_the_answers() {
    use roughcontact::bench::bem_sweep::{schedule, surfaces};
    let (_, kind) = surfaces(128).swap_remove(1);
    let map = HeightMap::generate(&kind, 128).unwrap();
    let mut pr = surface_problem(&map, Boundary::Free, E_STAR).unwrap();
    let deltas = schedule(&pr.separation, Boundary::Free);
    for hardness in [f64::INFINITY, 5e9] {
        let mut runs = Vec::new();
        for follow in [false, true] {
            let mut state = CgState::new(pr.cells());
            if follow {
                state.follow_branch();
            }
            let steps: Vec<_> = deltas
                .iter()
                .map(|&d| pr.step(Control::Approach(d), &settings(hardness), &mut state).unwrap())
                .collect();
            assert!(state.p.iter().all(|&p| (0.0..=hardness).contains(&p)), "H = {hardness:e}");
            runs.push(steps);
        }
        let total = |v: &[roughcontact::bem::BemStep]| v.iter().map(|s| s.iterations).sum::<usize>();
        let (plain, predicted) = (&runs[0], &runs[1]);
        for (a, b) in plain.iter().zip(predicted) {
            assert!((b.force / a.force - 1.0).abs() < 1e-7, "H = {hardness:e}: {:e} vs {:e}", b.force, a.force);
            assert_eq!(a.plastic_points > 0, b.plastic_points > 0);
        }
        if hardness.is_infinite() {
            assert!(total(predicted) < total(plain), "{} vs {}", total(predicted), total(plain));
        } else {
            assert!(predicted.iter().any(|s| s.plastic_points > 0), "the cap H = {hardness:e} is never reached");
        }
    }
}
