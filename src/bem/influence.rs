//! Free boundary: an isolated patch on an infinite elastic half-space by DC-FFT.
//!
//! The deflection at cell centre i from piecewise-constant pressures p_j on rectangular cells
//! 2a × 2b is the discrete linear convolution u_i = Σ_j K(x_i - x_j) p_j with the influence
//! coefficient of a uniform unit pressure on one cell (Love 1929, "The stress produced in a
//! semi-infinite solid by pressure on part of the boundary", Phil. Trans. A 228; Johnson,
//! Contact Mechanics, eq. 3.25):
//!
//!   K(x, y) = 1/(π E*) ∫∫_cell dx' dy' / √((x-x')² + (y-y')²)
//!           = 1/(π E*) [f(x+a, y+b) - f(x-a, y+b) - f(x+a, y-b) + f(x-a, y-b)],
//!   f(X, Y) = X asinh(Y/|X|) + Y asinh(X/|Y|)   (a term is 0 where its X or Y is 0),
//! with the differences of asinh paired without cancellation far from the cell.
//!
//! The linear convolution is computed exactly by a cyclic one on a zero-padded grid of at least
//! (2N - 1) per side (DC-FFT: Liu, Wang & Liu 2000, "A versatile method of discrete
//! convolution and FFT (DC-FFT) for contact analyses", Wear 243).
//!
//! Plane strain (one row): the half-plane deflection is defined up to a constant; the datum is
//! a point at distance `datum` (the block depth L of the FE model) from the load, so that
//!   K(x) = 2/(π E*) [2a ln(datum) - F(x+a) + F(x-a)],   F(t) = t ln|t| - t
//! (Flamant; Johnson, Contact Mechanics, eq. 2.19b integrated over a cell).

use super::fft::{smooth_size, Convolver};
use super::Influence;
use crate::error::Result;
use std::f64::consts::PI;

/// X [asinh(Y₁/|X|) - asinh(Y₂/|X|)], 0 when X = 0. For Y₁, Y₂ of one sign the difference is
/// asinh((Y₁ - Y₂)(Y₁ + Y₂) / (Y₁ r₂ + Y₂ r₁)), r = √(X² + Y²) (from asinh u - asinh v =
/// asinh(u √(1+v²) - v √(1+u²))): no cancellation, and Y₁ - Y₂ rounds alike in every pair.
fn pair(x: f64, y1: f64, y2: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    if y1 * y2 <= 0.0 {
        return x * ((y1 / x.abs()).asinh() - (y2 / x.abs()).asinh());
    }
    let (r1, r2) = (y1.hypot(x), y2.hypot(x));
    let sign = y1.signum();
    let (a1, a2) = (y1.abs(), y2.abs());
    sign * x * ((a1 - a2) * (a1 + a2) / (a1 * r2 + a2 * r1)).asinh()
}

/// Deflection at (x, y) from a unit pressure on the rectangle |x'| ≤ a, |y'| ≤ b.
pub fn love_coefficient(x: f64, y: f64, a: f64, b: f64, e_star: f64) -> f64 {
    let (xp, xm, yp, ym) = (x + a, x - a, y + b, y - b);
    (pair(xp, yp, ym) - pair(xm, yp, ym) + pair(yp, xp, xm) - pair(ym, xp, xm)) / (PI * e_star)
}

/// Plane-strain deflection at x from a unit pressure on |x'| ≤ a, datum at distance `datum`.
pub fn strip_coefficient(x: f64, a: f64, e_star: f64, datum: f64) -> f64 {
    let f = |t: f64| if t == 0.0 { 0.0 } else { t * t.abs().ln() - t };
    2.0 / (PI * e_star) * (2.0 * a * datum.ln() - f(x + a) + f(x - a))
}

/// Padded FFT size for a linear convolution of n points (1 stays 1).
pub fn padded(n: usize) -> usize {
    if n == 1 {
        1
    } else {
        smooth_size(2 * n - 1)
    }
}

/// Free-boundary compliance of a rows × cols patch of cells h_r × h_c. A single row is the
/// plane-strain profile with its datum at `datum`.
pub fn free(rows: usize, cols: usize, hr: f64, hc: f64, e_star: f64, datum: f64) -> Result<Influence> {
    let (pr, pc) = (padded(rows), padded(cols));
    let mut conv = Convolver::new(pr, pc, rows, cols)?;
    let mut kernel = vec![0.0; pr * pc];
    let offset = |k: usize, n: usize, p: usize| -> Option<f64> {
        if k < n {
            Some(k as f64)
        } else if k + n > p {
            Some(k as f64 - p as f64)
        } else {
            None
        }
    };
    for r in 0..pr {
        let Some(dr) = offset(r, rows, pr) else { continue };
        for c in 0..pc {
            let Some(dc) = offset(c, cols, pc) else { continue };
            kernel[r * pc + c] = if rows == 1 {
                strip_coefficient(dc * hc, 0.5 * hc, e_star, datum)
            } else {
                love_coefficient(dr * hr, dc * hc, 0.5 * hr, 0.5 * hc, e_star)
            };
        }
    }
    let diagonal = kernel[0];
    conv.set_kernel(&kernel)?;
    let cell_area = if rows == 1 { hc } else { hr * hc };
    Ok(Influence { conv, diagonal, cell_area })
}
