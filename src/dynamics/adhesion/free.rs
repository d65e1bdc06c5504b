//! Free undamped vibration with the adhesive closed form (`docs/theory.md` §3.1):
//! u'' + g_att(u) = 0 while attached, g_att(u) = (1/n)[(1+u)_+^n - 1] - γ.
//!
//! The equilibrium moves to u_e = (1 + nγ)^{1/n} - 1 (the static load plus the adhesive pull
//! press the contact), where the small-amplitude frequency is Ω₀ = √g'(u_e) = (1+u_e)^{(n-1)/2}.
//! The orbit at rest at u₀ stays attached while its energy is below that of the pull-off point,
//! V_att(u₀) < V_att(u_off), V_att(u) = V(u) - γu: the adhesive u_max is the root u > u_e of
//! V_att(u) = V_att(-1 - η) (Brent), the counterpart of u_max = (n+1)^{1/n} - 1 without
//! adhesion. Beyond it the orbit pulls off, flies, jumps in, and loses the loop area γη per
//! cycle: it is not periodic, and its first cycle is reported.
//!
//! Method: the hybrid integration ([`crate::dynamics::adhesion::hybrid`]) from (u₀, 0), the
//! period being the time to the second turning point (each half period has one), located on the
//! dense output to ≈1e-13; any law (closed form or table) goes through it.

use crate::dynamics::adhesion::hybrid::AdhesiveOscillator;
use crate::dynamics::adhesion::law::{AdhesiveLaw, Branches, Contact};
use crate::dynamics::brent::brent;
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::dynamics::ode::Options;
use crate::dynamics::restoring::exact_potential;
use crate::error::{require, Error, Result};
use std::f64::consts::PI;

/// One free orbit of the adhesive oscillator.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AdhesiveFreeOrbit {
    pub u0: f64,
    /// The first period (time to the second turning point).
    pub period: f64,
    pub omega0: f64,
    pub u_low: f64,
    pub u_high: f64,
    /// The orbit pulls off within its first period.
    pub pull_off: bool,
}

/// u_e of the closed form (module doc).
pub fn equilibrium(n: f64, gamma: f64) -> f64 {
    ((n * gamma).ln_1p() / n).exp_m1()
}

/// The adhesive u_max of the closed form (module doc); `None` for a table.
pub fn adhesive_u_max(law: &AdhesiveLaw) -> Option<f64> {
    let Branches::Closed(c) = &law.branches else { return None };
    let n = law.exponent;
    let v = |u: f64| exact_potential(n, u) - c.gamma * u;
    let target = v(-1.0 - c.eta);
    let ue = equilibrium(n, c.gamma);
    let f = |u: f64| v(u) - target;
    let mut hi = ue + 1.0;
    while f(hi) < 0.0 {
        hi = ue + 2.0 * (hi - ue);
    }
    Some(brent(f, ue, hi, f(ue), f(hi), 1e-15 * (1.0 + hi.abs())))
}

/// The free orbit at rest at u₀.
pub fn adhesive_free_orbit(law: &AdhesiveLaw, u0: f64) -> Result<AdhesiveFreeOrbit> {
    require(u0.is_finite(), "u0", u0, "must be finite")?;
    let osc = Oscillator {
        exponent: law.exponent,
        damping_ratio: 0.0,
        excitation: Excitation::Force { amplitude: 0.0 },
        restoring: Restoring::Exact,
        omega: 1.0,
    };
    let ao = AdhesiveOscillator::new(osc, law.clone())?;
    let o = Options { rtol: 1e-12, atol: 1e-14, ..Options::default() };
    let s0 = law.initial_state(u0);
    // Long enough for two turning points of any orbit that returns: 50 linear periods.
    let run = ao.integrate(0.0, [u0, 0.0], s0, 100.0 * PI, o, &[], &[])?;
    let turning: Vec<&(f64, f64)> = run.turning.iter().filter(|t| t.0 > 1e-9).collect();
    if turning.len() < 2 {
        return Err(Error::NotConverged {
            method: "adhesive free vibration".into(),
            detail: format!("the orbit from u0 = {u0} does not return within τ = 100π"),
        });
    }
    let period = turning[1].0;
    let (mut lo, mut hi) = (u0, u0);
    for t in &turning[..2] {
        lo = lo.min(t.1);
        hi = hi.max(t.1);
    }
    let pull_off = run.switches.iter().any(|w| w.tau <= period && w.to == Contact::Detached);
    Ok(AdhesiveFreeOrbit { u0, period, omega0: 2.0 * PI / period, u_low: lo, u_high: hi, pull_off })
}
