//! The fit on noisy, long and extreme curves (issue 14): the one-law test and the automatic
//! window account for noise; the cost is O(m) per window length (prefix sums, equal to the
//! direct fits); every reported number is finite or the fit is a clear error.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use roughcontact::fit::sums::LinePrefix;
use roughcontact::fit::{analyse, line, piecewise_power_law, FitOptions, Method, WindowChoice};

/// Thesis Table 2.1, D = 2.4, G = 1.36e-11 m, elastic: k = 2.7927, n = 1.5372.
const K: f64 = 2.7927;
const N: f64 = 1.5372;
const TRIALS: u64 = 200;

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    let u = |r: &mut ChaCha8Rng| ((r.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64);
    let (a, b) = (u(rng), u(rng));
    (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
}

/// m points log-spaced over two decades of δ*, 1e-3 .. 1e-1.
fn deltas(m: usize) -> Vec<f64> {
    (0..m).map(|i| 1e-3 * 100f64.powf(i as f64 / (m - 1) as f64)).collect()
}

/// P*(δ*) with multiplicative noise e^{σ ε}.
fn noisy(xs: &[f64], sigma: f64, seed: u64, law: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    xs.iter().map(|&x| (x, law(x) * (sigma * gauss(&mut rng)).exp())).collect()
}

fn not_one_law(w: &[String]) -> bool {
    w.iter().any(|w| w.contains("not one power law"))
}

#[test]
fn pure_power_law_with_two_percent_noise_is_one_law() {
    // The bands are built for a family-wise false-alarm rate of at most 5 % (Bonferroni); we
    // accept at most 5 % of 200 realisations (10) flagged, for the warning and for a window that
    // drops points, at 60 and at 400 points. The reported noise is the 2 % put in: its mean over
    // the realisations within 3 % (the estimator is unbiased for σ², Gasser et al. 1986; the
    // spread of one estimate at 60 points is about 13 %), each within 50 %.
    for m in [60, 400] {
        let xs = deltas(m);
        let (mut warned, mut dropped, mut sigma_sum) = (0, 0, 0.0);
        for seed in 0..TRIALS {
            let c = noisy(&xs, 0.02, seed, |x| K * x.powf(N));
            let r = analyse(&c, &FitOptions::default()).unwrap();
            warned += not_one_law(&r.warnings) as usize;
            dropped += !r.window.whole_curve as usize;
            let noise = r.noise.as_ref().unwrap();
            assert!((noise.sigma_ln_force / 0.02 - 1.0).abs() < 0.5, "{noise:?}");
            sigma_sum += noise.sigma_ln_force;
            assert!(r.n_ci[0] < N + 0.1 && r.n_ci[1] > N - 0.1);
        }
        let mean = sigma_sum / TRIALS as f64;
        eprintln!("m = {m}: {warned} warnings, {dropped} windows short of the curve in {TRIALS}; mean noise {mean:.5}");
        assert!((mean / 0.02 - 1.0).abs() < 0.03, "mean noise {mean}");
        assert!(warned <= 10, "m = {m}: {warned} of {TRIALS} realisations warned");
        assert!(dropped <= 10, "m = {m}: {dropped} of {TRIALS} windows dropped points");
    }
}

#[test]
fn a_true_change_of_law_is_found_under_noise() {
    // n = 1.3 below δ*_b = 1e-2, 3.0 above, 2 % noise, 60 points: the warning in at least
    // 95 % of 200 realisations (we see every one), the window inside one segment (within one
    // decade's tenth of the break), and the piecewise law finds both exponents within ±0.3.
    let xs = deltas(60);
    let xb = 1e-2;
    let law = |x: f64| if x <= xb { x.powf(1.3) } else { xb.powf(1.3) * (x / xb).powf(3.0) };
    let mut found = 0;
    let mut inside = 0;
    for seed in 0..TRIALS {
        let c = noisy(&xs, 0.02, 1000 + seed, law);
        let r = analyse(&c, &FitOptions::default()).unwrap();
        found += not_one_law(&r.warnings) as usize;
        let w = &r.window;
        inside += (w.delta_star[1] <= xb * 1.26 || w.delta_star[0] >= xb / 1.26) as usize;
        assert_eq!(r.segments.len(), 2);
        assert!((r.segments[0].n - 1.3).abs() < 0.3 && (r.segments[1].n - 3.0).abs() < 0.3, "{:?}", r.segments);
    }
    eprintln!("change of law found in {found} of {TRIALS}, window inside one segment in {inside}");
    assert!(found >= 190, "found in {found} of {TRIALS}");
    assert!(inside >= 190, "window inside one segment in {inside} of {TRIALS}");
}

#[test]
fn prefix_sum_lines_equal_direct_lines() {
    // Every run of a noisy curve of 300 points: slope and intercept from prefix sums equal the
    // two-pass fit (fit::line) to 1e-12 relative (the slope's scale: 1 + |slope|).
    let xs = deltas(300);
    let c = noisy(&xs, 0.05, 7, |x| K * x.powf(N));
    let logs: Vec<(f64, f64)> = c.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let prefix = LinePrefix::new(&logs);
    let mut worst = 0.0f64;
    for lo in (0..295).step_by(7) {
        for hi in (lo + 3..300).step_by(5) {
            let d = line(&logs[lo..=hi]).unwrap();
            let p = prefix.line(lo, hi).unwrap();
            let e = ((p.slope - d.slope).abs() / (1.0 + d.slope.abs()))
                .max((p.intercept - d.intercept).abs() / (1.0 + d.intercept.abs()));
            worst = worst.max(e);
        }
    }
    eprintln!("largest relative difference prefix vs direct: {worst:e}");
    assert!(worst < 1e-12, "largest relative difference {worst:e}");
}

#[test]
fn a_long_noisy_curve_fits_in_one_pass() {
    // 200 000 points (the automatic window by bisection on the length beyond 4096 points): an
    // exact law is found exactly, a noisy one within its interval, no warning.
    let m = 200_000;
    let xs: Vec<f64> = (1..=m).map(|i| 1e-5 * i as f64).collect();
    let exact: Vec<(f64, f64)> = xs.iter().map(|&x| (x, K * x.powf(N))).collect();
    let r = analyse(&exact, &FitOptions::default()).unwrap();
    assert!((r.n - N).abs() < 1e-9 && (r.k / K - 1.0).abs() < 1e-9, "{} {}", r.n, r.k);
    assert!(r.window.whole_curve && r.warnings.is_empty(), "{:?}", r.warnings);
    let c = noisy(&xs, 0.02, 3, |x| K * x.powf(N));
    let r = analyse(&c, &FitOptions::default()).unwrap();
    assert!(r.n_ci[0] <= N && N <= r.n_ci[1], "{:?}", r.n_ci);
    assert!(!not_one_law(&r.warnings) && r.window.whole_curve, "{:?}", r.warnings);
    // The piecewise law of a two-segment curve at this size: breakpoint within one step.
    let xb = 1.0;
    let two: Vec<(f64, f64)> =
        xs.iter().map(|&x| (x, if x <= xb { x.powf(1.4) } else { (x / xb).powf(3.5) })).collect();
    let p = piecewise_power_law(&two, 2).unwrap();
    assert!((p.breakpoints[0] - xb).abs() < 1e-5, "{:?}", p.breakpoints);
    assert!((p.segments[0].n - 1.4).abs() < 1e-8 && (p.segments[1].n - 3.5).abs() < 1e-8, "{:?}", p.segments);
}

#[test]
fn extreme_data_gives_a_finite_fit_or_a_clear_error() {
    // P* spanning 1e-300 .. 1e240 (a power law with n = 6 over 90 decades of δ*): the log-log
    // fit is exact; the linear-scale fit either is finite (scaled) or is a clear error.
    let xs: Vec<f64> = (0..50).map(|i| 10f64.powf(-50.0 + 90.0 * i as f64 / 49.0)).collect();
    let c: Vec<(f64, f64)> = xs.iter().map(|&x| (x, 1e0 * x.powf(6.0))).collect();
    let r = analyse(&c, &FitOptions::default()).unwrap();
    assert!((r.n - 6.0).abs() < 1e-9);
    for v in [r.k, r.r2, r.k_ci[0], r.k_ci[1], r.n_ci[0], r.n_ci[1]] {
        assert!(v.is_finite());
    }
    if let Some(nl) = r.nonlinear {
        assert!(nl.sse.is_finite() && nl.r2.is_finite() && nl.k_ci[1].is_finite());
    }
    match analyse(&c, &FitOptions { method: Method::Nonlinear, window: WindowChoice::All, ..Default::default() }) {
        Ok(r) => {
            assert!([r.k, r.n, r.r2, r.k_ci[0], r.k_ci[1], r.n_ci[0], r.n_ci[1]].iter().all(|v| v.is_finite()));
            assert!((r.n - 6.0).abs() < 1e-6, "n = {}", r.n);
        }
        Err(e) => assert!(e.to_string().contains("Levenberg-Marquardt"), "{e}"),
    }
    // Large but representable (P* up to 1e150, whose squares overflow without the scaling): the
    // scaled iteration gives the exact law.
    let c: Vec<(f64, f64)> = (1..=30).map(|i| (1e15 * i as f64, 3.0 * (1e15 * i as f64).powf(9.0))).collect();
    let r = analyse(&c, &FitOptions { method: Method::Nonlinear, ..Default::default() }).unwrap();
    assert!((r.n - 9.0).abs() < 1e-8 && (r.k / 3.0 - 1.0).abs() < 1e-6 && r.r2.is_finite(), "{} {} {}", r.n, r.k, r.r2);
}
