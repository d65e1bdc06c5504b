//! Forced time histories of the adhesive oscillator (`docs/theory.md` §3.1): the counterpart of
//! [`crate::dynamics::response::time_history`] for the two-branch law, integrated by
//! [`crate::dynamics::adhesion::hybrid`] from (u₀, u'₀) at τ = 0 on the branch
//! [`AdhesiveLaw::initial_state`](crate::dynamics::adhesion::law::AdhesiveLaw::initial_state)
//! gives, over a whole number of forcing periods.
//!
//! Computed, as there: samples, Poincaré points, the last period's max, min and amplitude and
//! whether it is periodic; in addition the branch at each sample, the switches (pull-offs =
//! contact losses, jump-ins) and the last period's energy accounts (forcing work, viscous loss,
//! pull-offs × loop area).

use crate::dynamics::adhesion::hybrid::{AdhesiveOscillator, Switch};
use crate::dynamics::adhesion::law::Contact;
use crate::dynamics::ode::Stats;
use crate::dynamics::response::ResponseOptions;
use crate::error::{require, Result};

/// A computed adhesive time history.
#[derive(Debug, Clone, PartialEq)]
pub struct AdhesiveHistory {
    pub tau: Vec<f64>,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    /// The branch at each sample.
    pub contact: Vec<Contact>,
    /// (τ, u, u') at τ = kP, k = 0..=periods.
    pub poincare: Vec<[f64; 3]>,
    /// The branch at each Poincaré point.
    pub poincare_contact: Vec<Contact>,
    pub max: f64,
    pub min: f64,
    pub amplitude: f64,
    /// Detached at some time of the last period.
    pub contact_loss: bool,
    /// Pull-offs over the whole run.
    pub contact_losses: usize,
    pub switches: Vec<Switch>,
    pub poincare_mismatch: f64,
    pub periodic: bool,
    /// Over the last period: forcing work, viscous loss, pull-offs × loop area.
    pub forcing_work: f64,
    pub viscous_loss: f64,
    pub hysteresis_loss: f64,
    pub pull_offs_last_period: usize,
    pub stats: Stats,
}

/// Integrate from (u0, v0) at τ = 0 over `opts.periods` forcing periods.
pub fn adhesive_time_history(
    ao: &AdhesiveOscillator,
    u0: f64,
    v0: f64,
    opts: &ResponseOptions,
) -> Result<AdhesiveHistory> {
    ao.oscillator.validate()?;
    require(u0.is_finite(), "u0", u0, "must be finite")?;
    require(v0.is_finite(), "v0", v0, "must be finite")?;
    require(opts.periods >= 1, "periods", opts.periods, "must be >= 1")?;
    require(opts.samples_per_period >= 4, "samples_per_period", opts.samples_per_period, "must be >= 4")?;
    let p = ao.oscillator.forcing_period();
    let total = opts.periods;
    let t_end = total as f64 * p;
    let t_last = (total - 1) as f64 * p;
    let first_recorded = total - opts.record_periods.min(total);
    let stops: Vec<f64> = (1..=total).map(|k| k as f64 * p).collect();
    let m = opts.samples_per_period as u64;
    let samples: Vec<f64> = (first_recorded * m..=total * m).map(|j| j as f64 * p / m as f64).collect();
    let s0 = ao.law.initial_state(u0);
    let run = ao.integrate(0.0, [u0, v0], s0, t_end, opts.ode, &stops, &samples)?;

    let mut poincare = vec![[0.0, u0, v0]];
    let mut poincare_contact = vec![s0];
    let mut before_last = [0.0; 4];
    for (k, st) in run.stops.iter().enumerate() {
        poincare.push([st.tau, st.y[0], st.y[1]]);
        poincare_contact.push(st.contact);
        if k + 2 == run.stops.len() {
            before_last = st.y;
        }
    }
    if run.stops.len() < 2 {
        before_last = [u0, v0, 0.0, 0.0];
    }
    let end = run.end;
    let start = poincare[poincare.len() - 2];
    let (mut max, mut min) = (start[1].max(end.y[0]), start[1].min(end.y[0]));
    for &(t, u) in run.turning.iter().filter(|x| x.0 >= t_last) {
        let _ = t;
        max = max.max(u);
        min = min.min(u);
    }
    let last: Vec<&Switch> = run.switches.iter().filter(|w| w.tau >= t_last).collect();
    let pull_offs_last_period = last.iter().filter(|w| w.to == Contact::Detached).count();
    let detached_at_start = poincare_contact[poincare_contact.len() - 2] == Contact::Detached;
    let poincare_mismatch = (end.y[0] - start[1]).abs().max((end.y[1] - start[2]).abs());
    let state_repeats = poincare_contact[poincare_contact.len() - 1] == poincare_contact[poincare_contact.len() - 2];
    Ok(AdhesiveHistory {
        tau: run.samples.iter().map(|s| s.tau).collect(),
        u: run.samples.iter().map(|s| s.y[0]).collect(),
        v: run.samples.iter().map(|s| s.y[1]).collect(),
        contact: run.samples.iter().map(|s| s.contact).collect(),
        poincare,
        poincare_contact,
        max,
        min,
        amplitude: 0.5 * (max - min),
        contact_loss: detached_at_start || pull_offs_last_period > 0,
        contact_losses: run.switches.iter().filter(|w| w.to == Contact::Detached).count(),
        poincare_mismatch,
        periodic: state_repeats && poincare_mismatch <= opts.periodic_tolerance,
        forcing_work: end.y[2] - before_last[2],
        viscous_loss: end.y[3] - before_last[3],
        hysteresis_loss: pull_offs_last_period as f64 * ao.law.loop_energy(),
        pull_offs_last_period,
        switches: run.switches,
        stats: run.stats,
    })
}
