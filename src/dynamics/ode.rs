//! Adaptive explicit Runge-Kutta integration of y' = f(t, y), y ∈ ℝ^d, with dense output and
//! event location.
//!
//! Method: Dormand-Prince 5(4) (Dormand & Prince 1980, J. Comput. Appl. Math. 6:19-26;
//! coefficients as in Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., Table II.5.2),
//! 7 stages with FSAL (6 new evaluations per step), local extrapolation (the 5th-order solution
//! is propagated), error norm ‖e_i / (atol + rtol·max(|y_i|, |y_i^new|))‖_2/√d, step factor
//! 0.9·err^(-1/5) clamped to [0.2, 10] (no growth right after a rejection).
//! Dense output: the 4th-order continuous extension of Hairer, Nørsett & Wanner I, §II.6
//! (their code DOPRI5, `contd5`), which is exact at both step ends.
//!
//! Events: functions g(t, y) with a direction; a sign change over an accepted step is located
//! on the dense output by Brent's method (Brent 1973, `zeroin`) to ≈1e-13 in t. A *switching*
//! event (a surface where f is not smooth, e.g. contact loss at u = -1, where (1+u)_+^n has a
//! singular derivative for n < 1) makes the integrator discard the step that straddles it and
//! step exactly to the located root, then restart there (the FSAL derivative stays valid because
//! f is continuous), so no step ever straddles the kink. Two crossings inside one step are not
//! seen: bound the step with `h_max` if that matters.
//!
//! Stop times are hit exactly (the step is shortened to land on them), e.g. Poincaré sections
//! at multiples of the forcing period; sample times are filled from the dense output.
//! Exceeding `max_steps`, a step size underflow or a non-finite state is an error.

use crate::error::{require, Error, Result};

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

/// Which sign changes of g an event reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g goes from negative to positive.
    Rising,
    /// g goes from positive to negative.
    Falling,
    /// Either.
    Both,
}

/// An event function g(t, y) = 0.
pub struct Event<'a> {
    /// g(t, y).
    pub function: Box<dyn Fn(f64, &[f64]) -> f64 + 'a>,
    /// Crossings reported (and, if terminal, stopping).
    pub direction: Direction,
    /// Stop the integration at the first reported crossing.
    pub terminal: bool,
    /// g = 0 is a surface where f is not smooth: restart the integration exactly there
    /// (at every crossing, whatever `direction`).
    pub switching: bool,
}

impl<'a> Event<'a> {
    /// A non-terminal, non-switching event.
    pub fn new(function: impl Fn(f64, &[f64]) -> f64 + 'a, direction: Direction) -> Event<'a> {
        Event { function: Box::new(function), direction, terminal: false, switching: false }
    }
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }
    pub fn switching(mut self) -> Self {
        self.switching = true;
        self
    }
    fn reports(&self, rising: bool) -> bool {
        match self.direction {
            Direction::Both => true,
            Direction::Rising => rising,
            Direction::Falling => !rising,
        }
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

/// One located event.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// Index of the event in the solver's list.
    pub index: usize,
    pub t: f64,
    pub y: Vec<f64>,
    /// g went from negative to positive.
    pub rising: bool,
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

// Butcher tableau, HNW I Table II.5.2 (Dormand & Prince 1980).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// b - b̂: the 5th-order weights (row 7 of A) minus the embedded 4th-order ones.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense output coefficients (HNW I §II.6, DOPRI5 `d1..d7`).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One trial step: its end, error estimate and dense-output polynomial.
struct Step {
    t0: f64,
    h: f64,
    y1: Vec<f64>,
    /// f(t0+h, y1) (the FSAL stage).
    f1: Vec<f64>,
    err: f64,
    /// y(t0 + θh) = r0 + θ(r1 + (1-θ)(r2 + θ(r3 + (1-θ) r4))).
    r: [Vec<f64>; 5],
}

impl Step {
    fn dense(&self, t: f64, out: &mut [f64]) {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let [r0, r1, r2, r3, r4] = &self.r;
        for i in 0..out.len() {
            out[i] = r0[i] + th * (r1[i] + th1 * (r2[i] + th * (r3[i] + th1 * r4[i])));
        }
    }
    fn t1(&self) -> f64 {
        self.t0 + self.h
    }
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

    /// One trial step from (t, y) with f0 = f(t, y), written into `st` (buffers reused).
    fn step<S: System + ?Sized>(
        &self,
        sys: &S,
        t: f64,
        y: &[f64],
        f0: &[f64],
        h: f64,
        k: &mut [Vec<f64>; 7],
        st: &mut Step,
    ) {
        let d = y.len();
        k[0].copy_from_slice(f0);
        let ys = &mut st.y1;
        for s in 1..7 {
            for i in 0..d {
                let mut acc = 0.0;
                for j in 0..s {
                    acc += A[s][j] * k[j][i];
                }
                ys[i] = y[i] + h * acc;
            }
            sys.rhs(t + C[s] * h, ys, &mut k[s]);
        }
        // ys now holds y1 (stage 7 is evaluated at the 5th-order solution).
        let o = &self.options;
        let mut sum = 0.0;
        let [r0, r1, r2, r3, r4] = &mut st.r;
        for i in 0..d {
            let mut e = 0.0;
            let mut dd = 0.0;
            for s in 0..7 {
                e += E[s] * k[s][i];
                dd += D[s] * k[s][i];
            }
            let sc = o.atol + o.rtol * y[i].abs().max(ys[i].abs());
            sum += (h * e / sc).powi(2);
            r0[i] = y[i];
            r1[i] = ys[i] - y[i];
            r2[i] = h * k[0][i] - r1[i];
            r3[i] = r1[i] - h * k[6][i] - r2[i];
            r4[i] = h * dd;
        }
        st.f1.copy_from_slice(&k[6]);
        let err = (sum / d as f64).sqrt();
        st.err = if err.is_nan() { f64::INFINITY } else { err };
        st.t0 = t;
        st.h = h;
    }

    /// Initial step estimate (HNW I §II.4, "starting step size", order 5).
    fn initial_step<S: System + ?Sized>(&self, sys: &S, t: f64, y: &[f64], f0: &[f64], stats: &mut Stats) -> f64 {
        let o = &self.options;
        let d = y.len() as f64;
        let sc: Vec<f64> = y.iter().map(|v| o.atol + o.rtol * v.abs()).collect();
        let norm = |v: &[f64]| (v.iter().zip(&sc).map(|(a, s)| (a / s).powi(2)).sum::<f64>() / d).sqrt();
        let (d0, d1) = (norm(y), norm(f0));
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        h0 = h0.min(o.h_max);
        let y1: Vec<f64> = y.iter().zip(f0).map(|(a, b)| a + h0 * b).collect();
        let mut f1 = vec![0.0; y.len()];
        sys.rhs(t + h0, &y1, &mut f1);
        stats.rhs_evaluations += 1;
        let diff: Vec<f64> = f1.iter().zip(f0).map(|(a, b)| a - b).collect();
        let d2 = norm(&diff) / h0;
        let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
        (100.0 * h0).min(h1).min(o.h_max)
    }

    /// Integrate from (t0, y0) to t_end > t0.
    pub fn solve<S: System + ?Sized>(&self, sys: &S, t0: f64, y0: &[f64], t_end: f64) -> Result<Solution> {
        let o = &self.options;
        o.validate()?;
        require(t0.is_finite(), "t0", t0, "must be finite")?;
        require(t_end.is_finite() && t_end > t0, "t_end", t_end, "must be finite and > t0")?;
        require(!y0.is_empty(), "y0", "[]", "the state must have at least one component")?;
        if let Some((i, v)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::param(&format!("y0[{i}]"), v, "must be finite"));
        }
        let d = y0.len();
        let mut stats = Stats::default();
        let mut t = t0;
        let mut y = y0.to_vec();
        let mut f = vec![0.0; d];
        sys.rhs(t, &y, &mut f);
        stats.rhs_evaluations += 1;
        check_finite(&f, t, "f(t0, y0)")?;

        let mut sol =
            Solution { t, y: y.clone(), terminated_by: None, events: vec![], stops: vec![], samples: vec![], stats };
        let mut next_sample = self.sample_times.iter().position(|&s| s >= t0).unwrap_or(self.sample_times.len());
        while next_sample < self.sample_times.len() && self.sample_times[next_sample] == t0 {
            sol.samples.push((t0, y.clone()));
            next_sample += 1;
        }
        let mut next_stop = self.stop_times.iter().position(|&s| s > t0).unwrap_or(self.stop_times.len());
        // Sign of each g at the current step start (the post-crossing sign after a restart).
        let mut g_start: Vec<f64> = self.events.iter().map(|e| (e.function)(t, &y)).collect();
        // An event exactly at zero at t0 takes its sign from the end of the first step.
        let mut sign_start: Vec<Option<bool>> = g_start.iter().map(|&g| (g != 0.0).then_some(g > 0.0)).collect();

        let mut h = match (o.fixed_step, o.h_init) {
            (Some(h), _) | (None, Some(h)) => h.min(o.h_max),
            _ => self.initial_step(sys, t, &y, &f, &mut stats),
        };
        let mut k: [Vec<f64>; 7] = std::array::from_fn(|_| vec![0.0; d]);
        let mut st = Step {
            t0: t,
            h: 0.0,
            y1: vec![0.0; d],
            f1: vec![0.0; d],
            err: 0.0,
            r: std::array::from_fn(|_| vec![0.0; d]),
        };
        let mut g_end = vec![0.0; self.events.len()];
        let mut steps = 0u64;
        let mut last_rejected = false;
        // A switching event being landed on: (index, proposed step after landing, attempts).
        let mut landing: Option<(usize, f64, u32)> = None;
        let mut gbuf = vec![0.0; d];

        loop {
            steps += 1;
            if steps > o.max_steps {
                return Err(Error::NotConverged {
                    method: "Dormand-Prince 5(4)".into(),
                    detail: format!("max_steps = {} exceeded at t = {t} (t_end = {t_end})", o.max_steps),
                });
            }
            // A stop (or t_end) within rounding of t (e.g. after a restart just before it) is reached.
            let near = |s: f64| s - t <= 4.0 * f64::EPSILON * t.abs().max(1.0);
            while next_stop < self.stop_times.len() && near(self.stop_times[next_stop]) {
                sol.stops.push((self.stop_times[next_stop], y.clone()));
                next_stop += 1;
            }
            if near(t_end) {
                sol.t = t_end;
                sol.y = y;
                sol.stats = stats;
                return Ok(sol);
            }
            // Clip to the next stop time / t_end, landing exactly.
            let target = if next_stop < self.stop_times.len() { self.stop_times[next_stop].min(t_end) } else { t_end };
            let mut h_try = h.min(o.h_max);
            if landing.is_none() && t + h_try * (1.0 + 1e-12) >= target {
                h_try = target - t;
            }
            if !(h_try > 2.0 * f64::EPSILON * t.abs()) {
                return Err(Error::NotConverged {
                    method: "Dormand-Prince 5(4)".into(),
                    detail: format!("step size underflow (h = {h_try:e}) at t = {t}"),
                });
            }
            self.step(sys, t, &y, &f, h_try, &mut k, &mut st);
            stats.rhs_evaluations += 6;
            let hits_target = landing.is_none() && h_try == target - t;
            let err = if o.fixed_step.is_some() { 0.0 } else { st.err };
            if err > 1.0 {
                stats.rejected_steps += 1;
                let fac = (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
                h = h_try * fac;
                last_rejected = true;
                landing = None;
                continue;
            }
            let h_next = match o.fixed_step {
                Some(hf) => hf,
                None => {
                    let fac_max = if last_rejected { 1.0 } else { 10.0 };
                    let fac = if err == 0.0 { fac_max } else { (0.9 * err.powf(-0.2)).clamp(0.2, fac_max) };
                    h_try * fac
                }
            };
            last_rejected = false;
            check_finite(&st.y1, st.t1(), "the state")?;

            // Event signs at the step end.
            for (g, e) in g_end.iter_mut().zip(&self.events) {
                *g = (e.function)(st.t1(), &st.y1);
            }
            let crossed = |i: usize| sign_start[i].is_some_and(|s| (g_end[i] >= 0.0) != s);
            // Earliest switching crossing strictly inside the step: discard and land on it.
            let mut land_at: Option<(f64, usize)> = None;
            for (i, e) in self.events.iter().enumerate() {
                if e.switching && crossed(i) {
                    let tr = self.locate(e, &st, g_start[i], sign_start[i] == Some(true), g_end[i], &mut gbuf);
                    let tol = root_tol(st.t1());
                    let inside = tr > t + tol && tr < st.t1() - tol;
                    if inside && land_at.map_or(true, |(tl, _)| tr < tl) {
                        land_at = Some((tr, i));
                    }
                }
            }
            if let Some((tr, i)) = land_at {
                let attempts = landing.map_or(0, |l| l.2);
                if attempts < 4 {
                    let saved = landing.map_or(h_next, |l| l.1);
                    landing = Some((i, saved, attempts + 1));
                    h = tr - t;
                    stats.rejected_steps += 1;
                    continue;
                }
            }
            // Accept the step.
            stats.accepted_steps += 1;
            let landed = landing.take();
            let mut terminal: Option<(f64, usize)> = None;
            let mut hits: Vec<EventHit> = Vec::new();
            for (i, e) in self.events.iter().enumerate() {
                let at_end = landed.map(|l| l.0) == Some(i);
                if at_end {
                    // Landed on a switching surface: the crossing is at the step end.
                    let rising = sign_start[i] == Some(false);
                    if e.reports(rising) {
                        hits.push(EventHit { index: i, t: st.t1(), y: st.y1.clone(), rising });
                    }
                    continue;
                }
                if !crossed(i) {
                    continue;
                }
                let rising = g_end[i] >= 0.0;
                if !e.reports(rising) {
                    continue;
                }
                let tr = self.locate(e, &st, g_start[i], sign_start[i] == Some(true), g_end[i], &mut gbuf);
                let mut yr = vec![0.0; d];
                st.dense(tr, &mut yr);
                hits.push(EventHit { index: i, t: tr, y: yr, rising });
            }
            hits.sort_by(|a, b| a.t.partial_cmp(&b.t).unwrap());
            if let Some(p) = hits.iter().position(|hit| self.events[hit.index].terminal) {
                terminal = Some((hits[p].t, hits[p].index));
                hits.truncate(p + 1);
            }
            let t_stop = terminal.map_or(st.t1(), |x| x.0);
            // Sample times equal to t_end up to rounding belong to the last step.
            let t_stop = if terminal.is_none() && hits_target && target == t_end {
                t_end + 4.0 * f64::EPSILON * t_end.abs()
            } else {
                t_stop
            };
            while next_sample < self.sample_times.len() && self.sample_times[next_sample] <= t_stop {
                let ts = self.sample_times[next_sample];
                let mut ys = vec![0.0; d];
                if ts == st.t1() {
                    ys.copy_from_slice(&st.y1)
                } else {
                    st.dense(ts, &mut ys)
                };
                sol.samples.push((ts, ys));
                next_sample += 1;
            }
            sol.events.extend(hits);
            if let Some((tt, idx)) = terminal {
                let yt = sol.events.last().unwrap().y.clone();
                sol.t = tt;
                sol.y = yt;
                sol.terminated_by = Some(idx);
                sol.stats = stats;
                return Ok(sol);
            }
            // Advance.
            t = if hits_target { target } else { st.t1() };
            y.copy_from_slice(&st.y1);
            f.copy_from_slice(&st.f1);
            for i in 0..self.events.len() {
                g_start[i] = g_end[i];
                sign_start[i] =
                    Some(if landed.map(|l| l.0) == Some(i) { sign_start[i] == Some(false) } else { g_end[i] >= 0.0 });
            }
            if hits_target && next_stop < self.stop_times.len() && target == self.stop_times[next_stop] {
                sol.stops.push((t, y.clone()));
                next_stop += 1;
                while next_stop < self.stop_times.len() && self.stop_times[next_stop] <= t {
                    next_stop += 1;
                }
            }
            h = landed.map_or(h_next, |l| l.1.max(h_next));
            if t >= t_end {
                // Stop times equal to t_end up to rounding.
                while next_stop < self.stop_times.len()
                    && self.stop_times[next_stop] - t <= 4.0 * f64::EPSILON * t.abs().max(1.0)
                {
                    sol.stops.push((self.stop_times[next_stop], y.clone()));
                    next_stop += 1;
                }
                sol.t = t;
                sol.y = y;
                sol.stats = stats;
                return Ok(sol);
            }
        }
    }

    /// The root of g on the step's dense output, bracketed by the step start (whose sign is
    /// `sign_start`) and the step end.
    fn locate(&self, e: &Event, st: &Step, g0: f64, sign_start: bool, g1: f64, buf: &mut [f64]) -> f64 {
        // After a restart on this surface g0 may be a rounding-level value of the wrong sign.
        let g0 = if (g0 >= 0.0) == sign_start {
            g0
        } else if sign_start {
            f64::MIN_POSITIVE
        } else {
            -f64::MIN_POSITIVE
        };
        let g = |tt: f64, buf: &mut [f64]| {
            st.dense(tt, buf);
            (e.function)(tt, buf)
        };
        brent(|tt| g(tt, buf), st.t0, st.t1(), g0, g1, root_tol(st.t1()))
    }
}

fn root_tol(t: f64) -> f64 {
    1e-13_f64.max(4.0 * f64::EPSILON * t.abs())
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

/// Brent's root finder on [a, b] with f(a) = fa, f(b) = fb of opposite signs (or one zero),
/// to an absolute tolerance `tol` (Brent 1973, ch. 4, `zeroin`).
pub fn brent(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64, tol: f64) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_cubic_root() {
        let r = brent(|x| x * x * x - 2.0, 0.0, 2.0, -2.0, 6.0, 1e-14);
        assert!((r - 2f64.cbrt()).abs() < 1e-13);
    }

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
