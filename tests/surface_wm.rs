//! The Weierstrass-Mandelbrot surface of docs/theory.md, the W-M surface: scaling of the prefactor, seeds, the
//! M = 1 extrusion, agreement of the separable grid evaluation with direct summation, and the
//! recovery of the fractal dimension from generated profiles.

use roughcontact::surface::{estimate, HeightMap, RidgeIndexing, SurfaceKind, WmParams, WmSurface};

fn wm(p: &WmParams, n: usize) -> HeightMap {
    HeightMap::generate(&SurfaceKind::Wm(p.clone()), n).unwrap()
}

#[test]
fn thesis_defaults_give_f_max_4() {
    // docs/theory.md, the W-M surface: L = 1e-6, L_s = 1.5e-7, γ = 1.5 → f_max = floor(ln(6.667)/ln 1.5) = floor(4.679) = 4.
    assert_eq!(WmParams::default().f_max(), 4);
    let p = WmParams { cutoff: 1e-6 / 1.5f64.powi(3), ..Default::default() };
    assert_eq!(p.f_max(), 3, "L/L_s = γ^3 exactly must give f_max = 3 despite round-off");
}

#[test]
fn doubling_g_scales_heights_by_2_pow_d_minus_2() {
    for &d in &[2.3, 2.6] {
        let p1 = WmParams { fractal_dimension: d, ridges: 5, ..Default::default() };
        let p2 = WmParams { roughness: 2.0 * p1.roughness, ..p1.clone() };
        let (a, b) = (wm(&p1, 30), wm(&p2, 30));
        let factor = 2f64.powf(d - 2.0);
        let scale = a.z.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for (za, zb) in a.z.iter().zip(&b.z) {
            assert!((zb - factor * za).abs() <= 1e-12 * scale, "{zb} vs {factor} * {za}");
        }
    }
}

#[test]
fn heights_scale_with_the_prefactor() {
    // z = L (G/L)^(D-2) (ln γ / M)^(1/2) Σ(...): the sum depends on x/L, y/L, γ, D, M and the
    // phases only. Scaling L and L_s by s (same f_max, same phases) at scaled points scales
    // every height by the ratio of prefactors, s^(3-D).
    let p1 = WmParams { fractal_dimension: 2.45, ridges: 4, ..Default::default() };
    let s = 3.0;
    let p2 = WmParams { length: s * p1.length, cutoff: s * p1.cutoff, ..p1.clone() };
    assert_eq!(p1.f_max(), p2.f_max());
    let ratio = p2.prefactor() / p1.prefactor();
    assert!((ratio - s.powf(3.0 - 2.45)).abs() < 1e-12 * ratio);
    let (a, b) = (wm(&p1, 20), wm(&p2, 20));
    let scale = a.z.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for (za, zb) in a.z.iter().zip(&b.z) {
        assert!((zb / ratio - za).abs() <= 1e-12 * scale);
    }
    // The prefactor itself, by hand for the thesis values D = 2.4, G = 1.36e-11, L = 1e-6, γ = 1.5, M = 1.
    let p = WmParams::default();
    let by_hand = 1e-6 * (1.36e-11f64 / 1e-6).powf(0.4) * 1.5f64.ln().sqrt();
    assert!((p.prefactor() - by_hand).abs() < 1e-13 * by_hand, "D - 2 = 0.4 differs from 2.4 - 2.0 by round-off");
}

#[test]
fn separable_grid_equals_direct_summation() {
    let p = WmParams { fractal_dimension: 2.35, ridges: 7, cutoff: 1e-8, seed: 42, ..Default::default() };
    let s = WmSurface::new(&p).unwrap();
    let map = wm(&p, 17);
    let xs = map.coords();
    let scale = map.z.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for i in 0..17 {
        for j in 0..17 {
            assert!((map.at(i, j) - s.height(xs[i], xs[j])).abs() <= 1e-12 * scale);
        }
    }
}

#[test]
fn one_phase_per_ridge_and_frequency_from_the_seed() {
    let p = WmParams { ridges: 3, seed: 7, ..Default::default() };
    let a = WmSurface::new(&p).unwrap();
    assert_eq!(a.phases().len(), 3 * (p.f_max() + 1));
    assert!(a.phases().iter().all(|&f| (0.0..2.0 * std::f64::consts::PI).contains(&f)));
    let thesis = WmSurface::new(&WmParams { indexing: RidgeIndexing::FromZero, ..p.clone() }).unwrap();
    assert_eq!(thesis.phases().len(), 4 * (p.f_max() + 1), "m = 0..M has M + 1 ridges");
    // Same seed: identical surface. Another seed: different.
    assert_eq!(wm(&p, 25).z, wm(&p, 25).z);
    let other = wm(&WmParams { seed: 8, ..p.clone() }, 25);
    let diff = wm(&p, 25).z.iter().zip(&other.z).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(diff > 1e-3 * wm(&p, 25).stats().rq, "another seed must change the surface");
}

#[test]
fn one_ridge_varies_in_x_only() {
    for seed in 0..3 {
        let map = wm(&WmParams { ridges: 1, seed, ..Default::default() }, 40);
        assert!(map.y_variation() <= 1e-14, "y variation {}", map.y_variation());
        assert!(map.is_extruded_in_y());
        assert!(map.stats().rq > 1e-10, "the surface is not trivially flat");
    }
    let multi = wm(&WmParams { ridges: 3, ..Default::default() }, 40);
    assert!(!multi.is_extruded_in_y());
}

#[test]
fn statistics_of_a_known_surface() {
    // The paraboloid z = -r²/(2R) on an odd grid has its apex on a grid point: peak z_max = 0.
    let map = HeightMap::generate(&SurfaceKind::Paraboloid { radius: 1e-5, length: 1e-6 }, 21).unwrap();
    let st = map.stats();
    assert_eq!(st.z_max, 0.0);
    // Corner: r² = 2 (L/2)² → z = -(0.5e-12)/(2e-5) = -2.5e-8.
    assert!((st.z_min + 2.5e-8).abs() < 1e-20);
    assert!(st.rq > 0.0 && st.ra > 0.0 && st.ra <= st.rq, "Ra <= Rq always");
    let flat = HeightMap::generate(&SurfaceKind::Flat { length: 1e-6 }, 5).unwrap().stats();
    assert_eq!((flat.rq, flat.ra, flat.rms_slope), (0.0, 0.0, 0.0));
    // A linear ramp z = a x has rms slope: forward differences give exactly a in x and 0 in y,
    // over n(n-1) pairs each → sqrt(a²) = a.
    let n = 6;
    let ramp = HeightMap::closed(1.0, n, (0..n * n).map(|k| 0.3 * (k / n) as f64 / (n - 1) as f64).collect());
    assert!((ramp.stats().rms_slope - 0.3).abs() < 1e-14);
}

/// Structure-function estimate of D (see `surface::estimate`), averaged over 8 seeds and 4
/// profiles each, for M = 10, L/L_s = 1000 (f_max = 17), profiles of 8192 points, lags from
/// L_s to L/20. Tolerance ±0.05 (the issue's); observed: D = 2.3 → 2.326, D = 2.5 → 2.498.
#[test]
fn fractal_dimension_is_recovered() {
    for &d in &[2.3, 2.5] {
        let mut sum = 0.0;
        let seeds = 8;
        for seed in 0..seeds {
            let p = WmParams { fractal_dimension: d, ridges: 10, cutoff: 1e-9, seed, ..Default::default() };
            let s = WmSurface::new(&p).unwrap();
            let npts = 8192;
            let dx = p.length / npts as f64;
            let xs: Vec<f64> = (0..npts).map(|i| i as f64 * dx).collect();
            let profiles: Vec<Vec<f64>> = (0..4).map(|k| s.grid(&xs, &[p.length * (0.1 + 0.2 * k as f64)])).collect();
            sum += estimate::dimension_from_profiles(&profiles, dx, 8, 400).unwrap();
        }
        let est = sum / seeds as f64;
        assert!((est - d).abs() < 0.05, "D = {d}: estimated {est}");
    }
}
