//! Love (1929): normal surface deflection of an elastic half-space under a uniform pressure p on
//! the rectangle |x'| ≤ a, |y'| ≤ b, in the printed form of Johnson, Contact Mechanics (1985),
//! eq. 3.25:
//!
//!   u(x, y) = p/(π E*) { (x+a) ln[((y+b) + r₊₊)/((y-b) + r₊₋)] + (y+b) ln[((x+a) + r₊₊)/((x-a) + r₋₊)]
//!                      + (x-a) ln[((y-b) + r₋₋)/((y+b) + r₋₊)] + (y-b) ln[((x-a) + r₋₋)/((x+a) + r₊₋)] },
//!   r_±± = √((x ± a)² + (y ± b)²).
//!
//! Each ln(v + √(v² + w²)) with v < 0 is evaluated as ln(w² / (√(v² + w²) - v)) (no cancellation).
//! At the centre of a square (a = b): u = 8 ln(1 + √2) p a / (π E*) ≈ 2.24 p a / E*.

use std::f64::consts::PI;

/// ln(v + √(v² + w²)), stable for v < 0.
fn ln_plus(v: f64, w: f64) -> f64 {
    let r = v.hypot(w);
    if v >= 0.0 {
        (v + r).ln()
    } else {
        (w * w / (r - v)).ln()
    }
}

/// c · ln(num / den) with 0 when c = 0 (the logarithm may then be singular).
fn term(c: f64, num: f64, den: f64) -> f64 {
    if c == 0.0 {
        0.0
    } else {
        c * (num - den)
    }
}

/// Deflection (m) at (x, y) under pressure p (Pa) on the rectangle 2a × 2b centred at 0.
pub fn rectangle_deflection(x: f64, y: f64, a: f64, b: f64, pressure: f64, e_star: f64) -> f64 {
    let (xp, xm, yp, ym) = (x + a, x - a, y + b, y - b);
    let s = term(xp, ln_plus(yp, xp), ln_plus(ym, xp))
        + term(yp, ln_plus(xp, yp), ln_plus(xm, yp))
        + term(xm, ln_plus(ym, xm), ln_plus(yp, xm))
        + term(ym, ln_plus(xm, ym), ln_plus(xp, ym));
    pressure * s / (PI * e_star)
}

/// Deflection at the centre of a square of half-side a (m).
pub fn square_centre_deflection(a: f64, pressure: f64, e_star: f64) -> f64 {
    8.0 * (1.0 + 2f64.sqrt()).ln() * pressure * a / (PI * e_star)
}
