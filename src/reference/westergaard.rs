//! Westergaard (1939) contact of a rigid flat with an elastic sinusoidal profile
//! z = h cos(2π x / λ) in plane strain (Johnson, Contact Mechanics, 1985, §13.2):
//! full contact at the mean pressure p* = π E* h / λ; below it, contact on |x| < a per period
//! with p̄ = p* sin²(π a / λ) and
//!   p(x) = 2 p̄ cos(π x/λ) / sin²(π a/λ) · (sin²(π a/λ) - sin²(π x/λ))^(1/2).

use std::f64::consts::PI;

/// Mean pressure of full contact p* (Pa) for amplitude h and wavelength λ.
pub fn full_contact_pressure(e_star: f64, amplitude: f64, wavelength: f64) -> f64 {
    PI * e_star * amplitude / wavelength
}

/// Contact half-width a (m) at mean pressure p̄ ≤ p*.
pub fn half_width(mean_pressure: f64, p_star: f64, wavelength: f64) -> f64 {
    wavelength / PI * (mean_pressure / p_star).min(1.0).sqrt().asin()
}

/// Pressure at x (|x| ≤ λ/2 from a crest) for mean pressure p̄ < p*.
pub fn pressure(x: f64, mean_pressure: f64, p_star: f64, wavelength: f64) -> f64 {
    let sa2 = mean_pressure / p_star;
    let sx = (PI * x / wavelength).sin();
    let inside = sa2 - sx * sx;
    if inside <= 0.0 {
        0.0
    } else {
        2.0 * mean_pressure * (PI * x / wavelength).cos().abs() / sa2 * inside.sqrt()
    }
}
