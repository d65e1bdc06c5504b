//! Time-domain frequency sweep of u'' + 2ζu' + g(u) = p(τ) (`docs/theory.md` §3), the thesis's method
//! (thesis §3.4, `ode45` sweeps), with a steady-state test instead of a fixed number of periods.
//!
//! Given: an [`Oscillator`] and increasing frequencies Ω₁ < … < Ω_m. Computed: for the sweep up
//! (Ω₁ → Ω_m) and then down (Ω_m → Ω₁), carrying the state from one frequency to the next, the
//! periodic steady state at each Ω and its max u, min u, amplitude, first harmonic and contact
//! loss; the jumps between branches.
//!
//! Steady state: the Poincaré map x_{k+1} = φ_T(x_k) at τ = kT is iterated until the
//! estimated distance to its fixed point, |Δ_k| ρ/(1 − ρ) with Δ_k = x_{k+1} − x_k and the
//! observed contraction ρ = |Δ_k|/|Δ_{k−1}|, is below `tolerance` (relative to 1 + |x|).
//! Near a fold ρ → 1 and the estimate stays honest where a fixed count of periods would not.
//! A jump is a step whose amplitude change is both large (> 2 % of the amplitude range) and
//! isolated (> 3× both neighbouring changes); its frequency is the midpoint of the step, so it
//! is known to half the frequency step.

use crate::dynamics::model::{Oscillator, Restoring};
use crate::dynamics::ode::{Direction, Dopri5, Event, Options};
use crate::dynamics::shooting::{orbit_summary, OrbitSummary};
use crate::error::{require, Error, Result};

#[derive(Debug, Clone)]
pub struct SweepSettings {
    /// Distance to the Poincaré fixed point at which a state counts as steady (relative).
    pub tolerance: f64,
    /// Error, not a hang, beyond this many periods at one frequency.
    pub max_periods: usize,
    pub options: Options,
}

impl Default for SweepSettings {
    fn default() -> Self {
        SweepSettings {
            tolerance: 1e-10,
            max_periods: 20_000,
            options: Options { rtol: 1e-11, atol: 1e-13, ..Options::default() },
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    pub omega: f64,
    /// Poincaré point (u, u') at τ = 0 mod T.
    pub state: [f64; 2],
    pub summary: OrbitSummary,
    /// Periods integrated at this frequency.
    pub periods: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Jump {
    /// Midpoint of the frequency step where the amplitude jumps.
    pub omega: f64,
    pub from_amplitude: f64,
    pub to_amplitude: f64,
    /// Found while sweeping up in frequency.
    pub sweeping_up: bool,
}

#[derive(Debug, Clone)]
pub struct Sweep {
    pub up: Vec<SweepPoint>,
    pub down: Vec<SweepPoint>,
    pub jumps: Vec<Jump>,
}

/// Iterate the Poincaré map from `x` until steady (see the module doc).
/// Returns the steady Poincaré point and the number of periods used.
pub fn steady_state(osc: &Oscillator, x: [f64; 2], s: &SweepSettings) -> Result<([f64; 2], usize)> {
    osc.validate()?;
    require(s.tolerance > 0.0, "tolerance", s.tolerance, "must be > 0")?;
    let period = osc.forcing_period();
    let batch = 20;
    let mut o = s.options;
    o.h_max = o.h_max.min(period / 16.0);
    let stops: Vec<f64> = (1..=batch).map(|k| k as f64 * period).collect();
    let mut solver = Dopri5::new(o).with_stop_times(stops);
    if osc.restoring == Restoring::Exact {
        solver = solver.with_event(Event::new(|_, y: &[f64]| y[0] + 1.0, Direction::Both).switching());
    }
    let mut x = x;
    let mut last_step = f64::INFINITY;
    let mut periods = 0;
    while periods < s.max_periods {
        let sol = solver.solve(osc, 0.0, &x, batch as f64 * period)?;
        for (_, y) in &sol.stops {
            periods += 1;
            let step = (y[0] - x[0]).hypot(y[1] - x[1]);
            x = [y[0], y[1]];
            let rho = (step / last_step).min(0.999);
            last_step = step;
            let estimate = step * rho / (1.0 - rho);
            if periods > 2 && estimate < s.tolerance * (1.0 + x[0].hypot(x[1])) {
                return Ok((x, periods));
            }
        }
    }
    Err(Error::NotConverged {
        method: "time-domain steady state".into(),
        detail: format!(
            "no periodic steady state within {} periods at Ω = {} (ζ = {}: transients decay like e^(-ζτ))",
            s.max_periods, osc.omega, osc.damping_ratio
        ),
    })
}

/// The Poincaré point after `periods` forcing periods from `x` (no steady-state test).
pub fn advance(osc: &Oscillator, x: [f64; 2], periods: usize, options: Options) -> Result<[f64; 2]> {
    let period = osc.forcing_period();
    let mut o = options;
    o.h_max = o.h_max.min(period / 16.0);
    let mut solver = Dopri5::new(o);
    if osc.restoring == Restoring::Exact {
        solver = solver.with_event(Event::new(|_, y: &[f64]| y[0] + 1.0, Direction::Both).switching());
    }
    let sol = solver.solve(osc, 0.0, &x, periods.max(1) as f64 * period)?;
    Ok([sol.y[0], sol.y[1]])
}

fn one_way(
    osc: &Oscillator,
    omegas: impl Iterator<Item = f64>,
    mut x: [f64; 2],
    s: &SweepSettings,
) -> Result<Vec<SweepPoint>> {
    let mut out = Vec::new();
    for omega in omegas {
        let o = Oscillator { omega, ..*osc };
        let (xs, periods) = steady_state(&o, x, s)?;
        x = xs;
        out.push(SweepPoint { omega, state: xs, summary: orbit_summary(&o, &xs, s.options)?, periods });
    }
    Ok(out)
}

/// Jumps along one sweep (see the module doc).
pub fn detect_jumps(points: &[SweepPoint], sweeping_up: bool) -> Vec<Jump> {
    let omegas: Vec<f64> = points.iter().map(|p| p.omega).collect();
    let a: Vec<f64> = points.iter().map(|p| p.summary.amplitude).collect();
    amplitude_jumps(&omegas, &a, sweeping_up)
}

/// Jumps of the amplitudes `a` at the frequencies `omegas` along one sweep (see the module doc).
pub fn amplitude_jumps(omegas: &[f64], a: &[f64], sweeping_up: bool) -> Vec<Jump> {
    let range = a.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - a.iter().cloned().fold(f64::INFINITY, f64::min);
    let d: Vec<f64> = a.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let mut jumps = Vec::new();
    for i in 0..d.len() {
        let left = if i > 0 { d[i - 1] } else { 0.0 };
        let right = if i + 1 < d.len() { d[i + 1] } else { 0.0 };
        if d[i] > 0.02 * range && d[i] > 3.0 * left.max(right) {
            jumps.push(Jump {
                omega: 0.5 * (omegas[i] + omegas[i + 1]),
                from_amplitude: a[i],
                to_amplitude: a[i + 1],
                sweeping_up,
            });
        }
    }
    jumps
}

/// Sweep up over `omegas` (increasing) from rest, then down from the last state.
pub fn sweep(osc: &Oscillator, omegas: &[f64], s: &SweepSettings) -> Result<Sweep> {
    require(omegas.len() >= 2, "omegas", omegas.len(), "a sweep needs at least 2 frequencies")?;
    require(omegas.windows(2).all(|w| w[1] > w[0]), "omegas", "(list)", "frequencies must increase")?;
    let up = one_way(osc, omegas.iter().cloned(), [0.0, 0.0], s)?;
    let start = up.last().unwrap().state;
    let mut down = one_way(osc, omegas.iter().rev().cloned(), start, s)?;
    let mut jumps = detect_jumps(&up, true);
    jumps.extend(detect_jumps(&down, false));
    down.reverse();
    Ok(Sweep { up, down, jumps })
}
