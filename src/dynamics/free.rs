//! Free undamped vibration of the contact oscillator (thesis §3.4, `docs/theory.md` §3):
//!
//! ```text
//! u'' + g(u) = 0,   g(u) = (1/n)[(1+u)_+^n - 1],
//! energy  E = u'²/2 + V(u),  V(u) = [(1+u)^(n+1) - 1 - (n+1)u] / (n(n+1))   (u ≥ -1),
//!                            V(u) = 1/(n+1) - (u+1)/n                          (u < -1),
//! ```
//!
//! (n times the thesis's eq. 3.37). Given n and the initial displacement u₀ (at rest), computed:
//! the turning points u_lo < 0 < u_hi of the orbit (one is u₀, the other by Brent's method on
//! V(u) = V(u₀)), the period τ₀ = 2∫ du/√(2(E - V)) and Ω₀ = 2π/τ₀.
//!
//! Method: on [u_lo, u_hi] the substitution u = c + r sin θ (c, r the midpoint and half-width)
//! turns the two inverse-square-root endpoint singularities into a smooth integrand
//! r cos θ / √(2(E - V)); E - V is evaluated near each end from that end's turning point with
//! ln_1p/expm1 and the distance to it as r cos²θ/(1 ± sin θ), so there is no cancellation. The
//! θ-integral uses adaptive Gauss-Kronrod 7/15 (Piessens et al. 1983, QUADPACK `qk15`), which
//! also resolves the weak singularity of (1+u)^(n+1) at u = -1 when a turning point approaches it.
//!
//! Contact loss (beyond the thesis): the orbit through u₀ ≥ u_max = (n+1)^(1/n) - 1 (or through
//! any u₀ ≤ -1) leaves contact. Out of contact only the normalised static load acts, u'' = 1/n,
//! so the flight is ballistic: leaving u = -1 with speed v_c = √(2(E - 1/(n+1))) it lands after
//! 2 n v_c. The period is the contact time 2∫_{-1}^{u_hi} du/|u'| (substitutions
//! u = c + (u_hi-c) sin θ above the midpoint c and u = -1 + s² below it, which stays smooth as the
//! orbit grazes u = -1) plus that flight time. n = 1 in contact gives τ₀ = 2π exactly
//! (the integrand is identically 1 in θ).

use crate::dynamics::brent::brent;
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::dynamics::ode::{Direction, Dopri5, Event, Options};
use crate::dynamics::restoring::{exact_force as force, exact_potential as potential};
use crate::error::{require, Error, Result};
use std::f64::consts::{FRAC_PI_2, PI};

/// One free orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeOrbit {
    /// Exponent n.
    pub exponent: f64,
    /// Initial displacement u₀ (at rest).
    pub u0: f64,
    /// Lower turning point (below -1 when contact is lost).
    pub u_low: f64,
    /// Upper turning point.
    pub u_high: f64,
    /// E = V(u₀).
    pub energy: f64,
    /// The orbit leaves contact (reaches u < -1).
    pub contact_loss: bool,
    /// Time per period spent in contact (u ≥ -1).
    pub contact_time: f64,
    /// Time per period out of contact (0 without contact loss).
    pub flight_time: f64,
    /// τ₀ = contact_time + flight_time.
    pub period: f64,
    /// Ω₀ = 2π/τ₀.
    pub omega0: f64,
}

impl FreeOrbit {
    /// Half peak-to-peak amplitude A = (u_hi - u_lo)/2.
    pub fn amplitude(&self) -> f64 {
        (self.u_high - self.u_low) / 2.0
    }
}

/// V(x) - V(w) for x, w ≥ -1 with dx = x - w given exactly.
fn potential_drop(n: f64, w: f64, dx: f64) -> f64 {
    let m = n + 1.0;
    let base = 1.0 + w;
    if base > 2.0 * dx.abs() {
        (base.powf(m) * (m * (dx / base).ln_1p()).exp_m1() - m * dx) / (n * m)
    } else {
        (((1.0 + w + dx).max(0.0)).powf(m) - base.max(0.0).powf(m)) / (n * m) - dx / n
    }
}

fn check_exponent(n: f64) -> Result<()> {
    require(n.is_finite() && n > 0.0, "exponent", n, "the exponent n must be finite and > 0")
}

/// The free orbit through (u₀, 0) and its period.
pub fn orbit(n: f64, u0: f64) -> Result<FreeOrbit> {
    check_exponent(n)?;
    require(u0.is_finite(), "u0", u0, "the initial displacement must be finite")?;
    if u0 == 0.0 {
        // The equilibrium: the small-amplitude limit, τ₀ = 2π (ω_s is the linearised frequency).
        return Ok(FreeOrbit {
            exponent: n,
            u0,
            u_low: 0.0,
            u_high: 0.0,
            energy: 0.0,
            contact_loss: false,
            contact_time: 2.0 * PI,
            flight_time: 0.0,
            period: 2.0 * PI,
            omega0: 1.0,
        });
    }
    let e = potential(n, u0);
    let gap = |x: f64| potential(n, x) - e;
    // E - V(-1) ≥ 0 means contact loss; in closed form, V(u₀) - V(-1).
    let above_touch = if u0 > 0.0 {
        let r = u0 + 1.0;
        r.powf(n + 1.0) / (n * (n + 1.0)) - r / n
    } else {
        -(u0 + 1.0) / n
    };
    let (u_low, u_high) = if u0 > 0.0 {
        let lo = if above_touch >= 0.0 {
            -1.0 - n * above_touch // the flight's apex: V is linear out of contact
        } else {
            brent(gap, -1.0, 0.0, -above_touch, -e, 0.0)
        };
        (lo, u0)
    } else {
        let mut x = 1.0;
        while gap(x) <= 0.0 {
            x *= 2.0;
            if x > 1e150 {
                return Err(Error::Numerical {
                    context: "free::orbit".into(),
                    detail: format!("no upper turning point for u0 = {u0}"),
                });
            }
        }
        (u0, brent(gap, 0.0, x, -e, gap(x), 0.0))
    };
    let contact_loss = above_touch >= 0.0;
    let (contact_time, flight_time) = if !contact_loss {
        (2.0 * full_orbit_integral(n, u_low, u_high)?, 0.0)
    } else {
        let vc = (2.0 * above_touch.max(0.0)).sqrt();
        (2.0 * touching_integral(n, u_high, above_touch.max(0.0))?, 2.0 * n * vc)
    };
    let period = contact_time + flight_time;
    Ok(FreeOrbit {
        exponent: n,
        u0,
        u_low,
        u_high,
        energy: e,
        contact_loss,
        contact_time,
        flight_time,
        period,
        omega0: 2.0 * PI / period,
    })
}

/// Ω₀(u₀).
pub fn natural_frequency(n: f64, u0: f64) -> Result<f64> {
    Ok(orbit(n, u0)?.omega0)
}

/// ∫_a^b du/√(2(E - V)) with turning points a, b in contact, via u = c + r sin θ.
fn full_orbit_integral(n: f64, a: f64, b: f64) -> Result<f64> {
    let r = (b - a) / 2.0;
    let (ga, gb) = (force(n, a).abs(), force(n, b).abs());
    let f = |th: f64| {
        let (s, co) = th.sin_cos();
        let (drop, g_end) = if th >= 0.0 {
            // u = b - d, d = r(1 - sin θ): V(b) - V(u).
            let d = r * co * co / (1.0 + s);
            (potential_drop(n, b - d, d), gb)
        } else {
            let d = r * co * co / (1.0 - s);
            (potential_drop(n, a + d, -d), ga)
        };
        if drop > 0.0 {
            r * co / (2.0 * drop).sqrt()
        } else {
            (r / g_end).sqrt() // the limit at the turning point
        }
    };
    integrate(f, -FRAC_PI_2, FRAC_PI_2, QUAD_TOL)
}

/// ∫_{-1}^b du/√(2(E - V)) with E - V(-1) = `above` ≥ 0, split at c = (b-1)/2: on [c, b]
/// u = c + (b-c) sin θ removes the turning-point singularity; on [-1, c] u = -1 + s² removes the
/// one at u = -1 when the orbit grazes it (above = 0) and makes the near-grazing integrand
/// smooth, with E - V(u) = above - (w^(n+1)/(n(n+1)) - w/n), w = 1 + u = s², in closed form.
fn touching_integral(n: f64, b: f64, above: f64) -> Result<f64> {
    let m = n + 1.0;
    let c = (b - 1.0) / 2.0;
    let r = b - c;
    let gb = force(n, b);
    let upper = |th: f64| {
        let (s, co) = th.sin_cos();
        let d = r * co * co / (1.0 + s);
        let drop = potential_drop(n, b - d, d);
        if drop > 0.0 {
            r * co / (2.0 * drop).sqrt()
        } else {
            (r / gb).sqrt()
        }
    };
    let lower = |s: f64| {
        let w = s * s;
        let drop = above - (w.powf(m) / (n * m) - w / n);
        if drop > 0.0 {
            2.0 * s / (2.0 * drop).sqrt()
        } else {
            (2.0 * n).sqrt() // the grazing limit s → 0
        }
    };
    Ok(integrate(upper, 0.0, FRAC_PI_2, QUAD_TOL)? + integrate(lower, 0.0, (c + 1.0).sqrt(), QUAD_TOL)?)
}

/// Bound on |K15 - G7| per unit length of θ. K15's own error is far smaller (about
/// |K15 - G7|^1.5 for smooth pieces); pieces where it is not (near the non-analytic point u = -1)
/// need the tight bound. Ω₀ comes out to ≈1e-13 (checked against the
/// integrator in tests/dynamics_free.rs and bench::dynamics).
const QUAD_TOL: f64 = 1e-13;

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
fn gk15(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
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

/// The period of the free orbit through (u₀, 0) measured with the integrator: the time to the
/// next passage through u₀ at rest (the second turning point event u' = 0), with contact loss
/// and re-contact at u = -1 as switching events. Returns (period, RHS evaluations).
pub fn period_by_integration(n: f64, u0: f64, rtol: f64) -> Result<(f64, u64)> {
    check_exponent(n)?;
    require(u0.is_finite() && u0 != 0.0, "u0", u0, "must be finite and non-zero")?;
    let osc = Oscillator {
        exponent: n,
        damping_ratio: 0.0,
        excitation: Excitation::Force { amplitude: 0.0 },
        restoring: Restoring::Exact,
        omega: 1.0,
    };
    // Back at u₀ (a maximum if u₀ > 0, a minimum if u₀ < 0) u' changes sign the way it does at τ = 0⁺.
    let back = if u0 > 0.0 { Direction::Falling } else { Direction::Rising };
    let solver = Dopri5::new(Options { rtol, atol: rtol * 1e-2, ..Default::default() })
        .with_event(Event::new(|_t, y: &[f64]| y[1], back).terminal())
        .with_event(Event::new(|_t, y: &[f64]| y[0] + 1.0, Direction::Both).switching());
    // A generous bound: the quadrature's period is not used, only its order of magnitude.
    let t_max = 10.0 * orbit(n, u0)?.period + 10.0;
    let sol = solver.solve(&osc, 0.0, &[u0, 0.0], t_max)?;
    if sol.terminated_by != Some(0) {
        return Err(Error::NotConverged {
            method: "period_by_integration".into(),
            detail: format!("no return to u0 = {u0} before τ = {t_max}"),
        });
    }
    Ok((sol.t, sol.stats.rhs_evaluations))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_kronrod_is_exact_for_degree_22() {
        let (k, _) = gk15(&|x: f64| x.powi(22) + x.powi(21), -1.0, 1.0);
        assert!((k - 2.0 / 23.0).abs() < 1e-15);
    }

    #[test]
    fn potential_drop_matches_difference() {
        let n = 1.5372;
        for (w, dx) in [(0.3, 0.2), (-0.9, 0.5), (-0.99, 1.7), (0.5, -1.3)] {
            let direct = potential(n, w + dx) - potential(n, w);
            assert!((potential_drop(n, w, dx) - direct).abs() < 1e-14);
        }
    }
}
