//! Adaptive explicit Runge-Kutta integration of y' = f(t, y), y ∈ ℝ^d, from (t0, y0) to t_end,
//! with dense output, event location and exact stop times.
//!
//! Method: Dormand-Prince 5(4) (Dormand & Prince 1980, J. Comput. Appl. Math. 6:19-26;
//! coefficients as in Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., Table II.5.2),
//! 7 stages with FSAL (6 new evaluations per step), local extrapolation, error norm
//! ‖e_i / (atol + rtol·max(|y_i|, |y_i^new|))‖_2/√d, and the 4th-order continuous extension of
//! HNW I §II.6 (DOPRI5 `contd5`). The parts, as ODE codes split them:
//!
//! - `stepper`: the tableau, one trial step with its error estimate and dense polynomial, the
//!   starting step size (HNW I §II.4);
//! - `controller`: step acceptance and the next step size, 0.9·err^(-1/5) clamped to
//!   [0.2, 10] (no growth right after a rejection);
//! - `events`: sign changes of g(t, y) located by Brent's method on the dense output to
//!   ≈1e-13 in t; *switching* events (a surface where f is not smooth, e.g. contact loss at
//!   u = -1) make the step land exactly on the root and restart there, so no step straddles it;
//! - `output`: stop times hit exactly (the step is shortened to land on them, e.g. Poincaré
//!   sections at multiples of the forcing period) and sample times filled from the dense output.
//!
//! This file holds the driver [`Dopri5::solve`] that ties them together. Exceeding `max_steps`,
//! a step size underflow or a non-finite state is an error.

mod controller;
mod events;
mod output;
mod stepper;

pub use events::{Direction, Event, EventFunction, EventHit};

use crate::error::{require, Error, Result};
use controller::Controller;
use events::EventState;
use output::{near, Output};
use stepper::Step;

/// A first-order system y' = f(t, y) of any dimension (the dimension is that of y0).
pub trait System {
    /// Write f(t, y) into `dy` (same length as `y`).
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
}

impl<F: Fn(f64, &[f64], &mut [f64])> System for F {
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self(t, y, dy)
    }
}

/// Accuracy and work limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance, > 0.
    pub atol: f64,
    /// Largest step (> 0, may be infinite).
    pub h_max: f64,
    /// First step; `None`: chosen by the estimate of HNW I §II.4.
    pub h_init: Option<f64>,
    /// Most steps (accepted + rejected) before giving up with an error.
    pub max_steps: u64,
    /// Fixed step size (no error control), for convergence studies.
    pub fixed_step: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options { rtol: 1e-9, atol: 1e-12, h_max: f64::INFINITY, h_init: None, max_steps: 10_000_000, fixed_step: None }
    }
}

impl Options {
    pub fn validate(&self) -> Result<()> {
        require(self.rtol.is_finite() && self.rtol > 0.0, "rtol", self.rtol, "must be finite and > 0")?;
        require(self.atol.is_finite() && self.atol > 0.0, "atol", self.atol, "must be finite and > 0")?;
        require(self.h_max > 0.0, "h_max", self.h_max, "must be > 0")?;
        if let Some(h) = self.h_init {
            require(h.is_finite() && h > 0.0, "h_init", h, "must be finite and > 0")?;
        }
        if let Some(h) = self.fixed_step {
            require(h.is_finite() && h > 0.0, "fixed_step", h, "must be finite and > 0")?;
        }
        require(self.max_steps > 0, "max_steps", self.max_steps, "must be > 0")
    }
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub rhs_evaluations: u64,
    pub accepted_steps: u64,
    pub rejected_steps: u64,
}

/// The result of [`Dopri5::solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Final time (t_end, or the time of the terminal event).
    pub t: f64,
    /// Final state.
    pub y: Vec<f64>,
    /// The terminal event that stopped the integration, if any.
    pub terminated_by: Option<usize>,
    /// Reported events in time order.
    pub events: Vec<EventHit>,
    /// States at the stop times reached (each a step end).
    pub stops: Vec<(f64, Vec<f64>)>,
    /// States at the sample times reached (dense output).
    pub samples: Vec<(f64, Vec<f64>)>,
    pub stats: Stats,
}

/// The Dormand-Prince 5(4) integrator with its events and output times.
pub struct Dopri5<'a> {
    pub options: Options,
    pub events: Vec<Event<'a>>,
    /// Increasing times the steps land on exactly.
    pub stop_times: Vec<f64>,
    /// Increasing times filled from the dense output.
    pub sample_times: Vec<f64>,
}

impl<'a> Dopri5<'a> {
    pub fn new(options: Options) -> Dopri5<'a> {
        Dopri5 { options, events: Vec::new(), stop_times: Vec::new(), sample_times: Vec::new() }
    }
    pub fn with_event(mut self, e: Event<'a>) -> Self {
        self.events.push(e);
        self
    }
    pub fn with_stop_times(mut self, t: Vec<f64>) -> Self {
        self.stop_times = t;
        self
    }
    pub fn with_sample_times(mut self, t: Vec<f64>) -> Self {
        self.sample_times = t;
        self
    }

    /// Integrate from (t0, y0) to t_end > t0.
    pub fn solve<S: System + ?Sized>(&self, sys: &S, t0: f64, y0: &[f64], t_end: f64) -> Result<Solution> {
        self.check_inputs(t0, y0, t_end)?;
        let o = &self.options;
        let mut stats = Stats::default();
        let (mut t, mut y, mut f) = (t0, y0.to_vec(), vec![0.0; y0.len()]);
        sys.rhs(t, &y, &mut f);
        stats.rhs_evaluations += 1;
        check_finite(&f, t, "f(t0, y0)")?;
        let mut out = Output::new(&self.stop_times, &self.sample_times, t0, &y);
        let mut ev = EventState::new(&self.events, t, &y);
        let mut events: Vec<EventHit> = Vec::new();
        let mut h = match (o.fixed_step, o.h_init) {
            (Some(h), _) | (None, Some(h)) => h.min(o.h_max),
            _ => stepper::initial_step(sys, t, &y, &f, o, &mut stats),
        };
        let (mut st, mut ctl) = (Step::new(t, y0.len()), Controller::new(o.fixed_step));
        let mut landing: Option<Landing> = None;
        for _ in 0..o.max_steps {
            out.reach_stops_near(t, &y);
            if near(t_end, t) {
                return Ok(finish(t_end, y, None, events, out, stats));
            }
            let target = out.target(t_end);
            let h_try = trial_step(h, o, t, target, landing.is_some())?;
            st.take(sys, t, &y, &f, h_try, o);
            stats.rhs_evaluations += 6;
            let hits_target = landing.is_none() && h_try == target - t;
            let err = ctl.error(st.err);
            if err > 1.0 {
                stats.rejected_steps += 1;
                h = ctl.rejected(h_try, err);
                landing = None;
                continue;
            }
            let h_next = ctl.accepted(h_try, err);
            check_finite(&st.y1, st.t1(), "the state")?;
            ev.evaluate_end(&st);
            // A switching surface crossed inside the step: discard it and land on the root.
            if let Some((tr, index)) = ev.switching_crossing(&st, t) {
                if let Some(next) = Landing::attempt(landing, index, h_next) {
                    (landing, h) = (Some(next), tr - t);
                    stats.rejected_steps += 1;
                    continue;
                }
            }
            stats.accepted_steps += 1;
            let landed = landing.take().map(|l| (l.index, l.h_after));
            let (hits, terminal) = ev.hits(&st, landed.map(|l| l.0));
            let t_stop = match terminal {
                Some((tt, _)) => tt,
                // Sample times equal to t_end up to rounding belong to the last step.
                None if hits_target && target == t_end => t_end + 4.0 * f64::EPSILON * t_end.abs(),
                None => st.t1(),
            };
            out.fill_samples(&st, t_stop);
            events.extend(hits);
            if let Some((tt, index)) = terminal {
                let yt = events.last().map(|e| e.y.clone()).unwrap_or_default();
                return Ok(finish(tt, yt, Some(index), events, out, stats));
            }
            t = if hits_target { target } else { st.t1() };
            y.copy_from_slice(&st.y1);
            f.copy_from_slice(&st.f1);
            ev.advance(landed.map(|l| l.0));
            if hits_target {
                out.landed_on(target, t, &y);
            }
            h = landed.map_or(h_next, |l| l.1.max(h_next));
            if t >= t_end {
                out.reach_stops_near(t, &y); // stop times equal to t_end up to rounding
                return Ok(finish(t, y, None, events, out, stats));
            }
        }
        Err(not_converged(format!("max_steps = {} exceeded at t = {t} (t_end = {t_end})", o.max_steps)))
    }

    fn check_inputs(&self, t0: f64, y0: &[f64], t_end: f64) -> Result<()> {
        self.options.validate()?;
        require(t0.is_finite(), "t0", t0, "must be finite")?;
        require(t_end.is_finite() && t_end > t0, "t_end", t_end, "must be finite and > t0")?;
        require(!y0.is_empty(), "y0", "[]", "the state must have at least one component")?;
        if let Some((i, v)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::param(&format!("y0[{i}]"), v, "must be finite"));
        }
        Ok(())
    }
}

/// The trial step from t: h capped by h_max and, unless landing on a switching surface,
/// clipped to land exactly on `target` (the next stop time or t_end).
fn trial_step(h: f64, o: &Options, t: f64, target: f64, landing: bool) -> Result<f64> {
    let mut h_try = h.min(o.h_max);
    if !landing && t + h_try * (1.0 + 1e-12) >= target {
        h_try = target - t;
    }
    if h_try.is_nan() || h_try <= 2.0 * f64::EPSILON * t.abs() {
        return Err(not_converged(format!("step size underflow (h = {h_try:e}) at t = {t}")));
    }
    Ok(h_try)
}

/// A switching event being landed on: its index, the step proposed before landing, attempts.
#[derive(Clone, Copy)]
struct Landing {
    index: usize,
    h_after: f64,
    attempts: u32,
}

impl Landing {
    /// The next attempt to land on switching event `index` after `prev` (none after 4
    /// attempts: the step is then accepted as it is); `h_next` is the step proposed now.
    fn attempt(prev: Option<Landing>, index: usize, h_next: f64) -> Option<Landing> {
        let attempts = prev.map_or(0, |l| l.attempts);
        let h_after = prev.map_or(h_next, |l| l.h_after);
        (attempts < 4).then_some(Landing { index, h_after, attempts: attempts + 1 })
    }
}

fn finish(
    t: f64,
    y: Vec<f64>,
    terminated_by: Option<usize>,
    events: Vec<EventHit>,
    out: Output,
    stats: Stats,
) -> Solution {
    Solution { t, y, terminated_by, events, stops: out.stops, samples: out.samples, stats }
}

fn not_converged(detail: String) -> Error {
    Error::NotConverged { method: "Dormand-Prince 5(4)".into(), detail }
}

fn check_finite(v: &[f64], t: f64, what: &str) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::Numerical {
            context: "Dormand-Prince 5(4)".into(),
            detail: format!("{what} is not finite at t = {t}: {v:?}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_decay_to_tolerance() {
        let sys = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0];
        let sol = Dopri5::new(Options { rtol: 1e-10, atol: 1e-14, ..Default::default() })
            .solve(&sys, 0.0, &[1.0], 5.0)
            .unwrap();
        assert_eq!(sol.t, 5.0);
        assert!((sol.y[0] - (-5f64).exp()).abs() < 1e-11, "{}", sol.y[0] - (-5f64).exp());
    }

    #[test]
    fn dense_output_events_and_stops() {
        // Harmonic oscillator y = (cos t, -sin t): u = cos t falls through 0 at t = π/2 + kπ.
        let sys = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
        };
        let stops: Vec<f64> = (1..=3).map(|k| k as f64).collect();
        let samples: Vec<f64> = (0..=20).map(|k| 0.37 * k as f64).collect();
        let solver = Dopri5::new(Options { rtol: 1e-11, atol: 1e-13, ..Default::default() })
            .with_event(Event::new(|_t, y: &[f64]| y[0], Direction::Falling))
            .with_event(Event::new(|_t, y: &[f64]| y[1], Direction::Rising).terminal())
            .with_stop_times(stops)
            .with_sample_times(samples);
        let sol = solver.solve(&sys, 0.0, &[1.0, 0.0], 10.0).unwrap();
        // u' = -sin t rises through 0 at t = π: terminal.
        assert_eq!(sol.terminated_by, Some(1));
        assert!((sol.t - std::f64::consts::PI).abs() < 1e-10);
        let falls: Vec<&EventHit> = sol.events.iter().filter(|e| e.index == 0).collect();
        assert_eq!(falls.len(), 1);
        assert!((falls[0].t - std::f64::consts::FRAC_PI_2).abs() < 1e-10);
        assert_eq!(sol.stops.len(), 3);
        for (t, y) in &sol.stops {
            assert!((y[0] - t.cos()).abs() < 1e-10);
        }
        assert_eq!(sol.samples.len(), 9); // 0, 0.37, ..., 2.96 < π
        for (t, y) in &sol.samples {
            assert!((y[0] - t.cos()).abs() < 1e-9 && (y[1] + t.sin()).abs() < 1e-9, "t={t}");
        }
    }

    #[test]
    fn max_steps_is_an_error() {
        let sys = |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = y[0].cos();
        let r = Dopri5::new(Options { max_steps: 10, h_max: 0.01, ..Default::default() }).solve(&sys, 0.0, &[0.0], 1.0);
        assert!(matches!(r, Err(Error::NotConverged { .. })));
    }
}
