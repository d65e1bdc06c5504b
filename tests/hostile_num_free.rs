//! Free vibration at small and extreme amplitudes (issue 14): Ω₀(u₀) continuous through the
//! equilibrium, right to 1e-10 there, and a typed error (naming u0) where the orbit overflows.

use roughcontact::dynamics::free::{
    lindstedt_series, natural_frequency, orbit, period_by_integration, series_amplitude,
};
use roughcontact::dynamics::model::taylor_coefficients;

const EXPONENTS: [f64; 6] = [0.3, 0.6914, 1.0, 1.5372, 2.1092, 4.0];

/// Ω₀ = 1 + ω₂u₀² + ω₃u₀³, derived here independently of the library by Lindstedt-Poincaré
/// for u'' + u + α₂u² + α₃u³ = 0 with u(0) = u₀ at every order: ω₂ = 3α₃/8 - 5α₂²/12 (Nayfeh &
/// Mook 1979, §4.1) and ω₃ = 2α₂ω₂/3 (u₀ = A - α₂A²/3 + O(A³), A the first-harmonic amplitude).
fn series(n: f64, u0: f64) -> f64 {
    let (a2, a3) = taylor_coefficients(n);
    let w2 = 3.0 * a3 / 8.0 - 5.0 * a2 * a2 / 12.0;
    1.0 + w2 * u0 * u0 + 2.0 * a2 * w2 / 3.0 * u0.powi(3)
}

#[test]
fn every_small_amplitude_has_a_frequency_close_to_the_series() {
    // |u₀| from 1e-16 to 3e-4, both signs: Ω₀ exists and equals the series to 1e-12 + the
    // series' own truncation error, bounded by 10 ((n-1)... ) |u₀|⁴ (the next term is O(u₀⁴)
    // with a coefficient of size α₂⁴ + |α₃|² + |α₄| ≤ 10 for these exponents).
    for n in EXPONENTS {
        let (a2, _) = taylor_coefficients(n);
        let c4 = 10.0 * (1.0 + a2.abs()).powi(4);
        for k in 0..=50 {
            let mag = 10f64.powf(-16.0 + k as f64 * (16.0 - 3.5229) / 50.0); // 1e-16 .. 3e-4
            for u0 in [mag, -mag] {
                let w = natural_frequency(n, u0).unwrap_or_else(|e| panic!("n = {n}, u0 = {u0}: {e}"));
                let tol = 1e-12 + c4 * u0.powi(4);
                assert!((w - series(n, u0)).abs() < tol, "n = {n}, u0 = {u0:e}: {w} vs series {}", series(n, u0));
            }
        }
    }
}

#[test]
fn continuous_through_the_switch_to_the_series() {
    // Just below and just above the switch amplitude the two methods meet to 1e-13 (the
    // quadrature's accuracy), on both sides of the equilibrium; and at u₀ = 0, Ω₀ = 1 exactly.
    for n in EXPONENTS {
        let s = series_amplitude(n);
        for sign in [1.0, -1.0] {
            let below = natural_frequency(n, sign * s * (1.0 - 1e-9)).unwrap();
            let above = natural_frequency(n, sign * s * (1.0 + 1e-9)).unwrap();
            assert!((below - above).abs() < 1e-13, "n = {n}: series {below} vs quadrature {above}");
        }
        assert_eq!(natural_frequency(n, 0.0).unwrap(), 1.0);
        let w = natural_frequency(n, 1e-300).unwrap();
        assert_eq!(w, 1.0, "n = {n}");
    }
}

#[test]
fn library_series_matches_the_derivation_and_turning_points_are_consistent() {
    // The library's series equals the one derived above (to rounding), and its other turning
    // point has the energy of u₀: V(u_other) = V(u₀) to O(u₀⁵), i.e. 1e-20 relative at 1e-5.
    for n in EXPONENTS {
        for u0 in [1e-5, -1e-5, 3e-7] {
            let (w, other) = lindstedt_series(n, u0);
            assert!((w - series(n, u0)).abs() < 1e-15);
            let o = orbit(n, u0).unwrap();
            assert!(o.u_low < 0.0 && o.u_high > 0.0 && !o.contact_loss);
            assert!(other == o.u_low || other == o.u_high);
            // The quadrature at 30 u₀ (above the switch) finds the other turning point by
            // Brent; the series' is within O(u₀⁴) of it.
            let big = 30.0 * u0;
            let ob = orbit(n, big).unwrap();
            let (_, other_b) = lindstedt_series(n, big);
            let brent_other = if big > 0.0 { ob.u_low } else { ob.u_high };
            let (a2, _) = taylor_coefficients(n);
            assert!(
                (other_b - brent_other).abs() < 10.0 * (1.0 + a2.abs()).powi(3) * big.powi(4) + 1e-18,
                "n = {n}, u0 = {big}: series {other_b} vs Brent {brent_other}"
            );
        }
    }
}

#[test]
fn quadrature_matches_the_integrator_at_moderate_small_amplitude() {
    // A high-precision reference independent of the quadrature: the integrator at rtol 1e-12
    // (its period is good to ~1e-11 relative here, tests/dynamics_free.rs) at u₀ = ±1e-3, ±1e-2.
    for n in [0.6914, 1.5372, 2.1092] {
        for u0 in [1e-3, -1e-3, 1e-2, -1e-2] {
            let o = orbit(n, u0).unwrap();
            let (t, _) = period_by_integration(n, u0, 1e-12).unwrap();
            assert!((t / o.period - 1.0).abs() < 1e-9, "n = {n}, u0 = {u0}: {} vs {t}", o.period);
        }
    }
}

#[test]
fn overflowing_amplitudes_are_a_clear_error() {
    for n in [0.6914, 1.5372, 4.0] {
        for u0 in [1e308, -1e308, 1e200, -1e305] {
            match orbit(n, u0) {
                Ok(o) => assert!(
                    o.omega0.is_finite() && o.omega0 > 0.0 && o.period.is_finite() && o.u_low.is_finite(),
                    "n = {n}, u0 = {u0}: {o:?}"
                ),
                Err(e) => {
                    let e = e.to_string();
                    assert!(e.contains("u0") && e.contains("overflow"), "{e}");
                }
            }
        }
        // Large but representable amplitudes still give a finite, positive frequency.
        let w = natural_frequency(n, 1e6).unwrap();
        assert!(w.is_finite() && w > 0.0);
    }
    assert!(orbit(1.5372, 1e308).is_err());
}
