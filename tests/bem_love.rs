//! Love's (1929) uniform-pressure influence on a rectangle (Johnson, Contact Mechanics, eq. 3.25)
//! against the BEM's coefficients and its DC-FFT convolution.

use roughcontact::bem::influence::{free, love_coefficient};
use roughcontact::reference::love::{rectangle_deflection, square_centre_deflection};

const E_STAR: f64 = 1e11;

#[test]
fn printed_form_gives_the_square_centre_value() {
    // u(0,0) = 8 ln(1+√2) p a / (π E*) (Johnson §3.4): to round-off.
    let (a, p) = (2e-6, 3e8);
    let u = rectangle_deflection(0.0, 0.0, a, a, p, E_STAR);
    assert!((u / square_centre_deflection(a, p, E_STAR) - 1.0).abs() < 1e-14);
}

/// Largest relative difference between the two forms over points up to `reach` cells away.
fn worst_difference(reach: i32) -> f64 {
    let (a, b) = (0.5e-6, 0.75e-6);
    let mut worst: f64 = 0.0;
    for i in -reach..=reach {
        for j in [-reach, -5, -1, 0, 1, 2, 9, reach] {
            let (x, y) = (i as f64 * 1e-6 + 0.13e-6, j as f64 * 1.5e-6);
            let u = love_coefficient(x, y, a, b, E_STAR);
            let v = rectangle_deflection(x, y, a, b, 1.0, E_STAR);
            worst = worst.max((u / v - 1.0).abs());
        }
    }
    worst
}

#[test]
fn cell_coefficients_match_the_printed_form() {
    // Two different closed forms of the same integral (asinh corners vs Johnson's logs):
    // 1e-12 out to 80 cells (both keep the round-off near ε r/h).
    let worst = worst_difference(80);
    assert!(worst < 1e-12, "worst relative difference {worst:e}");
}

#[test]
fn dc_fft_of_a_uniform_block_is_love_for_the_block() {
    // Superposition is exact: a uniform pressure on a block of 10 × 6 cells inside a free
    // 32 × 24 patch deflects the surface as Love's rectangle of the block's size (1e-12 of max u).
    let (rows, cols, hr, hc, p) = (32, 24, 1e-6, 0.5e-6, 2e8);
    let mut op = free(rows, cols, hr, hc, E_STAR, 1.0).unwrap();
    let mut pressure = vec![0.0; rows * cols];
    let (r0, r1, c0, c1) = (5, 15, 8, 14);
    for r in r0..r1 {
        for c in c0..c1 {
            pressure[r * cols + c] = p;
        }
    }
    let mut u = vec![0.0; rows * cols];
    op.conv.apply(&pressure, &mut u).unwrap();
    let (xc, yc) = (0.5 * (r0 + r1 - 1) as f64 * hr, 0.5 * (c0 + c1 - 1) as f64 * hc);
    let (a, b) = (0.5 * (r1 - r0) as f64 * hr, 0.5 * (c1 - c0) as f64 * hc);
    let mut worst: f64 = 0.0;
    let mut umax: f64 = 0.0;
    for r in 0..rows {
        for c in 0..cols {
            let exact = rectangle_deflection(r as f64 * hr - xc, c as f64 * hc - yc, a, b, p, E_STAR);
            worst = worst.max((u[r * cols + c] - exact).abs());
            umax = umax.max(exact);
        }
    }
    assert!(worst / umax < 1e-12, "worst {:e} of max u", worst / umax);
}
