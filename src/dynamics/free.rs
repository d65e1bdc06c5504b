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
//! r cos θ / √(2(E - V)); E - V is evaluated near each end from that end's turning point
//! ([`crate::dynamics::restoring::potential_difference`], a sum of two terms of one sign) and
//! the distance to it as r cos²θ/(1 ± sin θ), so there is no cancellation at any amplitude. The
//! θ-integral uses adaptive Gauss-Kronrod 7/15 ([`crate::dynamics::quadrature`]), which also
//! resolves the weak singularity of (1+u)^(n+1) at u = -1 when a turning point approaches it.
//!
//! Small amplitudes, |u₀| < [`series_amplitude`] (1e-4/max(1, |n-1|)): the Lindstedt-Poincaré
//! series Ω₀ = 1 + ω₂u₀² + ω₃u₀³ ([`lindstedt_series`]), whose truncation error there is below
//! 1e-15 and which is continuous through the equilibrium u₀ = 0 (Ω₀ = 1). Above it the
//! quadrature agrees with the series to 1e-13 (tests/hostile_num_free.rs).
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
use crate::dynamics::quadrature::{integrate, QUAD_TOL};
use crate::dynamics::restoring::{
    exact_force as force, exact_potential as potential, potential_difference, taylor_coefficients,
};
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

fn check_exponent(n: f64) -> Result<()> {
    require(n.is_finite() && n > 0.0, "exponent", n, "the exponent n must be finite and > 0")
}

/// Below this |u₀| Ω₀ comes from the Lindstedt-Poincaré series: there the series' truncation
/// error, of order ((n-1)u₀)⁴, is below 1e-15, while the quadrature keeps full accuracy down to it.
pub fn series_amplitude(n: f64) -> f64 {
    1e-4 / (n - 1.0).abs().max(1.0)
}

/// The Lindstedt-Poincaré series of the small-amplitude orbit through (u₀, 0) for
/// u'' + u + α₂u² + α₃u³ + ... = 0 (α₂ = (n-1)/2, α₃ = (n-1)(n-2)/6), expanded in u₀ itself
/// (u(0) = u₀ at every order): Ω₀ = 1 + ω₂u₀² + ω₃u₀³ + O(u₀⁴) with ω₂ = 3α₃/8 - 5α₂²/12
/// (the Helmholtz-Duffing coefficient; Nayfeh & Mook 1979, *Nonlinear Oscillations*, §4.1)
/// and ω₃ = 2α₂ω₂/3 = α₂α₃/4 - 5α₂³/18 (from u₀ = A - α₂A²/3 + O(A³), A the first-harmonic
/// amplitude), and the other turning point u(π) = -u₀ - (2α₂/3)u₀² - (4α₂²/9)u₀³ + O(u₀⁴).
/// Returns (Ω₀, other turning point).
pub fn lindstedt_series(n: f64, u0: f64) -> (f64, f64) {
    let (a2, a3) = taylor_coefficients(n);
    let w2 = 3.0 * a3 / 8.0 - 5.0 * a2 * a2 / 12.0;
    let w3 = a2 * a3 / 4.0 - 5.0 * a2.powi(3) / 18.0;
    let omega = 1.0 + u0 * u0 * (w2 + w3 * u0);
    let other = -u0 * (1.0 + u0 * (2.0 * a2 / 3.0 + 4.0 * a2 * a2 / 9.0 * u0));
    (omega, other)
}

/// The small-amplitude orbit from the series ([`lindstedt_series`]); u₀ = 0 is the equilibrium.
fn series_orbit(n: f64, u0: f64) -> FreeOrbit {
    let (omega0, other) = lindstedt_series(n, u0);
    let period = 2.0 * PI / omega0;
    FreeOrbit {
        exponent: n,
        u0,
        u_low: u0.min(other),
        u_high: u0.max(other),
        energy: potential(n, u0),
        contact_loss: false,
        contact_time: period,
        flight_time: 0.0,
        period,
        omega0,
    }
}

/// The free orbit through (u₀, 0) and its period. Errors name u₀ when the orbit does not fit
/// in double precision (its energy or turning point overflows).
pub fn orbit(n: f64, u0: f64) -> Result<FreeOrbit> {
    check_exponent(n)?;
    require(u0.is_finite(), "u0", u0, "the initial displacement must be finite")?;
    if u0.abs() < series_amplitude(n) {
        return Ok(series_orbit(n, u0));
    }
    let overflow = |what: &str| {
        Error::param(
            "u0",
            format!("{u0:e}"),
            &format!("the free orbit for n = {n} overflows double precision ({what}); use a smaller |u0|"),
        )
    };
    let e = potential(n, u0);
    if !(e.is_finite() && e * n * (n + 1.0) < 1e300) {
        return Err(overflow("its energy V(u0)"));
    }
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
        }
        if !gap(x).is_finite() {
            return Err(overflow("its upper turning point"));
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
    let omega0 = 2.0 * PI / period;
    if !(period.is_finite() && omega0.is_finite() && omega0 > 0.0 && u_low.is_finite()) {
        return Err(overflow("its period"));
    }
    Ok(FreeOrbit { exponent: n, u0, u_low, u_high, energy: e, contact_loss, contact_time, flight_time, period, omega0 })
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
            (potential_difference(n, b - d, d), gb)
        } else {
            let d = r * co * co / (1.0 - s);
            (potential_difference(n, a + d, -d), ga)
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
        let drop = potential_difference(n, b - d, d);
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
    fn potential_difference_matches_difference() {
        let n = 1.5372;
        for (w, dx) in [(0.3, 0.2), (-0.9, 0.5), (-0.99, 1.7), (0.5, -1.3)] {
            let direct = potential(n, w + dx) - potential(n, w);
            assert!((potential_difference(n, w, dx) - direct).abs() < 1e-14);
        }
    }
}
