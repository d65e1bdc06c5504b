//! Time integration of the oscillator with the two-branch adhesive law (`docs/theory.md` §3.1),
//! a hybrid system: u'' + 2ζu' + g_s(u) = p(τ) with the discrete state s switched by events.
//!
//! Method: Dormand-Prince 5(4) ([`crate::dynamics::ode`]) on one branch at a time, with the
//! state augmented by the forcing work and the viscous loss,
//!
//! ```text
//! y = (u, u', W_f, D),   W_f' = p(τ) u',   D' = 2ζ u'²,
//! ```
//!
//! and the switch as a terminal event located by Brent's method on the dense output (≈1e-13 in
//! τ): u falls through u_off while attached (pull-off), u rises through u_in while detached
//! (jump-in). The integration restarts there on the other branch, the FSAL derivative
//! recomputed (g jumps). A grazing switch, the orbit dipping past the threshold and back
//! within one step, would show no sign change at the step ends: so the turning point towards
//! the threshold (a minimum while attached, a maximum while detached) is a terminal event too,
//! and when it lies beyond the threshold the stretch since the last restart is integrated again
//! with a 16 times smaller largest step (up to 4 times), which resolves the dip. Kinks inside a branch (the contact edge u = -1 of the closed form) are
//! switching events of the integrator (restart without a change of branch). So over any
//! stretch, with E = u'²/2 + V_s(u) (V_s' = g_s), E_end - E_start = W_f - D - (the loop areas of
//! the completed switch pairs): the energy balance the tests check.

use crate::dynamics::adhesion::law::{AdhesiveLaw, Contact};
use crate::dynamics::model::Oscillator;
use crate::dynamics::ode::{Direction, Dopri5, Event, Options, Stats};
use crate::error::{Error, Result};

/// The forced oscillator with an adhesive law.
#[derive(Debug, Clone, PartialEq)]
pub struct AdhesiveOscillator {
    /// Exponent, damping, excitation and Ω (its `restoring` is not used).
    pub oscillator: Oscillator,
    pub law: AdhesiveLaw,
}

/// One branch of the hybrid vector field, with the energy accumulators.
struct OnBranch<'a> {
    osc: &'a Oscillator,
    law: &'a AdhesiveLaw,
    state: Contact,
}

impl crate::dynamics::ode::System for OnBranch<'_> {
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let p = self.osc.forcing(t);
        let z = self.osc.damping_ratio;
        dy[0] = y[1];
        dy[1] = p - 2.0 * z * y[1] - self.law.force(self.state, y[0]);
        dy[2] = p * y[1];
        dy[3] = 2.0 * z * y[1] * y[1];
    }
}

/// A switch between the branches.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Switch {
    pub tau: f64,
    pub u: f64,
    pub v: f64,
    /// The branch after the switch (Detached: pull-off, Attached: jump-in).
    pub to: Contact,
}

/// A state of the hybrid system at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridState {
    pub tau: f64,
    /// (u, u', W_f, D).
    pub y: [f64; 4],
    pub contact: Contact,
}

/// The result of [`AdhesiveOscillator::integrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct HybridRun {
    pub end: HybridState,
    pub switches: Vec<Switch>,
    /// The states at the stop times.
    pub stops: Vec<HybridState>,
    /// The states at the sample times.
    pub samples: Vec<HybridState>,
    /// Turning points (τ, u) where u' = 0.
    pub turning: Vec<(f64, f64)>,
    pub stats: Stats,
}

fn to4(y: &[f64]) -> [f64; 4] {
    [y[0], y[1], y[2], y[3]]
}

impl AdhesiveOscillator {
    /// Check the oscillator and that the law's exponent is the oscillator's.
    pub fn new(oscillator: Oscillator, law: AdhesiveLaw) -> Result<AdhesiveOscillator> {
        oscillator.validate()?;
        crate::error::require(
            law.exponent == oscillator.exponent,
            "exponent",
            oscillator.exponent,
            "the adhesive law was normalised with another exponent",
        )?;
        Ok(AdhesiveOscillator { oscillator, law })
    }

    /// The same at another frequency.
    pub fn at(&self, omega: f64) -> AdhesiveOscillator {
        AdhesiveOscillator { oscillator: Oscillator { omega, ..self.oscillator }, law: self.law.clone() }
    }

    /// Integrate from (τ0, u0, v0) on branch `s0` to τ_end, landing on the increasing
    /// `stop_times` and filling `sample_times` (options.h_max is capped at a 16th of the period).
    // The start (τ0, x0, s0), the end, the tolerances and the two output-time lists are the
    // integrator's own inputs; a struct for them would only rename them.
    #[allow(clippy::too_many_arguments)]
    pub fn integrate(
        &self,
        tau0: f64,
        x0: [f64; 2],
        s0: Contact,
        tau_end: f64,
        options: Options,
        stop_times: &[f64],
        sample_times: &[f64],
    ) -> Result<HybridRun> {
        let mut o = options;
        o.h_max = o.h_max.min(self.oscillator.forcing_period() / 16.0);
        let (u_in, u_off, (_, u_top)) = (self.law.jump_in(), self.law.pull_off(), self.law.domain());
        let mut state = HybridState { tau: tau0, y: [x0[0], x0[1], 0.0, 0.0], contact: s0 };
        let mut run = HybridRun {
            end: state,
            switches: Vec::new(),
            stops: Vec::new(),
            samples: Vec::new(),
            turning: Vec::new(),
            stats: Stats::default(),
        };
        let mut first = true;
        let mut refine = 0u32;
        loop {
            let t = state.tau;
            let s = state.contact;
            let stops: Vec<f64> = stop_times.iter().copied().filter(|&x| x > t && x <= tau_end).collect();
            let samples: Vec<f64> =
                sample_times.iter().copied().filter(|&x| (x > t || (first && x == t)) && x <= tau_end).collect();
            let mut oo = o;
            oo.h_max = o.h_max / 16f64.powi(refine as i32);
            oo.max_steps = o.max_steps.saturating_sub(run.stats.accepted_steps + run.stats.rejected_steps).max(1);
            let mut solver = Dopri5::new(oo)
                .with_stop_times(stops)
                .with_sample_times(samples)
                .with_event(Event::new(|_, y: &[f64]| y[1], Direction::Both));
            // 1: the switch of this branch (terminal), when it exists.
            let threshold = match s {
                Contact::Attached => u_off,
                Contact::Detached => u_in,
            };
            let switch_index = threshold.is_finite().then(|| {
                let e = match s {
                    Contact::Attached => Event::new(move |_, y: &[f64]| y[0] - threshold, Direction::Falling),
                    Contact::Detached => Event::new(move |_, y: &[f64]| y[0] - threshold, Direction::Rising),
                };
                solver.events.push(e.terminal());
                solver.events.len() - 1
            });
            let top_index = (u_top.is_finite() && s == Contact::Attached).then(|| {
                solver.events.push(Event::new(move |_, y: &[f64]| y[0] - u_top, Direction::Rising).terminal());
                solver.events.len() - 1
            });
            // The turning point towards the threshold (terminal): minima while attached,
            // maxima while detached.
            let turn_index = threshold.is_finite().then(|| {
                let dir = if s == Contact::Attached { Direction::Rising } else { Direction::Falling };
                solver.events.push(Event::new(|_, y: &[f64]| y[1], dir).terminal());
                solver.events.len() - 1
            });
            if let Some(k) = self.law.kinks(s) {
                solver.events.push(Event::new(move |_, y: &[f64]| y[0] - k, Direction::Both).switching());
            }
            let sys = OnBranch { osc: &self.oscillator, law: &self.law, state: s };
            let y0 = state.y;
            let sol = solver.solve(&sys, t, &y0, tau_end)?;
            let beyond = |u: f64| if s == Contact::Attached { u < threshold } else { u > threshold };
            if sol.terminated_by.is_some() && sol.terminated_by == turn_index && beyond(sol.y[0]) && refine < 4 {
                // A switch missed inside one step: integrate this stretch again, finer.
                run.stats.rhs_evaluations += sol.stats.rhs_evaluations;
                refine += 1;
                continue;
            }
            refine = 0;
            run.stats.rhs_evaluations += sol.stats.rhs_evaluations;
            run.stats.accepted_steps += sol.stats.accepted_steps;
            run.stats.rejected_steps += sol.stats.rejected_steps;
            run.stops.extend(sol.stops.iter().map(|(tt, y)| HybridState { tau: *tt, y: to4(y), contact: s }));
            run.samples.extend(sol.samples.iter().map(|(tt, y)| HybridState { tau: *tt, y: to4(y), contact: s }));
            run.turning.extend(sol.events.iter().filter(|e| e.index == 0).map(|e| (e.t, e.y[0])));
            state = HybridState { tau: sol.t, y: to4(&sol.y), contact: s };
            first = false;
            match sol.terminated_by {
                None => break,
                Some(i) if Some(i) == top_index => return Err(beyond_table(state.y[0], state.tau, u_top)),
                Some(i) if Some(i) == switch_index => {
                    let to = match s {
                        Contact::Attached => Contact::Detached,
                        Contact::Detached => Contact::Attached,
                    };
                    run.switches.push(Switch { tau: state.tau, u: state.y[0], v: state.y[1], to });
                    state.contact = to;
                    if run.switches.len() as u64 > o.max_steps {
                        return Err(Error::NotConverged {
                            method: "adhesive oscillator".into(),
                            detail: format!("more than {} branch switches", o.max_steps),
                        });
                    }
                }
                // Restart at the turning point with u' = 0 exactly (it is zero to the event
                // tolerance), so the restarted turn event does not see the same root again.
                Some(i) if Some(i) == turn_index => state.y[1] = 0.0,
                Some(_) => break,
            }
            if state.tau >= tau_end {
                break;
            }
        }
        run.end = state;
        Ok(run)
    }

    /// φ_T: the hybrid state after one forcing period from (x, s) at τ = 0.
    pub fn period_map(&self, x: [f64; 2], s: Contact, options: Options) -> Result<HybridRun> {
        self.integrate(0.0, x, s, self.oscillator.forcing_period(), options, &[], &[])
    }
}

/// The orbit left the restoring table's range: u at τ went past its last row u_top.
pub(crate) fn beyond_table(u: f64, tau: f64, u_top: f64) -> Error {
    Error::Numerical {
        context: "adhesive oscillator".into(),
        detail: format!(
            "the orbit reaches u = {} at τ = {}, beyond the restoring table's last row (u = {u_top})",
            crate::error::number(u),
            crate::error::number(tau)
        ),
    }
}
