//! Events of the integrator: functions g(t, y) whose sign changes over an accepted step are
//! located on the step's dense output by Brent's method ([`crate::dynamics::brent`]) to ≈1e-13
//! in t. A *switching* event (a surface where f is not smooth, e.g. contact loss at u = -1,
//! where (1+u)_+^n has a singular derivative for n < 1) makes the integrator discard the step
//! that straddles it and step exactly to the located root, then restart there (the FSAL
//! derivative stays valid because f is continuous), so no step ever straddles the kink. Two
//! crossings inside one step are not seen: bound the step with `h_max` if that matters.
//! (Event location on the continuous extension: Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! 2nd ed., §II.6; restart at discontinuities: ibid.)

use super::stepper::Step;
use crate::dynamics::brent::brent;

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

/// An event function g(t, y), boxed.
pub type EventFunction<'a> = Box<dyn Fn(f64, &[f64]) -> f64 + 'a>;

/// An event function g(t, y) = 0.
pub struct Event<'a> {
    /// g(t, y).
    pub function: EventFunction<'a>,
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

/// The signs of every g at the current step start and end.
pub(super) struct EventState<'e, 'a> {
    events: &'e [Event<'a>],
    /// g at the step start (the post-crossing sign after a restart).
    g_start: Vec<f64>,
    /// Sign of g at the step start; `None` for a g exactly zero at t0, which takes its sign
    /// from the end of the first step.
    sign_start: Vec<Option<bool>>,
    g_end: Vec<f64>,
    buf: Vec<f64>,
}

impl<'e, 'a> EventState<'e, 'a> {
    pub fn new(events: &'e [Event<'a>], t: f64, y: &[f64]) -> Self {
        let g_start: Vec<f64> = events.iter().map(|e| (e.function)(t, y)).collect();
        let sign_start = g_start.iter().map(|&g| (g != 0.0).then_some(g > 0.0)).collect();
        EventState { events, g_start, sign_start, g_end: vec![0.0; events.len()], buf: vec![0.0; y.len()] }
    }

    /// Evaluate every g at the end of the trial step `st`.
    pub fn evaluate_end(&mut self, st: &Step) {
        for (g, e) in self.g_end.iter_mut().zip(self.events) {
            *g = (e.function)(st.t1(), &st.y1);
        }
    }

    fn crossed(&self, i: usize) -> bool {
        self.sign_start[i].is_some_and(|s| (self.g_end[i] >= 0.0) != s)
    }

    /// The root of g_i on the step's dense output.
    fn locate(&mut self, i: usize, st: &Step) -> f64 {
        let e = &self.events[i];
        locate(e, st, self.g_start[i], self.sign_start[i] == Some(true), self.g_end[i], &mut self.buf)
    }

    /// The earliest crossing of a switching surface strictly inside the step from t: (time, index).
    pub fn switching_crossing(&mut self, st: &Step, t: f64) -> Option<(f64, usize)> {
        let mut land_at: Option<(f64, usize)> = None;
        for i in 0..self.events.len() {
            if self.events[i].switching && self.crossed(i) {
                let tr = self.locate(i, st);
                let tol = root_tol(st.t1());
                let inside = tr > t + tol && tr < st.t1() - tol;
                if inside && land_at.is_none_or(|(tl, _)| tr < tl) {
                    land_at = Some((tr, i));
                }
            }
        }
        land_at
    }

    /// The reported crossings of the accepted step `st` in time order, up to and including the
    /// first terminal one, whose (time, index) is returned too. `landed`: the switching event
    /// the step was shortened to land on (its crossing is at the step end).
    pub fn hits(&mut self, st: &Step, landed: Option<usize>) -> (Vec<EventHit>, Option<(f64, usize)>) {
        let mut hits: Vec<EventHit> = Vec::new();
        for i in 0..self.events.len() {
            if landed == Some(i) {
                let rising = self.sign_start[i] == Some(false);
                if self.events[i].reports(rising) {
                    hits.push(EventHit { index: i, t: st.t1(), y: st.y1.clone(), rising });
                }
                continue;
            }
            if !self.crossed(i) {
                continue;
            }
            let rising = self.g_end[i] >= 0.0;
            if !self.events[i].reports(rising) {
                continue;
            }
            let tr = self.locate(i, st);
            let mut yr = vec![0.0; st.y1.len()];
            st.dense(tr, &mut yr);
            hits.push(EventHit { index: i, t: tr, y: yr, rising });
        }
        hits.sort_by(|a, b| a.t.partial_cmp(&b.t).unwrap());
        let mut terminal = None;
        if let Some(p) = hits.iter().position(|hit| self.events[hit.index].terminal) {
            terminal = Some((hits[p].t, hits[p].index));
            hits.truncate(p + 1);
        }
        (hits, terminal)
    }

    /// Move to the next step: its start signs are this step's end signs (flipped for the
    /// switching surface `landed` on, whose g is zero up to rounding there).
    pub fn advance(&mut self, landed: Option<usize>) {
        for i in 0..self.events.len() {
            self.g_start[i] = self.g_end[i];
            self.sign_start[i] =
                Some(if landed == Some(i) { self.sign_start[i] == Some(false) } else { self.g_end[i] >= 0.0 });
        }
    }
}

/// The root of g on the step's dense output, bracketed by the step start (whose sign is
/// `sign_start`) and the step end.
fn locate(e: &Event, st: &Step, g0: f64, sign_start: bool, g1: f64, buf: &mut [f64]) -> f64 {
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

/// The absolute tolerance in t of located roots near t.
fn root_tol(t: f64) -> f64 {
    1e-13_f64.max(4.0 * f64::EPSILON * t.abs())
}
