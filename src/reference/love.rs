//! Love (1929): normal surface deflection of an elastic half-space under a uniform pressure p on
//! the rectangle |x'| ≤ a, |y'| ≤ b, in the printed form of Johnson, Contact Mechanics (1985),
//! eq. 3.25:
//!
//!   u(x, y) = p/(π E*) { (x+a) ln[((y+b) + r₊₊)/((y-b) + r₊₋)] + (y+b) ln[((x+a) + r₊₊)/((x-a) + r₋₊)]
//!                      + (x-a) ln[((y-b) + r₋₋)/((y+b) + r₋₊)] + (y-b) ln[((x-a) + r₋₋)/((x+a) + r₊₋)] },
//!   r_±± = √((x ± a)² + (y ± b)²).
//!
//! Each ln(v + √(v² + w²)) with v < 0 is evaluated as ln(w² / (√(v² + w²) - v)), and each ratio
//! of two such terms through ln_1p of its distance from 1 (no cancellation far from the load).
//! At the centre of a square (a = b): u = 8 ln(1 + √2) p a / (π E*) ≈ 2.24 p a / E*.

use std::f64::consts::PI;

/// w · ln[(v₁ + √(v₁² + w²)) / (v₂ + √(v₂² + w²))], with the ratio's distance from 1 formed
/// without cancellation when v₁ and v₂ have the same sign (0 when w = 0).
fn term(w: f64, v1: f64, v2: f64) -> f64 {
    if w == 0.0 {
        return 0.0;
    }
    let (r1, r2) = (v1.hypot(w), v2.hypot(w));
    let log = if v1 >= 0.0 && v2 >= 0.0 {
        ((v1 - v2) * (1.0 + (v1 + v2) / (r1 + r2)) / (v2 + r2)).ln_1p()
    } else if v1 < 0.0 && v2 < 0.0 {
        ((v2 - v1) * ((v1 + v2) / (r1 + r2) - 1.0) / (r1 - v1)).ln_1p()
    } else {
        mixed_log(v1, v2, w)
    };
    w * log
}

/// ln[(v₁ + r₁)/(v₂ + r₂)] for v₁, v₂ of opposite signs: with v₂ + r₂ = w²/(r₂ - v₂) the ratio
/// is (v₁ + r₁)(r₂ - v₂)/w², whose excess over 1 is a sum of terms of one sign.
fn mixed_log(v1: f64, v2: f64, w: f64) -> f64 {
    if v1 < v2 {
        return -mixed_log(v2, v1, w);
    }
    let (r1, r2, w2) = (v1.hypot(w), v2.hypot(w), w * w);
    let excess = v1 * r2 - r1 * v2 - v1 * v2 + (w2 * (v1 * v1 + v2 * v2) + v1 * v1 * v2 * v2) / (r1 * r2 + w2);
    (excess / w2).ln_1p()
}

/// Deflection (m) at (x, y) under pressure p (Pa) on the rectangle 2a × 2b centred at 0.
pub fn rectangle_deflection(x: f64, y: f64, a: f64, b: f64, pressure: f64, e_star: f64) -> f64 {
    let (xp, xm, yp, ym) = (x + a, x - a, y + b, y - b);
    let s = term(xp, yp, ym) + term(yp, xp, xm) + term(xm, ym, yp) + term(ym, xm, xp);
    pressure * s / (PI * e_star)
}

/// Deflection at the centre of a square of half-side a (m).
pub fn square_centre_deflection(a: f64, pressure: f64, e_star: f64) -> f64 {
    8.0 * (1.0 + 2f64.sqrt()).ln() * pressure * a / (PI * e_star)
}
