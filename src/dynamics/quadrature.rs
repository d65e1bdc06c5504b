//! Adaptive Gauss-Kronrod 7/15 quadrature of a smooth scalar function on [a, b]
//! (Piessens et al. 1983, QUADPACK `qk15`): ∫_a^b f is estimated on each piece by the
//! 15-point Kronrod rule, and |K15 - G7| (the embedded 7-point Gauss rule) is its error
//! indicator; pieces are bisected until the indicator meets the tolerance. Used by the free
//! vibration's period integrals ([`crate::dynamics::free`]).

use crate::error::{Error, Result};

/// Bound on |K15 - G7| per unit length of θ. K15's own error is far smaller (about
/// |K15 - G7|^1.5 for smooth pieces); pieces where it is not (near the non-analytic point u = -1)
/// need the tight bound. Ω₀ comes out to ≈1e-13 (checked against the
/// integrator in tests/dynamics_free.rs and bench::dynamics).
pub const QUAD_TOL: f64 = 1e-13;

// Gauss-Kronrod 7/15 nodes and weights (QUADPACK qk15), to the 33 digits QUADPACK prints them
// (kept as published; the compiler rounds them to the nearest f64).
#[allow(clippy::excessive_precision)]
const XGK: [f64; 8] = [
    0.991455371120812639206854697526329,
    0.949107912342758524526189684047851,
    0.864864423359769072789712788640926,
    0.741531185599394439863864773280788,
    0.586087235467691130294144845693013,
    0.405845151377397166906606412076961,
    0.207784955007898467600689403773245,
    0.0,
];
#[allow(clippy::excessive_precision)]
const WGK: [f64; 8] = [
    0.022935322010529224963732008058970,
    0.063092092629978553290700663189204,
    0.104790010322250183839876322541518,
    0.140653259715525918745189590510238,
    0.169004726639267902826583426598550,
    0.190350578064785409913256402421014,
    0.204432940075298892414161999234649,
    0.209482141084727828012999174891714,
];
/// 7-point Gauss weights at XGK[1], XGK[3], XGK[5], XGK[7].
#[allow(clippy::excessive_precision)]
const WG: [f64; 4] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
];

/// (Kronrod estimate, |Kronrod - Gauss|) on [a, b].
pub fn gk15(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let (c, h) = ((a + b) / 2.0, (b - a) / 2.0);
    let fc = f(c);
    let (mut k, mut g) = (WGK[7] * fc, WG[3] * fc);
    for j in 0..7 {
        let x = h * XGK[j];
        let s = f(c - x) + f(c + x);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// Adaptive Gauss-Kronrod: bisect until |K15 - G7| ≤ tol·(b-a)/(b0-a0) on every piece,
/// a conservative bound (the K15 error is far below |K15 - G7| for smooth pieces), or until
/// the difference is at the rounding level of the piece. At most 20 000 pieces (then an error).
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> Result<f64> {
    let width = b - a;
    let mut stack = vec![(a, b)];
    let mut total = 0.0;
    let mut pieces = 0;
    while let Some((lo, hi)) = stack.pop() {
        pieces += 1;
        if pieces > 20_000 {
            return Err(Error::NotConverged {
                method: "adaptive Gauss-Kronrod".into(),
                detail: format!("more than 20000 pieces on [{a}, {b}]"),
            });
        }
        let (k, err) = gk15(&f, lo, hi);
        if !k.is_finite() {
            return Err(Error::Numerical {
                context: "Gauss-Kronrod quadrature".into(),
                detail: format!("non-finite integrand on [{lo}, {hi}]"),
            });
        }
        if err <= tol * (hi - lo) / width || err <= 100.0 * f64::EPSILON * k.abs() {
            total += k;
        } else {
            let mid = (lo + hi) / 2.0;
            stack.push((lo, mid));
            stack.push((mid, hi));
        }
    }
    Ok(total)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_kronrod_is_exact_for_degree_22() {
        let (k, _) = gk15(&|x: f64| x.powi(22) + x.powi(21), -1.0, 1.0);
        assert!((k - 2.0 / 23.0).abs() < 1e-15);
    }
}
