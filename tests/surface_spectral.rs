//! Spectral self-affine surfaces against the moments of their PSD (Persson et al. 2005;
//! Jacobs, Junge & Pastewka 2017): Rq² = 2π ∫ q C dq, ⟨|∇z|²⟩ = 2π ∫ q³ C dq.

use roughcontact::surface::{Grid, HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use std::f64::consts::PI;

const L: f64 = 1e-4;

fn params(seed: u64) -> SpectralParams {
    SpectralParams {
        hurst: 0.7,
        length: L,
        rolloff: L / 8.0,
        cutoff: L / 64.0,
        amplitude: SpectralAmplitude::Rq(1e-7),
        seed,
    }
}

fn map(p: &SpectralParams, n: usize) -> HeightMap {
    HeightMap::generate(&SurfaceKind::Spectral(p.clone()), n).unwrap()
}

/// `--grid N` is N distinct samples of one period (spacing L/N, no repeated edge); on the
/// closed grid (N + 1 points over [0, L]) the last row and column repeat the first.
#[test]
fn periodic_and_seeded() {
    let n = 64;
    let m = map(&params(1), n);
    assert_eq!((m.grid, m.periodic, m.n, m.intervals()), (Grid::Open, true, n, n));
    assert_eq!(m.spacing(), L / n as f64);
    assert_eq!(m.coords()[n - 1], L * (n - 1) as f64 / n as f64);
    assert!((0..n).any(|i| m.at(n - 1, i) != m.at(0, i)), "no repeated row");
    let c = m.to_closed();
    assert_eq!((c.grid, c.n, c.length), (Grid::Closed, n + 1, L));
    for i in 0..=n {
        assert_eq!(c.at(i, n), c.at(i, 0));
        assert_eq!(c.at(n, i), c.at(0, i));
        assert_eq!(c.at(i % n, 3), m.at(i % n, 3));
    }
    assert!(c.edges_repeat() && !m.edges_repeat());
    assert_eq!(m, map(&params(1), n));
    assert_ne!(m.z, map(&params(2), n).z);
}

#[test]
fn rq_is_the_requested_value_and_the_psd_integral() {
    let p = params(5);
    let n = 512;
    let m = map(&p, n);
    // Rq over one period: every sample.
    let z = m.z.clone();
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let rq = (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64).sqrt();
    // Phases do not change the variance: exact to round-off.
    assert!((rq / 1e-7 - 1.0).abs() < 1e-12, "rq {rq:e}");
    assert!(mean.abs() < 1e-12 * rq);
    // The continuous integral with the same C₀: the discrete sum is a midpoint rule on a
    // lattice of spacing 2π/L, whose error is a few percent with 8 modes below roll-off.
    let continuous = p.rq_integral(p.prefactor(n)).sqrt();
    assert!((continuous / rq - 1.0).abs() < 0.05, "continuous {continuous:e} vs {rq:e}");
}

#[test]
fn rms_slope_matches_parseval_and_the_psd_integral() {
    let p = params(9);
    let n = 512;
    let m = map(&p, n);
    let (k, h) = (n, L / n as f64);
    // Mean squared forward differences over one period (the neighbour of the last sample is
    // the first).
    let mut sum = 0.0;
    for i in 0..k {
        for j in 0..k {
            let (i1, j1) = ((i + 1) % k, (j + 1) % k);
            sum += ((m.at(i1, j) - m.at(i, j)) / h).powi(2) + ((m.at(i, j1) - m.at(i, j)) / h).powi(2);
        }
    }
    let fd = sum / (k * k) as f64;
    // Parseval: Σ_q |ẑ_q|² (2 sin(q_x h/2)/h)² + (…q_y…)² with |ẑ_q|² = C(q) (2π/L)².
    let (c0, dq) = (p.prefactor(n), 2.0 * PI / L);
    let mut parseval = 0.0;
    let hi = (k as i64 - 1) / 2;
    for a in -hi..=hi {
        for b in -hi..=hi {
            let (qx, qy) = (dq * a as f64, dq * b as f64);
            let c = c0 * p.shape((qx * qx + qy * qy).sqrt()) * dq * dq;
            parseval += c * (4.0 * (qx * h / 2.0).sin().powi(2) + 4.0 * (qy * h / 2.0).sin().powi(2)) / (h * h);
        }
    }
    assert!((fd / parseval - 1.0).abs() < 1e-10, "fd {fd:e} vs Parseval {parseval:e}");
    // The continuous moment: lattice sum error plus the finite-difference factor
    // (sin(qh/2)/(qh/2))² ≥ 0.994 at q_s = 8 × 2π/(64 h): within 5 %.
    let continuous = p.slope_integral(c0);
    assert!((fd / continuous - 1.0).abs() < 0.05, "fd {fd:e} vs integral {continuous:e}");
    // HeightMap::stats measures the same slope (over the same pairs, across the period's edge).
    let st = m.stats().rms_slope;
    assert!((st / fd.sqrt() - 1.0).abs() < 1e-12);
}

#[test]
fn bad_parameters_are_named() {
    let mut p = params(1);
    p.hurst = 1.2;
    let e = HeightMap::generate(&SurfaceKind::Spectral(p), 33).unwrap_err().to_string();
    assert!(e.contains("hurst"), "{e}");
    let mut p = params(1);
    p.rolloff = 2.0 * L;
    let e = HeightMap::generate(&SurfaceKind::Spectral(p), 33).unwrap_err().to_string();
    assert!(e.contains("rolloff"), "{e}");
}
