//! Free vibration (docs/theory.md, the contact oscillator, thesis §3.4): u_max, Ω₀(u₀) by quadrature, against closed forms
//! and against the integrator.

use roughcontact::dynamics::free::{natural_frequency, orbit, period_by_integration};
use roughcontact::dynamics::model::taylor_coefficients;
use roughcontact::reference::oscillator::helmholtz_duffing_coefficient;
use roughcontact::reference::oscillator::u_max;
use roughcontact::reference::samples::{EXPONENTS, THESIS_TABLE_3_1};
use std::f64::consts::PI;

#[test]
fn thesis_table_3_1_u_max_to_4_digits() {
    // Source: thesis Table 3.1 (u_max printed to 4 decimals).
    for (n, printed) in THESIS_TABLE_3_1 {
        let u = u_max(n);
        assert!((u - printed).abs() <= 0.5e-4, "n = {n}: u_max = {u}, thesis {printed}");
    }
}

#[test]
fn linear_exponent_gives_unit_frequency() {
    // n = 1: V = u²/2, Ω₀ = 1 for every orbit in contact (-1 < u₀ ≤ u_max = 1).
    for i in 0..=40 {
        let u0 = -0.999 + 1.998 * i as f64 / 40.0;
        let w = natural_frequency(1.0, u0).unwrap();
        assert!((w - 1.0).abs() < 1e-12, "u0 = {u0}: Ω₀ - 1 = {:e}", w - 1.0);
    }
}

#[test]
fn linear_exponent_with_contact_loss_matches_closed_form() {
    // n = 1, u₀ > 1: in contact u = u₀ cos τ until u = -1 (time π/2 + asin(1/u₀) each way),
    // then a flight with u'' = 1 leaving at speed √(u₀² - 1): τ₀ = π + 2 asin(1/u₀) + 2√(u₀²-1).
    for u0 in [1.0 + 1e-6, 1.001, 1.3, 2.0, 5.0f64] {
        let exact = PI + 2.0 * (1.0 / u0).asin() + 2.0 * (u0 * u0 - 1.0).sqrt();
        let o = orbit(1.0, u0).unwrap();
        assert!(o.contact_loss);
        assert!((o.period - exact).abs() < 1e-10 * exact, "u0 = {u0}: {} vs {exact}", o.period);
    }
}

#[test]
fn small_amplitude_tends_to_helmholtz_duffing_coefficient() {
    // Lindstedt-Poincaré: (Ω₀ - 1)/A² → 3α₃/8 - 5α₂²/12 with A = (u_hi - u_lo)/2 the half
    // peak-to-peak amplitude; the remainder is O(A²), so A = 1e-2 is within 1 %.
    for n in EXPONENTS {
        let (a2, a3) = taylor_coefficients(n);
        let kappa = helmholtz_duffing_coefficient(a2, a3);
        for u0 in [1e-2, -1e-2] {
            let o = orbit(n, u0).unwrap();
            let a = o.amplitude();
            let measured = (o.omega0 - 1.0) / (a * a);
            assert!((measured / kappa - 1.0).abs() < 0.01, "n = {n}, u0 = {u0}: {measured} vs κ = {kappa}");
        }
    }
}

#[test]
fn quadrature_agrees_with_integrator_over_the_whole_range() {
    // The period from the integrator (rtol 1e-12; time to return to u₀ at rest) against the
    // quadrature, to 1e-9 relative, from near u₀ = -1 to within 1e-3 of u_max and beyond it
    // (contact loss: ballistic flight, integrated with switching events at u = -1).
    for n in EXPONENTS {
        let um = u_max(n);
        for u0 in [-0.999, -0.6, -0.1, 0.05, 0.4, um - 1e-3, um - 1e-6, um + 1e-6, um + 1e-3, um + 0.3] {
            let o = orbit(n, u0).unwrap();
            let (t, _) = period_by_integration(n, u0, 1e-12).unwrap();
            let rel = (t - o.period).abs() / o.period;
            assert!(rel < 1e-9, "n = {n}, u0 = {u0}: quadrature {} integrator {t} (rel {rel:e})", o.period);
            assert_eq!(o.contact_loss, u0 > um, "n = {n}, u0 = {u0}");
        }
    }
}

#[test]
fn frequency_trends_softening_and_hardening() {
    // docs/theory.md, the contact oscillator: Ω₀ falls with amplitude for n > 1 and rises for n < 1.
    assert!(natural_frequency(1.5372, 0.5).unwrap() < natural_frequency(1.5372, 0.2).unwrap());
    assert!(natural_frequency(1.5372, 0.2).unwrap() < 1.0);
    assert!(natural_frequency(0.6914, 0.5).unwrap() > natural_frequency(0.6914, 0.2).unwrap());
    assert!(natural_frequency(0.6914, 0.2).unwrap() > 1.0);
}

#[test]
fn hard_cases_error_or_answer() {
    // n ≤ 0 and non-finite input: a clear error naming the parameter.
    for n in [0.0, -1.0, f64::NAN] {
        let e = natural_frequency(n, 0.3).unwrap_err().to_string();
        assert!(e.contains("exponent"), "{e}");
    }
    assert!(natural_frequency(1.5, f64::INFINITY).unwrap_err().to_string().contains("u0"));
    // n → 1: continuous, no division by n - 1.
    for n in [1.0 - 1e-12, 1.0 + 1e-12, 1.0 + 1e-6] {
        let w = natural_frequency(n, 0.5).unwrap();
        assert!((w - 1.0).abs() < 1e-6, "n = {n}: {w}");
    }
    // u₀ ≤ -1: the mass starts at or beyond the contact-loss boundary; the orbit is the one
    // whose upper turning point is u_max (u₀ = -1) or beyond: a correct answer.
    let n = 1.5372;
    let at = orbit(n, -1.0).unwrap();
    assert!((at.u_high - u_max(n)).abs() < 1e-12 && at.flight_time == 0.0);
    assert!((at.omega0 - natural_frequency(n, u_max(n)).unwrap()).abs() < 1e-10);
    let below = orbit(n, -1.2).unwrap();
    assert!(below.contact_loss && below.omega0.is_finite());
    let (t, _) = period_by_integration(n, -1.2, 1e-12).unwrap();
    assert!((t / below.period - 1.0).abs() < 1e-9);
    // n < 1 near contact loss (g' singular at u = -1): finite, converged.
    let w = natural_frequency(0.6, u_max(0.6) - 1e-9).unwrap();
    assert!(w.is_finite() && w > 1.0);
}
