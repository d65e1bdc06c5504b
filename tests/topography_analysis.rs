//! Surface analysis against closed forms: Hurst exponents of spectrally synthesised self-affine
//! surfaces, Parseval for the PSD normalisation, Rq of a W-M surface, slope and curvature of
//! quadratics.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use roughcontact::surface::{HeightMap, SurfaceKind, WmParams};
use roughcontact::topography::analysis::{analyse, Options};
use roughcontact::topography::detrend::Detrend;
use roughcontact::topography::moments::moments;
use roughcontact::topography::psd::Window;
use roughcontact::topography::Topography;
use rustfft::num_complex::Complex;
use std::f64::consts::PI;

/// A periodic self-affine surface by spectral synthesis (Persson et al. 2005; Jacobs et al.
/// 2017): Fourier amplitudes √C(q) with C ∝ q^(-2(1+H)) for every q ≠ 0 of an n × n grid,
/// random phases made antisymmetric, φ(-q) = -φ(q), so that the inverse FFT is real and every
/// |h̃(q)| is exactly the power law.
fn self_affine(n: usize, hurst: f64, seed: u64) -> Topography {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let d = 1e-8;
    let l = n as f64 * d;
    let mut a = vec![Complex::new(0.0, 0.0); n * n];
    let u: Vec<f64> = (0..n * n).map(|_| 2.0 * PI * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64).collect();
    for k in 0..n {
        for m in 0..n {
            let fk = if k > n / 2 { k as f64 - n as f64 } else { k as f64 };
            let fm = if m > n / 2 { m as f64 - n as f64 } else { m as f64 };
            let q = 2.0 * PI / l * (fk * fk + fm * fm).sqrt();
            if q > 0.0 {
                let amp = q.powf(-(1.0 + hurst));
                let phase = u[k * n + m] - u[((n - k) % n) * n + (n - m) % n];
                a[k * n + m] = Complex::from_polar(amp, phase);
            }
        }
    }
    let mut planner = rustfft::FftPlanner::<f64>::new();
    let f = planner.plan_fft_inverse(n);
    a.chunks_exact_mut(n).for_each(|r| f.process(r));
    let mut col = vec![Complex::new(0.0, 0.0); n];
    for m in 0..n {
        (0..n).for_each(|k| col[k] = a[k * n + m]);
        f.process(&mut col);
        (0..n).for_each(|k| a[k * n + m] = col[k]);
    }
    let max = a.iter().map(|v| v.re.abs()).fold(0.0, f64::max);
    assert!(a.iter().all(|v| v.im.abs() <= 1e-9 * max), "antisymmetric phases give a real field");
    let z: Vec<f64> = a.iter().map(|v| v.re * 1e-12).collect();
    Topography::new(n, n, d, d, z).unwrap()
}

#[test]
fn hurst_exponent_of_spectral_synthesis_within_0_05() {
    for &h in &[0.3, 0.6, 0.9] {
        let t = self_affine(256, h, 7);
        // The synthesised surface is periodic: no window, mean removed (a Hann window on one
        // 256² realisation scatters H by about ±0.1, SurfaceTopography alike).
        let opts = Options { window: Window::None, detrend: Detrend::Mean, ..Options::default() };
        let a = analyse(&t, &opts).unwrap();
        let got = a.hurst.expect("a PSD fit");
        // Tolerance ±0.05: the acceptance of the issue (the default fit range 8π/L..π/(2d)).
        assert!((got - h).abs() <= 0.05, "H = {h}: fitted {got} (CI {:?})", a.hurst_ci);
        assert!((a.dimension.unwrap() - (3.0 - got)).abs() < 1e-15);
        let ci = a.hurst_ci.unwrap();
        assert!(ci[0] <= got && got <= ci[1]);
        let sf = a.hurst_structure.expect("a structure-function fit");
        eprintln!("H = {h}: PSD {got:.4} CI {ci:?}, structure function {:.4}", sf.hurst);
    }
}

#[test]
fn psd_integral_equals_rq_squared() {
    // Parseval: Σ C Δq_x Δq_y / (2π)² = <z²> = Rq² for zero-mean heights without a window;
    // tolerance 1e-10 relative (the issue's), round-off is ~1e-15.
    for (nx, ny, dx, dy) in [(64, 64, 1e-8, 1e-8), (50, 36, 1.3e-7, 3.1e-7)] {
        let mut t = self_affine(64, 0.7, 3);
        if nx != 64 || ny != 64 {
            let z: Vec<f64> = (0..nx * ny).map(|p| t.z[(p / ny) * 64 + p % ny] + 1e-9 * (p % 7) as f64).collect();
            t = Topography::new(nx, ny, dx, dy, z).unwrap();
        }
        let opts = Options { window: Window::None, detrend: Detrend::Mean, ..Options::default() };
        let a = analyse(&t, &opts).unwrap();
        let rq2 = a.moments.rq * a.moments.rq;
        assert!((a.psd_integral - rq2).abs() <= 1e-10 * rq2, "{nx}x{ny}: {} vs {rq2}", a.psd_integral);
    }
}

#[test]
fn rq_of_a_wm_surface_matches_its_closed_form() {
    // M = 1 ridge (x only), γ = 2, L/L_s = 2^5: every wave has a whole number of periods on the
    // N - 1 points of [0, L), where the cosines are orthogonal, so that
    // Rq² = C² Σ_f γ^(2(D-3)f) / 2 exactly (C the prefactor); tolerance 1e-12 (round-off).
    let p = WmParams { ridges: 1, gamma: 2.0, cutoff: 1e-6 / 32.0, fractal_dimension: 2.3, ..Default::default() };
    let n = 129;
    let map = HeightMap::generate(&SurfaceKind::Wm(p.clone()), n).unwrap();
    let m = n - 1;
    let z: Vec<f64> = (0..m * m).map(|k| map.at(k / m, k % m)).collect();
    let t = Topography::new(m, m, map.spacing(), map.spacing(), z).unwrap();
    let got = moments(&t).rq;
    let c = p.prefactor();
    let want = (0..=p.f_max())
        .map(|f| c * c * p.gamma.powf(2.0 * (p.fractal_dimension - 3.0) * f as f64) / 2.0)
        .sum::<f64>()
        .sqrt();
    assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
}

#[test]
fn slope_and_curvature_of_quadratics_are_exact() {
    // z = a x + b y: every forward difference is exact, rms slope = √(a² + b²).
    // z = (x² + y²)/(2R): central second differences are exact, rms curvature = ½ · 2/R = 1/R.
    let (nx, ny, dx, dy) = (30, 20, 1e-7, 2e-7);
    let (a, b, r) = (0.02, -0.03, 1e-5);
    let plane = (0..nx * ny).map(|p| a * (p / ny) as f64 * dx + b * (p % ny) as f64 * dy).collect();
    let m = moments(&Topography::new(nx, ny, dx, dy, plane).unwrap());
    assert!((m.rms_slope - (a * a + b * b).sqrt()).abs() < 1e-12 * m.rms_slope);
    assert!(m.rms_curvature.abs() < 1e-3, "a plane has no curvature: {}", m.rms_curvature);
    let bowl = (0..nx * ny)
        .map(|p| {
            let (x, y) = ((p / ny) as f64 * dx, (p % ny) as f64 * dy);
            (x * x + y * y) / (2.0 * r)
        })
        .collect();
    let m = moments(&Topography::new(nx, ny, dx, dy, bowl).unwrap());
    assert!((m.rms_curvature - 1.0 / r).abs() < 1e-6 / r, "{} vs {}", m.rms_curvature, 1.0 / r);
}
