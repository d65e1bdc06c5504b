//! The pressure-capped (elastic-perfectly-plastic) constrained CG converges on rough surfaces:
//! the three sets of the capped contact (p = 0 with g ≥ 0, 0 < p < H with g = 0, p = H with
//! g ≤ 0) are checked point by point on the returned fields, over seeds, boundaries and caps
//! from above the elastic peak down to a cap so low that the whole contact saturates; there
//! the force is H × (the bearing area {s < δ}) (the elastic deflection is negligible against
//! the heights: closed form), and H → ∞ is the elastic answer bit for bit.

use roughcontact::bem::solver::surface_problem;
use roughcontact::bem::{BemStep, Boundary, CgSettings, CgState};
use roughcontact::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind, WmParams};

const E_STAR: f64 = 2.2e11;
const TOL: f64 = 1e-10;

fn settings(hardness: f64) -> CgSettings {
    CgSettings { tolerance: TOL, max_iterations: 20_000, hardness }
}

/// An isotropic spectral surface, L = 1 mm, Rq = 1 µm.
fn spectral(n: usize, seed: u64) -> HeightMap {
    let p = SpectralParams {
        hurst: 0.7,
        length: 1e-3,
        rolloff: 2.5e-4,
        cutoff: 1e-3 / 16.0,
        amplitude: SpectralAmplitude::Rq(1e-6),
        seed,
    };
    HeightMap::generate(&SurfaceKind::Spectral(p), n).unwrap()
}

/// The thesis's W-M surface with M = 10 ridges (the surface of the stalled case).
fn wm(n: usize, dimension: f64, seed: u64) -> HeightMap {
    let p = WmParams { fractal_dimension: dimension, ridges: 10, seed, ..WmParams::default() };
    HeightMap::generate(&SurfaceKind::Wm(p), n).unwrap()
}

/// The optimality conditions of the capped problem on the returned fields, relative to the
/// scale of the gaps (‖u‖ + ‖s‖ as in the solver's stopping test, here per point: max |s|).
fn assert_three_sets(state: &CgState, separation: &[f64], h: f64, label: &str) {
    let scale = separation.iter().cloned().fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (&p, &g) in state.p.iter().zip(&state.g) {
        assert!((0.0..=h).contains(&p), "{label}: pressure {p:e} outside [0, {h:e}]");
        let violation = if p <= 0.0 {
            (-g).max(0.0)
        } else if p >= h {
            g.max(0.0)
        } else {
            g.abs()
        };
        worst = worst.max(violation / scale);
    }
    // A residual of 1e-10 in the 2-norm over ≤ 65² points bounds each point by about 1e-8.
    assert!(worst < 1e-7, "{label}: worst complementarity violation {worst:e} of max s");
}

fn solve(map: &HeightMap, boundary: Boundary, deltas: &[f64], h: f64) -> (Vec<BemStep>, CgState, Vec<f64>) {
    let mut pr = surface_problem(map, boundary, E_STAR).unwrap();
    let (steps, state) =
        pr.displacement_control(deltas, &settings(h)).unwrap_or_else(|e| panic!("{boundary:?}, H = {h:e}: {e}"));
    (steps, state, pr.separation.clone())
}

#[test]
fn capped_solves_converge_over_seeds_and_caps() {
    for seed in 1..=4 {
        let map = spectral(64, seed);
        for boundary in [Boundary::Periodic, Boundary::Free] {
            let delta = 1.5e-6;
            let (elastic, se, _) = solve(&map, boundary, &[0.5 * delta, delta], f64::INFINITY);
            let peak = se.p.iter().cloned().fold(0.0, f64::max);
            let mut last_force = elastic[1].force;
            // From a cap just below the elastic peak to one far below the mean contact pressure.
            for fraction in [0.9, 0.5, 0.2, 0.05, 0.01] {
                let h = fraction * peak;
                let label = format!("seed {seed}, {boundary:?}, H = {fraction} p_max");
                let (steps, state, sep) = solve(&map, boundary, &[0.5 * delta, delta], h);
                assert_three_sets(&state, &sep, h, &label);
                let last = steps[1];
                assert!(last.residual <= TOL, "{label}: residual {:e}", last.residual);
                assert!(last.plastic_points > 0, "{label}: no point at the cap");
                // A lower cap carries less force at the same approach.
                assert!(last.force < last_force, "{label}: {:e} ≥ {:e}", last.force, last_force);
                last_force = last.force;
            }
        }
    }
}

#[test]
fn the_stalled_thesis_case_converges() {
    // The repro: W-M D = 2.6, M = 10, seed 1, 65², free, H = 2.8 × 250 MPa, 8 steps
    // to δ = 10 nm (E = 200 GPa, ν = 0.3), which stalled before the projected CG.
    let map = wm(65, 2.6, 1);
    let e_star = 200e9 / (1.0 - 0.09);
    let h = 2.8 * 250e6;
    let deltas: Vec<f64> = (1..=8).map(|k| 1e-8 * k as f64 / 8.0).collect();
    let mut pr = surface_problem(&map, Boundary::Free, e_star).unwrap();
    let (steps, state) = pr.displacement_control(&deltas, &settings(h)).unwrap();
    assert_three_sets(&state, &pr.separation, h, "thesis D = 2.6 capped");
    let last = steps[steps.len() - 1];
    assert!(last.plastic_points > 0 && last.residual <= TOL);
    // The force is monotone in δ.
    assert!(steps.windows(2).all(|w| w[1].force >= w[0].force));
}

#[test]
fn full_saturation_carries_h_times_the_bearing_area() {
    for seed in [1, 2, 3] {
        let map = spectral(64, seed);
        for boundary in [Boundary::Periodic, Boundary::Free] {
            let delta = 1.5e-6;
            // H so small that the elastic deflection (≈ H L / E* ≈ 5e-15 m) is nothing against
            // the heights: every point with s < δ is at the cap, all others open.
            let h = 1.0;
            let (steps, state, sep) = solve(&map, boundary, &[delta], h);
            let label = format!("seed {seed}, {boundary:?}, saturated");
            assert_three_sets(&state, &sep, h, &label);
            let bearing = sep.iter().filter(|&&s| s < delta).count();
            let s = steps[0];
            assert_eq!(s.contact_points, s.plastic_points, "{label}: a contact point below the cap");
            assert_eq!(s.contact_points, bearing, "{label}: contact set against {{s < δ}}");
            let cell = map.spacing() * map.spacing();
            let closed = h * bearing as f64 * cell;
            assert!((s.force / closed - 1.0).abs() < 1e-12, "{label}: {:e} vs H A_c = {closed:e}", s.force);
        }
    }
}

#[test]
fn an_infinite_cap_is_the_elastic_answer_bit_for_bit_on_many_seeds() {
    for seed in 1..=3 {
        let map = wm(65, 2.4, seed);
        let delta = 5e-9;
        let (a, sa, _) = solve(&map, Boundary::Free, &[delta], f64::INFINITY);
        let (b, sb, _) = solve(&map, Boundary::Free, &[delta], f64::MAX);
        assert_eq!(a, b, "seed {seed}");
        assert!(sa.p.iter().zip(&sb.p).all(|(x, y)| x.to_bits() == y.to_bits()), "seed {seed}");
    }
}

#[test]
fn capped_load_control_finds_the_approach_of_displacement_control() {
    // Load control by the secant on F(δ): the force of a capped displacement solve, given back
    // as a load, returns the same approach and pressures (to the tolerances: a residual of
    // 1e-10 fixes the force of a solve to about 1e-8).
    let map = spectral(64, 5);
    for boundary in [Boundary::Periodic, Boundary::Free] {
        let h = 3e8;
        let delta = 1.5e-6;
        let (d, sd, _) = solve(&map, boundary, &[delta], h);
        let mut pr = surface_problem(&map, boundary, E_STAR).unwrap();
        let (l, sl) = pr.load_control(&[d[0].force], &settings(h)).unwrap();
        assert!(
            (l[0].force / d[0].force - 1.0).abs() < 1e-7,
            "{boundary:?}: force {:e} vs {:e}",
            l[0].force,
            d[0].force
        );
        assert!((l[0].delta / delta - 1.0).abs() < 1e-6, "{boundary:?}: δ {:e} vs {delta:e}", l[0].delta);
        let pmax = sd.p.iter().cloned().fold(0.0, f64::max);
        let diff = sd.p.iter().zip(&sl.p).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(diff < 1e-5 * pmax, "{boundary:?}: pressures differ by {diff:e} of {pmax:e}");
    }
}
