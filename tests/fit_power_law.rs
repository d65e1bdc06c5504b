//! The power-law fit, the local exponent, the automatic window and the piecewise law on
//! synthetic curves with known answers (issues 7 and 9).

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use roughcontact::fit::{
    analyse, local_exponent, piecewise_power_law, power_law_nonlinear, FitOptions, Law, Method, WindowChoice,
};

/// Thesis Table 2.1, D = 2.4, G = 1.36e-11 m, elastic: k = 2.7927, n = 1.5372.
const K: f64 = 2.7927;
const N: f64 = 1.5372;

/// Uneven steps: δ*_i = 1e-4 (i + 0.05 i²), i = 1..m (spacing grows fourfold along the curve).
fn uneven(m: usize) -> Vec<f64> {
    (1..=m).map(|i| 1e-4 * (i as f64 + 0.05 * (i * i) as f64)).collect()
}

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    let u = |r: &mut ChaCha8Rng| ((r.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64);
    let (a, b) = (u(rng), u(rng));
    (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
}

/// Two-segment continuous law in log-log: n1 below the break δ*_b, n2 above (issue 9's
/// measured values 1.4 and 3.5), meeting at δ*_b.
fn two_segment(x: f64, k1: f64, n1: f64, n2: f64, xb: f64) -> f64 {
    if x <= xb {
        k1 * x.powf(n1)
    } else {
        k1 * xb.powf(n1) * (x / xb).powf(n2)
    }
}

#[test]
fn exact_power_law_is_recovered_by_both_methods() {
    let curve: Vec<(f64, f64)> = uneven(30).into_iter().map(|x| (x, K * x.powf(N))).collect();
    for method in [Method::Loglog, Method::Nonlinear] {
        let r = analyse(&curve, &FitOptions { method, ..Default::default() }).unwrap();
        assert!((r.k - K).abs() < 1e-10 * K, "{method:?}: k = {}", r.k);
        assert!((r.n - N).abs() < 1e-10, "{method:?}: n = {}", r.n);
        assert!((r.r2 - 1.0).abs() < 1e-12);
    }
    let nl = power_law_nonlinear(&curve).unwrap();
    assert!((nl.k - K).abs() < 1e-10 * K && (nl.n - N).abs() < 1e-10);
}

#[test]
fn exact_law_has_constant_local_exponent_and_whole_window() {
    let curve: Vec<(f64, f64)> = uneven(40).into_iter().map(|x| (x, K * x.powf(N))).collect();
    for h in [1, 2, 4] {
        for e in local_exponent(&curve, h) {
            assert!((e.n_loc - N).abs() < 1e-10, "h = {h}: n_loc({}) = {}", e.delta_star, e.n_loc);
        }
    }
    let r = analyse(&curve, &FitOptions::default()).unwrap();
    assert_eq!(r.window.rule, "auto");
    assert!(r.window.whole_curve && r.window.first_step == 1 && r.window.last_step == 40, "{:?}", r.window);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert_eq!(r.local_exponent.len(), 40);
}

#[test]
fn local_exponent_is_second_order_on_uneven_steps() {
    // P = exp(δ) has n_loc = δ (d ln P / d ln δ = δ). With h = 1 (three-point quadratic) on
    // uneven steps the error at interior points falls as (step)^2: halving every step (by
    // doubling the number of points over the same range) divides it by about 4.
    let err = |m: usize| {
        let xs: Vec<f64> = (1..=m).map(|i| 0.5 + 1.5 * ((i as f64 / m as f64).powf(1.5))).collect();
        let c: Vec<(f64, f64)> = xs.iter().map(|&x| (x, x.exp())).collect();
        let e = local_exponent(&c, 1);
        e[1..m - 1].iter().map(|p| (p.n_loc - p.delta_star).abs()).fold(0.0, f64::max)
    };
    let order = (err(20) / err(40)).log2();
    assert!((order - 2.0).abs() < 0.3, "observed order {order}");
}

#[test]
fn two_segment_law_is_split_at_its_breakpoint() {
    // Break at δ*_b = 4.6e-3, between the data points of the uneven schedule.
    let xb = 4.6e-3;
    let xs = uneven(40);
    let curve: Vec<(f64, f64)> = xs.iter().map(|&x| (x, two_segment(x, 0.8, 1.4, 3.5, xb))).collect();
    let p = piecewise_power_law(&curve, 2).unwrap();
    assert_eq!(p.segments.len(), 2);
    let step = xs.windows(2).find(|w| w[1] >= xb).map(|w| w[1] - w[0]).unwrap();
    assert!((p.breakpoints[0] - xb).abs() < step, "breakpoint {} vs {xb} (step {step})", p.breakpoints[0]);
    assert!((p.segments[0].n - 1.4).abs() < 1e-6, "n1 = {}", p.segments[0].n);
    assert!((p.segments[1].n - 3.5).abs() < 1e-6, "n2 = {}", p.segments[1].n);
    assert!((p.segments[0].k - 0.8).abs() < 1e-6 * 0.8, "k1 = {}", p.segments[0].k);
    let k2 = 0.8 * xb.powf(1.4 - 3.5);
    assert!((p.segments[1].k / k2 - 1.0).abs() < 1e-6, "k2 = {} vs {k2}", p.segments[1].k);

    // The report: the whole curve is not one law; the automatic window stays on one side of
    // the break; the piecewise law gives the exponent at an operating point.
    let r = analyse(&curve, &FitOptions { law: Law::Piecewise, ..Default::default() }).unwrap();
    assert!(!r.window.whole_curve);
    assert!(r.window.delta_star[1] <= xb * 1.3 || r.window.delta_star[0] >= xb / 1.3, "{:?}", r.window);
    assert!(r.warnings.iter().any(|w| w.contains("not one power law")), "{:?}", r.warnings);
    assert!((r.exponent_at(2e-3) - 1.4).abs() < 1e-6);
    assert!((r.exponent_at(1e-2) - 3.5).abs() < 1e-6);
    assert!(r.law_at(1e-2).source.contains("segment 2 of 2"));
}

#[test]
fn three_segment_law_is_recovered() {
    let xs = uneven(45);
    let (b1, b2) = (3.1e-3, 9.3e-3);
    let f = |x: f64| {
        let y1 = 0.5 * x.powf(1.2);
        if x <= b1 {
            y1
        } else if x <= b2 {
            0.5 * b1.powf(1.2) * (x / b1).powf(2.0)
        } else {
            0.5 * b1.powf(1.2) * (b2 / b1).powf(2.0) * (x / b2).powf(3.0)
        }
    };
    let curve: Vec<(f64, f64)> = xs.iter().map(|&x| (x, f(x))).collect();
    let p = piecewise_power_law(&curve, 3).unwrap();
    for (s, n) in p.segments.iter().zip([1.2, 2.0, 3.0]) {
        assert!((s.n - n).abs() < 1e-6, "segments {:?}", p.segments);
    }
    assert!(
        (p.breakpoints[0] / b1 - 1.0).abs() < 1e-6 && (p.breakpoints[1] / b2 - 1.0).abs() < 1e-6,
        "{:?}",
        p.breakpoints
    );
}

/// Coverage of a 95 % interval over 400 seeds must lie in [0.90, 0.99] (binomial standard
/// deviation of the observed coverage at p = 0.95, 400 trials: 0.011).
fn assert_coverage(name: &str, hits: usize, trials: usize) {
    let c = hits as f64 / trials as f64;
    eprintln!("{name}: coverage {c}");
    assert!((0.90..=0.99).contains(&c), "{name}: coverage {c} over {trials} seeds");
}

#[test]
fn noisy_loglog_fit_covers_the_truth() {
    // Multiplicative noise P* = k δ*^n e^{σ ε}, σ = 0.05: the log-log model holds exactly, so
    // the t intervals are exact.
    let xs = uneven(25);
    let trials = 400;
    let (mut hit_k, mut hit_n) = (0, 0);
    for seed in 0..trials {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let curve: Vec<(f64, f64)> = xs.iter().map(|&x| (x, K * x.powf(N) * (0.05 * gauss(&mut rng)).exp())).collect();
        let r = analyse(&curve, &FitOptions { window: WindowChoice::All, ..Default::default() }).unwrap();
        hit_k += (r.k_ci[0] <= K && K <= r.k_ci[1]) as usize;
        hit_n += (r.n_ci[0] <= N && N <= r.n_ci[1]) as usize;
    }
    assert_coverage("log-log k", hit_k, trials as usize);
    assert_coverage("log-log n", hit_n, trials as usize);
}

#[test]
fn noisy_nonlinear_fit_covers_the_truth() {
    // Additive noise on the linear scale, σ = 1 % of the largest P*: the linear-scale model.
    let xs = uneven(25);
    let pmax = K * xs[xs.len() - 1].powf(N);
    let trials = 400;
    let (mut hit_k, mut hit_n) = (0, 0);
    for seed in 0..trials {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
        let curve: Vec<(f64, f64)> = xs.iter().map(|&x| (x, K * x.powf(N) + 0.01 * pmax * gauss(&mut rng))).collect();
        let f = power_law_nonlinear(&curve).unwrap();
        hit_k += (f.k_ci[0] <= K && K <= f.k_ci[1]) as usize;
        hit_n += (f.n_ci[0] <= N && N <= f.n_ci[1]) as usize;
    }
    assert_coverage("nonlinear k", hit_k, trials as usize);
    assert_coverage("nonlinear n", hit_n, trials as usize);
}

#[test]
fn noisy_two_segment_law_within_intervals() {
    // Multiplicative noise σ = 0.01 on the two-segment law; the Gauss-Newton intervals
    // (breakpoint uncertainty included) must cover both exponents and the breakpoint.
    let xb = 4.6e-3;
    let xs = uneven(40);
    let trials = 400;
    let mut hits = [0usize; 3];
    for seed in 0..trials {
        let mut rng = ChaCha8Rng::seed_from_u64(5000 + seed);
        let curve: Vec<(f64, f64)> =
            xs.iter().map(|&x| (x, two_segment(x, 0.8, 1.4, 3.5, xb) * (0.01 * gauss(&mut rng)).exp())).collect();
        let p = piecewise_power_law(&curve, 2).unwrap();
        let s = &p.segments;
        hits[0] += (s[0].n_ci[0] <= 1.4 && 1.4 <= s[0].n_ci[1]) as usize;
        hits[1] += (s[1].n_ci[0] <= 3.5 && 3.5 <= s[1].n_ci[1]) as usize;
        hits[2] += (p.breakpoint_ci[0][0] <= xb && xb <= p.breakpoint_ci[0][1]) as usize;
    }
    assert_coverage("segment 1 n", hits[0], trials as usize);
    assert_coverage("segment 2 n", hits[1], trials as usize);
    assert_coverage("breakpoint", hits[2], trials as usize);
}

#[test]
fn explicit_windows_and_no_contact_rows() {
    // Rows with P* = 0 (before first contact) are left out with a warning; a step window
    // selects exactly its rows.
    let mut curve: Vec<(f64, f64)> = vec![(1e-4, 0.0), (2e-4, 0.0)];
    curve.extend(uneven(20).into_iter().map(|x| (x + 2e-4, K * (x + 2e-4).powf(N))));
    let r = analyse(&curve, &FitOptions { window: "steps:5,15".parse().unwrap(), ..Default::default() }).unwrap();
    assert_eq!((r.window.first_step, r.window.last_step, r.window.points), (5, 15, 11));
    assert!((r.n - N).abs() < 1e-10);
    assert!(r.warnings.iter().any(|w| w.contains("2 row(s)")), "{:?}", r.warnings);
    let r = analyse(&curve, &FitOptions { window: "delta:1e-3,3e-3".parse().unwrap(), ..Default::default() }).unwrap();
    assert!(r.window.delta_star[0] >= 1e-3 && r.window.delta_star[1] <= 3e-3);
    assert!("steps:5".parse::<WindowChoice>().is_err());
    assert!("steps:9,3".parse::<WindowChoice>().is_err());
    assert!("delta:abc,1".parse::<WindowChoice>().is_err());
}
