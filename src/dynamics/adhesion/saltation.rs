//! The linearised period map of the adhesive oscillator (`docs/theory.md` §3.1.1): the
//! monodromy Φ = ∂φ_T/∂x of the hybrid system u'' + 2ζu' + g_s(u) = p(τ) with the saltation
//! matrices of its switching events, and the sensitivity ∂φ_T/∂Ω.
//!
//! On a branch s the variational equations are those of the smooth oscillator,
//!
//! ```text
//! Φ' = A_s Φ,   w' = A_s w + (0, ∂p/∂Ω),   A_s = [0 1; −g_s'(u) −2ζ],   Φ(0) = I, w(0) = 0,
//! ```
//!
//! integrated with the orbit (8 components; ∂p/∂Ω by a central difference in Ω at fixed τ,
//! as in [`crate::dynamics::shooting`]). At a switch on the surface h(y) = u − u_* = 0
//! (u_* = u_off for a pull-off, u_in for a jump-in), where the vector field jumps from f⁻ to
//! f⁺, the perturbations jump by the saltation matrix (Aizerman & Gantmakher 1958; Leine &
//! Nijmeijer 2004, *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*, §3.5)
//!
//! ```text
//! S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻),   n = ∇h = (1, 0),   f± = (u', p − 2ζu' − g±(u)),
//! S = [1 0; (g⁻(u_*) − g⁺(u_*))/u' 1],
//! ```
//!
//! so Φ⁺ = S Φ⁻ and w⁺ = S w⁻ (the surface does not move with Ω; the forcing, continuous,
//! cancels from f⁺ − f⁻). For the closed form g⁻ − g⁺ = −γ at a pull-off and +γ at a jump-in;
//! at the contact edge u = −1 inside a branch the field is continuous and S = I. The Floquet
//! multipliers are the eigenvalues of Φ(T); det S = 1, so Liouville's det Φ(T) = e^{−2ζT} holds
//! through the switches (a test). S grows as 1/u' at the switch: a **grazing** orbit (a switch
//! with u' → 0, or a turning point towards a threshold reaching it) is where the period map
//! stops being smooth. [`LinearisedPeriod::grazing_margin`] measures the distance to it: the
//! smallest |u'| at a switch and the smallest distance of a turning point towards the
//! branch's threshold from it (attached minima above u_off, detached maxima below u_in).
//!
//! The integration and its event location are those of [`crate::dynamics::adhesion::hybrid`]
//! (Dormand-Prince 5(4), switches located by Brent on the dense output, turning points
//! towards the threshold terminal with refinement of a missed dip, kinks restarted).

use crate::dynamics::adhesion::hybrid::{AdhesiveOscillator, Switch};
use crate::dynamics::adhesion::law::{AdhesiveLaw, Contact};
use crate::dynamics::model::Oscillator;
use crate::dynamics::ode::{Direction, Dopri5, Event, Options, System};
use crate::error::{Error, Result};

/// The orbit, Φ and w over one branch.
struct Variational<'a> {
    osc: Oscillator,
    minus: Oscillator,
    plus: Oscillator,
    dh: f64,
    law: &'a AdhesiveLaw,
    state: Contact,
}

impl System for Variational<'_> {
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let z = self.osc.damping_ratio;
        let k = self.law.stiffness(self.state, y[0]);
        dy[0] = y[1];
        dy[1] = self.osc.forcing(t) - 2.0 * z * y[1] - self.law.force(self.state, y[0]);
        for c in 0..3 {
            let (a, b) = (y[2 + 2 * c], y[3 + 2 * c]);
            dy[2 + 2 * c] = b;
            dy[3 + 2 * c] = -k * a - 2.0 * z * b;
        }
        dy[7] += (self.plus.forcing(t) - self.minus.forcing(t)) / (2.0 * self.dh);
    }
}

/// φ_T with its derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearisedPeriod {
    /// (u, u') at τ = T.
    pub end: [f64; 2],
    /// The branch at τ = T.
    pub contact: Contact,
    /// Φ(T) = ∂φ_T/∂x, row-major.
    pub monodromy: [[f64; 2]; 2],
    /// dφ_T/dΩ = w(T) + f(T) dT/dΩ, dT/dΩ = −2π/Ω² (the end time moves with Ω).
    pub d_omega: [f64; 2],
    pub switches: Vec<Switch>,
    /// Distance to grazing (module doc); +∞ when no turning point or switch.
    pub grazing_margin: f64,
}

fn apply(s21: f64, y: &mut [f64]) {
    // [a; b] ↦ [a; b + s21 a] for the three perturbation columns.
    for c in 0..3 {
        y[3 + 2 * c] += s21 * y[2 + 2 * c];
    }
}

impl AdhesiveOscillator {
    /// φ_T from (x, s) at τ = 0 with Φ(T) and dφ_T/dΩ (module doc).
    pub fn linearised_period_map(&self, x: [f64; 2], s0: Contact, options: Options) -> Result<LinearisedPeriod> {
        let osc = self.oscillator;
        let omega = osc.omega;
        let period = osc.forcing_period();
        let dh = 1e-6 * omega;
        let mut o = options;
        o.h_max = o.h_max.min(period / 16.0);
        let (u_in, u_off, (_, u_top)) = (self.law.jump_in(), self.law.pull_off(), self.law.domain());
        let mut y = vec![x[0], x[1], 1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        let (mut t, mut s) = (0.0, s0);
        let mut switches = Vec::new();
        let mut margin = f64::INFINITY;
        let mut refine = 0u32;
        let mut steps = 0u64;
        while t < period {
            let threshold = match s {
                Contact::Attached => u_off,
                Contact::Detached => u_in,
            };
            let mut oo = o;
            oo.h_max = o.h_max / 16f64.powi(refine as i32);
            oo.max_steps = o.max_steps.saturating_sub(steps).max(1);
            let mut solver = Dopri5::new(oo);
            let switch_index = threshold.is_finite().then(|| {
                let dir = if s == Contact::Attached { Direction::Falling } else { Direction::Rising };
                solver.events.push(Event::new(move |_, y: &[f64]| y[0] - threshold, dir).terminal());
                solver.events.len() - 1
            });
            let turn_index = threshold.is_finite().then(|| {
                let dir = if s == Contact::Attached { Direction::Rising } else { Direction::Falling };
                solver.events.push(Event::new(|_, y: &[f64]| y[1], dir).terminal());
                solver.events.len() - 1
            });
            let top_index = (u_top.is_finite() && s == Contact::Attached).then(|| {
                solver.events.push(Event::new(move |_, y: &[f64]| y[0] - u_top, Direction::Rising).terminal());
                solver.events.len() - 1
            });
            if let Some(k) = self.law.kinks(s) {
                solver.events.push(Event::new(move |_, y: &[f64]| y[0] - k, Direction::Both).switching());
            }
            let sys = Variational {
                osc,
                minus: Oscillator { omega: omega - dh, ..osc },
                plus: Oscillator { omega: omega + dh, ..osc },
                dh,
                law: &self.law,
                state: s,
            };
            let sol = solver.solve(&sys, t, &y, period)?;
            let beyond = |u: f64| if s == Contact::Attached { u < threshold } else { u > threshold };
            if sol.terminated_by.is_some() && sol.terminated_by == turn_index && beyond(sol.y[0]) && refine < 4 {
                refine += 1;
                continue;
            }
            refine = 0;
            steps += sol.stats.accepted_steps + sol.stats.rejected_steps;
            (t, y) = (sol.t, sol.y);
            match sol.terminated_by {
                None => break,
                Some(i) if Some(i) == top_index => return Err(super::hybrid::beyond_table(y[0], t, u_top)),
                Some(i) if Some(i) == switch_index => {
                    let to = match s {
                        Contact::Attached => Contact::Detached,
                        Contact::Detached => Contact::Attached,
                    };
                    // S = I + (f⁺ − f⁻)nᵀ/(nᵀf⁻): only the (2,1) entry, (g⁻ − g⁺)/u'.
                    let s21 = (self.law.force(s, y[0]) - self.law.force(to, y[0])) / y[1];
                    apply(s21, &mut y);
                    margin = margin.min(y[1].abs());
                    switches.push(Switch { tau: t, u: y[0], v: y[1], to });
                    s = to;
                    if switches.len() as u64 > o.max_steps {
                        return Err(Error::NotConverged {
                            method: "adhesive oscillator".into(),
                            detail: format!("more than {} branch switches", o.max_steps),
                        });
                    }
                }
                Some(i) if Some(i) == turn_index => {
                    margin = margin.min((y[0] - threshold).abs());
                    y[1] = 0.0;
                }
                Some(_) => break,
            }
        }
        let f_end = [y[1], osc.forcing(period) - 2.0 * osc.damping_ratio * y[1] - self.law.force(s, y[0])];
        let dt = -period / omega;
        Ok(LinearisedPeriod {
            end: [y[0], y[1]],
            contact: s,
            monodromy: [[y[2], y[4]], [y[3], y[5]]],
            d_omega: [y[6] + f_end[0] * dt, y[7] + f_end[1] * dt],
            switches,
            grazing_margin: margin,
        })
    }
}
