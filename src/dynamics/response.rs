//! Forced time histories of the contact oscillator u'' + 2ζu' + g(u) = p(τ) (`docs/theory.md` §3,
//! models in [`crate::dynamics::model`]), from a given initial state (u₀, u'₀) at τ = 0 over
//! a whole number of forcing periods P = 2π/Ω.
//!
//! Computed: samples (τ, u, u') over the last recorded periods (dense output), the Poincaré
//! points at τ = kP (steps land on them exactly), and over the last forcing period the exact
//! maximum and minimum of u (turning-point events u' = 0 located on the dense output, plus the
//! period's end points), the amplitude (max - min)/2, whether contact is lost there (min < -1),
//! and whether the response is P-periodic (the last two Poincaré points agree to a tolerance).
//! For the exact law, contact loss and re-contact (u = -1) are switching events: the integrator
//! restarts there (Dormand-Prince 5(4), [`crate::dynamics::ode`]).

use crate::dynamics::model::{Oscillator, Restoring};
use crate::dynamics::ode::{Direction, Dopri5, Event, Options, Stats};
use crate::error::{require, Result};

/// Length of the run and what is recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseOptions {
    /// Forcing periods integrated, ≥ 1.
    pub periods: u64,
    /// Last periods sampled into the time history (all when ≥ `periods`).
    pub record_periods: u64,
    /// Dense-output samples per forcing period, ≥ 4.
    pub samples_per_period: usize,
    /// Integrator settings (max_steps bounds the work: exceeding it is an error).
    pub ode: Options,
    /// The last two Poincaré points agree to this (max of |Δu|, |Δu'|) ⇒ `periodic`.
    pub periodic_tolerance: f64,
}

impl Default for ResponseOptions {
    fn default() -> Self {
        ResponseOptions {
            periods: 100,
            record_periods: 20,
            samples_per_period: 100,
            ode: Options { rtol: 1e-9, atol: 1e-12, max_steps: 2_000_000, ..Default::default() },
            periodic_tolerance: 1e-6,
        }
    }
}

/// A computed time history.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeHistory {
    /// Sample times over the recorded periods.
    pub tau: Vec<f64>,
    /// u at the samples (the relative displacement for the consistent base model).
    pub u: Vec<f64>,
    /// u' at the samples.
    pub v: Vec<f64>,
    /// (τ, u, u') at τ = kP, k = 0..=periods.
    pub poincare: Vec<[f64; 3]>,
    /// Largest u over the last forcing period.
    pub max: f64,
    /// Smallest u over the last forcing period.
    pub min: f64,
    /// (max - min)/2 over the last forcing period.
    pub amplitude: f64,
    /// u < -1 somewhere in the last forcing period.
    pub contact_loss: bool,
    /// Number of contact losses (crossings of u = -1 downwards) over the whole run.
    pub contact_losses: usize,
    /// max(|Δu|, |Δu'|) between the last two Poincaré points.
    pub poincare_mismatch: f64,
    /// `poincare_mismatch` ≤ the tolerance.
    pub periodic: bool,
    pub stats: Stats,
}

/// Integrate `osc` from (u0, v0) at τ = 0 over `opts.periods` forcing periods.
pub fn time_history(osc: &Oscillator, u0: f64, v0: f64, opts: &ResponseOptions) -> Result<TimeHistory> {
    osc.validate()?;
    require(u0.is_finite(), "u0", u0, "must be finite")?;
    require(v0.is_finite(), "v0", v0, "must be finite")?;
    require(opts.periods >= 1, "periods", opts.periods, "must be >= 1")?;
    require(opts.samples_per_period >= 4, "samples_per_period", opts.samples_per_period, "must be >= 4")?;
    require(
        opts.periodic_tolerance.is_finite() && opts.periodic_tolerance > 0.0,
        "periodic_tolerance",
        opts.periodic_tolerance,
        "must be finite and > 0",
    )?;
    let p = osc.forcing_period();
    let total = opts.periods;
    let t_end = total as f64 * p;
    let t_last = (total - 1) as f64 * p;
    let first_recorded = total - opts.record_periods.min(total);
    let stops: Vec<f64> = (1..=total).map(|k| k as f64 * p).collect();
    let m = opts.samples_per_period as u64;
    let samples: Vec<f64> = (first_recorded * m..=total * m).map(|j| j as f64 * p / m as f64).collect();

    let mut solver = Dopri5::new(opts.ode)
        .with_stop_times(stops)
        .with_sample_times(samples)
        // 0: turning points (only those of the last period are used).
        .with_event(Event::new(|_t, y: &[f64]| y[1], Direction::Both));
    if osc.restoring == Restoring::Exact {
        // 1: contact loss / re-contact, a switching surface of (1+u)_+^n.
        solver = solver.with_event(Event::new(|_t, y: &[f64]| y[0] + 1.0, Direction::Both).switching());
    }
    let sol = solver.solve(osc, 0.0, &[u0, v0], t_end)?;

    let mut poincare = vec![[0.0, u0, v0]];
    poincare.extend(sol.stops.iter().map(|(t, y)| [*t, y[0], y[1]]));
    let start = poincare[poincare.len() - 2];
    let end = poincare[poincare.len() - 1];
    let (mut max, mut min) = (start[1].max(end[1]), start[1].min(end[1]));
    for e in sol.events.iter().filter(|e| e.index == 0 && e.t >= t_last) {
        max = max.max(e.y[0]);
        min = min.min(e.y[0]);
    }
    let contact_losses = sol.events.iter().filter(|e| e.index == 1 && !e.rising).count();
    let poincare_mismatch = (end[1] - start[1]).abs().max((end[2] - start[2]).abs());
    let mut th = TimeHistory {
        tau: Vec::with_capacity(sol.samples.len()),
        u: Vec::with_capacity(sol.samples.len()),
        v: Vec::with_capacity(sol.samples.len()),
        poincare,
        max,
        min,
        amplitude: (max - min) / 2.0,
        contact_loss: min < -1.0,
        contact_losses,
        poincare_mismatch,
        periodic: poincare_mismatch <= opts.periodic_tolerance,
        stats: sol.stats,
    };
    for (t, y) in &sol.samples {
        th.tau.push(*t);
        th.u.push(y[0]);
        th.v.push(y[1]);
    }
    Ok(th)
}
